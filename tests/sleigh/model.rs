//! The sleigh's model: parameters, initial data, the constraint row, energy and the reaction.

use nalgebra::Vector2;
use nhfork::sleigh::{
    SleighClosedForm, SleighError, SleighForces, SleighParams, SleighState, kinetic_energy,
    multiplier, reaction, residual,
};

use super::closed_form::SEED;
use super::{random_sleigh, times};
use crate::common::Rng;

/// A state with arbitrary velocities, on the constraint or not.
fn random_state(rng: &mut Rng) -> SleighState {
    SleighState::from_array(std::array::from_fn(|_| rng.range(-2.0, 2.0)))
}

#[test]
fn params_are_checked_and_the_blade_normalised() {
    let (p, b) = (Vector2::new(-0.5, 0.0), Vector2::new(3.0, 4.0));
    let ok = SleighParams::new(1.0, 0.2, p, b).unwrap();
    assert!(
        (ok.blade - Vector2::new(0.6, 0.8)).norm() <= 1e-16,
        "{:?}",
        ok.blade
    );
    let bad = [
        (SleighParams::new(0.0, 0.2, p, b), SleighError::Mass(0.0)),
        (
            SleighParams::new(1.0, -1.0, p, b),
            SleighError::Inertia(-1.0),
        ),
        (
            SleighParams::new(1.0, 0.2, Vector2::new(f64::INFINITY, 0.0), b),
            SleighError::BladePoint(Vector2::new(f64::INFINITY, 0.0)),
        ),
        (
            SleighParams::new(1.0, 0.2, p, Vector2::zeros()),
            SleighError::Blade(Vector2::zeros()),
        ),
    ];
    for (got, want) in bad {
        assert_eq!(got, Err(want));
    }
    assert!(SleighParams::new(f64::NAN, 0.2, p, b).is_err());
}

#[test]
fn the_constraint_row_gives_the_blade_points_velocity_across_the_blade() {
    // A q̇ uses s = b · p; the rigid-body velocity v_C + ω perp(R p) uses all of p. Their
    // agreement for arbitrary velocities is the step n · perp(R p) = b · p of the derivation.
    let mut rng = Rng(SEED);
    let mut worst = 0.0f64;
    for k in 0..200 {
        let (params, _) = random_sleigh(&mut rng, k % 2 == 0);
        let s = random_state(&mut rng);
        let direct = s.blade_point_velocity(&params).dot(&s.normal(&params));
        worst = worst.max((residual(&params, &s) - direct).abs());
    }
    // Measured: 8.9e-16 over 200 states with |v|, |ω| up to 2.8.
    assert!(worst <= 3e-15, "A q̇ differs from n · v_P by {worst:e}");
}

#[test]
fn initial_data_satisfy_the_constraint() {
    // to_state builds v_C from perp(R p); the residual uses b · p. (That the blade point then
    // moves at `speed` along the blade holds by construction and is not tested.)
    let mut rng = Rng(SEED ^ 1);
    let mut worst = 0.0f64;
    for k in 0..200 {
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        worst = worst.max(residual(&params, &initial.to_state(&params)).abs());
    }
    // Measured: 4.4e-16.
    assert!(worst <= 2e-15, "initial residual {worst:e}");
}

#[test]
fn kinetic_energy_on_the_constraint_is_m_u2_plus_j_omega2_over_2() {
    let mut rng = Rng(SEED ^ 2);
    let mut worst = 0.0f64;
    for k in 0..200 {
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        let s = initial.to_state(&params);
        let u = s.forward_speed(&params);
        let body = 0.5 * (params.mass * u * u + params.pivot_inertia() * s.omega * s.omega);
        let t = kinetic_energy(&params, &s);
        worst = worst.max((t - body).abs() / t);
    }
    // Measured: 6.2e-16 relative.
    assert!(
        worst <= 2e-15,
        "T differs from m u²/2 + J ω²/2 by {worst:e}"
    );
}

#[test]
fn the_multiplier_matches_the_body_frame_equations() {
    // λ = m (ω u − s ω̇) − m g · n with J ω̇ = m s u ω − s m g · n: the components of
    // m v̇ = m g + λ n in the body frame, against the projected multiplier.
    let mut rng = Rng(SEED ^ 3);
    let mut worst = 0.0f64;
    for k in 0..200 {
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        let gravity = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let forces = SleighForces { gravity };
        let s = initial.to_state(&params);
        let (m, sb, u, w) = (
            params.mass,
            params.along(),
            s.forward_speed(&params),
            s.omega,
        );
        let gn = gravity.dot(&s.normal(&params));
        let w_dot = (m * sb * u * w - sb * m * gn) / params.pivot_inertia();
        let body = m * (w * u - sb * w_dot) - m * gn;
        let lambda = multiplier(&params, &forces, &s);
        worst = worst.max((lambda - body).abs() / (1.0 + body.abs()));
    }
    // Measured: 7.7e-16.
    assert!(
        worst <= 3e-15,
        "λ differs from the body-frame λ by {worst:e}"
    );
}

/// f'(t) by the five-point stencil (error h⁴ f⁽⁵⁾ / 30 plus round-off ~ ε |f| / h).
fn derivative(f: impl Fn(f64) -> Vector2<f64>, t: f64, h: f64) -> Vector2<f64> {
    (8.0 * (f(t + h) - f(t - h)) - (f(t + 2.0 * h) - f(t - 2.0 * h))) / (12.0 * h)
}

#[test]
fn the_reaction_is_the_force_that_turns_the_closed_form_motion() {
    // m dv_C/dt = R and I dω/dt = s λ, by fourth-order central differences of the exact
    // closed-form velocities.
    let mut rng = Rng(SEED ^ 4);
    let none = SleighForces::default();
    let mut worst = 0.0f64;
    for k in 0..6 {
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        let cf = SleighClosedForm::new(params, none, &initial).unwrap();
        // h = 1e-3 over the fastest spin |Ω| = |ω(t0)|, so that h⁴ f⁽⁵⁾ stays small.
        let spin = cf
            .turning_time()
            .map_or(0.0, |t0| cf.spin_at(t0).omega.abs());
        let h = 1e-3 / spin.max(1.0);
        for t in times(8.0).step_by(50).skip(1) {
            let s = cf.state_at(t);
            let r = reaction(&params, &none, &s);
            let dv = derivative(|t| cf.velocity_at(t), t, h);
            let dw = derivative(|t| Vector2::new(cf.spin_at(t).omega, 0.0), t, h).x;
            let torque = params.along() * multiplier(&params, &none, &s);
            let scale = 1.0 + r.norm();
            worst = worst
                .max((params.mass * dv - r).norm() / scale)
                .max((params.inertia * dw - torque).abs() / scale);
        }
    }
    // Measured: 2.8e-11 (relative to 1 + |R|; the stencil's own error).
    assert!(worst <= 9e-11, "momentum balance off by {worst:e}");
}
