//! A plain dynamic body out of the joints' reach (`step_world`): by default its contacts are
//! rapier's, which bounces it at a step's end, not at its time of impact; with
//! `set_every_contact(true)` the joints solve them at their time (the bodies engine's choice:
//! comparisons/push.toml's puck hits a wall 0.72 m from the sleigh).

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
fn ball_into_wall(every: bool) -> (Vec<f64>, f64) {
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
    solver.set_every_contact(every);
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
fn a_plain_body_bounces_at_its_time_of_impact_when_every_contact_is_the_joints() {
    // With `set_every_contact(true)` the ball's wall hit is found by the geometric step's
    // time-of-impact search. Measured: one impact, at the touch to 1e-15 s, x to 2e-16 m (the
    // search holds gaps to 1e-10 v h, 2.3e-12 m here; free flight is exact).
    let (impacts, x) = ball_into_wall(true);
    let touch = (WALL - RADIUS - START) / SPEED;
    let exact = (WALL - RADIUS) - SPEED * (1.5 - touch);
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

#[test]
fn by_default_a_plain_body_out_of_the_joints_reach_is_rapiers() {
    // Rapier's solver stops the ball on the wall at the end of the step that crosses (0.8 s)
    // and turns it there: 0.020 m behind the exact bounce (v (0.8 − 0.7857)).
    let (impacts, x) = ball_into_wall(false);
    let exact = (WALL - RADIUS) - SPEED * (1.5 - (WALL - RADIUS - START) / SPEED);
    assert!(impacts.is_empty(), "{impacts:?}");
    assert!((x - exact).abs() > 1e-3, "x {x} against {exact}");
}
