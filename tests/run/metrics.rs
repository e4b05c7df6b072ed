use nhfork::run::{Verdict, run_scenario};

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
