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
