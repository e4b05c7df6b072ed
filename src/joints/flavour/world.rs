//! One call a frame: the joints and rapier's world stepped together (its `PhysicsWorld`, or
//! its pipeline and sets apart), with every contact in reach of the joints' bodies solved with
//! the joints, and rapier's multibodies checked first.

use super::apply::StepInputs;
use super::forces::{ForceField, Widened};
use super::rapier::math::Vector;
use super::rapier::prelude::{
    BroadPhaseBvh, CCDSolver, Collider, ColliderSet, EventHandler, ImpulseJointSet,
    IntegrationParameters, IslandManager, MultibodyJointSet, NarrowPhase, PhysicsHooks,
    PhysicsPipeline, PhysicsWorld, RigidBodyHandle, RigidBodySet, SoftBodySet,
};
use super::world_contacts::{WorldContacts, WorldParts, broad_phase_lacks_colliders};
use super::{NonholonomicError, NonholonomicJointSet, NonholonomicSolver};

/// The parts of rapier's world that [`NonholonomicSolver::contacts_in_reach`] reads, and
/// changes (the masses of bodies without one, and the solver groups it holds).
pub(crate) struct WorldMut<'a> {
    pub bodies: &'a mut RigidBodySet,
    pub colliders: &'a mut ColliderSet,
    pub impulse_joints: &'a ImpulseJointSet,
    /// Filled with every collider when rapier has not stepped them in yet.
    pub broad_phase: &'a mut BroadPhaseBvh,
    pub narrow_phase: &'a NarrowPhase,
    /// The user's hooks: a pair they filter out is not a contact.
    pub hooks: &'a dyn PhysicsHooks,
}

impl WorldMut<'_> {
    /// The parts the search for contacts reads.
    fn parts(&self) -> WorldParts<'_> {
        WorldParts {
            bodies: self.bodies,
            colliders: self.colliders,
            impulse_joints: self.impulse_joints,
            broad_phase: self.broad_phase,
            narrow_phase: self.narrow_phase,
            hooks: self.hooks,
        }
    }
}

impl NonholonomicSolver {
    /// One step of rapier's `world` with the joints: [`Self::step_with_contacts`] with the
    /// world's gravity, parameters and sets, `field`'s forces (`&()` for none), and every
    /// contact in reach of the joints' bodies (see [`Self::step_pipeline`]). A joint on a body that is a
    /// link of one of the world's multibodies is refused first
    /// ([`NonholonomicError::MultibodyLink`]), before anything moves. A joint's dynamic body
    /// that has no mass yet gets it from its colliders and additional mass first, as rapier
    /// would give it in its step (no `recompute_mass_properties_from_colliders` needed).
    ///
    /// ```
    /// use nhfork::joints::f64::prelude::*;
    ///
    /// let mut world = PhysicsWorld::default();
    /// world.gravity = Vector::ZERO;
    /// let sleigh = world.bodies.insert(
    ///     RigidBodyBuilder::dynamic()
    ///         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
    ///         .linvel(Vector::new(1.0, 0.25)),
    /// );
    /// let mut joints = NonholonomicJointSet::new();
    /// let knife = joints.insert(
    ///     KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0)),
    /// );
    /// let mut solver = NonholonomicSolver::new();
    /// for _ in 0..60 {
    ///     solver.step_world(&mut joints, &mut world, &())?;
    /// }
    /// assert!(joints.residual(&world.bodies, knife).unwrap().abs() < 1e-15);
    /// # Ok::<(), NonholonomicError>(())
    /// ```
    pub fn step_world(
        &mut self,
        joints: &mut NonholonomicJointSet,
        world: &mut PhysicsWorld,
        field: &dyn ForceField,
    ) -> Result<(), NonholonomicError> {
        let w = world;
        self.step_pipeline(
            &mut w.physics_pipeline,
            w.gravity,
            &w.integration_parameters,
            &mut w.islands,
            &mut w.broad_phase,
            &mut w.narrow_phase,
            &mut w.bodies,
            &mut w.colliders,
            &mut w.impulse_joints,
            &mut w.multibody_joints,
            &mut w.soft_bodies,
            &mut w.ccd_solver,
            joints,
            field,
            &(),
            &(),
        )
    }

    /// [`Self::step_world`] with rapier's pipeline and sets apart, as
    /// [`PhysicsPipeline::step`] takes them, the joint set and the force field after them,
    /// then the hooks and the event handler rapier's step is given.
    ///
    /// Every contact of a joint's body that rapier's broad phase holds in reach of the step is
    /// solved with the joints, by the impact law (with the colliders' friction): with fixed and
    /// kinematic bodies' colliders, with other knife-edge bodies, and with plain dynamic
    /// bodies, which join the joints' group for the steps in which they may touch. While the
    /// joints solve a body's contacts its colliders are held in no solver group (rapier's
    /// narrow phase still finds their contacts and sends their events); a collider leaving
    /// the joints' reach gets its own groups back. A pair that the hooks' `filter_contact_pair`
    /// drops, or keeps from the solver (for colliders with
    /// `ActiveHooks::FILTER_CONTACT_PAIRS`), is no contact for the joints either.
    ///
    /// The search reads rapier's broad phase, which rapier updates only in its step. It fills
    /// the broad phase first where it lacks a collider (a world's first step, a collider
    /// added or enabled since) or where a joint's body moved out of its box since. It does not
    /// notice a body without joints moved by `set_position`, or a new collider in the slot
    /// of one removed since rapier's last step: for that one step such a collider is met
    /// where rapier last saw it.
    ///
    /// ```
    /// use nhfork::joints::f64::prelude::*;
    ///
    /// let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    /// let sleigh = bodies.insert(RigidBodyBuilder::dynamic().linvel(Vector::new(1.0, 0.0)));
    /// let shape = ColliderBuilder::cuboid(0.4, 0.2).restitution(1.0).friction(0.0);
    /// colliders.insert_with_parent(shape, sleigh, &mut bodies);
    /// let crate_ = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(1.5, 0.0)));
    /// let shape = ColliderBuilder::cuboid(0.25, 0.25).restitution(1.0).friction(0.0);
    /// colliders.insert_with_parent(shape, crate_, &mut bodies);
    /// let mut joints = NonholonomicJointSet::new();
    /// joints.insert(KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)));
    /// let (mut pipeline, mut solver) = (PhysicsPipeline::new(), NonholonomicSolver::new());
    /// let (mut islands, mut broad_phase, mut narrow_phase) =
    ///     (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
    /// let (mut impulse_joints, mut multibody_joints) =
    ///     (ImpulseJointSet::new(), MultibodyJointSet::new());
    /// let (mut soft_bodies, mut ccd) = (SoftBodySet::new(), CCDSolver::new());
    /// let params = IntegrationParameters::default();
    /// for _ in 0..120 {
    ///     solver.step_pipeline(
    ///         &mut pipeline, Vector::ZERO, &params, &mut islands, &mut broad_phase,
    ///         &mut narrow_phase, &mut bodies, &mut colliders, &mut impulse_joints,
    ///         &mut multibody_joints, &mut soft_bodies, &mut ccd, &mut joints, &(), &(), &(),
    ///     )?;
    /// }
    /// // The sleigh knocked the crate along (e = 1: at rapier's default e = 0 the two would
    /// // go on together, the crate held on the sleigh's face).
    /// assert!(bodies[crate_].linvel().x > 0.5);
    /// # Ok::<(), NonholonomicError>(())
    /// ```
    // Rapier's own `PhysicsPipeline::step` takes its sets one by one too.
    #[allow(clippy::too_many_arguments)]
    pub fn step_pipeline(
        &mut self,
        pipeline: &mut PhysicsPipeline,
        gravity: Vector,
        params: &IntegrationParameters,
        islands: &mut IslandManager,
        broad_phase: &mut BroadPhaseBvh,
        narrow_phase: &mut NarrowPhase,
        bodies: &mut RigidBodySet,
        colliders: &mut ColliderSet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
        soft_bodies: &mut SoftBodySet,
        ccd_solver: &mut CCDSolver,
        joints: &mut NonholonomicJointSet,
        field: &dyn ForceField,
        hooks: &dyn PhysicsHooks,
        events: &dyn EventHandler,
    ) -> Result<(), NonholonomicError> {
        self.check_multibody_joints(joints, multibody_joints)?;
        // Before the search for contacts, which reads the bodies' velocities.
        self.transaction.begin(bodies, joints)?;
        let world = WorldMut {
            bodies: &mut *bodies,
            colliders: &mut *colliders,
            impulse_joints,
            broad_phase: &mut *broad_phase,
            narrow_phase,
            hooks,
        };
        let contacts = self.contacts_in_reach(joints, world, params, gravity);
        let rapier_step = |b: &mut RigidBodySet, ij: &mut ImpulseJointSet, g: Vector| {
            pipeline.step(
                g,
                params,
                islands,
                broad_phase,
                narrow_phase,
                b,
                colliders,
                ij,
                multibody_joints,
                soft_bodies,
                ccd_solver,
                hooks,
                events,
            );
        };
        let field = Widened::new(field);
        let step = StepInputs::new(params, gravity, &field, Some(&contacts));
        let stepped = self.step_begun(joints, bodies, impulse_joints, step, rapier_step);
        // The search's lists, for the next step's to fill.
        self.found_contacts = contacts;
        stepped
    }

    /// The contacts in reach of the joints' bodies over a step of `params.dt`, the bodies that
    /// will touch given their mass, and rapier's solver kept off their colliders (see
    /// [`Self::step_pipeline`]).
    pub(crate) fn contacts_in_reach(
        &mut self,
        joints: &NonholonomicJointSet,
        world: WorldMut,
        params: &IntegrationParameters,
        gravity: Vector,
    ) -> WorldContacts {
        give_mass(joints, world.bodies, world.colliders);
        let mut contacts = std::mem::take(&mut self.found_contacts);
        let (held, scratch, every) = (&self.held, &mut self.contact_search, self.every_contact);
        let mut search = |contacts: &mut WorldContacts, world: &WorldMut| {
            contacts.search(
                scratch,
                joints,
                world.parts(),
                params.dt,
                gravity,
                params.prediction_distance(),
                every,
                &|h, c: &Collider| held.own_groups(h, c),
            )
        };
        // Rapier fills its broad phase only in its step: a world's first, a collider added
        // since, or (found by the search) a searched body moved far since, is put in here.
        if broad_phase_lacks_colliders(world.parts()) {
            fill_broad_phase(world.broad_phase, world.colliders, params);
        }
        search(&mut contacts, &world);
        if contacts.missed_unstepped_colliders() {
            fill_broad_phase(world.broad_phase, world.colliders, params);
            search(&mut contacts, &world);
        }
        let WorldMut {
            bodies, colliders, ..
        } = world;
        give_mass_to(contacts.moving_bodies(), bodies, colliders);
        self.hold_colliders(contacts.moving_bodies(), bodies, colliders);
        contacts
    }

    /// Whether [`Self::step_pipeline`] solves the contacts of every awake dynamic body, not
    /// only those in reach of the joints' bodies (rapier's solver then resolves none: every
    /// impact is at its time, as the joints' step finds it). Off by default: a plain body
    /// away from the knife-edge bodies is rapier's, which bounces it at the end of a step.
    pub fn set_every_contact(&mut self, every: bool) {
        self.every_contact = every;
    }

    /// Keeps rapier's solver off the contacts the joints solve: the colliders of the dynamic
    /// `moving` bodies are held in no solver group (their own groups kept, and given back when
    /// the body leaves the joints' contacts).
    fn hold_colliders(
        &mut self,
        moving: &[RigidBodyHandle],
        bodies: &RigidBodySet,
        colliders: &mut ColliderSet,
    ) {
        // In the order of `moving`: rapier's contact order follows the order in which
        // colliders are changed.
        let wanted = moving
            .iter()
            .filter_map(|h| bodies.get(*h).filter(|b| b.is_dynamic()))
            .flat_map(|b| b.colliders().iter().copied());
        self.held.hold(wanted, colliders);
    }

    /// The first enabled joint with a body that is a link of a multibody of
    /// `multibody_joints`, as [`NonholonomicError::MultibodyLink`]; the closure forms of the
    /// step, which do not see rapier's multibodies, can call it themselves.
    pub fn check_multibody_joints(
        &self,
        joints: &NonholonomicJointSet,
        multibody_joints: &MultibodyJointSet,
    ) -> Result<(), NonholonomicError> {
        for (joint, j) in joints.iter().filter(|(_, j)| j.enabled) {
            for body in j.kind.bodies().into_iter().flatten() {
                if multibody_joints.rigid_body_link(body).is_some() {
                    return Err(NonholonomicError::MultibodyLink { joint, body });
                }
            }
        }
        Ok(())
    }
}

/// Each dynamic body of an enabled joint with no mass yet, its mass properties computed from
/// its colliders and additional mass (rapier does it only inside its step).
fn give_mass(joints: &NonholonomicJointSet, bodies: &mut RigidBodySet, colliders: &ColliderSet) {
    for (_, j) in joints.iter().filter(|(_, j)| j.enabled) {
        give_mass_to(j.kind.bodies().iter().flatten(), bodies, colliders);
    }
}

/// [`give_mass`] for the dynamic bodies of `handles`.
fn give_mass_to<'h>(
    handles: impl IntoIterator<Item = &'h RigidBodyHandle>,
    bodies: &mut RigidBodySet,
    colliders: &ColliderSet,
) {
    for &body in handles {
        // `get_mut` marks the body changed for rapier: taken only when there is work.
        let massless = bodies
            .get(body)
            .is_some_and(|b| b.is_dynamic() && b.mass() == 0.0);
        if let Some(rb) = bodies.get_mut(body).filter(|_| massless) {
            rb.recompute_mass_properties_from_colliders(colliders);
        }
    }
}

/// Every enabled collider's box put into rapier's broad phase as it is now (those rapier
/// would skip for a box that is not finite are skipped too).
fn fill_broad_phase(
    broad_phase: &mut BroadPhaseBvh,
    colliders: &ColliderSet,
    params: &IntegrationParameters,
) {
    for (h, co) in colliders.iter_enabled() {
        let aabb = co.compute_aabb();
        if aabb.mins.is_finite() && aabb.maxs.is_finite() {
            broad_phase.set_aabb(params, h, aabb);
        }
    }
}
