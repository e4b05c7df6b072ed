//! `mclachlan-perlmutter`: McLachlan & Perlmutter's (4.18) on the fork in Cartesian coordinates.

use nalgebra::Vector4;
use nhfork::fork::{Forces, Masses, Residuals, Spring};
use nhfork::method::{Method, StopReason};
use nhfork::methods::MethodName;
use nhfork::reference::{CartesianFork, ConstrainedSystem, McLachlan};
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;
use nhfork::stability::default_dts;

use crate::common::comparison;

/// A file of comparisons/ at step `dt`, sampled every 1/30 s (a multiple of every dt here).
fn at(file: &str, dt: f64) -> Scenario {
    comparison(file).with_timing(dt, 1.0 / 30.0).unwrap()
}

/// The metrics of `mclachlan-perlmutter` against the scene's own reference.
fn metrics(s: &Scenario) -> Metrics {
    let method = MethodName::find("mclachlan-perlmutter").unwrap();
    let run = run_method(s, method);
    assert!(run.stop.is_none(), "{}: {:?}", s.name, run.stop);
    Metrics::of(s, &run, &run_method(s, nhfork::methods::reference_of(s)))
}

fn max_error(s: &Scenario) -> f64 {
    metrics(s).max_position_error.unwrap()
}

/// Error ratios per halving of dt from 1/30 to 1/240, measured 3.999–4.0004 on the four scenes:
/// second order, and not more.
#[test]
fn converges_at_order_2_on_paper_circle_gravity_and_spring() {
    for file in ["paper.toml", "circle.toml", "gravity.toml", "spring.toml"] {
        let errors: Vec<f64> = [30.0, 60.0, 120.0, 240.0]
            .iter()
            .map(|n| max_error(&at(file, 1.0 / n)))
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((3.5..=4.5).contains(&ratio), "{file}: {errors:?}");
        }
    }
}

/// The max position errors at dt = 1/60 that `nhfork run FILE --methods mclachlan-perlmutter`
/// printed on copies of the files with dt = 1/60 and sample_every = 0.05 (the same figures
/// with sample_every = 1/60 and 0.1): 9.55e-5, 1.16e-4, 9.80e-5, 5.18e-4; the figures
/// were 9.5e-5, 1.2e-4, 9.8e-5 and 5.2e-4. Each within ±10 %.
#[test]
fn errors_at_dt_1_60_match_the_measured_figures() {
    let measured = [
        ("paper.toml", 9.55e-5),
        ("circle.toml", 1.16e-4),
        ("gravity.toml", 9.80e-5),
        ("spring.toml", 5.18e-4),
    ];
    for (file, figure) in measured {
        let e = max_error(&comparison(file).with_timing(1.0 / 60.0, 0.05).unwrap());
        assert!(
            (e / figure - 1.0).abs() <= 0.1,
            "{file}: {e:e} for {figure:e}"
        );
    }
}

/// The scheme does not impose the energy, so its drift is evidence. Measured at dt = 1/60:
/// paper 1.55e-15 and circle 8.88e-16 (round-off: without forces the scheme keeps this
/// fork's energy), gravity 1.86e-4 and spring 2.05e-4; each bound is 3× that, rounded up.
/// With forces the drift falls by a factor 3.9998–4.0003 from dt = 1/60 to 1/120 (measured):
/// the scheme's O(h²).
#[test]
fn energy_drift_is_round_off_without_forces_and_second_order_with_them() {
    let bounds = [
        ("paper.toml", 5e-15),
        ("circle.toml", 3e-15),
        ("gravity.toml", 6e-4),
        ("spring.toml", 7e-4),
    ];
    for (file, bound) in bounds {
        let drift = metrics(&at(file, 1.0 / 60.0)).max_energy_drift;
        assert!(drift <= bound, "{file}: {drift:e} > {bound:e}");
    }
    for file in ["gravity.toml", "spring.toml"] {
        let coarse = metrics(&at(file, 1.0 / 60.0)).max_energy_drift;
        let fine = metrics(&at(file, 1.0 / 120.0)).max_energy_drift;
        assert!(
            (3.5..=4.5).contains(&(coarse / fine)),
            "{file}: {coarse:e}, {fine:e}"
        );
    }
}

/// The residual A(q1) v1 = (v1·e_r, v2·e_φ) after each step is what Newton solves for, so
/// its smallness is no evidence of accuracy: this only checks that the solve reaches
/// round-off, in the few iterations an exact Jacobian gives. Measured at dt = 1/60 and
/// 0.001: residual at most 4.4e-16 and at most 3 iterations on the four scenes (6 near the
/// meeting of collapse.toml, which is not run here).
#[test]
fn newton_reaches_round_off_in_few_iterations() {
    for file in ["paper.toml", "circle.toml", "gravity.toml", "spring.toml"] {
        for dt in [1.0 / 60.0, 0.001] {
            let s = comparison(file).with_timing(dt, 0.05).unwrap();
            let mut m = McLachlan::new(&s);
            for k in 0..=s.sample_intervals() {
                let smp = m.advance_to(s.sample_time(k)).unwrap();
                let r = Residuals::of(smp.fork_state().unwrap()).max_knife();
                assert!(r <= 2e-15, "{file}, dt = {dt}: residual {r:e}");
            }
            let n = m.most_newton_iterations();
            assert!((1..=9).contains(&n), "{file}, dt = {dt}: {n} iterations");
        }
    }
}

/// The analytic ∂(A(q) v)/∂q of the fork against central differences (step 1e-6) of A(q) v:
/// measured relative difference 2.8e-10 (round-off of the differences), bound 9e-10.
#[test]
fn the_fork_rows_derivative_matches_central_differences() {
    let fork = CartesianFork {
        masses: Masses { m1: 1.5, m2: 0.7 },
        forces: Forces {
            gravity: nalgebra::Vector2::new(0.0, -1.0),
            spring: Some(Spring {
                stiffness: 4.0,
                rest_length: 1.0,
            }),
        },
    };
    let cases = [
        ([-0.5, -0.5, 0.5, -0.5], [0.0, -1.0, 1.0, 0.0]),
        ([0.3, 1.2, -0.4, 2.0], [0.7, -1.3, 0.4, 2.5]),
        ([2.0, -1.0, 2.1, -1.05], [-3.0, 1.0, 0.5, -0.2]),
    ];
    let h = 1e-6;
    for (q, v) in cases {
        let (q, v) = (Vector4::from(q), Vector4::from(v));
        let analytic = fork.constraint_rows_derivative(&q, &v);
        for j in 0..4 {
            let e = Vector4::ith(j, h);
            let plus = fork.constraint_rows(&(q + e)) * v;
            let minus = fork.constraint_rows(&(q - e)) * v;
            let diff = ((plus - minus) / (2.0 * h) - analytic.column(j)).amax();
            assert!(
                diff <= 9e-10 * analytic.amax(),
                "q = {q:?}, column {j}: {diff:e}"
            );
        }
    }
}

/// collapse.toml (ξ̇0 < 0, the masses meet at t* = 2): at every dt of the stability list the
/// method stops one step before t* with the meeting report, every sample finite.
#[test]
fn the_collapse_stops_with_the_meeting_report_at_every_dt() {
    for dt in default_dts() {
        let s = at("collapse.toml", dt);
        let t_star = s.fork().initial.xi / -s.fork().initial.xi_dot;
        let run = run_method(&s, MethodName::find("mclachlan-perlmutter").unwrap());
        let stop = run.stop.expect("the masses meet inside the run");
        assert!(
            matches!(stop.reason, StopReason::MassesMeet { .. }),
            "dt = {dt}: {stop}"
        );
        assert!(
            stop.t <= t_star && stop.t >= t_star - dt - 1e-9,
            "dt = {dt}: stopped at {}",
            stop.t
        );
        assert!(run.samples.iter().all(|smp| smp.state.is_finite()));
    }
}

/// stiff-spring.toml (ω = 600 rad/s) at the stability list's dts, where the explicit force
/// evaluation of (4.18) is unstable for ω dt ≥ 2: a run either reaches the end or stops with a
/// reason, and every sample it reports is finite (measured: diverged for dt ≥ 1/240).
#[test]
fn a_blow_up_is_a_stop_never_a_non_finite_sample() {
    let mut stopped = 0;
    for dt in default_dts() {
        let s = at("stiff-spring.toml", dt);
        let run = run_method(&s, MethodName::find("mclachlan-perlmutter").unwrap());
        assert!(run.samples.iter().all(|smp| smp.state.is_finite()));
        if let Some(stop) = run.stop {
            assert!(
                matches!(stop.reason, StopReason::Diverged { .. }),
                "dt = {dt}: {stop}"
            );
            stopped += 1;
        }
    }
    assert_eq!(stopped, 4, "dt = 1/30 … 1/240 diverge");
}
