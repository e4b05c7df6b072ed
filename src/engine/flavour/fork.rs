//! The fork as two rapier dynamic bodies (point masses, no colliders) with two knife edges
//! from [`super::joints`], stepped through rapier's own pipeline.

use nalgebra::Vector2;

use super::joints::{Blade, KnifeEdge, NonholonomicJointSet, ProjectionError};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::{Real, real};
use crate::engine::Scheme;
use crate::fork::{Forces, ForkState, MEETING_FRACTION, Masses, contact_ahead};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::Scenario;

fn to64(v: Vector) -> Vector2<f64> {
    Vector2::new(super::wide(v.x), super::wide(v.y))
}

fn from64(v: Vector2<f64>) -> Vector {
    Vector::new(real(v.x), real(v.y))
}

/// Everything rapier needs to step a world.
struct World {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl World {
    fn new(dt: f64) -> Self {
        let mut params = IntegrationParameters {
            dt: real(dt),
            ..Default::default()
        };
        // No speed cap: the fork's speeds are physics, not a tunnelling risk.
        params.normalized_max_linear_velocity = Real::MAX;
        Self {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    fn step(&mut self, gravity: Vector) {
        self.pipeline.step(
            gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// The fork in rapier, advanced by one of the [`Scheme`]s.
pub struct RapierFork {
    scheme: Scheme,
    world: World,
    joints: NonholonomicJointSet,
    m1: RigidBodyHandle,
    m2: RigidBodyHandle,
    masses: Masses,
    forces: Forces,
    dt: f64,
    step: u64,
    xi_meet: f64,
    reactions: Option<(Vector2<f64>, Vector2<f64>)>,
}

impl RapierFork {
    /// The scenario's fork with `scheme`, stepping at the scenario's `dt`.
    pub fn new(scenario: &Scenario, scheme: Scheme) -> Self {
        Self::with_dt(scenario, scheme, scenario.dt)
    }

    /// The scenario's fork with another step.
    pub fn with_dt(scenario: &Scenario, scheme: Scheme, dt: f64) -> Self {
        let mut world = World::new(dt);
        let s = scenario.initial_state();
        let body = |r: Vector2<f64>, v: Vector2<f64>, m: f64| {
            RigidBodyBuilder::dynamic()
                .translation(from64(r))
                .linvel(from64(v))
                .additional_mass(real(m))
                .can_sleep(false)
        };
        let m1 = world.bodies.insert(body(s.r1, s.v1, scenario.masses.m1));
        let m2 = world.bodies.insert(body(s.r2, s.v2, scenario.masses.m2));
        // Rapier applies additional mass inside its first step; the plugin needs it before.
        for h in [m1, m2] {
            world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
        }
        let mut joints = NonholonomicJointSet::new();
        // M1's blade lies across the rod (v1 · e_r = 0), M2's along it (v2 · e_φ = 0).
        joints.insert(KnifeEdge {
            body: m1,
            local_point: Vector::ZERO,
            blade: Blade::AcrossLineTo(m2),
        });
        joints.insert(KnifeEdge {
            body: m2,
            local_point: Vector::ZERO,
            blade: Blade::AlongLineTo(m1),
        });
        Self {
            scheme,
            world,
            joints,
            m1,
            m2,
            masses: scenario.masses,
            forces: scenario.forces,
            dt,
            step: 0,
            xi_meet: scenario.initial.xi * MEETING_FRACTION,
            reactions: None,
        }
    }

    /// The fork's state as the engine holds it.
    pub fn state(&self) -> ForkState {
        let (b1, b2) = (&self.world.bodies[self.m1], &self.world.bodies[self.m2]);
        ForkState {
            r1: to64(b1.translation()),
            r2: to64(b2.translation()),
            v1: to64(b1.linvel()),
            v2: to64(b2.linvel()),
        }
    }

    /// The joints, for residual checks.
    pub fn joints(&self) -> &NonholonomicJointSet {
        &self.joints
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.world.bodies
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The applied forces other than gravity (the spring), set as rapier user forces.
    fn set_spring_forces(&mut self) {
        let s = self.state();
        let no_gravity = Forces {
            gravity: Vector2::zeros(),
            ..self.forces
        };
        let (f1, f2) = no_gravity.at(&self.masses, s.r1, s.r2);
        for (h, f) in [(self.m1, f1), (self.m2, f2)] {
            let b = &mut self.world.bodies[h];
            b.reset_forces(false);
            b.add_force(from64(f), false);
        }
    }

    /// Velocities changed by `dt` times the applied forces at the current positions.
    fn kick(&mut self, dt: f64) {
        let s = self.state();
        let (f1, f2) = self.forces.at(&self.masses, s.r1, s.r2);
        for (h, f, m) in [(self.m1, f1, self.masses.m1), (self.m2, f2, self.masses.m2)] {
            let b = &mut self.world.bodies[h];
            b.set_linvel(b.linvel() + from64(f * (dt / m)), false);
        }
    }

    fn positions(&self) -> [Vector; 2] {
        [
            self.world.bodies[self.m1].translation(),
            self.world.bodies[self.m2].translation(),
        ]
    }

    fn velocities(&self) -> [Vector; 2] {
        [
            self.world.bodies[self.m1].linvel(),
            self.world.bodies[self.m2].linvel(),
        ]
    }

    /// One step of the scheme.
    fn step_once(&mut self) -> Result<(), ProjectionError> {
        let before = self.state();
        let dt = self.dt;
        match self.scheme {
            Scheme::Projection => {
                self.set_spring_forces();
                self.world.step(from64(self.forces.gravity));
                self.joints.project(&mut self.world.bodies, real(dt))?;
            }
            Scheme::Geometric => {
                // Kick (half) – drift along the mid-step blades – kick (half): Strang splitting.
                self.kick(0.5 * dt);
                self.joints.project(&mut self.world.bodies, real(dt))?;
                // Turn the velocities onto the blades at the predicted mid-step positions, let
                // rapier move the bodies, then turn them onto the blades where they arrived.
                // Turning keeps each speed, so the drift conserves energy exactly.
                let (p, v) = (self.positions(), self.velocities());
                let half = real(0.5 * dt);
                let p_mid = [p[0] + v[0] * half, p[1] + v[1] * half];
                self.turn_between(p, p_mid, v);
                self.world.step(Vector::ZERO);
                let (end, v_mid) = (self.positions(), self.velocities());
                self.turn_between(p_mid, end, v_mid);
                self.kick(0.5 * dt);
                self.joints.project(&mut self.world.bodies, real(dt))?;
            }
        }
        // Reaction: the velocity change not explained by the applied forces, over the step.
        let after = self.state();
        let (f1a, f2a) = self.forces.at(&self.masses, before.r1, before.r2);
        let (f1b, f2b) = self.forces.at(&self.masses, after.r1, after.r2);
        let r1 = self.masses.m1 * (after.v1 - before.v1) / dt - 0.5 * (f1a + f1b);
        let r2 = self.masses.m2 * (after.v2 - before.v2) / dt - 0.5 * (f2a + f2b);
        self.reactions = Some((r1, r2));
        Ok(())
    }

    /// Velocities `v` (along the blades at positions `from`) turned onto the blades at
    /// positions `to`.
    fn turn_between(&mut self, from: [Vector; 2], to: [Vector; 2], v: [Vector; 2]) {
        let e_from = (from[1] - from[0]).normalize();
        let e_to = (to[1] - to[0]).normalize();
        // M1 moves across the rod, M2 along it.
        let v1 = e_to.perp() * v[0].dot(e_from.perp());
        let v2 = e_to * v[1].dot(e_from);
        self.world.bodies[self.m1].set_linvel(v1, false);
        self.world.bodies[self.m2].set_linvel(v2, false);
    }
}

impl Method for RapierFork {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let target = (t / self.dt).round() as u64;
        while self.step < target {
            let now = self.time();
            let s = self.state();
            if let Some(left) = contact_ahead(
                s.xi(),
                s.xi_dot(),
                (s.v2 - s.v1).norm(),
                self.xi_meet,
                self.dt,
            ) {
                return Err(Stop {
                    t: now,
                    reason: StopReason::MassesMeet {
                        xi: s.xi(),
                        t_meet: now + left,
                    },
                });
            }
            if let Err(e) = self.step_once() {
                let reason = match e {
                    ProjectionError::LostRank { relative_pivot } => StopReason::LostRank {
                        detail: format!(
                            "J M⁻¹ Jᵀ has relative eigenvalue {relative_pivot:.2e} in the step after t = {now}"
                        ),
                    },
                    other => StopReason::Diverged {
                        detail: format!("{other:?} in the step after t = {now}"),
                    },
                };
                return Err(Stop { t: now, reason });
            }
            let s = self.state();
            if !s.is_finite() || s.v1.norm() > 1e12 || s.v2.norm() > 1e12 {
                return Err(Stop {
                    t: now,
                    reason: StopReason::Diverged {
                        detail: format!("state blew up in the step after t = {now}"),
                    },
                });
            }
            self.step += 1;
        }
        Ok(Sample {
            t: self.time(),
            state: self.state(),
            reactions: self.reactions,
        })
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
