//! A rapier world without its bodies: what the fork and the sleigh step through, and the
//! joints' step hands the bodies to.

use super::joints::{
    ContactField, ForceFieldInF64, NonholonomicError, NonholonomicJointSet, NonholonomicSolver,
    StepInputs, WorldMut,
};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::{Real, real};
use crate::engine::RapierSettings;

/// Everything rapier needs to step a world, but the bodies (which the joints' step hands to
/// the pipeline).
pub struct Sets {
    /// The pipeline.
    pub pipeline: PhysicsPipeline,
    /// The step and solver settings.
    pub params: IntegrationParameters,
    /// Rapier's island manager.
    pub islands: IslandManager,
    /// The broad phase.
    pub broad_phase: BroadPhaseBvh,
    /// The narrow phase.
    pub narrow_phase: NarrowPhase,
    /// The colliders (none in nhfork's scenes).
    pub colliders: ColliderSet,
    /// Rapier's impulse joints (the motors).
    pub impulse_joints: ImpulseJointSet,
    /// Rapier's multibody joints (none).
    pub multibody_joints: MultibodyJointSet,
    /// Rapier's soft bodies (none).
    pub soft_bodies: SoftBodySet,
    /// The CCD solver.
    pub ccd: CCDSolver,
}

/// Damping of a knife edge's motor: infinite in effect (rapier's constraint-force mixing goes
/// to 0), which makes the motor a hard velocity constraint.
const MOTOR_DAMPING: Real = Real::MAX;

/// A knife edge as rapier's own solve takes it (the motor scheme): a joint to the ground that
/// locks nothing and drives its free linear axis X to zero velocity. Its frames are turned onto
/// the blade's normal at the blade point before each step.
pub fn knife_motor() -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::empty())
        .motor_velocity(JointAxis::LinX, 0.0, MOTOR_DAMPING)
        .motor_max_force(JointAxis::LinX, Real::MAX)
        .build()
}

/// Each wall, a point and its unit normal into the free side, as a half-space of restitution
/// `e` and friction `mu` on a fixed body of its own; their colliders, in order.
pub fn insert_walls(
    sets: &mut Sets,
    bodies: &mut RigidBodySet,
    walls: impl IntoIterator<Item = (nalgebra::Vector2<f64>, nalgebra::Vector2<f64>)>,
    (e, mu): (Real, Real),
) -> Vec<ColliderHandle> {
    let vector = |v: nalgebra::Vector2<f64>| Vector::new(real(v.x), real(v.y));
    (walls.into_iter())
        .map(|(point, normal)| {
            let wall = bodies.insert(RigidBodyBuilder::fixed().translation(vector(point)));
            // The model normalised it: rapier takes it as it is.
            let normal = super::rapier::na::Unit::new_unchecked(vector(normal));
            let half_space = ColliderBuilder::halfspace(normal)
                .friction(mu)
                .restitution(e);
            sets.colliders.insert_with_parent(half_space, wall, bodies)
        })
        .collect()
}

/// One pipeline step of the bodies with the impulse joints given, under the gravity given.
pub type PipelineStep<'a> = dyn FnMut(&mut RigidBodySet, &mut ImpulseJointSet, Vector) + 'a;

/// Writes each body's own velocity back through [`RigidBodySet::get_mut`], changing nothing:
/// what any plugin that sets velocities between pipeline steps pays inside rapier's next step
/// (rapier handles every body taken through `get_mut` as a user change). The floor row of the
/// benchmarks.
pub fn rewrite_velocities(
    bodies: &mut RigidBodySet,
    handles: impl IntoIterator<Item = RigidBodyHandle>,
) {
    for h in handles {
        if let Some(rb) = bodies.get_mut(h) {
            let (v, w) = (rb.linvel(), rb.angvel());
            rb.set_linvel(v, false);
            rb.set_angvel(w, false);
        }
    }
}

impl Sets {
    /// Empty sets stepping at `dt` with the scenario's `[rapier]` settings.
    pub fn new(dt: f64, settings: &RapierSettings) -> Self {
        let params = IntegrationParameters {
            dt: real(dt),
            num_solver_iterations: settings.substeps,
            num_internal_pgs_iterations: settings.pgs_iterations,
            warmstart_coefficient: real(settings.warmstart),
            length_unit: real(settings.length_unit),
            // No speed cap unless set: the fork's speeds are physics, not a tunnelling risk.
            normalized_max_linear_velocity: settings.max_linear_velocity.map_or(Real::MAX, real),
            ..Default::default()
        };
        Self {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One pipeline step of `bodies`.
    pub fn step(&mut self, bodies: &mut RigidBodySet, gravity: Vector) {
        self.with_impulse_joints(|step, impulse_joints| step(bodies, impulse_joints, gravity));
    }

    /// `f` with the world's impulse joints apart from a step of the rest of it, as the plugin's
    /// step takes them (its closure steps the world with the joints it is handed back). The
    /// sets are borrowed apart, not moved: an empty `ImpulseJointSet` allocates.
    pub fn with_impulse_joints<T>(
        &mut self,
        f: impl FnOnce(&mut PipelineStep, &mut ImpulseJointSet) -> T,
    ) -> T {
        let Sets {
            pipeline,
            params,
            islands,
            broad_phase,
            narrow_phase,
            colliders,
            impulse_joints,
            multibody_joints,
            soft_bodies,
            ccd,
        } = self;
        let mut step = |bodies: &mut RigidBodySet, joints: &mut ImpulseJointSet, g: Vector| {
            pipeline.step(
                g,
                params,
                islands,
                broad_phase,
                narrow_phase,
                bodies,
                colliders,
                joints,
                multibody_joints,
                soft_bodies,
                ccd,
                &(),
                &(),
            );
        };
        f(&mut step, impulse_joints)
    }

    /// Rapier's step of `bodies`, then the joints' projection (with `contacts`, where the
    /// joints solve them): the projection schemes of every system.
    pub fn step_then_project(
        &mut self,
        bodies: &mut RigidBodySet,
        gravity: Vector,
        joints: &mut NonholonomicJointSet,
        solver: &mut NonholonomicSolver,
        contacts: Option<&dyn ContactField>,
    ) -> Result<(), NonholonomicError> {
        self.step(bodies, gravity);
        self.quarantined()?;
        let dt = self.params.dt;
        self.with_impulse_joints(|_, ij| match contacts {
            Some(c) => solver.project_with_contacts(joints, bodies, ij, c),
            None => solver.project_over(joints, bodies, ij, dt),
        })
    }

    /// The joints' geometric step around rapier's step of `bodies`, with `field`'s forces (in
    /// f64, as the models compute them) and `contacts`: the geometric scheme of every system.
    pub(crate) fn geometric_step(
        &mut self,
        bodies: &mut RigidBodySet,
        gravity: Vector,
        joints: &mut NonholonomicJointSet,
        solver: &mut NonholonomicSolver,
        field: &dyn ForceFieldInF64,
        contacts: Option<&dyn ContactField>,
    ) -> Result<(), NonholonomicError> {
        let params = self.params;
        let step = StepInputs::new(&params, gravity, field, contacts);
        self.with_impulse_joints(|pipeline, ij| {
            let drift = |b: &mut RigidBodySet, ij: &mut ImpulseJointSet, g| pipeline(b, ij, g);
            solver.step_in_f64(joints, bodies, ij, step, drift)
        })
    }

    /// The contacts in reach of the joints' bodies over the next step, found in the world as
    /// the plugin's `step_world` finds them (rapier's solver kept off them).
    pub fn contacts_in_reach(
        &mut self,
        bodies: &mut RigidBodySet,
        gravity: Vector,
        joints: &NonholonomicJointSet,
        solver: &mut NonholonomicSolver,
    ) -> impl ContactField + use<> {
        let world = WorldMut {
            bodies,
            colliders: &mut self.colliders,
            impulse_joints: &self.impulse_joints,
            broad_phase: &mut self.broad_phase,
            narrow_phase: &self.narrow_phase,
            hooks: &(),
        };
        solver.contacts_in_reach(joints, world, &self.params, gravity)
    }

    /// An error if rapier quarantined a body in the last step (it would otherwise hide the
    /// non-finite state by zeroing the velocity).
    pub fn quarantined(&self) -> Result<(), NonholonomicError> {
        let q = self.pipeline.quarantine();
        match q.bodies().first() {
            Some(&body) => Err(NonholonomicError::Quarantined { body }),
            None if q.is_empty() => Ok(()),
            None => Err(NonholonomicError::Quarantined {
                body: RigidBodyHandle::invalid(),
            }),
        }
    }
}
