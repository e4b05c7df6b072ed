//! Friction in resting and sliding contact: a contact held at rest sticks while the force
//! it needs across its normal is at most μ times its normal force, and slides beyond, the
//! force μ N opposing the slip (Coulomb).

use nhfork::joints::f64::prelude::*;
use rapier2d_f64::na::Unit;

const G: f64 = 9.81;

/// A world with a floor y = 0 of friction `mu` (the colliders' own, averaged as rapier
/// averages them), gravity g along (sin θ, −cos θ) (the floor as an incline of θ), and every
/// contact solved by the joints.
fn floor(mu: f64, theta: f64) -> PhysicsWorld {
    let mut world = super::world::empty(Vector::new(theta.sin(), -theta.cos()) * G, 60.0);
    world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y))
            .friction(mu)
            .restitution(0.0),
    );
    world
}

/// A box of mass 1 (0.4 × 0.2) `drop` above the floor, moving along it at `speed`. (A world's
/// first step is rapier's alone for a plain body: its broad phase has not yet put the box in
/// reach of the floor. A drop of a few steps lets the joints find the landing.)
fn crate_on(world: &mut PhysicsWorld, mu: f64, speed: f64, drop: f64) -> RigidBodyHandle {
    let (b, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.1 + drop))
            .linvel(Vector::new(speed, 0.0))
            .can_sleep(false),
        ColliderBuilder::cuboid(0.2, 0.1)
            .density(1.0 / 0.08)
            .friction(mu)
            .restitution(0.0),
    );
    b
}

fn stepper() -> (NonholonomicSolver, NonholonomicJointSet) {
    let mut solver = NonholonomicSolver::new();
    solver.set_every_contact(true);
    (solver, NonholonomicJointSet::new())
}

/// A box dropped 5 cm onto a floor (e = 0) while moving along it at 3 m/s, with μ = 0.5: once
/// held it slides slowing at exactly μ g, v = v₁ − μ g (t − t₁) from the second step it is
/// held (t₁, v₁), until it stops; then it stays, on the floor.
#[test]
fn a_box_sliding_on_a_floor_slows_at_mu_g_until_it_stops() {
    let (mu, v0, drop) = (0.5, 3.0, 0.05);
    let mut world = floor(mu, 0.0);
    let b = crate_on(&mut world, mu, v0, drop);
    let (mut solver, mut joints) = stepper();
    let h = world.integration_parameters.dt;
    let landing = ((2.0 * drop / G).sqrt() / h).ceil() as usize;
    let mut held: Option<(f64, f64)> = None;
    let mut worst = 0.0f64;
    for n in 1..=120 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {n}: {e}"));
        let (v, x) = (world.bodies[b].linvel(), world.bodies[b].translation());
        let t = n as f64 * h;
        if n == landing + 2 {
            held = Some((t, v.x));
        }
        if let Some((t1, v1)) = held {
            let expected = (v1 - mu * G * (t - t1)).max(0.0);
            worst = worst.max((v.x - expected).abs());
            assert!(
                (x.y - 0.1).abs() < 1e-9 && v.y.abs() < 1e-9,
                "step {n}: {x:?} {v:?}"
            );
        }
    }
    let (_, v1) = held.expect("it landed");
    // Measured: 1.0e-13 m/s off v₁ − μ g (t − t₁). Before t₁ the landing's impact (its
    // friction impulse) and the first held step take their share: that step takes back what
    // the landing step went in (1.3 mm) by a normal force, which friction follows.
    assert!(worst < 1e-12, "{worst:e}");
    assert!(v1 < v0, "{v1}");
    // Stopped: since the first step's search sees the floor (the broad phase filled before
    // it), the stopped box's velocity is no longer exactly 0 but round-off of its support,
    // measured within ±5e-60 m/s over the steps after it stops; before, it was 0.0.
    let v = world.bodies[b].linvel().x;
    assert!(v.abs() < 1e-50, "it stopped: {v:e}");
}

/// On an incline of 20° a box held by μ = 0.5 > tan 20° = 0.364 stays put; with μ = 0.2 it
/// slides down at g (sin θ − μ cos θ), from the step after it is held.
#[test]
fn a_box_on_an_incline_sticks_above_tan_theta_and_slides_below_it() {
    let theta = 20f64.to_radians();
    for mu in [0.5, 0.2] {
        let mut world = floor(mu, theta);
        let b = crate_on(&mut world, mu, 0.0, 0.0);
        let (mut solver, mut joints) = stepper();
        let mut speeds = Vec::new();
        for n in 0..60 {
            solver
                .step_world(&mut joints, &mut world, &())
                .unwrap_or_else(|e| panic!("step {n}: {e}"));
            speeds.push(world.bodies[b].linvel().x);
        }
        let h = world.integration_parameters.dt;
        let expected = if mu > theta.tan() {
            0.0
        } else {
            G * (theta.sin() - mu * theta.cos())
        };
        let rate = (speeds[59] - speeds[9]) / (50.0 * h);
        // Measured: 9e-30 (stuck) and 2.7e-13 m/s² off.
        assert!(
            (rate - expected).abs() < 1e-11,
            "μ {mu}: {rate} against {expected}"
        );
    }
}

/// A disk on an incline with friction enough rolls without slipping: a = g sin θ / (1 + I/m r²)
/// = 2/3 g sin θ for a uniform disk, its contact point still.
#[test]
fn a_disk_on_an_incline_rolls_without_slipping() {
    let (theta, r) = (20f64.to_radians(), 0.15);
    let mut world = floor(0.5, theta);
    let (b, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, r))
            .can_sleep(false),
        ColliderBuilder::ball(r).friction(0.5).restitution(0.0),
    );
    let (mut solver, mut joints) = stepper();
    for n in 0..60 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {n}: {e}"));
    }
    let body = &world.bodies[b];
    let (v, w) = (body.linvel().x, body.angvel());
    let expected = 2.0 / 3.0 * G * theta.sin() * 1.0;
    // Measured: v equal to it to the last bit, and no slip at all.
    assert!((v - expected).abs() < 1e-13, "{v} against {expected}");
    assert!((v + w * r).abs() < 1e-13, "slip {}", v + w * r);
}
