//! The fork as two rapier dynamic bodies (point masses, no colliders) with two knife edges
//! from [`super::joints`], stepped through rapier's own pipeline. A world may hold many
//! independent forks, for benchmarks; the run loop's method (`RapierFork`, with the
//! `reference` feature) reports the first.

use nalgebra::Vector2;

use super::joints::{
    Blade, BodyPoses, ColliderContacts, ForceFieldInF64, Impact, ImpactInF64, Integrator,
    KnifeEdge, NonholonomicError, NonholonomicJointSet, NonholonomicSolver, Orthogonality,
};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::real;
use super::world::Sets;
use crate::engine::{RapierSettings, Scheme};
use crate::fork::{Forces, ForkState, Masses, Walls};

#[cfg(feature = "reference")]
mod method;
#[cfg(feature = "reference")]
pub use method::RapierFork;

fn to64(v: Vector) -> Vector2<f64> {
    Vector2::new(super::wide(v.x), super::wide(v.y))
}

fn from64(v: Vector2<f64>) -> Vector {
    Vector::new(real(v.x), real(v.y))
}

/// The two bodies of one fork, and its motors under [`Scheme::Motor`].
#[derive(Clone, Copy, Debug)]
struct ForkBodies {
    m1: RigidBodyHandle,
    m2: RigidBodyHandle,
    motors: Option<[ImpulseJointHandle; 2]>,
}

/// The spring between the masses of each fork, as the joints' step evaluates it (in f64, as
/// the model computes it, in either flavour): each body's partner is the other body of its
/// group.
struct SpringField {
    forces: Forces,
    masses: Masses,
    /// Per body (by index): true for M1.
    is_m1: Vec<bool>,
}

impl ForceFieldInF64 for SpringField {
    fn force_in_f64(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64) {
        let Some(spring) = self.forces.spring else {
            return (Vector2::zeros(), 0.0);
        };
        let only_spring = Forces {
            gravity: Vector2::zeros(),
            spring: Some(spring),
        };
        let me = at.center_of_mass_in_f64(body);
        let other = at
            .bodies_in_f64()
            .find(|(h, _)| *h != body)
            .map(|(_, com)| com);
        let (Some(me), Some(other)) = (me, other) else {
            // A fork's group holds both of its masses; nothing else is in this world.
            return (Vector2::zeros(), 0.0);
        };
        let m1 = self.is_m1[body.into_raw_parts().0 as usize];
        let (r1, r2) = if m1 { (me, other) } else { (other, me) };
        let (f1, f2) = only_spring.at(&self.masses, r1, r2);
        (if m1 { f1 } else { f2 }, 0.0)
    }
}

/// One or more forks in one rapier world, advanced together by a [`Scheme`], or by bare
/// pipeline steps without joints (`scheme = None`, the cost baseline of the benchmarks).
pub struct RapierForks {
    scheme: Option<Scheme>,
    sets: Sets,
    bodies: RigidBodySet,
    joints: NonholonomicJointSet,
    solver: NonholonomicSolver,
    forks: Vec<ForkBodies>,
    field: SpringField,
    dt: f64,
    /// The disks' contacts with the walls, when the joints solve them (every scheme but the
    /// motor's, which leaves them to rapier).
    contacts: Option<ColliderContacts>,
    /// The bench's motor floor: the motors' frames are never re-aligned.
    motor_frames_held: bool,
}

impl RapierForks {
    /// `count` copies of the fork of `masses` under `forces`, starting from `initial`, side by
    /// side in one world of `settings` stepping at `dt`; `scheme` None makes bare pipeline
    /// steps without joints.
    pub fn from_model(
        masses: Masses,
        forces: Forces,
        initial: &ForkState,
        settings: &RapierSettings,
        scheme: Option<Scheme>,
        dt: f64,
        count: usize,
    ) -> Self {
        let sets = Sets::new(dt, settings);
        let mut bodies = RigidBodySet::new();
        let integrator = match scheme {
            Some(Scheme::Geometric) => Integrator::Geometric,
            _ => Integrator::Projection,
        };
        let mut joints = NonholonomicJointSet::new();
        let s = initial;
        let spacing = 4.0 * (s.xi() + 1.0);
        let ground =
            (scheme == Some(Scheme::Motor)).then(|| bodies.insert(RigidBodyBuilder::fixed()));
        let mut impulse_joints = ImpulseJointSet::new();
        let forks = (0..count)
            .map(|k| {
                let shift = Vector2::new(k as f64 * spacing, 0.0);
                let mut body = |r: Vector2<f64>, v: Vector2<f64>, m: f64| {
                    let h = bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .translation(from64(r + shift))
                            .linvel(from64(v))
                            .additional_mass(real(m))
                            .can_sleep(false),
                    );
                    // Rapier applies additional mass inside its first step; joints need it before.
                    bodies[h].recompute_mass_properties_from_colliders(&sets.colliders);
                    h
                };
                let (m1, m2) = (body(s.r1, s.v1, masses.m1), body(s.r2, s.v2, masses.m2));
                if let Some(scheme) = scheme {
                    fork_joints(&mut joints, scheme, m1, m2);
                }
                let motors = ground.map(|g| {
                    [m1, m2].map(|m| {
                        let joint = super::world::knife_motor();
                        impulse_joints.insert(g, m, joint, true)
                    })
                });
                ForkBodies { m1, m2, motors }
            })
            .collect::<Vec<_>>();
        let mut is_m1 = vec![false; bodies.len() + 1];
        for f in &forks {
            is_m1[f.m1.into_raw_parts().0 as usize] = true;
        }
        let mut forks = Self {
            scheme,
            sets: Sets {
                impulse_joints,
                ..sets
            },
            bodies,
            joints,
            solver: NonholonomicSolver::with_integrator(integrator),
            forks,
            field: SpringField {
                forces,
                masses,
                is_m1,
            },
            dt,
            contacts: None,
            motor_frames_held: false,
        };
        forks.align_motors();
        forks
    }

    /// From now on the motors' frames stay where they are: what rapier's own solve of the
    /// motors costs without the rebuild that re-aligning them makes (the bench's motor floor).
    /// The knife edges then stay at their first directions, so it is not the motor scheme.
    pub fn hold_motor_frames(&mut self) {
        self.motor_frames_held = true;
    }

    /// The step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// How many forks the world holds.
    pub fn count(&self) -> usize {
        self.forks.len()
    }

    /// The state of fork `k` as the engine holds it.
    pub fn state(&self, k: usize) -> ForkState {
        let f = &self.forks[k];
        let (b1, b2) = (&self.bodies[f.m1], &self.bodies[f.m2]);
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

    /// The nonholonomic joints, to change or disable one (the groups are rebuilt at the next
    /// step).
    pub fn joints_mut(&mut self) -> &mut NonholonomicJointSet {
        &mut self.joints
    }

    /// The solver of the joints, to set how it runs (with `parallel`, where the pool starts).
    pub fn solver_mut(&mut self) -> &mut NonholonomicSolver {
        &mut self.solver
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.bodies
    }

    /// The colliders: none unless [`Self::with_walls`] gave the masses disks and the walls
    /// half-spaces.
    pub fn colliders(&self) -> &ColliderSet {
        &self.sets.colliders
    }

    /// The same world with walls: each mass a ball collider of its disk's radius (no density:
    /// the mass stays the model's), each wall a fixed body with a half-space collider, all
    /// with the walls' restitution and friction. Under the motors and in bare steps rapier's
    /// own solve resolves the contacts (together with the motors); under the joints' schemes
    /// rapier only finds them (the balls are in no solver group) and the joints solve them
    /// with the knife edges, by the plugin's impact law (of ideal constraints where the walls
    /// are frictionless).
    #[must_use]
    pub fn with_walls(mut self, walls: &Walls) -> Self {
        let (e, mu) = (real(walls.restitution), real(walls.friction));
        let collider = |shape: ColliderBuilder| shape.friction(mu).restitution(e);
        let joints_solve = !matches!(self.scheme, None | Some(Scheme::Motor));
        let mut balls = Vec::new();
        for f in &self.forks {
            for (body, radius) in [(f.m1, walls.radii[0]), (f.m2, walls.radii[1])] {
                let mut ball = collider(ColliderBuilder::ball(real(radius))).density(0.0);
                if joints_solve {
                    ball = ball.solver_groups(InteractionGroups::none());
                }
                balls.push(
                    self.sets
                        .colliders
                        .insert_with_parent(ball, body, &mut self.bodies),
                );
            }
        }
        let lines = walls.walls.iter().map(|w| (w.point, w.normal));
        let halfspaces =
            super::world::insert_walls(&mut self.sets, &mut self.bodies, lines, (e, mu));
        if joints_solve {
            self.contacts = Some(ColliderContacts::new(
                &self.sets.colliders,
                balls,
                halfspaces,
            ));
        }
        self
    }

    /// True when the joints solve the contacts (every scheme with walls but the motor's).
    pub fn solves_contacts(&self) -> bool {
        self.contacts.is_some()
    }

    /// The impacts that the joints solved in the last step, each with its time after the
    /// step's start (none under the motors, whose contacts rapier solves). The projection
    /// schemes meet them at the step's end, where they project.
    pub fn impacts(&self) -> impl Iterator<Item = (f64, Impact)> + '_ {
        self.impacts_in_f64().map(|(t, i)| (t, i.narrowed()))
    }

    /// [`Self::impacts`] as the solver found them, in f64 whatever the flavour.
    fn impacts_in_f64(&self) -> impl Iterator<Item = (f64, ImpactInF64)> + '_ {
        let projected = matches!(self.scheme, Some(Scheme::Projection | Scheme::Chetayev));
        let offset = if projected { self.dt } else { 0.0 };
        self.solver
            .impacts_in_f64()
            .iter()
            .map(move |i| (offset + i.time, *i))
    }

    /// The wall (its index in the scene's list) that an impact's `pair` of
    /// [`Self::impacts`] names.
    pub fn wall_of(&self, pair: usize) -> Option<usize> {
        self.contacts.as_ref()?.obstacle_of(pair)
    }

    /// Fork `k`'s two bodies (M1, M2).
    pub fn fork_bodies(&self, k: usize) -> (RigidBodyHandle, RigidBodyHandle) {
        (self.forks[k].m1, self.forks[k].m2)
    }

    /// The largest constraint residual against the constraints as the last solve saw them:
    /// for the motors, each mass's velocity along its motor axis (set at the step's start);
    /// for the joints, their residuals now.
    pub fn solve_residual(&self) -> f64 {
        match self.scheme {
            Some(Scheme::Motor) => self
                .forks
                .iter()
                .flat_map(|f| f.motors.into_iter().flatten().zip([f.m1, f.m2]))
                .filter_map(|(j, m)| {
                    let j = self.sets.impulse_joints.get(j)?;
                    let axis = to64(j.data.local_frame1.rotation * Vector::X);
                    Some(axis.dot(&to64(self.bodies[m].linvel())).abs())
                })
                .fold(0.0, f64::max),
            _ => super::wide(self.joints.max_residual(&self.bodies)),
        }
    }

    /// Writes every body's velocity back unchanged (see [`super::world::rewrite_velocities`]).
    pub fn rewrite_velocities(&mut self) {
        let handles = self.forks.iter().flat_map(|f| [f.m1, f.m2]);
        super::world::rewrite_velocities(&mut self.bodies, handles);
    }

    /// The applied forces other than gravity (the spring), set as rapier user forces; a fork
    /// without a spring leaves its bodies alone (each write costs rapier a user change). A
    /// force beyond the flavour's range (f32) is refused here: rapier would quarantine its body.
    fn set_spring_forces(&mut self) -> Result<(), NonholonomicError> {
        if self.field.forces.spring.is_none() {
            return Ok(());
        }
        let no_gravity = Forces {
            gravity: Vector2::zeros(),
            ..self.field.forces
        };
        for k in 0..self.forks.len() {
            let s = self.state(k);
            let (f1, f2) = no_gravity.at(&self.field.masses, s.r1, s.r2);
            let f = self.forks[k];
            for (h, f) in [(f.m1, f1), (f.m2, f2)] {
                let f = from64(f);
                if !f.is_finite() {
                    return Err(NonholonomicError::NonFinite { body: h });
                }
                let b = &mut self.bodies[h];
                b.reset_forces(false);
                b.add_force(f, false);
            }
        }
        Ok(())
    }

    /// Turns each motor's free linear axis X onto its knife edge's normal: e_r at M1, e_φ at M2.
    /// Re-aligning through `get_mut` makes rapier rebuild the joint's constraint.
    fn align_motors(&mut self) {
        if self.motor_frames_held {
            return;
        }
        for f in &self.forks {
            let Some(handles) = f.motors else { continue };
            let (p1, p2) = (
                self.bodies[f.m1].translation(),
                self.bodies[f.m2].translation(),
            );
            let e_r = (p2 - p1).normalize();
            let angle = e_r.y.atan2(e_r.x);
            let quarter = real(std::f64::consts::FRAC_PI_2);
            for (h, (p, a)) in handles.iter().zip([(p1, angle), (p2, angle + quarter)]) {
                if let Some(j) = self.sets.impulse_joints.get_mut(*h, false) {
                    j.data.set_local_frame1(Pose::new(p, a));
                    j.data.set_local_frame2(Pose::IDENTITY);
                }
            }
        }
    }

    /// One step of every fork.
    pub fn step(&mut self) -> Result<(), NonholonomicError> {
        let gravity = from64(self.field.forces.gravity);
        match self.scheme {
            None => {
                self.set_spring_forces()?;
                self.sets.step(&mut self.bodies, gravity);
                self.sets.quarantined()?;
            }
            Some(Scheme::Motor) => {
                self.align_motors();
                self.set_spring_forces()?;
                self.sets.step(&mut self.bodies, gravity);
                self.sets.quarantined()?;
            }
            // Chetayev's projection is made once per step: iterated to convergence on
            // v1 · v2 = 0 it drifts onto the other branch of that constraint, v1 = 0, and loses
            // rank within 0.13 s in gravity.toml and spring.toml.
            Some(Scheme::Projection | Scheme::Chetayev) => {
                self.set_spring_forces()?;
                self.sets.step_then_project(
                    &mut self.bodies,
                    gravity,
                    &mut self.joints,
                    &mut self.solver,
                    self.contacts.as_ref().map(|c| c as _),
                )?;
            }
            Some(Scheme::Geometric) => {
                self.sets.geometric_step(
                    &mut self.bodies,
                    gravity,
                    &mut self.joints,
                    &mut self.solver,
                    &self.field,
                    self.contacts.as_ref().map(|c| c as _),
                )?;
                self.sets.quarantined()?;
            }
        }
        Ok(())
    }

    /// The first fork's reactions (R1, R2) over the last step, from its state `before` it,
    /// measured from momentum: each mass's change of momentum over the step, less the applied
    /// forces' impulse, over dt. Not from the solvers' own multipliers, which hold R1 ⊥ R2 by
    /// construction. The forces are taken where each scheme applies them: at the step's start
    /// for rapier's own force integration (the motor and the projections), at the predicted
    /// mid-step q₀ + dt/2 v₀ for the geometric step. None for bare steps.
    pub fn reactions_since(&self, before: &ForkState) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let dt = self.dt;
        let after = self.state(0);
        let masses = &self.field.masses;
        let unexplained = |f1: Vector2<f64>, f2: Vector2<f64>| {
            (
                masses.m1 * (after.v1 - before.v1) / dt - f1,
                masses.m2 * (after.v2 - before.v2) / dt - f2,
            )
        };
        let forces = &self.field.forces;
        match self.scheme? {
            Scheme::Motor | Scheme::Projection | Scheme::Chetayev => {
                let (f1, f2) = forces.at(masses, before.r1, before.r2);
                Some(unexplained(f1, f2))
            }
            Scheme::Geometric => {
                let half = |r: Vector2<f64>, v: Vector2<f64>| r + 0.5 * dt * v;
                let (f1, f2) = forces.at(
                    masses,
                    half(before.r1, before.v1),
                    half(before.r2, before.v2),
                );
                Some(unexplained(f1, f2))
            }
        }
    }
}

/// The fork's two joints for `scheme`: M1's blade across the rod (v1 · e_r = 0), M2's along it
/// (v2 · e_φ = 0); the paper's formulation keeps the first and replaces the second by
/// v1 · v2 = 0.
fn fork_joints(
    joints: &mut NonholonomicJointSet,
    scheme: Scheme,
    m1: RigidBodyHandle,
    m2: RigidBodyHandle,
) {
    if scheme == Scheme::Motor {
        return;
    }
    joints.insert(KnifeEdge::new(m1, Blade::AcrossLineTo(m2)));
    if scheme == Scheme::Chetayev {
        joints.insert(Orthogonality::new(m1, m2));
    } else {
        joints.insert(KnifeEdge::new(m2, Blade::AlongLineTo(m1)));
    }
}
