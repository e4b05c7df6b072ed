use nhfork::run::{Metrics, Verdict, run_method, run_scenario};

use crate::common::{PAPER, scenario, text};

#[test]
fn a_tolerance_below_the_measured_error_fails_and_above_passes() {
    let base = text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.01\nmethods = [\"chaplygin-rk4\"]",
        "",
    );
    let measured = {
        let run = run_scenario(&scenario(&base));
        run.metrics()[0].max_position_error.unwrap()
    };
    assert!(measured > 0.0);
    for (factor, pass) in [(0.5, false), (2.0, true)] {
        let t = format!(
            "{base}\n[tolerances.chaplygin-rk4]\nmax_position_error = {:e}\n",
            measured * factor
        );
        let run = run_scenario(&scenario(&t));
        let v = &run.metrics()[0].verdict;
        assert_eq!(v.ok(), pass, "{v:?}");
        assert_eq!(matches!(v, Verdict::Pass), pass);
    }
}

#[test]
fn the_reference_is_run_even_when_not_listed_and_has_zero_error_against_itself() {
    let run = run_scenario(&scenario(&text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.1\nmethods = [\"closed-form\", \"chaplygin-rk4\"]\nreference = \"chaplygin\"",
        "",
    )));
    assert_eq!(run.reference.method.name, "chaplygin");
    assert_eq!(run.reference.samples.len(), 11);
    assert!(
        run.metrics()
            .iter()
            .all(|m| m.max_position_error.unwrap() < 1e-8)
    );
    let run = run_scenario(&scenario(&text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.1",
        "",
    )));
    let m = run.metrics();
    let i = run
        .runs
        .iter()
        .position(|r| r.method.name == "closed-form")
        .unwrap();
    assert_eq!(m[i].max_position_error, Some(0.0));
}

#[test]
fn with_walls_the_deepest_penetration_is_measured_and_without_none() {
    // resting.toml: rapier's contact lets M2's disk sink a little into the floor while gravity
    // presses it there. Measured at the file's dt: 7.04e-6 m (bound 3x, 2.2e-5). The
    // reference restarts each bounce on the clear side of the wall: 0.
    let s = crate::common::comparison("resting.toml");
    let motor = nhfork::method::MethodName::find("rapier-motor-f64").unwrap();
    let reference = run_method(&s, s.reference);
    let engine = run_method(&s, motor);
    let deepest = Metrics::of(&s, &engine, &reference)
        .max_penetration
        .unwrap();
    assert!(deepest > 0.0 && deepest < 2.2e-5, "{deepest:e}");
    let own = Metrics::of(&s, &reference, &reference)
        .max_penetration
        .unwrap();
    assert_eq!(own, 0.0);
    let paper = crate::common::comparison("paper.toml");
    let r = run_method(&paper, paper.reference);
    assert!(Metrics::of(&paper, &r, &r).max_penetration.is_none());
}
