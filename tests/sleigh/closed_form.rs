//! The closed form against the DOP853 reference, its special cases, its end state and its
//! refusal.

use nalgebra::Vector2;
use nhfork::reference::sleigh::SleighReference;
use nhfork::sleigh::{
    ClosedFormRefusal, SleighClosedForm, SleighForces, SleighInitial, SleighParams, kinetic_energy,
    perp, rotate,
};

use super::{SCHEMA_INITIAL, differences, random_sleigh, reference_run, schema_params, times};
use crate::common::Rng;

/// Seed of the random sleighs.
pub const SEED: u64 = 0x51E1_6400;

/// Largest difference in position, heading and velocity between the reference at rtol = atol
/// = `tolerance` and the closed form over the samples of [0, 8].
fn worst(params: SleighParams, initial: &SleighInitial, tolerance: f64) -> [f64; 3] {
    let none = SleighForces::default();
    let mut cf = SleighClosedForm::new(params, none, initial).unwrap();
    let mut r = SleighReference::new(params, none, initial.to_state(&params), tolerance);
    let mut worst = [0.0f64; 3];
    for t in times(8.0) {
        let d = differences(&r.advance_to(t).unwrap(), &cf.advance_to(t));
        for (w, d) in worst.iter_mut().zip(d) {
            *w = w.max(d);
        }
    }
    worst
}

fn assert_within(worst: [f64; 3], tolerance: [f64; 3], what: &str) {
    let names = ["position", "heading", "velocity"];
    for ((w, tol), name) in worst.iter().zip(tolerance).zip(names) {
        assert!(*w <= tol, "{what}: {name} differs by {w:e} > {tol:e}");
    }
}

#[test]
fn closed_form_matches_the_reference_on_the_schema_sleigh() {
    let worst = worst(schema_params(), &SCHEMA_INITIAL, 1e-12);
    // Measured: position 3.3e-12, heading 5.1e-12, velocity 6.1e-12.
    assert_within(worst, [1e-11, 2e-11, 2e-11], "schema sleigh");
}

#[test]
fn closed_form_matches_the_reference_on_seeded_sleighs() {
    let mut rng = Rng(SEED);
    for k in 0..12 {
        // Even sets have the blade point on the blade's line through C, odd ones off it.
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        let worst = worst(params, &initial, 1e-12);
        // Measured over the 12 sets: position 4.1e-10 (×3 would pass 1e-9, the bound asked
        // for, which is kept), heading 8.1e-11, velocity 1.4e-10 (all set 7, s = 0.12, where
        // the difference is the reference's error: it falls tenfold per decade of rtol).
        assert_within(worst, [1e-9, 3e-10, 5e-10], &format!("set {k}"));
    }
}

#[test]
fn closed_form_agrees_with_a_tighter_reference_to_round_off() {
    let worst = worst(schema_params(), &SCHEMA_INITIAL, 1e-14);
    // Measured at rtol = atol = 1e-14: position 7.4e-14, heading 1.0e-13, velocity 1.2e-13.
    assert_within(worst, [3e-13, 4e-13, 4e-13], "schema sleigh at 1e-14");
}

#[test]
fn closed_form_runs_round_the_circle_when_the_blade_point_is_abreast_of_the_centre() {
    // b · p = 0: u and ω stay constant and C runs round a circle of radius |u0 / ω0|.
    let params =
        SleighParams::new(1.5, 0.3, Vector2::new(0.0, 0.4), Vector2::new(1.0, 0.0)).unwrap();
    let initial = SleighInitial {
        x: 0.2,
        y: -0.1,
        theta: 0.4,
        speed: 0.7,
        omega: 1.3,
    };
    let cf = SleighClosedForm::new(params, SleighForces::default(), &initial).unwrap();
    let start = initial.to_state(&params);
    let u0 = start.forward_speed(&params);
    let side = |theta: f64| perp(rotate(theta, params.blade));
    let mut worst = 0.0f64;
    for t in times(8.0) {
        let theta = initial.theta + initial.omega * t;
        let exact = start.position() - u0 / initial.omega * (side(theta) - side(initial.theta));
        worst = worst.max((cf.state_at(t).position() - exact).norm());
    }
    // Measured: 2.5e-15 (the quadrature against the circle's exact position).
    assert!(worst <= 8e-15, "quadrature off the circle by {worst:e}");
    let agree = self::worst(params, &initial, 1e-12);
    // Measured: position 4.7e-11, heading 1.4e-14, velocity 5.3e-11.
    assert_within(agree, [2e-10, 5e-14, 2e-10], "circle");
}

#[test]
fn closed_form_slides_straight_without_spin() {
    let mut initial = SCHEMA_INITIAL;
    initial.omega = 0.0;
    let agree = worst(schema_params(), &initial, 1e-12);
    // Measured: position 6.2e-15, heading and velocity 0 (the reference's multiplier is 0).
    assert_within(agree, [2e-14, 1e-15, 1e-15], "straight");
}

/// At t = 40: |ω|, |u − u∞| and 1 + cos of the angle between R p and v_C, for the closed
/// form and for the reference. u∞ = sign(a) √(2 T0 / m) from the initial kinetic energy.
fn end_state(params: SleighParams, initial: &SleighInitial) -> [[f64; 3]; 2] {
    let start = initial.to_state(&params);
    let u_end =
        (2.0 * kinetic_energy(&params, &start) / params.mass).sqrt() * -params.along().signum();
    let cf = SleighClosedForm::new(params, SleighForces::default(), initial).unwrap();
    let run = reference_run(params, SleighForces::default(), start, 40.0);
    let mut out = [[0.0; 3]; 2];
    for (o, s) in out
        .iter_mut()
        .zip([cf.state_at(40.0), run.last().unwrap().1])
    {
        let arm = rotate(s.theta, params.blade_point);
        let cos = arm.dot(&s.velocity()) / (arm.norm() * s.velocity().norm());
        *o = [
            s.omega.abs(),
            (s.forward_speed(&params) - u_end).abs(),
            1.0 + cos,
        ];
    }
    out
}

#[test]
fn the_sleigh_ends_moving_straight_with_the_blade_point_trailing() {
    let ahead = SleighParams::new(1.0, 0.2, Vector2::new(0.5, 0.0), Vector2::x()).unwrap();
    for (params, name) in [(schema_params(), "behind"), (ahead, "ahead")] {
        let [cf, r] = end_state(params, &SCHEMA_INITIAL);
        // Measured, blade point behind and ahead of C (ω0 = 0.5, |ω| e^(-|k| 40) ~ 1e-20):
        // closed form |ω| 2.2e-21 and 8.4e-20, |u − u∞| and 1 + cos 0; reference |ω| 2.1e-12
        // and 2.1e-11, |u − u∞| 3.6e-14 and 1.0e-13, 1 + cos 2.2e-16 and 0.
        let tolerances = [[3e-19, 1e-15, 1e-15], [7e-11, 4e-13, 1e-15]];
        for ((what, v), tol) in [("closed form", cf), ("reference", r)]
            .iter()
            .zip(tolerances)
        {
            assert!(v[0] <= tol[0], "{name}, {what}: ω = {:e}", v[0]);
            assert!(v[1] <= tol[1], "{name}, {what}: u − u∞ = {:e}", v[1]);
            assert!(v[2] <= tol[2], "{name}, {what}: 1 + cos = {:e}", v[2]);
        }
    }
}

#[test]
fn closed_form_refuses_gravity_and_accepts_an_offset_blade_point() {
    let gravity = Vector2::new(0.0, -1.0);
    let refused = SleighClosedForm::new(schema_params(), SleighForces { gravity }, &SCHEMA_INITIAL);
    let err = refused.err().expect("gravity must be refused");
    assert_eq!(err, ClosedFormRefusal::Forces { gravity });
    assert!(err.to_string().contains("gravity"), "{err}");
    let offset =
        SleighParams::new(1.0, 0.2, Vector2::new(-0.5, 0.3), Vector2::new(1.0, 0.0)).unwrap();
    assert!(SleighClosedForm::new(offset, SleighForces::default(), &SCHEMA_INITIAL).is_ok());
}
