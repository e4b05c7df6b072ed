//! A plain dynamic body out of the joints' reach (`step_world`): its contacts are left to
//! rapier's solver, which bounces it at a step's end, not at its time of impact. This is why
//! the geometric step's error on comparisons/push.toml stops falling at 9.7e-5 m (the puck's
//! wall hit, 0.72 m from the sleigh).

use nhfork::joints::f64::prelude::*;

/// The ball's speed towards the wall, its start and radius, the wall's line: it touches at
/// t = (1.9 − 0.8) / 1.4 = 0.7857 s, 0.14 of a step of 1/60 s past the grid.
const SPEED: f64 = 1.4;
const START: f64 = 0.8;
const RADIUS: f64 = 0.1;
const WALL: f64 = 2.0;

/// A sleigh at rest on its knife edge at the origin, and a plain ball 3 m away from it
/// moving at `SPEED` into a wall at x = `WALL` (e = 1), seen from above; stepped at 1/60 s
/// for 1.5 s. Returns the impacts the joints solved for the ball (their times from t = 0)
/// and its x at the end.
fn ball_into_wall() -> (Vec<f64>, f64) {
    let dt = 1.0 / 60.0;
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        integration_parameters: IntegrationParameters {
            dt,
            ..Default::default()
        },
        ..Default::default()
    };
    let elastic = |c: ColliderBuilder| c.restitution(1.0).friction(0.0);
    let (sleigh, _) = world.insert(
        RigidBodyBuilder::dynamic().can_sleep(false),
        elastic(ColliderBuilder::ball(0.2)),
    );
    let mut joints = NonholonomicJointSet::new();
    joints.insert(
        KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.2, 0.0)),
    );
    let (ball, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(START, 3.0))
            .linvel(Vector::new(SPEED, 0.0))
            .can_sleep(false),
        elastic(ColliderBuilder::ball(RADIUS)),
    );
    let facing = rapier2d_f64::na::Unit::new_unchecked(-Vector::X);
    let wall = ColliderBuilder::halfspace(facing).translation(Vector::new(WALL, 0.0));
    world.colliders.insert(elastic(wall));
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Geometric);
    let mut impacts = Vec::new();
    for k in 0..90 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        let start = k as f64 * dt;
        impacts.extend(
            solver
                .impacts()
                .filter(|i| i.body == ball)
                .map(|i| start + i.time),
        );
    }
    (impacts, world.bodies[ball].translation().x)
}

#[test]
#[ignore = "fails: the joints leave a plain body's contacts out of their reach to rapier"]
fn a_plain_body_out_of_the_joints_reach_bounces_at_its_time_of_impact() {
    // Fails today: the joints solve no impact of the ball. Rapier's solver stops it on the
    // wall at the end of the step that crosses (t = 0.8) and turns it there: x = 0.92 at the
    // end, v (0.8 - 0.7857) = 0.020 m behind the exact 0.90. The search of
    // src/joints/flavour/world_contacts.rs starts from the joints' bodies only; the proposed
    // fix seeds it with plain dynamic bodies too (on request), each with contacts in reach a
    // group of its own, so that the geometric step splits at their time of impact.
    let (impacts, x) = ball_into_wall();
    let touch = (WALL - RADIUS - START) / SPEED;
    let exact = (WALL - RADIUS) - SPEED * (1.5 - touch);
    // A bound for when it passes, not a measured figure: the time-of-impact search holds
    // gaps to 1e-10 v h (2.3e-12 m here), free flight is exact, and 1e-9 m leaves a wide
    // margin; rapier's bounce at a step's end is off by up to v h = 0.023 m.
    assert_eq!(
        impacts.len(),
        1,
        "impacts of the ball: {impacts:?}, x {x} (exact {exact})"
    );
    assert!(
        (impacts[0] - touch).abs() < 1e-9,
        "{impacts:?} against {touch}"
    );
    assert!((x - exact).abs() < 1e-9, "x {x} against {exact}");
}
