//! The fork as two rapier dynamic bodies (point masses, no colliders) with two knife edges
//! from [`super::joints`], stepped through rapier's own pipeline. A world may hold many
//! independent forks, for benchmarks; the [`Method`] reports the first.

use nalgebra::Vector2;

use super::joints::{Blade, KnifeEdge, NonholonomicJointSet, Orthogonality, ProjectionError};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::{Real, real};
use crate::engine::Scheme;
use crate::fork::{
    Forces, ForkState, MEETING_FRACTION, Masses, contact_ahead, meeting_or_unresolved,
};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::{RapierSettings, Scenario};

/// Damping of the motors: infinite in effect (rapier's constraint-force mixing goes to 0),
/// which makes each motor a hard velocity constraint.
const MOTOR_DAMPING: Real = Real::MAX;

/// The largest change |α − 1| of the last half kick that [`RapierForks::restore_energy`] makes.
const MAX_ENERGY_CORRECTION: f64 = 0.1;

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
    fn new(dt: f64, settings: &RapierSettings) -> Self {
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
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One pipeline step; an error if rapier quarantined a body (it would otherwise hide the
    /// non-finite state by zeroing the velocity).
    fn step(&mut self, gravity: Vector) -> Result<(), ProjectionError> {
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
        if self.pipeline.quarantine().is_empty() {
            Ok(())
        } else {
            Err(ProjectionError::Quarantined)
        }
    }
}

/// The two bodies of one fork, and its motors under [`Scheme::Motor`].
#[derive(Clone, Copy, Debug)]
struct ForkBodies {
    m1: RigidBodyHandle,
    m2: RigidBodyHandle,
    motors: Option<[ImpulseJointHandle; 2]>,
}

/// One or more forks in one rapier world, advanced together by a [`Scheme`], or by bare
/// pipeline steps without joints (`scheme = None`, the cost baseline of the benchmarks).
pub struct RapierForks {
    scheme: Option<Scheme>,
    world: World,
    joints: NonholonomicJointSet,
    forks: Vec<ForkBodies>,
    masses: Masses,
    forces: Forces,
    dt: f64,
    /// The projections' impulses on the first fork's M1 and M2, summed over the current step.
    step_impulse: [Vector2<f64>; 2],
    /// Per fork, the predicted mid-step positions, then the velocities before the last half
    /// kick (geometric scheme); kept to spare an allocation per step.
    mids: Vec<[Vector; 2]>,
    /// Per fork, the energy at the start of the step (geometric scheme).
    energies: Vec<f64>,
}

impl RapierForks {
    /// `count` copies of the scenario's fork, side by side, stepping at `dt`.
    pub fn new(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
        let mut world = World::new(dt, &scenario.rapier);
        let mut joints = NonholonomicJointSet::new();
        let s = scenario.initial_state();
        let spacing = 4.0 * (scenario.initial.xi + 1.0);
        let ground =
            (scheme == Some(Scheme::Motor)).then(|| world.bodies.insert(RigidBodyBuilder::fixed()));
        let forks = (0..count)
            .map(|k| {
                let shift = Vector2::new(k as f64 * spacing, 0.0);
                let mut body = |r: Vector2<f64>, v: Vector2<f64>, m: f64| {
                    let h = world.bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .translation(from64(r + shift))
                            .linvel(from64(v))
                            .additional_mass(real(m))
                            .can_sleep(false),
                    );
                    // Rapier applies additional mass inside its first step; joints need it before.
                    world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
                    h
                };
                let (m1, m2) = (
                    body(s.r1, s.v1, scenario.masses.m1),
                    body(s.r2, s.v2, scenario.masses.m2),
                );
                if scheme.is_some() {
                    // M1's blade lies across the rod (v1 · e_r = 0), M2's along it (v2 · e_φ = 0);
                    // the paper's formulation keeps the first and replaces the second by v1 · v2 = 0.
                    joints.insert(KnifeEdge {
                        body: m1,
                        local_point: Vector::ZERO,
                        blade: Blade::AcrossLineTo(m2),
                    });
                    if scheme == Some(Scheme::Chetayev) {
                        joints.insert(Orthogonality {
                            body1: m1,
                            body2: m2,
                        });
                    } else {
                        joints.insert(KnifeEdge {
                            body: m2,
                            local_point: Vector::ZERO,
                            blade: Blade::AlongLineTo(m1),
                        });
                    }
                }
                let motors = ground.map(|g| {
                    [m1, m2].map(|m| {
                        let joint = GenericJointBuilder::new(JointAxesMask::empty())
                            .motor_velocity(JointAxis::LinX, 0.0, MOTOR_DAMPING)
                            .motor_max_force(JointAxis::LinX, Real::MAX)
                            .build();
                        world.impulse_joints.insert(g, m, joint, true)
                    })
                });
                ForkBodies { m1, m2, motors }
            })
            .collect();
        let mut forks = Self {
            scheme,
            world,
            joints,
            forks,
            masses: scenario.masses,
            forces: scenario.forces,
            dt,
            step_impulse: [Vector2::zeros(); 2],
            mids: Vec::with_capacity(count),
            energies: Vec::with_capacity(count),
        };
        forks.align_motors();
        forks
    }

    /// How many forks the world holds.
    pub fn count(&self) -> usize {
        self.forks.len()
    }

    /// The state of fork `k` as the engine holds it.
    pub fn state(&self, k: usize) -> ForkState {
        let f = &self.forks[k];
        let (b1, b2) = (&self.world.bodies[f.m1], &self.world.bodies[f.m2]);
        ForkState {
            r1: to64(b1.translation()),
            r2: to64(b2.translation()),
            v1: to64(b1.linvel()),
            v2: to64(b2.linvel()),
        }
    }

    /// The nonholonomic joints.
    pub fn joints(&self) -> &NonholonomicJointSet {
        &self.joints
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.world.bodies
    }

    /// The colliders (none: nothing in the scene collides).
    pub fn colliders(&self) -> &ColliderSet {
        &self.world.colliders
    }

    /// The largest constraint residual against the constraints as the last solve saw them:
    /// for the motors, each mass's velocity along its motor axis (set at the step's start);
    /// for the projections, the joints' residuals now.
    pub fn solve_residual(&self) -> f64 {
        match self.scheme {
            Some(Scheme::Motor) => self
                .forks
                .iter()
                .flat_map(|f| f.motors.into_iter().flatten().zip([f.m1, f.m2]))
                .filter_map(|(j, m)| {
                    let j = self.world.impulse_joints.get(j)?;
                    let axis = to64(j.data.local_frame1.rotation * Vector::X);
                    Some(axis.dot(&to64(self.world.bodies[m].linvel())).abs())
                })
                .fold(0.0, f64::max),
            _ => super::wide(self.joints.max_residual(&self.world.bodies)),
        }
    }

    /// The applied forces other than gravity (the spring), set as rapier user forces.
    fn set_spring_forces(&mut self) {
        let no_gravity = Forces {
            gravity: Vector2::zeros(),
            ..self.forces
        };
        for k in 0..self.forks.len() {
            let s = self.state(k);
            let (f1, f2) = no_gravity.at(&self.masses, s.r1, s.r2);
            let f = self.forks[k];
            for (h, f) in [(f.m1, f1), (f.m2, f2)] {
                let b = &mut self.world.bodies[h];
                b.reset_forces(false);
                b.add_force(from64(f), false);
            }
        }
    }

    /// Velocities changed by `dt` times the applied forces at the current positions.
    fn kick(&mut self, dt: f64) {
        for k in 0..self.forks.len() {
            let s = self.state(k);
            let (f1, f2) = self.forces.at(&self.masses, s.r1, s.r2);
            let f = self.forks[k];
            for (h, f, m) in [(f.m1, f1, self.masses.m1), (f.m2, f2, self.masses.m2)] {
                let b = &mut self.world.bodies[h];
                b.set_linvel(b.linvel() + from64(f * (dt / m)), false);
            }
        }
    }

    /// Projects the velocities onto the joints and adds the first fork's impulses to the step's.
    fn project(&mut self) -> Result<(), ProjectionError> {
        self.joints.project(&mut self.world.bodies)?;
        let first = self.forks[0];
        for imp in self.joints.impulses() {
            for (body, linear) in [(imp.body1, imp.linear1), (imp.body2, imp.linear2)] {
                if body == Some(first.m1) {
                    self.step_impulse[0] += to64(linear);
                } else if body == Some(first.m2) {
                    self.step_impulse[1] += to64(linear);
                }
            }
        }
        Ok(())
    }

    /// Turns each motor's free linear axis X onto its knife edge's normal: e_r at M1, e_φ at M2.
    /// Re-aligning through `get_mut` makes rapier rebuild the joint's constraint.
    fn align_motors(&mut self) {
        for f in &self.forks {
            let Some(handles) = f.motors else { continue };
            let (p1, p2) = (
                self.world.bodies[f.m1].translation(),
                self.world.bodies[f.m2].translation(),
            );
            let e_r = (p2 - p1).normalize();
            let angle = e_r.y.atan2(e_r.x);
            let quarter = real(std::f64::consts::FRAC_PI_2);
            for (h, (p, a)) in handles.iter().zip([(p1, angle), (p2, angle + quarter)]) {
                if let Some(j) = self.world.impulse_joints.get_mut(*h, false) {
                    j.data.set_local_frame1(Pose::new(p, a));
                    j.data.set_local_frame2(Pose::IDENTITY);
                }
            }
        }
    }

    fn pair(&self, k: usize, of: impl Fn(&RigidBody) -> Vector) -> [Vector; 2] {
        let f = &self.forks[k];
        [of(&self.world.bodies[f.m1]), of(&self.world.bodies[f.m2])]
    }

    /// Velocities `v` of fork `k` (along its blades at positions `from`) turned onto its blades
    /// at positions `to`: M1 moves across the rod, M2 along it. Turning keeps each speed.
    fn turn_between(&mut self, k: usize, from: [Vector; 2], to: [Vector; 2], v: [Vector; 2]) {
        let e_from = (from[1] - from[0]).normalize();
        let e_to = (to[1] - to[0]).normalize();
        let f = self.forks[k];
        self.world.bodies[f.m1].set_linvel(e_to.perp() * v[0].dot(e_from.perp()), false);
        self.world.bodies[f.m2].set_linvel(e_to * v[1].dot(e_from), false);
    }

    /// Total energy of fork `k`.
    fn energy(&self, k: usize) -> f64 {
        self.forces.energy(&self.masses, &self.state(k))
    }

    /// Scales the last (constrained) half kick of fork `k`, from velocities `v0` to the current
    /// ones, by the factor α that makes its energy `target` again: T(v0 + α Δv) + V = target.
    /// α = 1 + O(dt²), so the scheme stays second order while the energy is kept to round-off.
    /// Where no α near 1 exists (the kick is nearly perpendicular to the velocities, as at a
    /// turning point), the kick is left as it is.
    fn restore_energy(&mut self, k: usize, v0: [Vector; 2], target: f64) {
        let f = self.forks[k];
        let v = self.pair(k, |b| b.linvel());
        let m = [self.masses.m1, self.masses.m2];
        let (v0, dv) = (
            [to64(v0[0]), to64(v0[1])],
            [to64(v[0] - v0[0]), to64(v[1] - v0[1])],
        );
        let s = self.state(k);
        let kinetic = target - self.forces.potential(&self.masses, s.r1, s.r2);
        let a: f64 = (0..2).map(|i| 0.5 * m[i] * dv[i].norm_squared()).sum();
        let b: f64 = (0..2).map(|i| m[i] * v0[i].dot(&dv[i])).sum();
        let c: f64 = (0..2)
            .map(|i| 0.5 * m[i] * v0[i].norm_squared())
            .sum::<f64>()
            - kinetic;
        // Leave an energy error at the engine's round-off alone: chasing it would only turn the
        // rounding of the velocities (f32) into noise in the kick.
        let round_off = 8.0 * super::wide(Real::EPSILON) * (kinetic.abs() + target.abs());
        let disc = b * b - 4.0 * a * c;
        if (a + b + c).abs() <= round_off || a <= 0.0 || disc < 0.0 {
            return;
        }
        let roots = [
            (-b + disc.sqrt()) / (2.0 * a),
            (-b - disc.sqrt()) / (2.0 * a),
        ];
        let alpha = if (roots[0] - 1.0).abs() <= (roots[1] - 1.0).abs() {
            roots[0]
        } else {
            roots[1]
        };
        if (alpha - 1.0).abs() > MAX_ENERGY_CORRECTION {
            return;
        }
        for (i, h) in [f.m1, f.m2].into_iter().enumerate() {
            self.world.bodies[h].set_linvel(from64(v0[i] + alpha * dv[i]), false);
        }
    }

    /// One step of every fork.
    pub fn step(&mut self) -> Result<(), ProjectionError> {
        self.step_impulse = [Vector2::zeros(); 2];
        let gravity = from64(self.forces.gravity);
        match self.scheme {
            None => {
                self.set_spring_forces();
                self.world.step(gravity)?;
            }
            Some(Scheme::Projection) => {
                self.set_spring_forces();
                self.world.step(gravity)?;
                self.project()?;
            }
            Some(Scheme::Motor) => {
                self.align_motors();
                self.set_spring_forces();
                self.world.step(gravity)?;
            }
            Some(Scheme::Chetayev) => {
                // One projection onto the constraints linearised at the current velocities, as
                // Chetayev's rule gives them. Iterating it to convergence on v1 · v2 = 0 drifts
                // onto the other branch of that constraint, v1 = 0, and loses rank within 0.13 s
                // in gravity.toml and spring.toml.
                self.set_spring_forces();
                self.world.step(gravity)?;
                self.project()?;
            }
            Some(Scheme::Geometric) => {
                // Kick (half), drift along the mid-step blades, kick (half): Strang splitting.
                self.energies.clear();
                for k in 0..self.count() {
                    self.energies.push(self.energy(k));
                }
                self.kick(0.5 * self.dt);
                self.project()?;
                // Turn the velocities onto the blades at the predicted mid-step positions, let
                // rapier move the bodies, then turn them onto the blades where they arrived.
                let half = real(0.5 * self.dt);
                self.mids.clear();
                for k in 0..self.count() {
                    let (p, v) = (
                        self.pair(k, |b| b.translation()),
                        self.pair(k, |b| b.linvel()),
                    );
                    let mid = [p[0] + v[0] * half, p[1] + v[1] * half];
                    self.turn_between(k, p, mid, v);
                    self.mids.push(mid);
                }
                self.world.step(Vector::ZERO)?;
                for k in 0..self.count() {
                    let (end, v) = (
                        self.pair(k, |b| b.translation()),
                        self.pair(k, |b| b.linvel()),
                    );
                    self.turn_between(k, self.mids[k], end, v);
                }
                // The mid-step positions are no longer needed: keep the velocities before the
                // last half kick in their place.
                for k in 0..self.count() {
                    self.mids[k] = self.pair(k, |b| b.linvel());
                }
                self.kick(0.5 * self.dt);
                self.project()?;
                for k in 0..self.count() {
                    self.restore_energy(k, self.mids[k], self.energies[k]);
                }
            }
        }
        Ok(())
    }

    /// The first fork's reactions (R1, R2) over the step from `before`: the projections'
    /// impulses over dt; for the motors (whose impulses rapier keeps per substep, the last one
    /// only) and for the geometric scheme (which turns velocities rather than applying
    /// impulses), the velocity change that the applied forces do not explain.
    fn reactions_since(&self, before: &ForkState) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let dt = self.dt;
        let after = self.state(0);
        let unexplained = |f1: Vector2<f64>, f2: Vector2<f64>| {
            (
                self.masses.m1 * (after.v1 - before.v1) / dt - f1,
                self.masses.m2 * (after.v2 - before.v2) / dt - f2,
            )
        };
        let (f1a, f2a) = self.forces.at(&self.masses, before.r1, before.r2);
        match self.scheme? {
            // Rapier holds the forces at their start-of-step values.
            Scheme::Motor => Some(unexplained(f1a, f2a)),
            Scheme::Projection | Scheme::Chetayev => {
                Some((self.step_impulse[0] / dt, self.step_impulse[1] / dt))
            }
            Scheme::Geometric => {
                let (f1b, f2b) = self.forces.at(&self.masses, after.r1, after.r2);
                Some(unexplained(0.5 * (f1a + f1b), 0.5 * (f2a + f2b)))
            }
        }
    }
}

/// The fork in rapier as a [`Method`], advanced by one of the [`Scheme`]s.
pub struct RapierFork {
    forks: RapierForks,
    step: u64,
    xi0: f64,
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
        Self {
            forks: RapierForks::new(scenario, Some(scheme), dt, 1),
            step: 0,
            xi0: scenario.initial.xi,
            xi_meet: scenario.initial.xi * MEETING_FRACTION,
            reactions: None,
        }
    }

    /// The world, for inspection.
    pub fn world(&self) -> &RapierForks {
        &self.forks
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.forks.dt
    }
}

impl Method for RapierFork {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let dt = self.forks.dt;
        let target = (t / dt).round() as u64;
        while self.step < target {
            let now = self.time();
            let before = self.forks.state(0);
            let closing = (before.v2 - before.v1).norm();
            if let Some(left) =
                contact_ahead(before.xi(), before.xi_dot(), closing, self.xi_meet, dt)
            {
                let reason = meeting_or_unresolved(before.xi(), self.xi0, now + left, closing * dt);
                return Err(Stop { t: now, reason });
            }
            if let Err(e) = self.forks.step() {
                let detail = match e {
                    ProjectionError::LostRank { min_eigenvalue } => {
                        let detail = format!(
                            "J M⁻¹ Jᵀ (unit diagonal) has smallest eigenvalue {min_eigenvalue:.2e} in the step after t = {now}"
                        );
                        return Err(Stop {
                            t: now,
                            reason: StopReason::LostRank { detail },
                        });
                    }
                    other => format!("{other:?} in the step after t = {now}"),
                };
                return Err(Stop {
                    t: now,
                    reason: StopReason::Diverged { detail },
                });
            }
            let s = self.forks.state(0);
            // Rapier zeroes non-finite velocities silently; catch trouble before it does.
            if !s.is_finite() || s.v1.norm() > 1e12 || s.v2.norm() > 1e12 {
                let detail = format!("state blew up in the step after t = {now}");
                return Err(Stop {
                    t: now,
                    reason: StopReason::Diverged { detail },
                });
            }
            self.reactions = self.forks.reactions_since(&before);
            self.step += 1;
        }
        Ok(Sample {
            t: self.time(),
            state: self.forks.state(0),
            reactions: self.reactions,
        })
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
