//! The sleigh's methods: (4.18) on the sleigh in q = (x, y, θ) ([`ConstrainedSleigh`]), and the
//! reference and closed form through the method interface.

use nalgebra::{Vector2, Vector3};
use nhfork::method::Method;
use nhfork::methods::MethodName;
use nhfork::reference::sleigh::{ConstrainedSleigh, SleighChaplygin, SleighExact, SleighMcLachlan};
use nhfork::reference::{ConstrainedSystem, REFERENCE_TOLERANCE};
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;
use nhfork::sleigh::{SleighForces, constraint_row, reaction};

use crate::common::{Rng, comparison};

/// A file of comparisons/ at step `dt`, sampled every 1/30 s.
fn at(file: &str, dt: f64) -> Scenario {
    comparison(file).with_timing(dt, 1.0 / 30.0).unwrap()
}

fn mclachlan_metrics(s: &Scenario) -> Metrics {
    let run = run_method(s, MethodName::find("mclachlan-perlmutter").unwrap());
    assert!(run.stop.is_none(), "{}: {:?}", s.name, run.stop);
    Metrics::of(s, &run, &run_method(s, nhfork::methods::reference_of(s)))
}

/// A(q) v as a function of q at fixed v, differentiated by central differences (step 1e-6):
/// the analytic ∂(A v)/∂q must match it on seeded sleighs (measured 3.7e-10, the differences'
/// round-off; bound 1.2e-9).
#[test]
fn the_rows_derivative_matches_finite_differences() {
    let mut rng = Rng(11);
    for _ in 0..50 {
        let (params, _) = crate::sleigh::random_sleigh(&mut rng, false);
        let g = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let sys = ConstrainedSleigh {
            params,
            forces: SleighForces { gravity: g },
        };
        let q = Vector3::new(
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-4.0, 4.0),
        );
        let v = Vector3::new(
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
        );
        let analytic = sys.constraint_rows_derivative(&q, &v);
        let h = 1e-6;
        for i in 0..3 {
            let mut dq = Vector3::zeros();
            dq[i] = h;
            let numeric = ((sys.constraint_rows(&(q + dq)) * v)[0]
                - (sys.constraint_rows(&(q - dq)) * v)[0])
                / (2.0 * h);
            assert!(
                (analytic[i] - numeric).abs() < 1.2e-9,
                "{i}: {} vs {numeric}",
                analytic[i]
            );
        }
        // The row is the model's, the mass matrix diag(m, m, I), the force m g without torque.
        let s = ConstrainedSleigh::state(&q, &v);
        assert_eq!(
            sys.constraint_rows(&q).transpose(),
            constraint_row(&params, &s)
        );
        assert_eq!(
            sys.mass_diagonal(),
            Vector3::new(params.mass, params.mass, params.inertia)
        );
        assert_eq!(
            sys.forces(&q),
            Vector3::new(params.mass * g.x, params.mass * g.y, 0.0)
        );
    }
}

/// Error ratios per halving of dt from 1/30 to 1/240, measured 4.00 on the three sleigh
/// scenes (`nhfork sweep` fits p = 2.00 on each): second order.
#[test]
fn mclachlan_converges_at_order_2_on_the_three_sleigh_scenes() {
    for file in ["sleigh.toml", "sleigh-incline.toml", "sleigh-offset.toml"] {
        let errors: Vec<f64> = [30.0, 60.0, 120.0, 240.0]
            .iter()
            .map(|n| {
                mclachlan_metrics(&at(file, 1.0 / n))
                    .max_position_error
                    .unwrap()
            })
            .collect();
        println!("{file}: {errors:?}");
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((3.8..=4.2).contains(&ratio), "{file}: {errors:?}");
        }
    }
}

/// The knife edge is held at each step's end to Newton's round-off, whatever the step
/// (measured ≤ 1.5e-15 at dt = 1/30 on the three scenes, where the energy drifts by 2.9e-5
/// to 2.8e-4); the energy drift falls as dt² (ratio 4 per halving).
#[test]
fn mclachlan_holds_the_blade_at_round_off_and_its_energy_drift_is_second_order() {
    for file in ["sleigh.toml", "sleigh-incline.toml", "sleigh-offset.toml"] {
        let coarse = mclachlan_metrics(&at(file, 1.0 / 30.0));
        let fine = mclachlan_metrics(&at(file, 1.0 / 60.0));
        assert!(
            coarse.max_constraint_violation < 5e-15,
            "{file}: {}",
            coarse.max_constraint_violation
        );
        assert!(
            coarse.max_energy_drift > 1e-6,
            "{file}: the drift is the scheme's, not zero"
        );
        let ratio = coarse.max_energy_drift / fine.max_energy_drift;
        println!(
            "{file}: constraint {:e}, energy drift {:e}, ratio {ratio}",
            coarse.max_constraint_violation, coarse.max_energy_drift
        );
        assert!((3.5..=4.5).contains(&ratio), "{file}: {ratio}");
    }
}

/// A step's reaction λ n(θ½) acts over the step: against the formula at the step's middle
/// (from the closed form at t − dt/2) it is second order: error ratio 4 per halving (measured
/// 3.47e-6 at dt = 0.01 and 8.65e-7 at 0.005, ratio 4.01).
#[test]
fn mclachlan_reaction_is_the_mid_step_reaction_to_second_order() {
    let error_at = |dt: f64| {
        let s = comparison("sleigh-offset.toml")
            .with_timing(dt, 0.1)
            .unwrap();
        let scene = *s.sleigh();
        let closed =
            nhfork::sleigh::SleighClosedForm::new(scene.params, scene.forces, &scene.initial)
                .unwrap();
        let mut m = SleighMcLachlan::method(&s);
        let mut worst = 0.0_f64;
        for k in 1..=30 {
            let t = k as f64 * 0.1;
            let r = m
                .advance_to(t)
                .unwrap()
                .sleigh_reaction()
                .expect("a reaction after a step");
            let mid = closed.state_at(t - 0.5 * dt);
            worst = worst.max((r - reaction(&scene.params, &scene.forces, &mid)).norm());
        }
        worst
    };
    let (coarse, fine) = (error_at(0.01), error_at(0.005));
    let ratio = coarse / fine;
    println!("reaction error against the mid-step formula: {coarse:e}, {fine:e}");
    assert!((3.5..=4.5).contains(&ratio), "{coarse:e} / {fine:e}");
    assert!(fine < 3e-6, "{fine:e}");
}

/// Through the method interface the reference and the closed form report sleigh samples with
/// the formula's reaction, and agree to the reference's tolerance (measured 5.8e-12 on the
/// schema's sleigh over 8 s).
#[test]
fn the_reference_and_the_closed_form_agree_through_the_method_interface() {
    let s = comparison("sleigh.toml");
    let scene = *s.sleigh();
    let mut reference = SleighChaplygin::new(&s, REFERENCE_TOLERANCE);
    let mut exact = SleighExact::new(&s);
    for k in 0..=80 {
        let t = k as f64 * 0.1;
        let (a, b) = (
            reference.advance_to(t).unwrap(),
            exact.advance_to(t).unwrap(),
        );
        let (sa, sb) = (a.sleigh_state().unwrap(), b.sleigh_state().unwrap());
        assert!((sa.position() - sb.position()).norm() < 2e-11, "t = {t}");
        let ra = a.sleigh_reaction().unwrap();
        // Fails if the sample's reaction is not the formula's at its own state (a stale one).
        assert_eq!(ra, reaction(&scene.params, &scene.forces, sa));
        // And it is the closed form's: measured 1.7e-12, bound 5e-12.
        let rb = b.sleigh_reaction().unwrap();
        assert!((ra - rb).norm() < 5e-12, "t = {t}: {ra} vs {rb}");
        assert!(a.fork_state().is_none() && a.fork_reactions().is_none());
    }
    assert!(reference.steps() > 0);
    assert_eq!(exact.steps(), 0);
}
