//! Drive (`Drives`): a force and a torque along a body's own axes, turning with the body
//! inside the step.

use nhfork::joints::f64::prelude::*;

fn skate(rate: f64) -> (PhysicsWorld, NonholonomicJointSet, RigidBodyHandle) {
    let mut world = super::world::empty(Vector::ZERO, rate);
    let body = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 2.0, 0.5))
            .can_sleep(false),
    );
    world.bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(body, Blade::Fixed(Vector::X)));
    (world, joints, body)
}

/// A skate from rest, pushed along its blade by f and turned by τ (its blade at the centre of
/// mass): v = f t / m along the heading θ = τ t² / 2I, so x(t) = ∫ v (cos θ, sin θ) dt.
#[test]
fn a_driven_skate_follows_its_closed_form_at_second_order() {
    let (m, inertia, f, tau, end) = (2.0, 0.5, 1.5, 0.2, 3.0);
    let error = |rate: f64| {
        let (mut world, mut joints, body) = skate(rate);
        let mut drives = Drives::new();
        let mut solver = NonholonomicSolver::new();
        for _ in 0..(end * rate) as usize {
            drives.set(body, Drive::new().force(Vector::new(f, 0.0)).torque(tau));
            solver.step_world(&mut joints, &mut world, &drives).unwrap();
        }
        (world.bodies[body].translation() - closed_form(m, inertia, f, tau, end)).length()
    };
    let errors = [60.0, 120.0, 240.0].map(error);
    // Measured: 9.27e-5, 2.32e-5, 5.79e-6 m after 3 s (ratios 4.00, 4.00).
    assert!(errors[0] < 2e-4, "{errors:?}");
    assert!(
        errors[0] / errors[1] > 3.8 && errors[1] / errors[2] > 3.8,
        "{errors:?}"
    );
}

/// ∫₀ᵗ v (cos θ, sin θ) dt by Simpson's rule on 20 000 intervals (error below 1e-14 here).
fn closed_form(m: f64, inertia: f64, f: f64, tau: f64, t: f64) -> Vector {
    let n = 20_000;
    let at = |s: f64| {
        let (v, theta) = (f * s / m, tau * s * s / (2.0 * inertia));
        Vector::new(theta.cos(), theta.sin()) * v
    };
    let h = t / n as f64;
    let mut sum = at(0.0) + at(t);
    for k in 1..n {
        sum += at(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * (h / 3.0)
}

/// A force at a point off the centre of mass turns the body by its lever: f at (0, d) along
/// the body's x gives the torque −d f whatever the heading, so ω = −d f t / I (its blade at
/// the centre of mass takes no torque); a pair of fields adds, here a torque that cancels it.
#[test]
fn a_force_off_the_centre_turns_the_body_by_its_lever_and_fields_add() {
    let (d, f, inertia) = (0.5, 1.0, 0.5);
    let (mut world, mut joints, body) = skate(60.0);
    let mut drives = Drives::new();
    drives.set(
        body,
        Drive::new()
            .force(Vector::new(f, 0.0))
            .point(Vector::new(0.0, d)),
    );
    let mut solver = NonholonomicSolver::new();
    let h = world.integration_parameters.dt;
    for n in 1..=60 {
        solver.step_world(&mut joints, &mut world, &drives).unwrap();
        let omega = world.bodies[body].angvel();
        assert!(
            (omega + d * f * n as f64 * h / inertia).abs() < 1e-13,
            "{omega}"
        );
    }
    let cancel = move |_: RigidBodyHandle, _: &BodyPoses| (Vector::ZERO, d * f);
    let spin = world.bodies[body].angvel();
    for _ in 0..60 {
        solver
            .step_world(&mut joints, &mut world, &(drives.clone(), cancel))
            .unwrap();
    }
    assert!((world.bodies[body].angvel() - spin).abs() < 1e-13);
    assert_eq!(
        drives.remove(body).map(|d| d.point),
        Some(Vector::new(0.0, d))
    );
    assert!(drives.get(body).is_none());
}
