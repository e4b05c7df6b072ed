//! Pushing: a driven body that meets a row of boxes with some restitution bounces off them
//! until the contacts come to rest, then pushes the row, the boxes pressed by the pusher
//! through one another; the contacts the joints hold at rest carry the push.

use nhfork::joints::f64::prelude::*;
use rapier2d_f64::parry;

const PUSH: f64 = 1.5;

/// A top-down world (no gravity, no floor): a disk robot of mass 2 on a knife edge along x
/// at its centre, and `boxes` boxes of mass 0.3 (0.3 × 0.3) in a row ahead of it, 0.2 apart,
/// every collider with restitution `e` and friction `mu`.
fn row(
    boxes: usize,
    e: f64,
    mu: f64,
) -> (PhysicsWorld, NonholonomicJointSet, Vec<RigidBodyHandle>) {
    let mut world = super::world::empty(Vector::ZERO, 60.0);
    let (robot, _) = world.insert(
        RigidBodyBuilder::dynamic().can_sleep(false),
        ColliderBuilder::ball(0.25)
            .density(2.0 / (std::f64::consts::PI * 0.0625))
            .restitution(e)
            .friction(mu),
    );
    let mut bodies = vec![robot];
    for k in 0..boxes {
        let x = 0.6 + 0.5 * k as f64;
        let (b, _) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, 0.0))
                .can_sleep(false),
            ColliderBuilder::cuboid(0.15, 0.15)
                .density(0.3 / 0.09)
                .restitution(e)
                .friction(mu),
        );
        bodies.push(b);
    }
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(robot, Blade::Fixed(Vector::X)));
    (world, joints, bodies)
}

/// What a push measured, step by step.
#[derive(Default)]
struct Pushed {
    /// The bodies' speeds along x after each step.
    speeds: Vec<Vec<f64>>,
    /// The work of the drive (F times the robot's speed along its heading, by the trapezoid
    /// rule) and the kinetic energy, after each step.
    work: Vec<f64>,
    energy: Vec<f64>,
    /// The deepest overlap of two colliders after any step.
    deepest: f64,
}

/// The robot pushed by 1.5 N along its blade for `seconds`, or the first step's error.
fn push(
    world: &mut PhysicsWorld,
    joints: &mut NonholonomicJointSet,
    bodies: &[RigidBodyHandle],
    seconds: f64,
) -> Result<Pushed, NonholonomicError> {
    let mut solver = NonholonomicSolver::new();
    solver.set_every_contact(true);
    let mut drives = Drives::new();
    let mut out = Pushed::default();
    let h = world.integration_parameters.dt;
    let along = |w: &PhysicsWorld| {
        let r = &w.bodies[bodies[0]];
        let a = r.rotation().angle();
        r.linvel().dot(Vector::new(a.cos(), a.sin()))
    };
    let mut work = 0.0;
    for _ in 0..(seconds / h).round() as usize {
        let before = along(world);
        drives.set(bodies[0], Drive::new().force(Vector::new(PUSH, 0.0)));
        solver.step_world(joints, world, &drives)?;
        work += 0.5 * h * PUSH * (before + along(world));
        out.work.push(work);
        out.energy
            .push(bodies.iter().map(|&b| kinetic(&world.bodies[b])).sum());
        out.speeds
            .push(bodies.iter().map(|&b| world.bodies[b].linvel().x).collect());
        out.deepest = out.deepest.max(deepest_overlap(world));
    }
    Ok(out)
}

fn kinetic(rb: &RigidBody) -> f64 {
    let inertia = rb.mass_properties().local_mprops.principal_inertia();
    0.5 * rb.mass() * rb.linvel().length_squared() + 0.5 * inertia * rb.angvel() * rb.angvel()
}

/// The deepest overlap between any two colliders of the world, by parry's contact query.
fn deepest_overlap(world: &PhysicsWorld) -> f64 {
    let colliders: Vec<&Collider> = world.colliders.iter().map(|(_, c)| c).collect();
    let mut deepest = 0.0f64;
    for (i, a) in colliders.iter().enumerate() {
        for b in &colliders[i + 1..] {
            let contact =
                parry::query::contact(a.position(), a.shape(), b.position(), b.shape(), 0.0);
            if let Ok(Some(c)) = contact {
                deepest = deepest.max(-c.dist);
            }
        }
    }
    deepest
}

/// Three boxes, e = 0.3 and μ = 0.5, at dt = 1/60: every impact is resolved, the contacts come
/// to rest, and from then on the four bodies move on together. The first box meets the second
/// at two corners at once, which the impact law meets one after the other (the touch is found
/// to the round-off): the row turns a little as it goes, as a real row of boxes pushed by a
/// disk does (it is unstable to turning), so its speeds agree closely, not exactly.
#[test]
fn a_robot_pushes_a_row_of_boxes_once_the_bounces_die() {
    let (mut world, mut joints, bodies) = row(3, 0.3, 0.5);
    let pushed = push(&mut world, &mut joints, &bodies, 6.0).expect("every step solves");
    let last = pushed.speeds.len() - 1;
    // The row moves on together in the last two seconds.
    for s in &pushed.speeds[last - 120..] {
        let spread = s.iter().fold(0.0f64, |a, v| a.max((v - s[0]).abs()));
        // Measured: at most 1.28e-3 m/s.
        assert!(spread < 3e-3, "the row does not move on together: {s:?}");
    }
    // The row is pushed: each box ahead of the last, touching, and at the robot's speed.
    let x: Vec<f64> = bodies
        .iter()
        .map(|&b| world.bodies[b].translation().x)
        .collect();
    assert!(x.windows(2).all(|w| w[1] > w[0] + 0.29), "{x:?}");
    assert!(pushed.speeds[last][0] > 3.0, "{:?}", pushed.speeds[last]);
    // Nothing passes into anything: measured 1.19e-4 m at most (a held contact's step goes in
    // by the rest of that step's motion, taken back in the next).
    assert!(pushed.deepest < 4e-4, "overlap {}", pushed.deepest);
    // The impacts (e < 1) and friction lose energy: the kinetic energy stays below the drive's
    // work, by what the bounces took, and never rises above it at any step (measured: at most
    // 1 + 9e-16 of it, before the first impact, where the two agree).
    for (k, (e, w)) in pushed.energy.iter().zip(&pushed.work).enumerate() {
        assert!(
            *e <= w * (1.0 + 1e-9),
            "step {k}: energy {e} above the work {w}"
        );
    }
    // Measured: 0.987 of the work is left at the end.
    let kept = pushed.energy[last] / pushed.work[last];
    assert!(kept > 0.8 && kept < 0.999, "kept {kept}");
}
