//! Broken methods fail the checks: a suite whose checks pass whatever a method does proves
//! nothing. Each mutant's samples are judged as the method it imitates, on paper.toml against
//! that method's own tolerances, beside the method itself, which passes.

use std::time::Duration;

use nhfork::claims::paper_law;
use nhfork::engine::Scheme;
use nhfork::engine::f64::fork::RapierForks;
use nhfork::method::Sample;
use nhfork::methods::MethodName;
use nhfork::run::{MethodRun, Metrics, Verdict, run_method};
use nhfork::scenario::Scenario;

use crate::common::comparison;

/// `samples` judged as `method`'s on `s`.
fn judged(s: &Scenario, method: &str, samples: Vec<Sample>) -> Verdict {
    let run = MethodRun {
        method: MethodName::find(method).unwrap(),
        samples,
        stop: None,
        steps: 0,
        wall: Duration::ZERO,
        impacts: Vec::new(),
    };
    Metrics::of(s, &run, &run_method(s, nhfork::methods::reference_of(s))).verdict
}

/// The fork in rapier under `scheme`, with `broken` done to its joints, sampled as the run
/// loop samples it.
fn engine_samples(s: &Scenario, scheme: Scheme, broken: bool) -> Vec<Sample> {
    let mut forks = RapierForks::new(s, Some(scheme), s.dt, 1);
    if broken {
        // Skip one joint: M2's knife edge (the second inserted) is disabled.
        let (second, _) = forks.joints().iter().nth(1).expect("two joints");
        forks.joints_mut().get_mut(second).unwrap().enabled = false;
    }
    let per_sample = (s.sample_every / s.dt).round() as usize;
    let mut samples = vec![Sample::fork(0.0, forks.state(0), None)];
    for k in 1..=s.sample_intervals() {
        for _ in 0..per_sample {
            forks.step().expect("a step");
        }
        samples.push(Sample::fork(s.sample_time(k), forks.state(0), None));
    }
    samples
}

#[test]
fn a_projection_or_geometric_step_that_skips_a_joint_fails_its_tolerances() {
    // Without M2's knife edge, M2 drifts off its blade: measured, the position error 5.2 m and
    // the constraint violation 0.79, against tolerances of 2e-2 (2e-6 geometric) and 1e-14.
    let s = comparison("paper.toml");
    for (scheme, name) in [
        (Scheme::Projection, "rapier-projection-f64"),
        (Scheme::Geometric, "rapier-geometric-f64"),
    ] {
        let whole = judged(&s, name, engine_samples(&s, scheme, false));
        assert_eq!(whole, Verdict::Pass, "{name}");
        match judged(&s, name, engine_samples(&s, scheme, true)) {
            Verdict::Fail(why) => assert!(
                why.iter().any(|w| w.contains("constraint")),
                "{name}: {why:?}"
            ),
            v => panic!("{name} without M2's knife edge: {v:?}"),
        }
    }
}

#[test]
fn the_closed_form_with_the_papers_misprint_fails_its_tolerances() {
    // The laws of motion as printed, with e^(t+1) where the derivation gives (t+1), judged as
    // the closed form on the paper's data; the corrected laws pass. Measured: constraint
    // violation 2.3e2 and energy drift 8.3e4, against 1e-14 each.
    let s = comparison("paper.toml");
    let law = |printed: bool| -> Vec<Sample> {
        (0..=s.sample_intervals())
            .map(|k| {
                let t = s.sample_time(k);
                Sample::fork(t, paper_law(t, printed), None)
            })
            .collect()
    };
    assert_eq!(judged(&s, "closed-form", law(false)), Verdict::Pass);
    match judged(&s, "closed-form", law(true)) {
        Verdict::Fail(why) => assert!(!why.is_empty()),
        v => panic!("{v:?}"),
    }
}
