use nhfork::method::Method;
use nhfork::reference::{ClosedForm, Rk4};

use crate::common::{PAPER, scenario, text};

/// Max position error of RK4 at step `dt` against the closed form over [0, 5].
fn error(dt: f64) -> f64 {
    let s = scenario(&text(
        PAPER,
        &format!("duration = 5.0\ndt = {dt}\nsample_every = 0.1"),
        "",
    ));
    let (mut rk, exact) = (Rk4::new(&s), ClosedForm::new(&s));
    (0..=s.sample_intervals())
        .map(|k| {
            let t = s.sample_time(k);
            let (a, b) = (
                rk.advance_to(t).unwrap().fork_state().copied().unwrap(),
                exact.state_at(t),
            );
            (a.r1 - b.r1).norm().max((a.r2 - b.r2).norm())
        })
        .fold(0.0, f64::max)
}

#[test]
fn chaplygin_rk4_converges_at_order_4() {
    for dt in [0.1, 0.05, 0.025] {
        let ratio = error(dt) / error(dt / 2.0);
        // Measured 16.02–16.04; the band excludes order 3 (8) and order 5 (32).
        assert!((12.0..=20.0).contains(&ratio), "dt = {dt}: ratio {ratio}");
    }
}
