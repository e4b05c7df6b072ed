//! A group's sleep (`sleep.rs`): a sleeping skate that rapier's drift wakes, struck by a ball
//! in rapier's own contacts, has its knife edge solved at the step's end, on the fast path
//! (the fused pass of plain groups) as on the general one.

use nhfork::joints::f64::prelude::*;

/// The ball's speed, and so the scale of the skate's velocities.
const SPEED: f64 = 2.0;

/// A sleeping skate (a disk on a knife edge along x at its centre) and a ball of its size
/// coming straight down at it, across the blade; no gravity, every contact rapier's.
fn world() -> (PhysicsWorld, NonholonomicJointSet, [RigidBodyHandle; 2]) {
    let mut world = super::world::empty(Vector::ZERO, 60.0);
    let (skate, _) = world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::ball(0.25));
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 1.0))
            .linvel(Vector::new(0.0, -SPEED))
            .can_sleep(false),
        ColliderBuilder::ball(0.25),
    );
    world.bodies[skate].sleep();
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
    (world, joints, [skate, ball])
}

/// The largest speed across the skate's blade after any of 40 steps, and whether the ball
/// was stopped (so that the skate was struck).
fn strike(integrator: Integrator) -> (f64, bool) {
    let (mut world, mut joints, [skate, ball]) = world();
    let mut solver = NonholonomicSolver::new();
    solver.set_integrator(integrator);
    let mut across = 0.0f64;
    for _ in 0..40 {
        super::world::step_by_closure(&mut solver, &mut joints, &mut world).unwrap();
        let rb = &world.bodies[skate];
        let normal: Vector = *rb.rotation() * Vector::Y;
        across = across.max(normal.dot(rb.linvel()).abs());
    }
    (across, world.bodies[ball].linvel().y > -0.5 * SPEED)
}

#[test]
fn a_sleeping_skate_woken_by_rapiers_drift_keeps_its_blade() {
    for integrator in [Integrator::Geometric, Integrator::Projection] {
        let (across, struck) = strike(integrator);
        assert!(struck, "{integrator:?}: the ball never met the skate");
        // Measured 4.9e-32 m/s under both; the fused end that left the woken group unsolved
        // kept 1.0 m/s under the geometric step (rapier's share of the strike).
        assert!(
            across <= 1e-12 * SPEED,
            "{integrator:?}: {across:.3e} m/s across the skate's blade"
        );
    }
}

/// A body asleep on a knife edge along x (its group's other body awake, at rest, about to
/// sleep: its blade along the line to the first), and a field pushing it across its blade.
fn kicked_world() -> (PhysicsWorld, NonholonomicJointSet, [RigidBodyHandle; 2]) {
    let mut world = super::world::empty(Vector::ZERO, 60.0);
    let mass = MassProperties::new(Vector::ZERO, 1.0, 0.1);
    let sleeper = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(mass)
            .sleeping(true),
    );
    let lead = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(2.0, 0.0))
            .additional_mass_properties(mass),
    );
    // Rapier puts the lead to sleep at the end of its first step.
    world.bodies[lead].activation_mut().time_until_sleep = 0.0;
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(sleeper, Blade::Fixed(Vector::X)));
    joints.insert(KnifeEdge::new(lead, Blade::AlongLineTo(sleeper)));
    (world, joints, [sleeper, lead])
}

/// Issue 22's sleeping body kicked by the field (seeds 1798145672859563675, world 1,079, and
/// 1798145741989325012, world 956, both at 0.49 and 0.09 m/s): the projection's kick gave a
/// sleeping body of an awake group the field's velocity and left it asleep; rapier's drift
/// put the group's other body to sleep, and the projection left the group, all asleep,
/// unsolved, the kick's velocity across the blade.
#[test]
fn a_sleeping_body_the_field_kicks_wakes_and_keeps_its_blade() {
    let (mut world, mut joints, [sleeper, _]) = kicked_world();
    let push = move |b: RigidBodyHandle, _: &BodyPoses| {
        let f = if b == sleeper { 6.0 } else { 0.0 };
        (Vector::new(0.0, f), 0.0)
    };
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    solver.step_world(&mut joints, &mut world, &push).unwrap();
    let across = world.bodies[sleeper].linvel().y;
    // Measured 0 m/s; left asleep, the sleeper kept the kick's 0.1 m/s across its blade.
    assert!(across.abs() <= 1e-15, "{across:.3e} m/s across the blade");
    assert!(world.bodies[sleeper].linvel().x == 0.0);
}
