use crate::common::{Rng, scenario, text};
use nhfork::method::Method;
use nhfork::reference::{Adaptive, ClosedForm, REFERENCE_TOLERANCE};

/// Max position error between the closed form and the adaptive Chaplygin solution over [0, 5].
fn max_difference(initial: [f64; 6]) -> f64 {
    let s = scenario(&text(
        initial,
        "duration = 5.0\ndt = 0.01\nsample_every = 0.05",
        "",
    ));
    let (mut exact, mut numeric) = (ClosedForm::new(&s), Adaptive::new(&s, REFERENCE_TOLERANCE));
    let mut worst: f64 = 0.0;
    for k in 0..=s.sample_intervals() {
        let t = s.sample_time(k);
        let (a, b) = (exact.advance_to(t).unwrap(), numeric.advance_to(t).unwrap());
        worst = worst
            .max((a.fork_state().unwrap().r1 - b.fork_state().unwrap().r1).norm())
            .max((a.fork_state().unwrap().r2 - b.fork_state().unwrap().r2).norm());
    }
    worst
}

#[test]
fn closed_form_matches_chaplygin_on_seeded_random_data() {
    let mut rng = Rng(20260101);
    for case in 0..24 {
        let xi = rng.range(0.5, 2.0);
        // Keep ξ(5) ≥ 0.3 so the masses do not meet within the run.
        let xi_dot = rng.range(-(xi - 0.3) / 5.0, 1.5);
        let initial = [
            xi,
            xi_dot,
            rng.range(-3.0, 3.0),
            rng.range(-2.0, 2.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ];
        let err = max_difference(initial);
        // Measured at most 4.8e-11 here and in the special cases below; bound 1.5e-10.
        assert!(err <= 1.5e-10, "case {case} {initial:?}: {err:e}");
    }
}

#[test]
fn closed_form_handles_the_special_cases_without_dividing_by_zero() {
    // C1 = 0 (circle), C2 = 0 (line), both zero (rest), and C1 tiny.
    for initial in [
        [1.0, 0.0, 0.3, 1.0, 0.1, 0.2],
        [1.0, 0.7, 0.3, 0.0, 0.1, 0.2],
        [1.0, 0.0, 0.3, 0.0, 0.1, 0.2],
        [1.0, 1e-12, 0.3, 1.0, 0.1, 0.2],
        [1.0, -1e-12, 0.3, -1.0, 0.1, 0.2],
    ] {
        let err = max_difference(initial);
        assert!(err <= 1.5e-10, "{initial:?}: {err:e}");
    }
}

#[test]
fn circle_keeps_m2_at_rest_and_m1_on_its_circle() {
    let s = scenario(&text(
        [1.5, 0.0, 0.2, 0.8, 0.0, 0.0],
        "duration = 5.0\ndt = 0.01\nsample_every = 0.05",
        "",
    ));
    let cf = ClosedForm::new(&s);
    let r2 = cf.state_at(0.0).r2;
    for t in [0.5, 1.0, 3.3, 5.0] {
        let st = cf.state_at(t);
        // Fails if the C1 = 0 branch moves M2, changes ξ or M1's speed. Measured 2.8e-16,
        // 2.2e-16, 4.4e-16; bound 1e-14.
        assert!((st.r2 - r2).norm() < 1e-14);
        assert!(((st.r1 - r2).norm() - 1.5).abs() < 1e-14);
        assert!((st.v1.norm() - 1.2).abs() < 1e-14);
    }
}

#[test]
fn line_keeps_m1_at_rest_and_m2_on_the_rod_line() {
    let s = scenario(&text(
        [1.0, 0.5, 0.4, 0.0, 0.3, -0.2],
        "duration = 5.0\ndt = 0.01\nsample_every = 0.05",
        "",
    ));
    let cf = ClosedForm::new(&s);
    for t in [0.5, 2.0, 5.0] {
        let st = cf.state_at(t);
        // Fails if the C2 = 0 branch moves M1, turns the rod or mis-grows ξ. Measured 0, 0,
        // 2.2e-16; bounds 1e-15, 1e-14, 1e-14.
        assert!((st.r1 - cf.state_at(0.0).r1).norm() < 1e-15);
        assert!((st.phi() - 0.4).abs() < 1e-14);
        assert!((st.xi() - (1.0 + 0.5 * t)).abs() < 1e-14);
    }
}
