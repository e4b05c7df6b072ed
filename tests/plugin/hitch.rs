//! Rapier's own joints inside the plugin's step: a tractor and a trailer, each on a knife
//! edge, hitched by rapier's `RevoluteJoint`, climbing an incline (gravity (0.3, −0.5)); and
//! the guide's sleigh towed by a kinematic tractor.

use nhfork::joints::f64::prelude::*;

/// The scenes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Scene {
    /// The tractor and its trailer on the incline; the hitch 0.5 behind the tractor's centre
    /// and 0.5 ahead of the trailer's.
    Trailer,
    /// The guide's example: a sleigh (m = 1, I = 0.2, blade 0.5 behind its centre) whose
    /// front is pulled by a kinematic tractor moving at (0.6, 0.8).
    TowedSleigh,
    /// The tractor with a slider on a prismatic joint along its x axis (no knife edge on the
    /// slider), on the incline.
    Slider,
    /// A compound pendulum: a body on a revolute to a fixed pivot, no knife edge anywhere
    /// (so only [`RapierJoints::All`] takes the joint).
    Pendulum,
    /// The tractor and the trailer welded by a fixed joint: one rigid body on two knife edges
    /// whose normals meet, so that it swings round that point under gravity.
    Welded,
}

impl Scene {
    fn hitch(self) -> [Vector; 2] {
        match self {
            Scene::TowedSleigh => [Vector::new(0.5, 0.0), Vector::new(-0.5, 0.0)],
            Scene::Slider => [Vector::new(-0.5, 0.0), Vector::ZERO],
            Scene::Pendulum => [Vector::new(-1.0, 0.0), Vector::ZERO],
            Scene::Trailer | Scene::Welded => [Vector::new(-0.5, 0.0), Vector::new(0.5, 0.0)],
        }
    }

    fn joint(self) -> GenericJoint {
        let [a1, a2] = self.hitch();
        match self {
            Scene::Trailer | Scene::TowedSleigh | Scene::Pendulum => RevoluteJointBuilder::new()
                .local_anchor1(a1)
                .local_anchor2(a2)
                .build()
                .into(),
            Scene::Slider => PrismaticJointBuilder::new(Vector::X)
                .local_anchor1(a1)
                .local_anchor2(a2)
                .build()
                .into(),
            Scene::Welded => FixedJointBuilder::new()
                .local_anchor1(a1)
                .local_anchor2(a2)
                .build()
                .into(),
        }
    }

    fn gravity(self) -> Vector {
        match self {
            Scene::TowedSleigh => Vector::ZERO,
            _ => Vector::new(0.3, -0.5),
        }
    }
}

/// A tractor and a trailer in a world of their own.
struct Hitched {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: NonholonomicJointSet,
    impulse_joints: ImpulseJointSet,
    solver: NonholonomicSolver,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    pair: [RigidBodyHandle; 2],
    hitch: ImpulseJointHandle,
    scene: Scene,
}

fn body(bodies: &mut RigidBodySet, x: f64, mass: f64, inertia: f64) -> RigidBodyHandle {
    bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, 0.0))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, mass, inertia))
            .linvel(Vector::new(1.0, 0.4))
            .angvel(0.8)
            .can_sleep(false),
    )
}

/// The scene's two bodies, with their knife edges in `joints`.
fn bodies_of(
    scene: Scene,
    joints: &mut NonholonomicJointSet,
) -> (RigidBodySet, [RigidBodyHandle; 2]) {
    let (mut bodies, colliders) = (RigidBodySet::new(), ColliderSet::new());
    let blade = Blade::Fixed(Vector::X);
    let pair = match scene {
        Scene::Trailer | Scene::Welded => {
            let tractor = body(&mut bodies, 0.0, 1.0, 0.08);
            let trailer = body(&mut bodies, -1.0, 0.6, 0.05);
            // Welded, two parallel blades on one line would only let the pair slide straight
            // (a motion the step integrates exactly): the trailer's turns it round a point.
            let trailer_blade = match scene {
                Scene::Welded => Blade::Fixed(Vector::new(1.0, 1.0)),
                _ => blade,
            };
            joints.insert(KnifeEdge::new(tractor, blade).local_point(Vector::new(0.2, 0.0)));
            let trailer_knife = KnifeEdge::new(trailer, trailer_blade);
            joints.insert(trailer_knife.local_point(Vector::new(-0.3, 0.0)));
            [tractor, trailer]
        }
        Scene::TowedSleigh => {
            let sleigh = bodies.insert(
                RigidBodyBuilder::dynamic()
                    .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
                    .can_sleep(false),
            );
            let tractor = bodies.insert(
                RigidBodyBuilder::kinematic_velocity_based()
                    .translation(Vector::new(1.0, 0.0))
                    .linvel(Vector::new(0.6, 0.8)),
            );
            joints.insert(KnifeEdge::new(sleigh, blade).local_point(Vector::new(-0.5, 0.0)));
            [sleigh, tractor]
        }
        Scene::Pendulum => {
            let bob = body(&mut bodies, 1.0, 0.7, 0.03);
            let pivot = bodies.insert(RigidBodyBuilder::fixed());
            [bob, pivot]
        }
        Scene::Slider => {
            let tractor = body(&mut bodies, 0.0, 1.0, 0.08);
            let slider = body(&mut bodies, -0.5, 0.5, 0.02);
            joints.insert(KnifeEdge::new(tractor, blade).local_point(Vector::new(0.2, 0.0)));
            [tractor, slider]
        }
    };
    for b in pair {
        bodies[b].recompute_mass_properties_from_colliders(&colliders);
    }
    (bodies, pair)
}

impl Hitched {
    fn new(dt: f64, integrator: Integrator, scene: Scene, rapier: RapierJoints) -> Self {
        let mut joints = NonholonomicJointSet::new();
        let (bodies, pair) = bodies_of(scene, &mut joints);
        let colliders = ColliderSet::new();
        let mut impulse_joints = ImpulseJointSet::new();
        let hitch = impulse_joints.insert(pair[0], pair[1], scene.joint(), true);
        let mut world = Self {
            bodies,
            colliders,
            joints,
            impulse_joints,
            solver: NonholonomicSolver::with_integrator(integrator),
            params: IntegrationParameters {
                dt,
                ..Default::default()
            },
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            pair,
            hitch,
            scene,
        };
        // The initial velocities onto the knife edges and the hitch (Gauss's least change).
        let (j, b, ij) = (
            &mut world.joints,
            &mut world.bodies,
            &mut world.impulse_joints,
        );
        world.solver.set_rapier_joints(RapierJoints::All);
        world.solver.project(j, b, ij).unwrap();
        world.solver.set_rapier_joints(rapier);
        world
    }

    fn step(&mut self) -> Result<(), NonholonomicError> {
        let (pipeline, params) = (&mut self.pipeline, &self.params);
        let (islands, broad, narrow) = (
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
        );
        let (colliders, mj, soft, ccd) = (
            &mut self.colliders,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
        );
        let rapier_step = |bodies: &mut RigidBodySet, ij: &mut ImpulseJointSet, g| {
            pipeline.step(
                g,
                params,
                islands,
                broad,
                narrow,
                bodies,
                colliders,
                ij,
                mj,
                soft,
                ccd,
                &(),
                &(),
            );
        };
        self.solver.step(
            &mut self.joints,
            &mut self.bodies,
            &mut self.impulse_joints,
            &self.params,
            self.scene.gravity(),
            &(),
            rapier_step,
        )
    }

    /// The hitch's gap: its anchors apart (m), across the slider's axis for the prismatic
    /// joint, and the frames' relative angle (rad) where it is locked.
    fn gap(&self) -> f64 {
        let [a1, a2] = self.scene.hitch();
        let [b1, b2] = self.pair.map(|b| &self.bodies[b]);
        let d = b2.position() * a2 - b1.position() * a1;
        let turn = (b2.rotation().angle() - b1.rotation().angle()).abs();
        match self.scene {
            Scene::Trailer | Scene::TowedSleigh | Scene::Pendulum => d.length(),
            Scene::Slider => {
                let (c, s) = (b1.rotation().cos(), b1.rotation().sin());
                Vector::new(-s, c).dot(d).abs().max(turn)
            }
            Scene::Welded => d.length().max(turn),
        }
    }

    /// Both centres of mass.
    fn centres(&self) -> [Vector; 2] {
        self.pair.map(|b| self.bodies[b].center_of_mass())
    }
}

/// Runs to t = 2 at `dt`: both centres there, and the largest hitch gap after any step.
fn run(dt: f64, integrator: Integrator, scene: Scene, rapier: RapierJoints) -> ([Vector; 2], f64) {
    let mut world = Hitched::new(dt, integrator, scene, rapier);
    let steps = (2.0 / dt).round() as usize;
    let mut gap = 0.0f64;
    for _ in 0..steps {
        world.step().unwrap();
        gap = gap.max(world.gap());
    }
    (world.centres(), gap)
}

fn error(a: [Vector; 2], b: [Vector; 2]) -> f64 {
    (a[0] - b[0]).length().max((a[1] - b[1]).length())
}

/// The errors at dt = 1/60, 1/120, 1/240, 1/480 against dt = 1/1920, their ratios per
/// halving, and the largest gap.
fn errors(integrator: Integrator, scene: Scene, rapier: RapierJoints) -> (Vec<f64>, Vec<f64>, f64) {
    let (reference, _) = run(1.0 / 1920.0, integrator, scene, rapier);
    let mut errors = Vec::new();
    let mut gap = 0.0f64;
    for n in [60.0, 120.0, 240.0, 480.0] {
        let (centres, g) = run(1.0 / n, integrator, scene, rapier);
        errors.push(error(centres, reference));
        gap = gap.max(g);
    }
    let ratios = errors.windows(2).map(|w| w[0] / w[1]).collect();
    eprintln!(
        "{scene:?} {integrator:?} {rapier:?}: errors {errors:?}, ratios {ratios:?}, gap {gap:.1e}"
    );
    (errors, ratios, gap)
}

/// The geometric step on `scene`, with rapier's joint in its solve: its errors fall ≥ 3.5×
/// per halving of dt from 1/60, and the joint holds to 1e-9 after every step.
fn assert_second_order(scene: Scene) {
    let rapier = match scene {
        Scene::Pendulum => RapierJoints::All,
        _ => RapierJoints::Attached,
    };
    let (_, ratios, gap) = errors(Integrator::Geometric, scene, rapier);
    assert!(ratios.iter().all(|r| *r >= 3.5), "{scene:?}: {ratios:?}");
    assert!(gap <= 1e-9, "{scene:?}: {gap:e}");
}

// Measured: ratios 4.01, 4.05, 4.20, gap 1.0e-14 m.
#[test]
fn a_hitched_trailer_keeps_the_geometric_step_second_order() {
    assert_second_order(Scene::Trailer);
}

// Measured: ratios 4.01, 4.05, 4.20, gap 1.5e-14 m.
#[test]
fn the_guides_towed_sleigh_is_second_order() {
    assert_second_order(Scene::TowedSleigh);
}

// Measured: the slider 4.01, 4.05, 4.20 (gap 2.6e-14); welded 4.01, 4.05, 4.20 (3.4e-14).
#[test]
fn prismatic_and_fixed_joints_keep_the_geometric_step_second_order() {
    assert_second_order(Scene::Slider);
    assert_second_order(Scene::Welded);
}

// The joints alone: a pendulum on a fixed pivot. Measured: 4.01, 4.05, 4.20; gap 2.7e-15 m.
#[test]
fn a_pendulum_on_rapiers_revolute_is_second_order() {
    assert_second_order(Scene::Pendulum);
}

// Measured: ratios 2.01, 2.12, 2.32 (against its own dt = 1/1920), gap 1.1e-12 m.
#[test]
fn the_projection_holds_the_hitch_at_first_order() {
    let (_, ratios, gap) = errors(
        Integrator::Projection,
        Scene::Trailer,
        RapierJoints::Attached,
    );
    assert!(ratios.iter().all(|r| (1.6..2.6).contains(r)), "{ratios:?}");
    assert!(gap <= 1e-9, "{gap:e}");
}

// The premise: left to rapier's solve, the hitch makes the geometric step first order, and
// rapier's soft joint leaves its anchors apart. Measured: 1.99, 2.10, 2.31; gap 5.8e-5 m.
#[test]
fn left_to_rapier_the_hitch_makes_the_geometric_step_first_order() {
    let (_, ratios, gap) = errors(Integrator::Geometric, Scene::Trailer, RapierJoints::None);
    assert!(ratios.iter().all(|r| *r < 2.6), "{ratios:?}");
    assert!(gap > 1e-7, "{gap:e}");
}

// A joint with a motor stays rapier's: enabled, and solved inside rapier's step.
#[test]
fn a_motorised_joint_is_left_to_rapier() {
    let mut world = Hitched::new(
        1.0 / 60.0,
        Integrator::Geometric,
        Scene::Trailer,
        RapierJoints::Attached,
    );
    let joint = world.impulse_joints.get_mut(world.hitch, false).unwrap();
    joint.data.set_motor_velocity(JointAxis::AngX, 0.5, 1.0);
    for _ in 0..30 {
        world.step().unwrap();
    }
    assert!(
        world
            .impulse_joints
            .get(world.hitch)
            .unwrap()
            .data
            .is_enabled()
    );
    // Rapier's soft joint: its anchors apart by more than the plugin's would be.
    assert!(world.gap() > 1e-9, "{:e}", world.gap());
}

#[test]
fn the_solver_holds_the_hitch_out_of_rapiers_solve_and_gives_it_back() {
    let mut world = Hitched::new(
        1.0 / 60.0,
        Integrator::Geometric,
        Scene::Trailer,
        RapierJoints::Attached,
    );
    assert!(
        world
            .impulse_joints
            .get(world.hitch)
            .unwrap()
            .data
            .is_enabled()
    );
    world.step().unwrap();
    assert!(
        !world
            .impulse_joints
            .get(world.hitch)
            .unwrap()
            .data
            .is_enabled()
    );
    world.solver.set_rapier_joints(RapierJoints::None);
    world.step().unwrap();
    assert!(
        world
            .impulse_joints
            .get(world.hitch)
            .unwrap()
            .data
            .is_enabled()
    );
}

/// The trailer after a second, its bodies given overlapping disks (no mass) and the hitch's
/// `contacts_enabled` set to `contacts`.
fn trailer_with_disks(disks: bool, contacts: bool) -> [Vector; 2] {
    let dt = 1.0 / 60.0;
    let mut world = Hitched::new(
        dt,
        Integrator::Geometric,
        Scene::Trailer,
        RapierJoints::Attached,
    );
    let joint = world.impulse_joints.get_mut(world.hitch, false).unwrap();
    joint.data.contacts_enabled = contacts;
    if disks {
        for b in world.pair {
            let disk = ColliderBuilder::ball(0.6).density(0.0);
            world
                .colliders
                .insert_with_parent(disk, b, &mut world.bodies);
        }
    }
    for _ in 0..60 {
        world.step().unwrap();
    }
    world.centres()
}

// Rapier reads `contacts_enabled` from the joints it no longer solves: the disks, 0.2 deep in
// each other, do not touch. Measured: 0 without contacts, 0.24 m with them.
#[test]
fn a_held_joint_keeps_its_contacts_flag() {
    let bare = trailer_with_disks(false, true);
    let apart = error(bare, trailer_with_disks(true, false));
    let pushed = error(bare, trailer_with_disks(true, true));
    eprintln!("disks apart {apart:e}, pushed {pushed:e}");
    assert!(apart < 1e-12, "{apart:e}");
    assert!(pushed > 1e-3, "{pushed:e}");
}

// A hitch whose anchors start 1 cm apart is closed by the first geometric step.
#[test]
fn a_joint_that_starts_apart_is_closed_in_the_first_step() {
    let mut world = Hitched::new(
        1.0 / 60.0,
        Integrator::Geometric,
        Scene::Trailer,
        RapierJoints::Attached,
    );
    let trailer = &mut world.bodies[world.pair[1]];
    trailer.set_translation(trailer.translation() + Vector::new(0.0, 0.01), true);
    assert!(world.gap() > 0.009, "{:e}", world.gap());
    world.step().unwrap();
    assert!(world.gap() <= 1e-9, "{:e}", world.gap());
}
