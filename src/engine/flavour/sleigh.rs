//! The Chaplygin sleigh as one rapier dynamic body (its mass and inertia, no collider) with a
//! knife edge from [`super::joints`], stepped through rapier's own pipeline by a [`Scheme`].

use nalgebra::Vector2;

use super::joints::{
    Blade, Integrator, KnifeEdge, NonholonomicError, NonholonomicJointSet, NonholonomicSolver,
};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::world::Sets;
use super::{real, wide};
use crate::engine::RapierSettings;
use crate::engine::Scheme;
use crate::sleigh::{SleighForces, SleighParams, SleighState};

fn from64(v: Vector2<f64>) -> Vector {
    Vector::new(real(v.x), real(v.y))
}

fn to64(v: Vector) -> Vector2<f64> {
    Vector2::new(wide(v.x), wide(v.y))
}

/// The sleigh in a rapier world of its own: one or more copies side by side (for
/// benchmarks; the first is the one reported), advanced by a [`Scheme`] or, with none, by bare
/// pipeline steps (the cost baseline).
pub struct RapierSleigh {
    scheme: Option<Scheme>,
    params: SleighParams,
    forces: SleighForces,
    sets: Sets,
    bodies: RigidBodySet,
    joints: NonholonomicJointSet,
    solver: NonholonomicSolver,
    /// Every sleigh's body and, under [`Scheme::Motor`], its motor from the ground to its
    /// blade point.
    sleighs: Vec<(RigidBodyHandle, Option<ImpulseJointHandle>)>,
    dt: f64,
    /// The blade's reaction over the last step, from the body's change of momentum.
    reaction: Option<Vector2<f64>>,
    /// The bench's motor floor: the motors' frames are never re-aligned.
    motor_frames_held: bool,
}

impl RapierSleigh {
    /// The sleigh `params` at `initial` under `forces`, advanced by `scheme` at step `dt`.
    /// [`Scheme::Chetayev`] is the fork's formulation (v1 · v2 = 0 between two bodies); a
    /// single body has no such row, so it is the projection here.
    pub fn new(
        params: &SleighParams,
        initial: &SleighState,
        forces: &SleighForces,
        scheme: Scheme,
        dt: f64,
        settings: &RapierSettings,
    ) -> Self {
        Self::with_count(params, initial, forces, Some(scheme), dt, settings, 1)
    }

    /// `count` copies of the sleigh side by side, with `scheme` (None: bare bodies, no joint).
    pub fn with_count(
        params: &SleighParams,
        initial: &SleighState,
        forces: &SleighForces,
        scheme: Option<Scheme>,
        dt: f64,
        settings: &RapierSettings,
        count: usize,
    ) -> Self {
        let mut sets = Sets::new(dt, settings);
        let mut bodies = RigidBodySet::new();
        let integrator = match scheme {
            Some(Scheme::Geometric) => Integrator::Geometric,
            _ => Integrator::Projection,
        };
        let mut joints = NonholonomicJointSet::new();
        let ground =
            (scheme == Some(Scheme::Motor)).then(|| bodies.insert(RigidBodyBuilder::fixed()));
        let spacing = 4.0 * (params.blade_point.norm() + 1.0);
        let sleighs: Vec<_> = (0..count)
            .map(|k| {
                let at = initial.position() + Vector2::new(k as f64 * spacing, 0.0);
                let body = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .pose(Pose::new(from64(at), real(initial.theta)))
                        .linvel(from64(initial.velocity()))
                        .angvel(real(initial.omega))
                        .additional_mass_properties(MassProperties::new(
                            Vector::ZERO,
                            real(params.mass),
                            real(params.inertia),
                        ))
                        .can_sleep(false),
                );
                // Rapier applies additional mass inside its first step; the joints need it
                // before.
                bodies[body].recompute_mass_properties_from_colliders(&sets.colliders);
                let motor = ground.map(|g| {
                    let joint = super::world::knife_motor();
                    sets.impulse_joints.insert(g, body, joint, true)
                });
                if scheme.is_some() && motor.is_none() {
                    joints.insert(
                        KnifeEdge::new(body, Blade::Fixed(from64(params.blade)))
                            .local_point(from64(params.blade_point)),
                    );
                }
                (body, motor)
            })
            .collect();
        let mut sleigh = Self {
            scheme,
            params: *params,
            forces: *forces,
            sets,
            bodies,
            joints,
            solver: NonholonomicSolver::with_integrator(integrator),
            sleighs,
            dt,
            reaction: None,
            motor_frames_held: false,
        };
        sleigh.align_motors();
        sleigh
    }

    /// Writes every body's velocity back unchanged (see [`super::world::rewrite_velocities`]).
    pub fn rewrite_velocities(&mut self) {
        let handles = self.sleighs.iter().map(|(h, _)| *h);
        super::world::rewrite_velocities(&mut self.bodies, handles);
    }

    /// The sleigh's state as the engine holds it (its centre of mass).
    pub fn state(&self) -> SleighState {
        let b = &self.bodies[self.sleighs[0].0];
        let (p, v) = (to64(b.translation()), to64(b.linvel()));
        SleighState {
            x: p.x,
            y: p.y,
            theta: wide(b.rotation().angle()),
            vx: v.x,
            vy: v.y,
            omega: wide(b.angvel()),
        }
    }

    /// The blade's reaction force over the last step: the change of the body's momentum that
    /// the applied force does not explain (None before the first step).
    pub fn reaction(&self) -> Option<Vector2<f64>> {
        self.reaction
    }

    /// The joints (none under [`Scheme::Motor`]).
    pub fn joints(&self) -> &NonholonomicJointSet {
        &self.joints
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.bodies
    }

    /// The colliders (none: nothing in the scene collides).
    pub fn colliders(&self) -> &ColliderSet {
        &self.sets.colliders
    }

    /// The blade point's velocity across the blade, against the blade as the last solve saw
    /// it: the motor's axis (set at the step's start), or the joint now.
    pub fn solve_residual(&self) -> f64 {
        let b = &self.bodies[self.sleighs[0].0];
        match self.sleighs[0]
            .1
            .and_then(|m| self.sets.impulse_joints.get(m))
        {
            Some(j) => {
                let axis = to64(j.data.local_frame1.rotation * Vector::X);
                let point = b.translation() + *b.rotation() * from64(self.params.blade_point);
                let v = to64(b.velocity_at_point(point));
                axis.dot(&v).abs()
            }
            None => wide(self.joints.max_residual(&self.bodies)),
        }
    }

    /// From now on the motors' frames stay where they are (the bench's motor floor; see
    /// the fork's).
    pub fn hold_motor_frames(&mut self) {
        self.motor_frames_held = true;
    }

    /// Turns each motor's free axis X onto its blade's normal at its blade point.
    fn align_motors(&mut self) {
        if self.motor_frames_held {
            return;
        }
        for &(body, motor) in &self.sleighs {
            let Some(m) = motor else { continue };
            let b = &self.bodies[body];
            let angle = wide(b.rotation().angle());
            let point =
                to64(b.translation()) + crate::sleigh::rotate(angle, self.params.blade_point);
            let normal = crate::sleigh::rotate(angle, self.params.normal());
            if let Some(j) = self.sets.impulse_joints.get_mut(m, false) {
                j.data
                    .set_local_frame1(Pose::new(from64(point), real(normal.y.atan2(normal.x))));
                j.data
                    .set_local_frame2(Pose::from_translation(from64(self.params.blade_point)));
            }
        }
    }

    /// One step.
    pub fn step(&mut self) -> Result<(), NonholonomicError> {
        let before = self.state();
        let gravity = from64(self.forces.gravity);
        match self.scheme {
            None => self.sets.step(&mut self.bodies, gravity),
            Some(Scheme::Motor) => {
                self.align_motors();
                self.sets.step(&mut self.bodies, gravity);
            }
            Some(Scheme::Projection | Scheme::Chetayev) => self.sets.step_then_project(
                &mut self.bodies,
                gravity,
                &mut self.joints,
                &mut self.solver,
                None,
            )?,
            Some(Scheme::Geometric) => self.sets.geometric_step(
                &mut self.bodies,
                gravity,
                &mut self.joints,
                &mut self.solver,
                &(),
                None,
            )?,
        }
        self.sets.quarantined()?;
        let after = self.state();
        if !after.is_finite() {
            return Err(NonholonomicError::NonFinite {
                body: self.sleighs[0].0,
            });
        }
        let force = self.forces.force(&self.params);
        self.reaction =
            Some(self.params.mass * (after.velocity() - before.velocity()) / self.dt - force);
        Ok(())
    }
}

/// Why the sleigh's step could not go on.
#[cfg(feature = "reference")]
#[derive(Clone, Debug, PartialEq)]
pub enum SleighStepError {
    /// The joints' solve or rapier's step failed.
    Joint(NonholonomicError),
    /// The state became too large to trust (|v| or |ω| above 1e12) or non-finite.
    BlewUp,
}

/// The sleigh in rapier as a fixed-step solver of the run loop: a state that blows up (rapier
/// would zero non-finite velocities silently) is caught here, after each step.
#[cfg(feature = "reference")]
impl crate::method::Stepper for RapierSleigh {
    type Error = SleighStepError;

    fn step(&mut self) -> Result<(), SleighStepError> {
        RapierSleigh::step(self).map_err(SleighStepError::Joint)?;
        let s = self.state();
        if !s.is_finite() || s.velocity().norm() > 1e12 || s.omega.abs() > 1e12 {
            return Err(SleighStepError::BlewUp);
        }
        Ok(())
    }

    fn sample(&self, t: f64) -> crate::method::Sample {
        crate::method::Sample::sleigh(t, self.state(), self.reaction())
    }

    fn stop_reason(&self, error: SleighStepError, t: f64) -> crate::method::StopReason {
        use crate::method::StopReason;
        match error {
            SleighStepError::Joint(e @ NonholonomicError::LostRank { .. }) => {
                StopReason::LostRank {
                    detail: format!("{e} in the step after t = {t}"),
                }
            }
            SleighStepError::Joint(e) => StopReason::Diverged {
                detail: format!("{e} in the step after t = {t}"),
            },
            SleighStepError::BlewUp => StopReason::Diverged {
                detail: format!("state blew up in the step after t = {t}"),
            },
        }
    }
}
