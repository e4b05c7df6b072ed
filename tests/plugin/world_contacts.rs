//! Contacts from rapier's world (`step_world`): a knife-edge body pushes a plain box, two
//! knife-edge bodies bounce off each other, and nothing passes through anything, for every
//! shape parry casts. The colliders are added as in any rapier world, with rapier's default
//! groups.

use nhfork::joints::f64::prelude::*;

/// A world seen from above (no gravity), stepped at `dt`.
pub(crate) fn top_down(dt: f64) -> PhysicsWorld {
    PhysicsWorld {
        gravity: Vector::ZERO,
        integration_parameters: IntegrationParameters {
            dt,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// A dynamic body at `x`, `y` with `collider` (its mass from the collider's density),
/// moving at `v`.
pub(crate) fn body(
    world: &mut PhysicsWorld,
    at: Vector,
    v: Vector,
    collider: ColliderBuilder,
) -> RigidBodyHandle {
    let (h, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(at)
            .linvel(v)
            .can_sleep(false),
        collider.restitution(1.0).friction(0.0),
    );
    h
}

/// A sleigh: a 0.8 × 0.4 cuboid of mass 1 with a knife edge along its axis, 0.3 behind its
/// centre.
pub(crate) fn sleigh(
    world: &mut PhysicsWorld,
    joints: &mut NonholonomicJointSet,
    at: Vector,
    v: Vector,
) -> RigidBodyHandle {
    let h = body(
        world,
        at,
        v,
        ColliderBuilder::cuboid(0.4, 0.2).density(1.0 / 0.32),
    );
    joints.insert(KnifeEdge::new(h, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.3, 0.0)));
    h
}

fn kinetic_energy(world: &PhysicsWorld) -> f64 {
    world
        .bodies
        .iter()
        .filter(|(_, b)| b.is_dynamic())
        .map(|(_, b)| {
            let mp = b.mass_properties();
            0.5 * b.mass() * b.linvel().length_squared()
                + 0.5 * b.angvel().powi(2) / mp.effective_world_inv_inertia
        })
        .sum()
}

/// The deepest overlap of any two colliders of the world (0 when none touch).
pub(crate) fn deepest(world: &PhysicsWorld) -> f64 {
    let colliders: Vec<_> = world.colliders.iter().collect();
    let mut depth = 0.0f64;
    for (i, (_, a)) in colliders.iter().enumerate() {
        for (_, b) in &colliders[i + 1..] {
            if a.parent().is_some() && a.parent() == b.parent() {
                continue;
            }
            let c = parry::query::contact(a.position(), a.shape(), b.position(), b.shape(), 0.0);
            if let Ok(Some(c)) = c {
                depth = depth.max(-c.dist);
            }
        }
    }
    depth
}

use rapier2d_f64::parry;

/// A sleigh at the origin moving at 1 m/s along its blade towards a still 0.5 × 0.5 box of
/// 0.25 kg at (1.52, `y`); both e = 1. Stepped for 2 s at 1/60 s, with the impacts with the
/// box, the deepest overlap, and the energy before and after.
struct Push {
    world: PhysicsWorld,
    joints: NonholonomicJointSet,
    sleigh: RigidBodyHandle,
    boxed: RigidBodyHandle,
    impacts: usize,
    depth: f64,
    energy: [f64; 2],
}

fn push(y: f64) -> Push {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let sleigh = sleigh(&mut world, &mut joints, Vector::ZERO, Vector::new(1.0, 0.0));
    let collider = ColliderBuilder::cuboid(0.25, 0.25).density(1.0);
    let boxed = body(&mut world, Vector::new(1.52, y), Vector::ZERO, collider);
    let mut solver = NonholonomicSolver::new();
    let before = kinetic_energy(&world);
    let (mut impacts, mut depth) = (0, 0.0f64);
    for _ in 0..120 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        impacts += solver.impacts().filter(|i| i.other == Some(boxed)).count();
        depth = depth.max(deepest(&world));
    }
    let energy = [before, kinetic_energy(&world)];
    Push {
        world,
        joints,
        sleigh,
        boxed,
        impacts,
        depth,
        energy,
    }
}

fn largest_knife_edge_residual(p: &Push) -> f64 {
    p.joints
        .iter()
        .map(|(h, _)| p.joints.residual(&p.world.bodies, h).unwrap().abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_sleigh_hitting_a_box_head_on_is_newtons_elastic_collision() {
    let p = push(0.0);
    // At both of the sleigh's front corners, on the box's face, at one instant.
    assert_eq!(p.impacts, 2);
    // Along its blade the sleigh is free, across it the knife edge holds it: a collision in
    // one dimension, v_box = 2 m v / (m + M) = 1.6 m/s, v_sleigh = (m - M) v / (m + M) = 0.6.
    let (vb, vs) = (
        p.world.bodies[p.boxed].linvel(),
        p.world.bodies[p.sleigh].linvel(),
    );
    assert!(
        (vb.x - 1.6).abs() < 1e-12 && vb.y.abs() < 1e-12,
        "box {vb:?}"
    );
    assert!(
        (vs.x - 0.6).abs() < 1e-12 && vs.y.abs() < 1e-12,
        "sleigh {vs:?}"
    );
    let [before, after] = p.energy;
    assert!(
        (after - before).abs() < 1e-12 * before,
        "energy {before} -> {after}"
    );
    // The touch is found by the step's time-of-impact search, to its gap tolerance.
    assert!(p.depth < 1e-9, "overlap {}", p.depth);
    // Out of reach again, the box's collider has its own solver groups back.
    let collider = p.world.bodies[p.boxed].colliders()[0];
    assert_eq!(
        p.world.colliders[collider].solver_groups(),
        InteractionGroups::all()
    );
}

#[test]
fn a_sleigh_pushes_a_box_off_centre_and_both_move_on() {
    let p = push(0.15);
    assert!(p.impacts >= 1, "the sleigh never met the box");
    let (vb, w) = (
        p.world.bodies[p.boxed].linvel(),
        p.world.bodies[p.sleigh].angvel(),
    );
    assert!(vb.x > 0.5, "the box was not pushed: {vb:?}");
    assert!(p.world.bodies[p.boxed].translation().x > 2.0);
    // Hit above its axis (the push at its front corner, along −x), the sleigh turns
    // counter-clockwise.
    assert!(w > 0.01, "the sleigh did not turn: {w}");
    // Nothing imposes the energy: the turning sleigh's steps change it by the scheme's O(h²),
    // and the face-to-face hit is at two points (the sleigh's corner on the box's face, the
    // box's on the sleigh's), where a contact the other's impulse pushes in joins at rest.
    // Measured −6.27e-7 J of 0.5 J (−1.29e-7 J at one point per pair); ×3.
    let [before, after] = p.energy;
    assert!((after - before).abs() < 2e-6, "energy {before} -> {after}");
    assert!(p.depth < 1e-9, "overlap {}", p.depth);
    assert!(largest_knife_edge_residual(&p) < 1e-12);
}

fn momentum(world: &PhysicsWorld) -> Vector {
    world
        .bodies
        .iter()
        .map(|(_, b)| b.linvel() * b.mass())
        .fold(Vector::ZERO, |a, b| a + b)
}

#[test]
fn two_sleighs_bounce_off_each_other_by_equal_and_opposite_impulses() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    // The faces meet off-centre (0.25 apart), so that both turn.
    let a = sleigh(
        &mut world,
        &mut joints,
        Vector::new(-0.6, 0.0),
        Vector::new(1.0, 0.0),
    );
    let b = sleigh(
        &mut world,
        &mut joints,
        Vector::new(0.61, 0.25),
        Vector::new(-0.5, 0.0),
    );
    let mut solver = NonholonomicSolver::new();
    let (mut impacts, mut worst) = (0, 0.0f64);
    for _ in 0..60 {
        let p0 = momentum(&world);
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        for i in solver.impacts() {
            let pair = [Some(i.body), i.other];
            assert!(
                pair == [Some(a), Some(b)] || pair == [Some(b), Some(a)],
                "{pair:?}"
            );
            impacts += 1;
        }
        // The momentum changes by the knife edges' impulses alone: the contact's on the two
        // bodies cancel.
        let knives = joints
            .impulses()
            .fold(Vector::ZERO, |s, (_, i)| s + i.linear1 + i.linear2);
        worst = worst.max((momentum(&world) - p0 - knives).length());
        assert!(deepest(&world) < 1e-9);
    }
    assert!(impacts >= 1);
    // Measured 2.0e-16; round-off of O(1) momenta.
    assert!(worst < 1e-14, "momentum not accounted for: {worst}");
    let (va, vb) = (world.bodies[a].linvel(), world.bodies[b].linvel());
    assert!(va.x < vb.x, "still closing: {va:?} {vb:?}");
    assert!(world.bodies[a].angvel().abs() > 0.01 && world.bodies[b].angvel().abs() > 0.01);
}

#[test]
fn nothing_passes_through_anything_at_100_metres_a_second() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    // 1.67 m a step against a box 0.5 wide: the step's end is clear of it.
    let s = sleigh(
        &mut world,
        &mut joints,
        Vector::ZERO,
        Vector::new(100.0, 0.0),
    );
    let collider = ColliderBuilder::cuboid(0.25, 0.25).density(1.0);
    // The sleigh's front ends its steps at 0.4, 2.07, 3.73, …: the box, 2.25 to 2.75, lies
    // between two ends, and the check of the ends alone lets the sleigh through.
    let boxed = body(&mut world, Vector::new(2.5, 0.1), Vector::ZERO, collider);
    let mut solver = NonholonomicSolver::new();
    let mut met = false;
    for _ in 0..30 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        met |= solver.impacts().any(|i| i.other == Some(boxed));
        assert!(deepest(&world) < 1e-9);
        let (xs, xb) = (
            world.bodies[s].translation().x,
            world.bodies[boxed].translation().x,
        );
        assert!(xs < xb, "the sleigh passed the box: {xs} {xb}");
    }
    assert!(met);
}

/// Shapes of about 0.5 across, each as parry builds it.
fn shapes() -> Vec<(&'static str, ColliderBuilder)> {
    let hexagon: Vec<Vector> = (0..6)
        .map(|k| {
            let a = std::f64::consts::FRAC_PI_3 * k as f64;
            Vector::new(0.25 * a.cos(), 0.25 * a.sin())
        })
        .collect();
    vec![
        ("disk", ColliderBuilder::ball(0.25)),
        ("cuboid", ColliderBuilder::cuboid(0.25, 0.2)),
        ("capsule", ColliderBuilder::capsule_y(0.1, 0.15)),
        ("hexagon", ColliderBuilder::convex_hull(&hexagon).unwrap()),
    ]
}

/// A knife-edge body of `mover`'s shape sent at 100 m/s at `target` 2.5 m ahead: a dynamic
/// body 0.05 off its axis, or a fixed one on its axis. It meets it, and never overlaps it or
/// crosses it (from one step's end to the next, within its width). Bounced off a fixed
/// obstacle by a corner, some bodies spin at 150 to 3200 rad/s (2.4 to 53 rad a step), where
/// the step's equations no longer converge: that stop, with its report, after the meeting,
/// ends the run without a failure.
fn hits_without_passing(
    mover: ColliderBuilder,
    target: ColliderBuilder,
    fixed: bool,
) -> Result<(), String> {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let s = body(
        &mut world,
        Vector::ZERO,
        Vector::new(100.0, 0.0),
        mover.density(4.0),
    );
    joints.insert(KnifeEdge::new(s, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.1, 0.0)));
    let rb = if fixed {
        RigidBodyBuilder::fixed()
    } else {
        RigidBodyBuilder::dynamic()
    };
    let y = if fixed { 0.0 } else { 0.05 };
    let (t, _) = world.insert(
        rb.translation(Vector::new(2.5, y)),
        target.restitution(1.0).friction(0.0),
    );
    let mut solver = NonholonomicSolver::new();
    let mut met = false;
    let side = |w: &PhysicsWorld| {
        let (ps, pt) = (w.bodies[s].translation(), w.bodies[t].translation());
        ((ps.x - pt.x).signum(), (ps.y - pt.y).abs() < 0.5)
    };
    for step in 0..20 {
        let before = side(&world);
        let spin = world.bodies[s].angvel() * world.integration_parameters.dt;
        match solver.step_world(&mut joints, &mut world, &()) {
            Err(NonholonomicError::NotConverged { .. }) if met && spin.abs() > 1.0 => break,
            Err(e) => return Err(format!("step {step}: {e}, {spin} rad a step")),
            Ok(()) => {}
        }
        met |= solver.impacts().next().is_some();
        let (depth, after) = (deepest(&world), side(&world));
        if depth > 1e-9 || (before.1 && after.1 && before.0 != after.0) {
            return Err(format!(
                "step {step}: overlap {depth}, crossed {before:?} -> {after:?}"
            ));
        }
    }
    met.then_some(()).ok_or_else(|| "never met".into())
}

#[test]
fn every_shape_meets_every_shape_at_100_metres_a_second() {
    let mut failed = Vec::new();
    for (m, mover) in shapes() {
        for (t, target) in shapes() {
            for fixed in [false, true] {
                if let Err(e) = hits_without_passing(mover.clone(), target.clone(), fixed) {
                    failed.push(format!("{m} on {t} (fixed {fixed}): {e}"));
                }
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn a_fast_disk_stops_at_a_half_space() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let s = body(
        &mut world,
        Vector::ZERO,
        Vector::new(100.0, 0.0),
        ColliderBuilder::ball(0.25),
    );
    joints.insert(KnifeEdge::new(s, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.1, 0.0)));
    let facing = rapier2d_f64::na::Unit::new_unchecked(Vector::new(-1.0, 0.0));
    let wall = ColliderBuilder::halfspace(facing).translation(Vector::new(2.5, 0.0));
    world.colliders.insert(wall.restitution(1.0).friction(0.0));
    let mut solver = NonholonomicSolver::new();
    for _ in 0..20 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        assert!(world.bodies[s].translation().x <= 2.25 + 1e-9);
    }
    // Bounced back at the speed it came (e = 1, along its blade).
    assert!((world.bodies[s].linvel().x + 100.0).abs() < 1e-9);
}

/// A contact filter that drops every pair with `ghost`.
struct PassThrough {
    ghost: ColliderHandle,
}

impl PhysicsHooks for PassThrough {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let ghostly = [context.collider1, context.collider2].contains(&self.ghost);
        (!ghostly).then_some(SolverFlags::COMPUTE_RIGID_IMPULSES)
    }
}

#[test]
fn a_pair_the_users_contact_filter_drops_is_no_contact_for_the_joints_either() {
    // The head-on push of `push`, with the box's collider asking for the user's filter; the
    // filter drops its pairs (the sleigh passes through), or keeps them (the box is pushed).
    for drops in [true, false] {
        let mut world = top_down(1.0 / 60.0);
        let mut joints = NonholonomicJointSet::new();
        let s = sleigh(&mut world, &mut joints, Vector::ZERO, Vector::new(1.0, 0.0));
        let collider = ColliderBuilder::cuboid(0.25, 0.25)
            .density(1.0)
            .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS);
        let boxed = body(&mut world, Vector::new(1.52, 0.0), Vector::ZERO, collider);
        let ghost = world.bodies[boxed].colliders()[0];
        let hooks = PassThrough {
            ghost: if drops {
                ghost
            } else {
                ColliderHandle::invalid()
            },
        };
        let mut solver = NonholonomicSolver::new();
        let (mut impacts, mut depth) = (0, 0.0f64);
        let w = &mut world;
        for _ in 0..120 {
            solver
                .step_pipeline(
                    &mut w.physics_pipeline,
                    w.gravity,
                    &w.integration_parameters,
                    &mut w.islands,
                    &mut w.broad_phase,
                    &mut w.narrow_phase,
                    &mut w.bodies,
                    &mut w.colliders,
                    &mut w.impulse_joints,
                    &mut w.multibody_joints,
                    &mut w.soft_bodies,
                    &mut w.ccd_solver,
                    &mut joints,
                    &(),
                    &hooks,
                    &(),
                )
                .unwrap();
            impacts += solver.impacts().len();
            depth = depth.max(deepest(w));
        }
        let (vs, vb) = (world.bodies[s].linvel().x, world.bodies[boxed].linvel().x);
        if drops {
            // Neither the joints nor rapier touch it: the sleigh goes through at 1 m/s.
            assert_eq!(impacts, 0);
            assert!(
                vb == 0.0 && (vs - 1.0).abs() < 1e-12,
                "box {vb}, sleigh {vs}"
            );
            assert!(depth > 0.3, "it never went through: {depth}");
        } else {
            assert!(impacts > 0 && (vb - 1.6).abs() < 1e-12, "box {vb}");
            assert!(depth < 1e-9, "overlap {depth}");
        }
    }
}

/// A tractor and a trailer whose boxes overlap at the hitch, rapier's revolute between them
/// with contacts turned off (`contacts_enabled(false)`), as a game builds a hitch: the joints
/// find no contact between them either, so the pair is not pushed apart or held against the
/// hitch (which lost rank before: a contact row beside the revolute's), and the hitch stays
/// closed as it turns.
#[test]
fn a_hitch_with_contacts_off_keeps_its_bodies_from_touching() {
    let mut world = top_down(1.0 / 60.0);
    let speed = Vector::new(1.0, 0.0);
    let tractor = body(
        &mut world,
        Vector::ZERO,
        speed,
        ColliderBuilder::cuboid(0.4, 0.2),
    );
    let trailer = body(
        &mut world,
        Vector::new(-0.75, 0.0),
        speed,
        ColliderBuilder::cuboid(0.4, 0.2),
    );
    world.bodies[tractor].set_angvel(0.5, true);
    let hitch = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(-0.35, 0.0))
        .local_anchor2(Vector::new(0.4, 0.0))
        .contacts_enabled(false);
    world.impulse_joints.insert(tractor, trailer, hitch, true);
    let mut joints = NonholonomicJointSet::new();
    for b in [tractor, trailer] {
        joints.insert(KnifeEdge::new(b, Blade::Fixed(Vector::X)));
    }
    let mut solver = NonholonomicSolver::new();
    let mut worst = 0.0f64;
    for step in 0..240 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        assert_eq!(
            solver.impacts().len(),
            0,
            "step {step}: an impact at the hitch"
        );
        let at = |b: RigidBodyHandle, p: Vector| world.bodies[b].position() * p;
        let gap =
            (at(tractor, Vector::new(-0.35, 0.0)) - at(trailer, Vector::new(0.4, 0.0))).length();
        worst = worst.max(gap);
    }
    // Measured: 9.5e-16 m.
    assert!(worst < 1e-12, "the hitch opened by {worst:e}");
}

/// The distance between the two ends of a rapier joint's anchor, `a1` on `b1` and `a2` on
/// `b2` (their local points).
fn hitch_gap(world: &PhysicsWorld, [b1, b2]: [RigidBodyHandle; 2], [a1, a2]: [Vector; 2]) -> f64 {
    let p1 = world.bodies[b1].position() * a1;
    let p2 = world.bodies[b2].position() * a2;
    (p1 - p2).length()
}

/// A sleigh at the origin moving at 1 m/s along x, towing a trailer on a revolute; the
/// hitch's anchors on the two bodies.
fn towing_sleigh(
    world: &mut PhysicsWorld,
    joints: &mut NonholonomicJointSet,
) -> ([RigidBodyHandle; 2], [Vector; 2]) {
    let s = sleigh(world, joints, Vector::ZERO, Vector::new(1.0, 0.0));
    let trailer = body(
        world,
        Vector::new(-0.9, 0.0),
        Vector::new(1.0, 0.0),
        ColliderBuilder::cuboid(0.3, 0.2).density(1.0 / 0.24),
    );
    let anchors = [Vector::new(-0.5, 0.0), Vector::new(0.4, 0.0)];
    let hitch = RevoluteJointBuilder::new()
        .local_anchor1(anchors[0])
        .local_anchor2(anchors[1]);
    world.impulse_joints.insert(s, trailer, hitch, true);
    ([s, trailer], anchors)
}

/// A fixed wall whose face is at `x`, elastic and without friction.
fn wall_at(world: &mut PhysicsWorld, x: f64) {
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(x + 0.5, 0.0)),
        ColliderBuilder::cuboid(0.5, 1.0)
            .restitution(1.0)
            .friction(0.0),
    );
}

/// The widest the hitch opens over `steps` steps, and the impacts of the first of them.
fn hitch_over(
    world: &mut PhysicsWorld,
    joints: &mut NonholonomicJointSet,
    solver: &mut NonholonomicSolver,
    (bodies, anchors): ([RigidBodyHandle; 2], [Vector; 2]),
    steps: usize,
) -> (f64, usize) {
    let (mut worst, mut first_impacts) = (0.0f64, 0);
    for n in 0..steps {
        solver
            .step_world(joints, world, &())
            .unwrap_or_else(|e| panic!("step {n}: {e}"));
        if n == 0 {
            first_impacts = solver.impacts().len();
        }
        worst = worst.max(hitch_gap(world, bodies, anchors));
    }
    (worst, first_impacts)
}

/// A sleigh towing a trailer on a revolute meets a wall in the world's first step: rapier's
/// broad phase holds no collider before rapier has stepped, so the joints' search must put
/// them in, or it finds no contact and rapier's own solver pushes the sleigh back in the
/// drift, opening the hitch (issue 22: 12 of 4,000 random worlds, up to 0.18 m; here 6.7e-3
/// m, with no impact met, without the fix). Measured with it: 3.3e-16 m over the first five
/// steps, and two impacts in the first.
#[test]
fn a_hitch_meeting_a_wall_in_the_worlds_first_step_stays_closed() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let towing = towing_sleigh(&mut world, &mut joints);
    wall_at(&mut world, 0.41);
    let mut solver = NonholonomicSolver::new();
    let (worst, first_impacts) = hitch_over(&mut world, &mut joints, &mut solver, towing, 5);
    assert!(worst < 1e-12, "the hitch opened by {worst:e} m");
    assert!(first_impacts > 0, "the first step meets the wall");
}

/// The same wall set down between steps, 0.01 m ahead of the sleigh after five: a collider
/// on a body without joints, which rapier's broad phase holds only from rapier's next step.
/// The search must notice the collider rapier's tree lacks and put it in. Without that: the
/// hitch opened by 6.7e-3 m and no impact was met; with it: 3.3e-16 m over five steps, two
/// impacts in the first.
#[test]
fn a_wall_set_down_between_steps_ahead_of_a_hitch_is_met_by_the_joints() {
    let mut world = top_down(1.0 / 60.0);
    let mut joints = NonholonomicJointSet::new();
    let towing = towing_sleigh(&mut world, &mut joints);
    let mut solver = NonholonomicSolver::new();
    hitch_over(&mut world, &mut joints, &mut solver, towing, 5);
    let nose = world.bodies[towing.0[0]].translation().x + 0.4;
    wall_at(&mut world, nose + 0.01);
    let (worst, first_impacts) = hitch_over(&mut world, &mut joints, &mut solver, towing, 5);
    assert!(worst < 1e-12, "the hitch opened by {worst:e} m");
    assert!(
        first_impacts > 0,
        "the step after the wall was set down meets it"
    );
}
