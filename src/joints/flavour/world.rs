//! One call a frame: the joints and rapier's whole `PhysicsWorld` stepped together, with
//! rapier's multibodies checked first.

use super::forces::ForceField;
use super::rapier::prelude::{
    ColliderSet, InteractionGroups, MultibodyJointSet, PhysicsWorld, RigidBodyHandle, RigidBodySet,
};
use super::world_contacts::{WorldContacts, WorldParts};
use super::{NonholonomicError, NonholonomicJointSet, NonholonomicSolver};

impl NonholonomicSolver {
    /// One step of rapier's `world` with the joints: [`Self::step`] with the world's gravity,
    /// parameters and sets, and `field`'s forces (`&()` for none). A joint on a body that is a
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
    /// world.bodies[sleigh].recompute_mass_properties_from_colliders(&world.colliders);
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
        self.check_multibody_joints(joints, &world.multibody_joints)?;
        give_mass(joints, &mut world.bodies, &world.colliders);
        let PhysicsWorld {
            gravity,
            integration_parameters,
            physics_pipeline,
            islands,
            broad_phase,
            narrow_phase,
            bodies,
            colliders,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            ..
        } = world;
        let params = *integration_parameters;
        let parts = WorldParts {
            bodies,
            colliders,
            impulse_joints,
            broad_phase,
            narrow_phase,
        };
        let held = &self.held;
        let contacts = WorldContacts::new(
            joints,
            parts,
            params.dt,
            *gravity,
            params.prediction_distance(),
            &|h, c| held.get(&h).copied().unwrap_or(c.solver_groups()),
        );
        give_mass_to(contacts.moving_bodies(), bodies, colliders);
        self.hold_colliders(contacts.moving_bodies(), bodies, colliders);
        self.step_with_contacts(
            joints,
            bodies,
            impulse_joints,
            &params,
            *gravity,
            field,
            &contacts,
            |b, ij, g| {
                physics_pipeline.step(
                    g, &params, islands, broad_phase, narrow_phase, b, colliders, ij,
                    multibody_joints, soft_bodies, ccd_solver, &(), &(),
                );
            },
        )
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
        let wanted: std::collections::HashSet<_> = moving
            .iter()
            .filter_map(|h| bodies.get(*h).filter(|b| b.is_dynamic()))
            .flat_map(|b| b.colliders().iter().copied())
            .collect();
        self.held.retain(|h, groups| {
            let keep = wanted.contains(h);
            if let Some(c) = colliders.get_mut(*h).filter(|_| !keep) {
                c.set_solver_groups(*groups);
            }
            keep && colliders.get(*h).is_some()
        });
        for h in wanted {
            if let Some(c) = colliders.get_mut(h).filter(|_| !self.held.contains_key(&h)) {
                self.held.insert(h, c.solver_groups());
                c.set_solver_groups(InteractionGroups::none());
            }
        }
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
        let massless = bodies.get(body).is_some_and(|b| b.is_dynamic() && b.mass() == 0.0);
        if let Some(rb) = bodies.get_mut(body).filter(|_| massless) {
            rb.recompute_mass_properties_from_colliders(colliders);
        }
    }
}
