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
        ColliderBuilder::ball(0.15)
            .density(1.0 / (std::f64::consts::PI * 0.0225))
            .friction(0.0),
    );
    let (_, _) = world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)).friction(0.0),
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

use super::world_contacts::{body, deepest, sleigh, top_down};

/// Every collider's restitution set to `e`.
fn with_restitution(world: &mut PhysicsWorld, e: f64) {
    for (_, c) in world.colliders.iter_mut() {
        c.set_restitution(e);
    }
}

/// The distance between the colliders of `a` and `b` (negative when they overlap); `b` first,
/// as parry 0.31 answers a half-space second with the wrong side.
fn distance(world: &PhysicsWorld, a: RigidBodyHandle, b: RigidBodyHandle) -> f64 {
    let (ca, cb) = (
        &world.colliders[world.bodies[a].colliders()[0]],
        &world.colliders[world.bodies[b].colliders()[0]],
    );
    let c = rapier2d_f64::parry::query::contact(
        cb.position(),
        cb.shape(),
        ca.position(),
        ca.shape(),
        1.0,
    );
    c.ok().flatten().map_or(f64::INFINITY, |c| c.dist)
}

#[test]
fn a_sleigh_pushing_a_box_at_e_0_holds_it_at_both_corners_and_both_move_on_as_one() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let s = sleigh(&mut world, &mut joints, Vector::ZERO, Vector::new(1.0, 0.0));
    let collider = ColliderBuilder::cuboid(0.25, 0.25).density(1.0);
    let b = body(&mut world, Vector::new(1.52, 0.0), Vector::ZERO, collider);
    with_restitution(&mut world, 0.0);
    let mut solver = NonholonomicSolver::new();
    let (mut impacts, mut worst, mut depth) = (0, 0.0f64, 0.0f64);
    for step in 0..180 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        impacts += solver.impacts().len();
        depth = depth.max(deepest(&world));
        if impacts > 0 {
            worst = worst.max(distance(&world, s, b).abs());
        }
    }
    // Held at both corners: one body of 1.25 kg at 1 m/s · 1 kg / 1.25 kg (measured to
    // 2.2e-15), face to face (measured 1.2e-13 m).
    assert!((1..=2).contains(&impacts), "{impacts} impacts");
    for v in [world.bodies[s].linvel(), world.bodies[b].linvel()] {
        assert!((v - Vector::new(0.8, 0.0)).length() < 1e-12, "{v:?}");
    }
    assert!(
        worst < 1e-9 && depth < 1e-9,
        "apart {worst}, overlap {depth}"
    );
}

/// What a box resting on a floor came to: its impacts, the step of the last, the farthest it
/// was from the floor (its lowest point) after that step, and its largest knife-edge residual.
struct Settled {
    impacts: usize,
    last_impact: usize,
    worst: f64,
    residual: f64,
}

/// A box sleigh (`sleigh`'s 0.8 × 0.4 cuboid) released 0.15 above a floor y = 0 (e = 0)
/// under gravity (0.4, −1), heading `heading` at 0.5 m/s, stepped for 4 s.
fn box_on_floor(heading: f64) -> Settled {
    let mut world = top_down(1.0 / 60.0);
    world.gravity = Vector::new(0.4, -1.0);
    let mut joints = NonholonomicJointSet::new();
    let v = Vector::new(heading.cos(), heading.sin()) * 0.5;
    let lowest = 0.4 * heading.sin().abs() + 0.2 * heading.cos().abs();
    let s = sleigh(&mut world, &mut joints, Vector::new(0.0, lowest + 0.15), v);
    world.bodies[s].set_rotation(Rotation::new(heading), true);
    let (floor, _) = world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)).friction(0.0),
    );
    with_restitution(&mut world, 0.0);
    let mut solver = NonholonomicSolver::new();
    let mut settled = Settled {
        impacts: 0,
        last_impact: 0,
        worst: 0.0,
        residual: 0.0,
    };
    for step in 0..240 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("heading {heading}, step {step}: {e}"));
        let n = solver.impacts().len();
        settled.impacts += n;
        if n > 0 {
            (settled.last_impact, settled.worst) = (step, 0.0);
        } else if settled.impacts > 0 {
            settled.worst = settled.worst.max(distance(&world, s, floor).abs());
        }
        let r = joints
            .iter()
            .map(|(h, _)| joints.residual(&world.bodies, h).unwrap().abs());
        settled.residual = r.fold(settled.residual, f64::max);
    }
    settled
}

#[test]
fn a_box_sleigh_pressed_onto_a_floor_rests_on_it_and_slides() {
    // Landing on a corner and pivoting on it as the blade steers (0, ±0.3, 3); tumbling and
    // landing again on other corners (2, π/2: it ends upright, jammed by its blade).
    for heading in [0.0, -0.3, 0.3, 2.0, std::f64::consts::FRAC_PI_2, 3.0] {
        let s = box_on_floor(heading);
        let at = format!(
            "heading {heading}: {} impacts, the last at step {}",
            s.impacts, s.last_impact
        );
        assert!((1..=4).contains(&s.impacts) && s.last_impact < 180, "{at}");
        // Measured at most 1.4e-14.
        assert!(s.worst < 1e-9, "{at}: {} m off the floor", s.worst);
        assert!(s.residual < 1e-12, "{at}: knife edge {}", s.residual);
    }
}

#[test]
fn a_box_sliding_off_a_tables_end_lets_go_of_it_and_falls() {
    // Seen from the side: a plain 0.8 × 0.4 box (the joints solve its contacts) resting on a
    // fixed 2 × 1 table whose top is y = 0 and ends at x = 1, sliding at 1 m/s, frictionless.
    let mut world = top_down(1.0 / 60.0);
    world.gravity = Vector::new(0.0, -1.0);
    let collider = ColliderBuilder::cuboid(0.4, 0.2).density(1.0);
    let b = body(
        &mut world,
        Vector::new(0.0, 0.2),
        Vector::new(1.0, 0.0),
        collider,
    );
    let (table, _) = world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, -0.5)),
        ColliderBuilder::cuboid(1.0, 0.5).friction(0.0),
    );
    with_restitution(&mut world, 0.0);
    let mut joints = NonholonomicJointSet::new();
    let mut solver = NonholonomicSolver::new();
    solver.set_every_contact(true);
    let (mut impacts, mut worst_on_table) = (0, 0.0f64);
    for step in 0..180 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        impacts += solver.impacts().len();
        // From the third step (the first two hold the pressed contacts and end up to 1.4e-4 m
        // in, the rest of their fall), while the box is whole on the table.
        if step > 1 && world.bodies[b].translation().x < 0.5 {
            worst_on_table = worst_on_table.max(distance(&world, b, table).abs());
        }
    }
    // Measured 7.2e-15 m.
    assert!(worst_on_table < 1e-9, "{worst_on_table} m off the table");
    assert!(impacts <= 2, "{impacts} impacts");
    let end = world.bodies[b].translation();
    assert!(end.x > 1.4 && end.y < -0.2, "it did not fall off: {end:?}");
}

/// A plain puck (radius 0.15) released at rest on top of a fixed round post (radius 0.3),
/// `theta0` off its top, frictionless and seen from the side (gravity 1), stepped at `dt`
/// for 3 s: the angle from the top at which it leaves (the first step that ends 1e-9 m off
/// the post), and the farthest it is off the post before (from the second step: the first
/// holds the pressed contact and ends by the rest of its fall inside).
fn off_a_post(theta0: f64, dt: f64) -> (f64, f64) {
    let mut world = top_down(dt);
    world.gravity = Vector::new(0.0, -1.0);
    let at = Vector::new(theta0.sin(), theta0.cos()) * 0.45;
    let puck = body(
        &mut world,
        at,
        Vector::ZERO,
        ColliderBuilder::ball(0.15).density(1.0).friction(0.0),
    );
    let (post, _) = world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::ball(0.3).friction(0.0),
    );
    with_restitution(&mut world, 0.0);
    let (mut joints, mut solver) = (NonholonomicJointSet::new(), NonholonomicSolver::new());
    solver.set_every_contact(true);
    let (mut left, mut worst) = (None, 0.0f64);
    for step in 0..(3.0 / dt) as usize {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        let c = world.bodies[puck].translation();
        let gap = distance(&world, puck, post);
        if left.is_none() && gap > 1e-9 {
            left = Some(c.x.atan2(c.y));
        } else if left.is_none() && step > 1 {
            worst = worst.max(gap.abs());
        }
    }
    (left.expect("it never left the post"), worst)
}

#[test]
fn a_puck_sliding_off_a_round_post_leaves_it_where_its_weight_no_longer_holds_it() {
    // Its centre slides on the circle of radius 0.45 until the post's push would pull:
    // where cos θ = (2/3) cos θ₀ (energy, and the normal force m g cos θ − m v²/R = 0).
    let theta0 = 0.2f64;
    let expected = (2.0 / 3.0 * theta0.cos()).acos();
    // Measured: 4.50e-2, 8.73e-3, 2.41e-3 rad late (the step that finds the pull, then the
    // first 1e-9 m of parting), on the post to 4.4e-15 m; bounds 2.7x, 4.6x, 2.5x those.
    let mut errors = Vec::new();
    for (dt, bound) in [(1.0 / 60.0, 0.12), (1.0 / 240.0, 0.04), (1.0 / 960.0, 6e-3)] {
        let (left, worst) = off_a_post(theta0, dt);
        let error = (left - expected).abs();
        assert!(error < bound, "dt {dt}: left at {left}, not {expected}");
        assert!(worst < 1e-9, "dt {dt}: {worst} m off the post while on it");
        errors.push(error);
    }
    // It converges: measured 5.2x and 3.6x per quartering of dt.
    assert!(
        errors[0] > 2.0 * errors[1] && errors[1] > 2.0 * errors[2],
        "{errors:?}"
    );
}

#[test]
fn a_puck_dropped_on_a_puck_on_a_floor_comes_to_rest_on_it() {
    // Seen from the side: a plain puck (radius 0.15) resting on a floor, and another dropped
    // onto it from 0.1 above, straight over it; e = 0. Before, a disk on a disk was a string
    // of impacts ending in ImpactsAccumulate.
    let mut world = top_down(1.0 / 60.0);
    world.gravity = Vector::new(0.0, -1.0);
    let disk = || ColliderBuilder::ball(0.15).density(1.0).friction(0.0);
    let low = body(&mut world, Vector::new(0.0, 0.15), Vector::ZERO, disk());
    let high = body(&mut world, Vector::new(0.0, 0.55), Vector::ZERO, disk());
    let (floor, _) = world.insert(
        RigidBodyBuilder::fixed(),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)).friction(0.0),
    );
    with_restitution(&mut world, 0.0);
    let (mut joints, mut solver) = (NonholonomicJointSet::new(), NonholonomicSolver::new());
    solver.set_every_contact(true);
    let (mut impacts, mut worst) = (0, 0.0f64);
    for step in 0..240 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        impacts += solver.impacts().len();
        // From 1 s, well after the landing (at 0.45 s).
        if step >= 60 {
            let gaps = [distance(&world, low, floor), distance(&world, high, low)];
            worst = gaps.iter().fold(worst, |w, g| w.max(g.abs()));
        }
    }
    // Measured: 2 impacts (the landing on the puck, then the pair on the floor), 2.8e-17 m.
    assert!((1..=3).contains(&impacts), "{impacts} impacts");
    assert!(worst < 1e-9, "{worst} m apart");
}
