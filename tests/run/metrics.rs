use nhfork::run::{HorizonError, Metrics, Verdict, run_method, run_scenario};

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
fn a_position_tolerance_with_a_horizon_checks_the_samples_up_to_it_alone() {
    // RK4 at a coarse dt: its error grows with time, so the first half's is the smaller.
    let base = text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.01\nmethods = [\"chaplygin-rk4\"]",
        "",
    );
    let whole_run = run_scenario(&scenario(&base)).metrics().remove(0);
    let whole = whole_run.max_position_error.unwrap();
    let first_half = (whole_run.series.iter())
        .filter(|m| m.t <= 0.5)
        .filter_map(|m| m.position_error)
        .fold(0.0, f64::max);
    // Measured 3.76e-11 and 5.09e-11.
    assert!(
        first_half > 0.0 && first_half < whole,
        "{first_half:e} {whole:e}"
    );
    let with = |limit: f64, horizon: &str| {
        let t = format!(
            "{base}\n[tolerances.chaplygin-rk4]\nmax_position_error = {limit:e}\n{horizon}\n"
        );
        run_scenario(&scenario(&t)).metrics().remove(0)
    };
    // Between the two figures: it holds up to 0.5 s, and not over the whole run.
    let between = (first_half * whole).sqrt();
    let checked = with(between, "position_error_until = 0.5");
    assert_eq!(checked.verdict, Verdict::Pass);
    let expected = HorizonError {
        until: 0.5,
        max: Some(first_half),
    };
    assert_eq!(checked.horizon_position_error, Some(expected));
    assert_eq!(checked.max_position_error, Some(whole));
    let unbounded = with(between, "");
    assert!(!unbounded.verdict.ok(), "{:?}", unbounded.verdict);
    assert_eq!(unbounded.horizon_position_error, None);
    // Below the horizon's own figure it fails, and says over what.
    match with(0.9 * first_half, "position_error_until = 0.5").verdict {
        Verdict::Fail(why) => assert!(why[0].contains("up to t = 0.5 s"), "{why:?}"),
        v => panic!("{v:?}"),
    }
}

#[test]
fn the_reference_is_run_even_when_not_listed_and_every_method_is_measured_against_it() {
    let s = scenario(&text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.1\nmethods = [\"closed-form\", \"chaplygin-rk4\"]\nreference = \"chaplygin\"",
        "",
    ));
    let run = run_scenario(&s);
    assert_eq!(run.reference.method.name, "chaplygin");
    assert_eq!(run.reference.samples.len(), 11);
    // The table is the listed methods': the reference is not added to it.
    let names: Vec<_> = run.runs.iter().map(|r| r.method.name).collect();
    assert_eq!(names, ["closed-form", "chaplygin-rk4"]);
    // Each error is against a chaplygin run: one measured against the method itself or
    // another listed method differs.
    let chaplygin = run_method(&s, nhfork::methods::reference_of(&s));
    for (r, m) in run.runs.iter().zip(run.metrics()) {
        let error = m.max_position_error.unwrap();
        assert_eq!(
            Some(error),
            Metrics::of(&s, r, &chaplygin).max_position_error,
            "{}",
            r.method.name
        );
        // Not a method against itself (0); within chaplygin's tolerance of the paper's
        // solution, so a reference off that solution fails too (measured 1.6e-12 closed-form,
        // 5.2e-11 chaplygin-rk4).
        assert!(error > 0.0 && error < 1e-8, "{}: {error:e}", r.method.name);
    }
    // Listed, the reference is measured against like any other: every method's error is the
    // one against a closed-form run.
    let s = scenario(&text(
        PAPER,
        "duration = 1.0\ndt = 0.01\nsample_every = 0.1",
        "",
    ));
    assert_eq!(s.reference, "closed-form");
    let run = run_scenario(&s);
    assert_eq!(run.reference.method.name, "closed-form");
    assert_eq!(run.runs.len(), s.methods.len());
    let closed_form = run_method(&s, nhfork::methods::reference_of(&s));
    for (r, m) in run.runs.iter().zip(run.metrics()) {
        let error = m.max_position_error.unwrap();
        assert_eq!(
            Some(error),
            Metrics::of(&s, r, &closed_form).max_position_error,
            "{}",
            r.method.name
        );
        // Measured against itself, a method reads 0.
        if r.method.name != "closed-form" {
            assert!(error > 0.0, "{}", r.method.name);
        }
    }
}

#[test]
fn with_walls_the_deepest_penetration_is_measured_and_without_none() {
    // resting.toml: rapier's contact lets M2's disk sink a little into the floor while gravity
    // presses it there. Measured at the file's dt: 7.04e-6 m (bound 3x, 2.2e-5). The
    // reference restarts each bounce on the clear side of the wall: 0.
    let s = crate::common::comparison("resting.toml");
    let motor = nhfork::methods::MethodName::find("rapier-motor-f64").unwrap();
    let reference = run_method(&s, nhfork::methods::reference_of(&s));
    let engine = run_method(&s, motor);
    let deepest = Metrics::of(&s, &engine, &reference)
        .max_penetration
        .unwrap();
    assert!(deepest > 0.0 && deepest < 2.2e-5, "{deepest:e}");
    // The penetration is the run's own, whatever it is measured against: the reference's,
    // measured against the engine's run, is 0 (an event located past the wall fails here).
    let own = Metrics::of(&s, &reference, &engine)
        .max_penetration
        .unwrap();
    assert_eq!(own, 0.0);
    let paper = crate::common::comparison("paper.toml");
    let r = run_method(&paper, nhfork::methods::reference_of(&paper));
    assert!(Metrics::of(&paper, &r, &r).max_penetration.is_none());
}

fn impact(t: f64, touching: nhfork::fork::Touching, wall: usize) -> nhfork::fork::ImpactEvent {
    nhfork::fork::ImpactEvent {
        t,
        touching,
        wall,
        point: nalgebra::Vector2::zeros(),
        energy_before: 1.0,
        energy_after: 1.0,
    }
}

#[test]
fn the_impact_time_error_is_over_the_impacts_that_match_in_order() {
    use nhfork::fork::Touching::{M1, M2};
    use nhfork::run::impact_time_error;
    let reference = [impact(1.0, M1, 0), impact(2.0, M2, 1), impact(3.0, M1, 0)];
    // Matching two, then a different wall: the third is not compared.
    let ours = [impact(1.25, M1, 0), impact(1.5, M2, 1), impact(9.0, M1, 2)];
    assert_eq!(impact_time_error(&ours, &reference), Some(0.5));
    // A first impact on another disk matches nothing.
    assert_eq!(impact_time_error(&[impact(1.0, M2, 0)], &reference), None);
    assert_eq!(impact_time_error(&[], &reference), None);
}

#[test]
fn the_motor_finds_the_first_impact_within_its_step() {
    // wall.toml at dt = 1e-3: rapier-motor's first impact (M1 on the floor), its time taken
    // where M1 moving as at the step's start meets the floor: 2.59e-5 from the reference's
    // (bound 3x, 8e-5). It misses the impact law, so its second impact never comes.
    let s = crate::common::comparison("wall.toml");
    let motor = nhfork::methods::MethodName::find("rapier-motor-f64").unwrap();
    let reference = run_method(&s, nhfork::methods::reference_of(&s));
    let engine = run_method(&s, motor);
    assert_eq!(engine.impacts.len(), 1);
    let error = Metrics::of(&s, &engine, &reference)
        .max_impact_time_error
        .unwrap();
    assert!(error < 8e-5, "{error:e}");
}
