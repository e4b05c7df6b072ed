//! Resting and sliding contact (`step_world`): a body pressed onto what it touches stays on it
//! and slides, held by a row of its group, and lets go when it would pull.

use nhfork::joints::f64::prelude::*;
use rapier2d_f64::na::Unit;

/// A sleigh (mass 1, a disk of radius 0.15, its blade 0.2 behind the centre) dropped `drop`
/// above a floor y = 0 (e = 0) under gravity (0.4, −1), heading `heading` at speed `speed`.
fn slide(
    drop: f64,
    heading: f64,
    speed: f64,
) -> (PhysicsWorld, NonholonomicJointSet, RigidBodyHandle) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.4, -1.0),
        integration_parameters: IntegrationParameters {
            dt: 1.0 / 60.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let v = Vector::new(heading.cos(), heading.sin()) * speed;
    let (s, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.15 + drop))
            .rotation(heading)
            .linvel(v)
            .can_sleep(false),
        ColliderBuilder::ball(0.15).density(1.0 / (std::f64::consts::PI * 0.0225)),
    );
    let (_, _) = world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)),
    );
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(s, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.2, 0.0)));
    (world, joints, s)
}

#[test]
fn a_sleigh_pressed_onto_a_floor_slides_along_it_turning_as_its_blade_steers() {
    let (mut world, mut joints, s) = slide(0.01, -2.0, 0.5);
    let mut solver = NonholonomicSolver::new();
    let (mut landed, mut worst, mut impacts) = (None, 0.0f64, 0);
    let heading0 = world.bodies[s].rotation().angle();
    for step in 0..240 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        impacts += solver.impacts().len();
        let gap = world.bodies[s].translation().y - 0.15;
        if landed.is_none() && impacts > 0 {
            landed = Some(step);
        }
        if landed.is_some_and(|l| step > l) {
            worst = worst.max(gap.abs());
        }
    }
    let landed = landed.expect("it never landed");
    // Held from the step after the landing: on the floor to round-off (measured 0; the
    // landing step itself ends 6.4e-5 m in, the rest of that step's fall).
    assert!(worst < 1e-9, "gap {worst} after landing at step {landed}");
    assert!(impacts <= 2, "{impacts} impacts");
    let turned = world.bodies[s].rotation().angle() - heading0;
    assert!(turned.abs() > 0.1, "it did not turn: {turned}");
    let r = joints
        .iter()
        .map(|(h, _)| joints.residual(&world.bodies, h).unwrap().abs())
        .fold(0.0, f64::max);
    assert!(r < 1e-12, "knife edge {r}");
}
