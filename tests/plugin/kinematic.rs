//! Kinematic bodies on rapier's joints (`src/joints/flavour/kinematic.rs`): the geometric
//! step predicts them where rapier's step puts them, so that a joint to one stays closed.

use nhfork::joints::f64::prelude::*;

/// A body on a knife edge hinged, by rapier's revolute joint, to a kinematic `driver` (its
/// anchor 0.29 of the way from the driver), at dt = 0.1 without gravity: issue 22's world,
/// seed 2 of the generator with spinning kinematic bodies, shrunk.
fn hinged_to(driver: RigidBodyBuilder) -> (PhysicsWorld, NonholonomicJointSet) {
    let mut world = crate::world::empty(Vector::ZERO, 10.0);
    let driver = world
        .bodies
        .insert(driver.translation(Vector::new(5.0, 0.0)));
    let skate = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(2.5, 5.0))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.01)),
    );
    world.bodies[skate].recompute_mass_properties_from_colliders(&world.colliders);
    let (pa, pb) = (
        *world.bodies[driver].position(),
        *world.bodies[skate].position(),
    );
    let anchor = pa.translation + (pb.translation - pa.translation) * 0.29341610162589904;
    let joint = RevoluteJointBuilder::new()
        .local_anchor1(anchor - pa.translation)
        .local_anchor2(anchor - pb.translation);
    world.impulse_joints.insert(driver, skate, joint, true);
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
    (world, joints)
}

/// The steps each test makes: the first, where the joint opened (the skate, held across its
/// blade, then whirls about the driver, faster than rapier's drift allows: `TooFast`).
const STEPS: usize = 1;

/// The largest gap of the world's rapier joints (m).
fn gap_now(world: &PhysicsWorld) -> f64 {
    let gaps = world.impulse_joints.iter().map(|(_, j)| {
        let (a, b) = (&world.bodies[j.body1()], &world.bodies[j.body2()]);
        let (fa, fb) = (
            *a.position() * j.data.local_frame1,
            *b.position() * j.data.local_frame2,
        );
        (fa.translation - fb.translation).length()
    });
    gaps.fold(0.0, f64::max)
}

/// Spinning at 4.6 rad/s (ω h = 0.46), rapier turns the driver by 4 atan(ω h / 4), 1.9e-3 rad
/// short of ω h: predicted at ω h, the joint opened by 3.3e-3 m in the first step.
#[test]
fn a_joint_to_a_spinning_velocity_based_kinematic_body_stays_closed() {
    let driver = RigidBodyBuilder::kinematic_velocity_based().angvel(4.616265810777963);
    let (mut world, mut joints) = hinged_to(driver);
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Geometric);
    let mut gap = 0.0f64;
    for _ in 0..STEPS {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        gap = gap.max(gap_now(&world));
    }
    // Measured: 3.3e-14 m (predicted at ω h, 3.3e-3 m), against the random worlds' bound of
    // 1e-8 m.
    assert!(gap <= 1e-8, "{gap:e}");
}

/// A position-based driver moved, each step, to its next position: turned by 0.46 rad and
/// moved by (0.3, -0.2) m.
#[test]
fn a_joint_to_a_position_based_kinematic_body_stays_closed() {
    let (mut world, mut joints) = hinged_to(RigidBodyBuilder::kinematic_position_based());
    let driver = world.bodies.iter().next().unwrap().0;
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Geometric);
    let mut gap = 0.0f64;
    for _ in 0..STEPS {
        let p = *world.bodies[driver].position();
        let angle = p.rotation.sin().atan2(p.rotation.cos()) + 0.46;
        let turned = Rotation::from_cos_sin_unchecked(angle.cos(), angle.sin());
        let next = Pose::from_parts(p.translation + Vector::new(0.3, -0.2), turned);
        world.bodies[driver].set_next_kinematic_position(next);
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        gap = gap.max(gap_now(&world));
    }
    // Measured: 1.6e-13 m (predicted with the body's velocity, its last step's, 0.73 m).
    assert!(gap <= 1e-8, "{gap:e}");
}

/// A position-based driver moved slowly along the skate's blade, 2 mm a step of 0.1 s (below
/// rapier's sleep thresholds), for 40 s. The skate follows it on the revolute the solver
/// takes, which rapier does not see: rapier put the skate to sleep after 2 s, and left it
/// where it was while the driver moved on (world 1,907 of seed 1798185030942218544, a
/// revolute opened by 2.3e-3 m in one step). A group a moving kinematic body drives is now
/// kept awake (`keep_driven_groups_awake`). Returns the largest gap and how far the skate
/// went.
fn slowly_driven(integrator: Integrator) -> (f64, f64) {
    let (mut world, mut joints) = hinged_to(RigidBodyBuilder::kinematic_position_based());
    let handles: Vec<RigidBodyHandle> = world.bodies.iter().map(|(h, _)| h).collect();
    let (driver, skate) = (handles[0], handles[1]);
    let start = world.bodies[skate].translation().x;
    let mut solver = NonholonomicSolver::with_integrator(integrator);
    let mut gap = 0.0f64;
    for _ in 0..400 {
        let p = *world.bodies[driver].position();
        let next = Pose::from_parts(p.translation + Vector::new(0.002, 0.0), p.rotation);
        world.bodies[driver].set_next_kinematic_position(next);
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        gap = gap.max(gap_now(&world));
    }
    (gap, world.bodies[skate].translation().x - start)
}

#[test]
fn a_body_a_slow_kinematic_body_drives_on_a_taken_joint_is_kept_awake() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        let (gap, went) = slowly_driven(integrator);
        // Measured: gaps 1.1e-12 m (projection) and 3.2e-15 m (geometric), the skate 0.799
        // and 0.800 m on; without the wake the projection's gap was 0.79 m (the skate asleep
        // from 2 s on). The bound is the random worlds'.
        assert!(gap <= 1e-8, "{integrator:?}: {gap:e}");
        assert!(went > 0.79, "{integrator:?}: {went}");
    }
}
