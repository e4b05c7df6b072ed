//! Blades that skid (`KnifeEdge::max_lateral_force`): the blade holds while the lateral force
//! it needs is within its limit, and beyond it slides, the limit force opposing the slip.

use nhfork::joints::f64::prelude::*;

/// A body of mass `m` and inertia `inertia` at the origin heading along x, its blade along x
/// at `point`, moving at `v` and turning at `omega`, in a world of its own at 1/`rate` s.
fn skate(
    m: f64,
    inertia: f64,
    point: Vector,
    v: Vector,
    omega: f64,
    limit: Option<f64>,
    rate: f64,
) -> (
    PhysicsWorld,
    NonholonomicJointSet,
    RigidBodyHandle,
    NonholonomicJointHandle,
) {
    let mut world = super::world::empty(Vector::ZERO, rate);
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(Vector::ZERO, m, inertia))
            .linvel(v)
            .angvel(omega)
            .can_sleep(false),
    );
    world.bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
    let mut knife = KnifeEdge::new(body, Blade::Fixed(Vector::X)).local_point(point);
    if let Some(f) = limit {
        knife = knife.max_lateral_force(f);
    }
    let mut joints = NonholonomicJointSet::new();
    let handle = joints.insert(knife);
    (world, joints, body, handle)
}

/// The skate of mass 2 (inertia 0.3) launched at (1, 0.81), across its blade, limit 0.5 N.
fn sideways() -> (
    PhysicsWorld,
    NonholonomicJointSet,
    RigidBodyHandle,
    NonholonomicJointHandle,
) {
    skate(
        2.0,
        0.3,
        Vector::ZERO,
        Vector::new(1.0, 0.81),
        0.0,
        Some(0.5),
        60.0,
    )
}

fn energy(b: &RigidBody, m: f64, inertia: f64) -> f64 {
    0.5 * m * b.linvel().length_squared() + 0.5 * inertia * b.angvel().powi(2)
}

/// A skate launched across its blade slows across it at F/m until the slip stops, then
/// holds: v_y = v₀ − F t / m, and the energy lost is ½ m v₀², the friction work F · v₀²m/2F.
#[test]
fn a_skate_launched_sideways_slows_at_the_limit_over_its_mass_then_holds() {
    let (m, f, vy0) = (2.0, 0.5, 0.81);
    let (mut world, mut joints, body, knife) = sideways();
    let mut solver = NonholonomicSolver::new();
    let e0 = energy(&world.bodies[body], m, 0.3);
    let h = world.integration_parameters.dt;
    let stop = m * vy0 / f;
    let mut worst = 0.0f64;
    for n in 1..=300 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        let t = n as f64 * h;
        let v = world.bodies[body].linvel();
        let expected = (vy0 - f / m * t).max(0.0);
        worst = worst.max((v.y - expected).abs()).max((v.x - 1.0).abs());
        assert_eq!(joints.get(knife).unwrap().skids(), t < stop, "step {n}");
    }
    // Measured 2.4e-15: a constant force, which the step integrates exactly.
    assert!(worst < 1e-13, "{worst:e}");
    let lost = e0 - energy(&world.bodies[body], m, 0.3);
    assert!((lost - 0.5 * m * vy0 * vy0).abs() < 1e-12, "{lost}");
    assert!(joints.residual(&world.bodies, knife).unwrap().abs() < 1e-14);
}

/// The projection integrator bounds the blade's impulse by F h: the same skate slows by
/// F h / m per step.
#[test]
fn the_projection_skids_at_the_limit_too() {
    let (m, f, vy0) = (2.0, 0.5, 0.81);
    let (mut world, mut joints, body, knife) = sideways();
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let h = world.integration_parameters.dt;
    for n in 1..=60 {
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        let v = world.bodies[body].linvel();
        assert!(
            (v.y - (vy0 - n as f64 * h * f / m)).abs() < 1e-13,
            "step {n}: {v:?}"
        );
        assert!(joints.get(knife).unwrap().skids());
    }
}

/// A turning sleigh (blade 0.5 behind the centre) launched with its blade point sliding
/// sideways: while it skids, the energy it loses is the friction work F ∫|w| dt, w the slip
/// at the blade point (the trapezoid over each step), and the balance closes at second order.
#[test]
fn the_energy_a_skidding_sleigh_loses_is_the_friction_work() {
    let balance = |rate: f64| {
        let (m, inertia, f) = (1.0, 0.2, 0.3);
        let point = Vector::new(-0.5, 0.0);
        let (mut world, mut joints, body, knife) =
            skate(m, inertia, point, Vector::new(1.0, 1.5), 0.8, Some(f), rate);
        let mut solver = NonholonomicSolver::new();
        let h = world.integration_parameters.dt;
        let e0 = energy(&world.bodies[body], m, inertia);
        let (mut work, mut w0) = (0.0, joints.residual(&world.bodies, knife).unwrap());
        let mut skidded = 0;
        for _ in 0..(0.5 * rate) as usize {
            solver.step_world(&mut joints, &mut world, &()).unwrap();
            let w1 = joints.residual(&world.bodies, knife).unwrap();
            assert!(joints.get(knife).unwrap().skids(), "the whole run skids");
            work += f * h * 0.5 * (w0.abs() + w1.abs());
            (w0, skidded) = (w1, skidded + 1);
        }
        let lost = e0 - energy(&world.bodies[body], m, inertia);
        assert!(skidded > 0 && w0.abs() > 0.1, "still skidding: {w0}");
        (lost - work) / lost
    };
    let (coarse, fine) = (balance(60.0), balance(120.0));
    // Measured: 1.61e-4 of the 0.0977 J lost at 1/60, 4.02e-5 at 1/120, 1.01e-5 at 1/240
    // (ratios 4.00, 4.00): the trapezoid and the step, both second order.
    assert!(coarse.abs() < 3.2e-4, "{coarse:e}");
    assert!((coarse / fine - 4.0).abs() < 0.2, "{coarse:e} {fine:e}");
}

/// A skate (blade at its centre of mass) driven round a circle of radius R at a rising
/// speed v = a t (a forward force m a along its heading, a torque I a / R): the blade holds
/// with the centripetal force m v ω = m v²/R until that reaches the limit F, at
/// v = √(F R / m).
#[test]
fn a_skate_driven_round_a_circle_skids_where_m_v_omega_reaches_the_limit() {
    let (m, inertia, radius, a, f) = (1.0, 0.2, 2.0, 0.5, 2.0);
    let (mut world, mut joints, body, knife) =
        skate(m, inertia, Vector::ZERO, Vector::ZERO, 0.0, Some(f), 60.0);
    let drive = move |_: RigidBodyHandle, at: &BodyPoses| {
        let heading = at.angle(body).unwrap();
        let along = Vector::new(heading.cos(), heading.sin());
        (along * (m * a), inertia * a / radius)
    };
    let mut solver = NonholonomicSolver::new();
    let onset = (0..600).find_map(|_| {
        solver.step_world(&mut joints, &mut world, &drive).unwrap();
        let skids = joints.get(knife).unwrap().skids();
        skids.then(|| world.bodies[body].linvel().length())
    });
    let predicted = (f * radius / m).sqrt();
    let onset = onset.expect("it skids within 10 s");
    // Measured: 2.0084 against 2, 0.42 % (the speed rises by a h = 0.0083 per step).
    assert!(
        (onset / predicted - 1.0).abs() < 0.01,
        "{onset} against {predicted}"
    );
}

/// A run's bodies after `steps` steps of a sleigh pushed sideways (its blade holding
/// against the push), with the blade's limit `limit`; and the largest |λ| it needed.
fn pushed_sleigh(limit: Option<f64>, steps: usize) -> (Vec<u64>, f64) {
    let (mut world, mut joints, body, knife) = skate(
        1.0,
        0.2,
        Vector::new(-0.5, 0.0),
        Vector::new(1.0, 0.25),
        0.5,
        limit,
        60.0,
    );
    let push = |_: RigidBodyHandle, _: &BodyPoses| (Vector::new(0.3, -0.2), 0.05);
    let mut solver = NonholonomicSolver::new();
    let h = world.integration_parameters.dt;
    let mut peak = 0.0f64;
    for _ in 0..steps {
        solver.step_world(&mut joints, &mut world, &push).unwrap();
        let imp = joints.get(knife).unwrap().impulse();
        peak = peak.max(imp.linear1.length() / h);
    }
    let b = &world.bodies[body];
    let (p, v) = (b.translation(), b.linvel());
    let bits = [p.x, p.y, b.rotation().angle(), v.x, v.y, b.angvel()].map(f64::to_bits);
    (bits.to_vec(), peak)
}

/// With no limit reached the run is bit for bit the plain knife edge's (so its order is the
/// plain step's, second): an infinite limit, and a finite one 1 % above the largest force the
/// blade needs.
#[test]
fn a_blade_within_its_limit_steps_bit_for_bit_as_a_plain_knife_edge() {
    let (plain, peak) = pushed_sleigh(None, 600);
    assert!(peak > 0.1, "the blade works: {peak}");
    assert_eq!(pushed_sleigh(Some(f64::INFINITY), 600).0, plain);
    assert_eq!(pushed_sleigh(Some(1.01 * peak), 600).0, plain);
    assert_ne!(
        pushed_sleigh(Some(0.9 * peak), 600).0,
        plain,
        "below the peak it skids"
    );
}

#[test]
fn a_negative_or_nan_limit_is_refused_before_anything_moves() {
    for bad in [-1.0, f64::NAN] {
        let (mut world, mut joints, body, knife) = skate(
            1.0,
            0.2,
            Vector::ZERO,
            Vector::new(1.0, 0.5),
            0.0,
            Some(bad),
            60.0,
        );
        let err = NonholonomicSolver::new()
            .step_world(&mut joints, &mut world, &())
            .unwrap_err();
        assert!(matches!(err, NonholonomicError::BadLimit { joint, .. } if joint == knife));
        assert!(err.to_string().contains("max_lateral_force"), "{err}");
        assert_eq!(world.bodies[body].linvel(), Vector::new(1.0, 0.5));
    }
}
