//! `nhfork bench` and [`nhfork::bench`]: the report's shape and sanity, never its timings.

use std::process::{Command, Output};

use nhfork::bench::{
    BenchConfig, BenchReport, Precision, engine_method, engine_methods, run_bench,
};
use nhfork::engine::Scheme;
use nhfork::method::all_methods;
use nhfork::scenario::Scenario;

fn nhfork(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nhfork"))
        .args(args)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Counts 1 and 10, 3 rounds of 50 steps.
fn tiny() -> BenchConfig {
    BenchConfig {
        rounds: 3,
        scale_rounds: 3,
        steps: 50,
        warmup: 10,
        counts: vec![1, 10],
        min_steps: 5,
        ..BenchConfig::default()
    }
}

fn tiny_report(scenario: &Scenario) -> BenchReport {
    run_bench(scenario, &tiny(), &mut |_| {}).unwrap()
}

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

#[test]
fn engine_method_finds_the_registry_entries_and_nothing_else() {
    // The registry's own consistency (names against schemes) is tests/method's.
    assert_eq!(
        engine_method("rapier-geometric-f32"),
        Some((Precision::F32, Scheme::Geometric))
    );
    assert_eq!(
        engine_method("rapier-motor-f64"),
        Some((Precision::F64, Scheme::Motor))
    );
    assert_eq!(engine_method("rapier-motor-f16"), None);
    assert_eq!(engine_method("chaplygin"), None);
}

#[test]
fn the_report_has_a_sane_row_for_every_engine_method_and_both_bare_worlds() {
    let r = tiny_report(&Scenario::embedded_default());
    let mut expected: Vec<String> = all_methods()
        .iter()
        .filter(|m| m.engine.is_some())
        .map(|m| m.name.to_string())
        .collect();
    expected.extend(["bare-f64", "bare-f32", "floor-f64", "floor-f32"].map(String::from));
    assert_eq!(r.rows.len(), expected.len());
    for name in &expected {
        let row = r.row(name).unwrap_or_else(|| panic!("no row {name}"));
        assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
        let single = row.single.unwrap();
        assert_eq!(single.count, 3, "{name}");
        assert!(positive(single.median), "{name}: {single:?}");
        assert!(
            single.min <= single.q1 && single.q1 <= single.median,
            "{name}"
        );
        assert!(
            single.median <= single.q3 && single.q3 <= single.max,
            "{name}"
        );
        let divided = row.scheme.is_some() || row.floor;
        assert_eq!(row.ratio.is_some(), divided, "{name}");
        if let Some(ratio) = row.ratio {
            assert!(positive(ratio.median), "{name}: {ratio:?}");
        }
        assert_eq!(
            row.scaling.iter().map(|s| s.count).collect::<Vec<_>>(),
            [1, 10],
            "{name}"
        );
        for s in &row.scaling {
            assert!(positive(s.ns_per_fork_step.unwrap().median), "{name}");
            if divided {
                assert!(positive(s.ratio.unwrap().median), "{name}");
            }
        }
    }
    // The one-fork numbers are the N = 1 column.
    for row in &r.rows {
        assert_eq!(row.scaling[0].ns_per_fork_step, row.single);
    }
    // Geometric against motor, in each precision.
    let pairs: Vec<_> = r
        .geometric_vs_motor
        .iter()
        .map(|p| (p.numerator.as_str(), p.denominator.as_str()))
        .collect();
    assert_eq!(
        pairs,
        [
            ("rapier-geometric-f64", "rapier-motor-f64"),
            ("rapier-geometric-f32", "rapier-motor-f32")
        ]
    );
    for p in &r.geometric_vs_motor {
        assert!(positive(p.single.unwrap().median));
        assert!(p.scaling.iter().all(|(_, s)| positive(s.unwrap().median)));
    }
    assert!(r.machine.threads >= 1 && !r.machine.cpu.is_empty());
}

#[test]
fn a_scenario_whose_fork_fails_is_reported_not_panicked_on() {
    // φ̇0 = 0: M1 is at rest, so the Chetayev rows are dependent from the first step.
    let text = nhfork::scenario::EMBEDDED_PAPER.replace("phi_dot = 1.0", "phi_dot = 0.0");
    let s = Scenario::parse(&text, "line.toml").unwrap();
    let config = BenchConfig {
        methods: engine_methods(&["rapier-chetayev-f64".into(), "rapier-projection-f64".into()])
            .unwrap(),
        ..tiny()
    };
    let r = run_bench(&s, &config, &mut |_| {}).unwrap();
    let names: Vec<_> = r.rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "bare-f64",
            "floor-f64",
            "rapier-chetayev-f64",
            "rapier-projection-f64"
        ]
    );
    let chetayev = r.row("rapier-chetayev-f64").unwrap();
    assert!(chetayev.single.is_none() && chetayev.ratio.is_none());
    assert!(
        chetayev.failure.as_deref().unwrap().contains("LostRank"),
        "{:?}",
        chetayev.failure
    );
    assert!(positive(
        r.row("rapier-projection-f64")
            .unwrap()
            .ratio
            .unwrap()
            .median
    ));
    assert!(r.geometric_vs_motor.is_empty());
}

#[test]
fn reference_solvers_and_unknown_names_are_refused() {
    for names in [vec!["chaplygin"], vec!["rapier-motor-f64", "nope"], vec![]] {
        let names: Vec<String> = names.into_iter().map(String::from).collect();
        assert!(engine_methods(&names).is_err(), "{names:?}");
    }
    let both = engine_methods(&["rapier-motor-f32".into(), "rapier-motor-f64".into()]).unwrap();
    // Registry order, whatever the order asked.
    assert_eq!(
        both.iter().map(|m| m.name).collect::<Vec<_>>(),
        ["rapier-motor-f64", "rapier-motor-f32"]
    );
}

#[test]
fn bench_refuses_a_reference_solver_with_exit_2() {
    let o = nhfork(&["bench", "--quick", "--methods", "chaplygin"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("chaplygin") && err.contains("rapier-motor-f64"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn bench_refuses_an_invalid_scenario_with_exit_2() {
    let o = nhfork(&["bench", "--quick", "/nonexistent/nowhere.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nowhere.toml"));
    let o = nhfork(&["bench", "--quick", "--counts", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

#[test]
fn bench_help_works() {
    let o = nhfork(&["bench", "--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for option in ["--methods", "--samples", "--steps", "--counts", "--quick"] {
        assert!(out.contains(option), "{out}");
    }
}

#[test]
fn bench_quick_prints_both_sections() {
    let o = nhfork(&[
        "bench",
        "--quick",
        "--methods",
        "rapier-geometric-f64,rapier-motor-f64",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "machine:",
        "1. One fork",
        "2. N forks",
        "bare-f64",
        "rapier-motor-f64",
        "rapier-geometric-f64 / rapier-motor-f64 = ",
    ] {
        assert!(out.contains(needle), "{needle}\n{out}");
    }
    assert!(!out.contains("bare-f32"), "{out}");
}

#[test]
fn a_world_that_fails_mid_batch_is_rebuilt_and_timing_goes_on() {
    // The collapse: the masses meet at t* = 2, and the Chetayev rows lose rank on the way
    // (v1 → 0); a batch of 2500 steps runs into it, rebuilds and carries on.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons/collapse.toml");
    let s = Scenario::from_file(&path).unwrap();
    let config = BenchConfig {
        methods: engine_methods(&["rapier-chetayev-f64".into()]).unwrap(),
        rounds: 1,
        steps: 2500,
        warmup: 10,
        counts: vec![1],
        ..tiny()
    };
    let r = run_bench(&s, &config, &mut |_| {}).unwrap();
    let row = r.row("rapier-chetayev-f64").unwrap();
    assert!(row.failure.is_none(), "{:?}", row.failure);
    assert!(row.rebuilds >= 1, "{row:?}");
    assert!(
        row.first_error.as_deref().unwrap().contains("LostRank"),
        "{row:?}"
    );
    assert!(positive(row.single.unwrap().median));
    assert!(positive(row.ratio.unwrap().median));
    assert_eq!(r.row("bare-f64").unwrap().rebuilds, 0);
}

#[test]
fn a_sleigh_scenario_is_timed_with_the_sleighs_rapier_methods() {
    let s = crate::common::comparison("sleigh.toml");
    let mut config = BenchConfig::quick();
    config.methods.retain(|m| m.applies_to(s.kind()));
    let report = run_bench(&s, &config, &mut |_| {}).unwrap();
    assert!(report.row("rapier-chetayev-f64").is_none());
    for name in [
        "bare-f64",
        "rapier-motor-f64",
        "rapier-projection-f64",
        "rapier-geometric-f32",
    ] {
        let row = report.row(name).unwrap_or_else(|| panic!("{name}"));
        assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
        assert!(row.single.unwrap().median > 0.0, "{name}");
    }
    // Chetayev's formulation is the fork's: asked on the sleigh, it is refused.
    let mut all = BenchConfig::quick();
    all.methods = nhfork::bench::engine_methods(&["rapier-chetayev-f64".to_string()]).unwrap();
    let err = run_bench(&s, &all, &mut |_| {}).unwrap_err();
    assert!(err.contains("does not run the sleigh"), "{err}");
}
