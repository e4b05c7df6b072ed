//! The paper's printed laws of motion of M1 and M2 (section 2), with (t+1) and as printed with
//! e^(t+1).

use nalgebra::Vector2;
use nhfork::method::Method;
use nhfork::reference::ClosedForm;

use crate::common::{PAPER, scenario, text};

/// The printed law, with the prefactor `a(t)` in front of the braces: (t+1) is right, the paper
/// prints e^(t+1).
fn law(t: f64, a: impl Fn(f64) -> f64) -> (Vector2<f64>, Vector2<f64>) {
    let l = (t + 1.0).ln();
    let (s, c) = l.sin_cos();
    let r1 = a(t) / 2.0 * Vector2::new(s - c, -(s + c));
    (r1, r1 + (t + 1.0) * Vector2::new(c, s))
}

fn corrected(t: f64) -> (Vector2<f64>, Vector2<f64>) {
    law(t, |t| t + 1.0)
}

fn printed(t: f64) -> (Vector2<f64>, Vector2<f64>) {
    law(t, |t| (t + 1.0).exp())
}

/// Knife-edge residuals of a curve pair, from central-difference velocities.
fn knife_residuals(curve: impl Fn(f64) -> (Vector2<f64>, Vector2<f64>), t: f64) -> (f64, f64) {
    let h = 1e-6;
    let ((a1, a2), (b1, b2), (r1, r2)) = (curve(t + h), curve(t - h), curve(t));
    let (v1, v2) = ((a1 - b1) / (2.0 * h), (a2 - b2) / (2.0 * h));
    let rod = (r2 - r1).normalize();
    let across = Vector2::new(-rod.y, rod.x);
    (v1.dot(&rod), v2.dot(&across))
}

#[test]
fn printed_law_with_t_plus_1_matches_the_closed_form() {
    let s = scenario(&text(
        PAPER,
        "duration = 5.0\ndt = 0.01\nsample_every = 0.01",
        "",
    ));
    let mut cf = ClosedForm::new(&s);
    for k in 0..=s.sample_intervals() {
        let t = s.sample_time(k);
        let st = cf.advance_to(t).unwrap().fork_state().copied().unwrap();
        let (r1, r2) = corrected(t);
        // Measured 1.8e-15; bound 6e-15.
        assert!(
            (st.r1 - r1).norm() < 6e-15 && (st.r2 - r2).norm() < 6e-15,
            "t = {t}"
        );
    }
    for t in [0.5, 2.0, 4.5] {
        let (k1, k2) = knife_residuals(corrected, t);
        // The differences' round-off, ε / h: measured 9.3e-11; bound 3e-10.
        assert!(
            k1.abs() < 3e-10 && k2.abs() < 3e-10,
            "corrected law at t = {t}: {k1:e}, {k2:e}"
        );
    }
}

#[test]
fn printed_law_with_e_to_the_t_plus_1_violates_the_constraints() {
    for t in [0.5, 2.0, 4.5] {
        let (k1, k2) = knife_residuals(printed, t);
        // Measured at least 2.7 (t = 0.5); threshold 0.1.
        assert!(
            k1.abs().max(k2.abs()) > 0.1,
            "printed law at t = {t}: {k1:e}, {k2:e}"
        );
    }
    // And it starts at the wrong place: r1(0) = (e/2)(−1, −1), not the data's r1(0), which the
    // corrected law and the closed form start from (measured 1.2 apart).
    let s = scenario(&text(
        PAPER,
        "duration = 5.0\ndt = 0.01\nsample_every = 0.01",
        "",
    ));
    let start = ClosedForm::new(&s).state_at(0.0).r1;
    assert!((corrected(0.0).0 - start).norm() < 1e-15);
    assert!((printed(0.0).0 - start).norm() > 0.8);
}
