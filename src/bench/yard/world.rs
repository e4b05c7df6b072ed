//! The yard as one rapier world (`rapier2d-f64`), in each of its variants: the plugin's knife
//! edges (geometric or projection step), rapier's own knife-edge motors, or no knife edges.
//! The same bodies, colliders and hitches in every variant, and the same drive.

use crate::engine::RapierSettings;
use crate::engine::f64::world::{Sets, knife_motor};
use crate::joints::f64::prelude::*;

use super::Variant;
use super::layout::{BOX_HALF, Layout, Place, vehicle};

/// The boxes' density: a box of 0.3 m a side weighs 0.18 kg, a vehicle 1.5 kg.
const BOX_DENSITY: f64 = 2.0;
/// The boxes' damping: the ground's drag on a box pushed across the yard (seen from above).
const BOX_DAMPING: f64 = 0.5;
/// Every collider's friction (rapier's default) and restitution (none: boxes do not bounce).
const FRICTION: f64 = 0.5;
const RESTITUTION: f64 = 0.0;

/// The cruise control: the speed each tractor holds along its heading, the gain of the force
/// that holds it, and the largest force it gives.
const CRUISE: (f64, f64, f64) = (1.5, 2.0, 2.0);
/// The steering: a torque on the tractor of this amplitude and period, each vehicle at its own
/// phase (the golden angle apart), so the vehicles weave through the boxes and into each other.
const STEER: (f64, f64) = (0.05, 4.0);
const GOLDEN_ANGLE: f64 = 2.399_963_229_728_653;

/// One vehicle in the world.
#[derive(Clone, Copy, Debug)]
pub(super) struct Vehicle {
    pub tractor: RigidBodyHandle,
    pub trailer: RigidBodyHandle,
}

/// The yard's rapier world in one variant.
pub(super) struct YardWorld {
    variant: Variant,
    sets: Sets,
    bodies: RigidBodySet,
    vehicles: Vec<Vehicle>,
    /// The knife edges' bodies, tractor and trailer of each vehicle, in order. Each body's
    /// blade is its x axis through its centre (the roller racer's).
    knives: Vec<RigidBodyHandle>,
    /// The plugin's knife edges (none under the motors or with none).
    joints: NonholonomicJointSet,
    solver: NonholonomicSolver,
    drives: Drives,
    /// Under the motors: one per knife edge, in the order of `knives`.
    motors: Vec<ImpulseJointHandle>,
    steps: usize,
}

impl YardWorld {
    /// The yard of `layout` in `variant`, stepping at `dt` with rapier's default settings.
    pub fn new(layout: &Layout, variant: Variant, dt: f64) -> Self {
        let mut sets = Sets::new(dt, &RapierSettings::default());
        let mut bodies = RigidBodySet::new();
        insert_walls(layout, &mut bodies, &mut sets);
        for b in &layout.boxes {
            insert_box(*b, &mut bodies, &mut sets);
        }
        let vehicles: Vec<Vehicle> = (layout.vehicles.iter())
            .map(|v| insert_vehicle(v.tractor, v.trailer, &mut bodies, &mut sets))
            .collect();
        let knives: Vec<RigidBodyHandle> = (vehicles.iter())
            .flat_map(|v| [v.tractor, v.trailer])
            .collect();
        let mut joints = NonholonomicJointSet::new();
        let mut motors = Vec::new();
        match variant {
            Variant::Geometric | Variant::Projection | Variant::GeometricRapierContacts => {
                for &h in &knives {
                    joints.insert(KnifeEdge::new(h, Blade::Fixed(Vector::X)));
                }
            }
            Variant::Motor => {
                let ground = bodies.insert(RigidBodyBuilder::fixed());
                for &h in &knives {
                    let m = sets.impulse_joints.insert(ground, h, knife_motor(), true);
                    motors.push(m);
                }
            }
            Variant::Bare => {}
        }
        let integrator = match variant {
            Variant::Projection => Integrator::Projection,
            _ => Integrator::Geometric,
        };
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        if variant == Variant::GeometricRapierContacts {
            // Rapier's contact solve must see the hitches: taken out of it, it pushed tractor
            // and trailer apart alone, and the hitches opened to 2.7e-2 m.
            solver.set_rapier_joints(RapierJoints::None);
        }
        Self {
            variant,
            sets,
            bodies,
            vehicles,
            knives,
            joints,
            solver,
            drives: Drives::new(),
            motors,
            steps: 0,
        }
    }

    /// One frame: the drives set from the state, then the step of the variant. The error
    /// says what failed.
    pub fn step(&mut self) -> Result<(), String> {
        self.set_drives();
        match self.variant {
            Variant::Bare => self.sets.step(&mut self.bodies, Vector::ZERO),
            Variant::Motor => {
                self.align_motors();
                self.sets.step(&mut self.bodies, Vector::ZERO);
            }
            Variant::Geometric | Variant::Projection => self.plugin_step()?,
            Variant::GeometricRapierContacts => self.plugin_step_rapier_contacts()?,
        }
        self.sets.quarantined().map_err(|e| e.to_string())?;
        self.steps += 1;
        Ok(())
    }

    /// The plugin's one call a frame, finding the contacts of the knife edges' bodies itself.
    fn plugin_step(&mut self) -> Result<(), String> {
        let s = &mut self.sets;
        let result = self.solver.step_pipeline(
            &mut s.pipeline,
            Vector::ZERO,
            &s.params,
            &mut s.islands,
            &mut s.broad_phase,
            &mut s.narrow_phase,
            &mut self.bodies,
            &mut s.colliders,
            &mut s.impulse_joints,
            &mut s.multibody_joints,
            &mut s.soft_bodies,
            &mut s.ccd,
            &mut self.joints,
            &self.drives,
            &(),
            &(),
        );
        result.map_err(|e| e.to_string())
    }

    /// The plugin's step around rapier's, every contact left to rapier.
    fn plugin_step_rapier_contacts(&mut self) -> Result<(), String> {
        let params = self.sets.params;
        let (solver, joints, bodies) = (&mut self.solver, &mut self.joints, &mut self.bodies);
        let drives = &self.drives;
        let result = self.sets.with_impulse_joints(|pipeline, ij| {
            let drift = |b: &mut RigidBodySet, ij: &mut ImpulseJointSet, g| pipeline(b, ij, g);
            solver.step(joints, bodies, ij, &params, Vector::ZERO, drives, drift)
        });
        result.map_err(|e| e.to_string())
    }

    /// Each tractor's drive for this frame: the cruise control's force along its heading and
    /// the steering torque, in the drives (the plugin) or as rapier user forces (the others).
    fn set_drives(&mut self) {
        let t = self.steps as f64 * self.sets.params.dt;
        let (target, gain, most) = CRUISE;
        let (amplitude, period) = STEER;
        for (k, v) in self.vehicles.iter().enumerate() {
            let b = &self.bodies[v.tractor];
            let heading = *b.rotation() * Vector::X;
            let push = (gain * (target - b.linvel().dot(heading))).clamp(-most, most);
            let phase = std::f64::consts::TAU * t / period + k as f64 * GOLDEN_ANGLE;
            let torque = amplitude * phase.sin();
            if self.variant.has_plugin() {
                let drive = Drive::new().force(Vector::new(push, 0.0)).torque(torque);
                self.drives.set(v.tractor, drive);
            } else {
                let b = &mut self.bodies[v.tractor];
                b.reset_forces(false);
                b.reset_torques(false);
                b.add_force(heading * push, true);
                b.add_torque(torque, true);
            }
        }
    }

    /// Turns each motor's free axis onto its blade's normal at the blade point (the body's
    /// centre), as the engine's motor scheme does before each step.
    fn align_motors(&mut self) {
        for (&h, &m) in self.knives.iter().zip(&self.motors) {
            let b = &self.bodies[h];
            let normal = *b.rotation() * Vector::Y;
            let frame = Pose::new(b.translation(), normal.y.atan2(normal.x));
            if let Some(j) = self.sets.impulse_joints.get_mut(m, false) {
                j.data.set_local_frame1(frame);
                j.data.set_local_frame2(Pose::IDENTITY);
            }
        }
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.bodies
    }

    /// The colliders.
    pub fn colliders(&self) -> &ColliderSet {
        &self.sets.colliders
    }

    /// Rapier's narrow phase, with the contact pairs of the last step.
    pub fn narrow_phase(&self) -> &NarrowPhase {
        &self.sets.narrow_phase
    }

    /// The vehicles.
    pub fn vehicles(&self) -> &[Vehicle] {
        &self.vehicles
    }

    /// The knife edges' bodies (every variant has them; only some hold them).
    pub fn knives(&self) -> &[RigidBodyHandle] {
        &self.knives
    }

    /// The plugin's solver (of the plugin's variants; idle under the others).
    pub fn solver(&self) -> &NonholonomicSolver {
        &self.solver
    }

    /// The steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }
}

/// A dynamic body at `place` with its mass and inertia given (its cuboid weighs nothing) and a
/// cuboid of half extents `half`.
fn insert_body(
    place: Place,
    (mass, inertia): (f64, f64),
    half: [f64; 2],
    bodies: &mut RigidBodySet,
    sets: &mut Sets,
) -> RigidBodyHandle {
    let [x, y] = place.position;
    let body = RigidBodyBuilder::dynamic()
        .pose(Pose::new(Vector::new(x, y), place.angle))
        .additional_mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
        .can_sleep(false);
    let h = bodies.insert(body);
    let shape = ColliderBuilder::cuboid(half[0], half[1])
        .density(0.0)
        .friction(FRICTION)
        .restitution(RESTITUTION);
    sets.colliders.insert_with_parent(shape, h, bodies);
    // Rapier applies additional mass inside its first step; the joints need it before.
    bodies[h].recompute_mass_properties_from_colliders(&sets.colliders);
    h
}

/// A vehicle: tractor and trailer, and rapier's revolute between them (their cuboids do not
/// collide with each other).
fn insert_vehicle(
    tractor: Place,
    trailer: Place,
    bodies: &mut RigidBodySet,
    sets: &mut Sets,
) -> Vehicle {
    let front = insert_body(
        tractor,
        vehicle::TRACTOR,
        vehicle::TRACTOR_HALF,
        bodies,
        sets,
    );
    let rear = insert_body(
        trailer,
        vehicle::TRAILER,
        vehicle::TRAILER_HALF,
        bodies,
        sets,
    );
    let ([ax, ay], [bx, by]) = vehicle::HITCH;
    let hitch = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(ax, ay))
        .local_anchor2(Vector::new(bx, by))
        .contacts_enabled(false);
    sets.impulse_joints.insert(front, rear, hitch, true);
    Vehicle {
        tractor: front,
        trailer: rear,
    }
}

/// A plain dynamic box at `at`, upright, damped by the ground.
fn insert_box(at: [f64; 2], bodies: &mut RigidBodySet, sets: &mut Sets) {
    let body = RigidBodyBuilder::dynamic()
        .translation(Vector::new(at[0], at[1]))
        .linear_damping(BOX_DAMPING)
        .angular_damping(BOX_DAMPING);
    let h = bodies.insert(body);
    let shape = ColliderBuilder::cuboid(BOX_HALF, BOX_HALF)
        .density(BOX_DENSITY)
        .friction(FRICTION)
        .restitution(RESTITUTION);
    sets.colliders.insert_with_parent(shape, h, bodies);
}

/// The four walls, cuboids on one fixed body.
fn insert_walls(layout: &Layout, bodies: &mut RigidBodySet, sets: &mut Sets) {
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    for w in &layout.walls {
        let shape = ColliderBuilder::cuboid(w.half[0], w.half[1])
            .translation(Vector::new(w.center[0], w.center[1]))
            .friction(FRICTION)
            .restitution(RESTITUTION);
        sets.colliders.insert_with_parent(shape, ground, bodies);
    }
}
