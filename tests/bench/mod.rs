//! `nhfork bench` and [`nhfork::bench`]: the report's shape and sanity, never its timings.

use std::process::{Command, Output};

use nhfork::bench::{
    BenchConfig, BenchReport, Precision, Rounds, Stats, engine_method, engine_methods, ratio_stats,
    ratios, run_bench, stats,
};
use nhfork::engine::Scheme;
use nhfork::methods::all_methods;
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

/// Counts 1 and 10, 3 rounds of 50 steps with one fork and 2 rounds with more (different, so
/// that a count of rounds tells which measurement a number comes from).
fn tiny() -> BenchConfig {
    BenchConfig {
        rounds: 3,
        scale_rounds: 2,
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
    expected.extend(
        [
            "bare-f64",
            "bare-f32",
            "floor-f64",
            "floor-f32",
            "motor-floor-f64",
            "motor-floor-f32",
        ]
        .map(String::from),
    );
    assert_eq!(r.rows.len(), expected.len());
    for name in &expected {
        let row = r.row(name).unwrap_or_else(|| panic!("no row {name}"));
        assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
        // Rounds of the one-fork measurement, not the scaling's (3, not 2).
        let single = row.single.unwrap();
        assert_eq!(single.count, 3, "{name}");
        // A time that rounds to 0 ns (an integer division, say) fails here.
        assert!(positive(single.median), "{name}: {single:?}");
        let divided = row.scheme.is_some() || row.floor;
        assert_eq!(row.ratio.is_some(), divided, "{name}");
        if let Some(ratio) = row.ratio {
            // One ratio per round in which both were measured.
            assert_eq!(ratio.count, 3, "{name}: {ratio:?}");
            assert!(positive(ratio.median), "{name}: {ratio:?}");
        }
        assert_eq!(
            row.scaling.iter().map(|s| s.count).collect::<Vec<_>>(),
            [1, 10],
            "{name}"
        );
        for s in &row.scaling {
            // N = 1 has the one-fork rounds, N = 10 the scaling rounds.
            let rounds = if s.count == 1 { 3 } else { 2 };
            let ns = s.ns_per_fork_step.unwrap();
            assert_eq!(ns.count, rounds, "{name}: N = {}", s.count);
            assert!(positive(ns.median), "{name}");
            if divided {
                assert!(positive(s.ratio.unwrap().median), "{name}");
            }
        }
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
    // A model name read as an empty string fails here ("unknown" if none is found).
    assert!(!r.machine.cpu.is_empty());
}

#[test]
fn the_scaling_columns_are_the_counts_asked_for_even_without_one_fork() {
    // Counts [10] alone: the one-fork section is still measured (3 rounds), and the only
    // scaling column is N = 10's (2 rounds, max(5, 50 / 10) = 5 steps). A column read from
    // the wrong measurement (the first, N = 1) would have 3 rounds.
    let config = BenchConfig {
        methods: engine_methods(&["rapier-motor-f64".into()]).unwrap(),
        counts: vec![10],
        ..tiny()
    };
    let r = run_bench(&Scenario::embedded_default(), &config, &mut |_| {}).unwrap();
    for name in ["bare-f64", "rapier-motor-f64"] {
        let row = r.row(name).unwrap();
        assert_eq!(row.single.unwrap().count, 3, "{name}");
        assert_eq!(row.scaling.len(), 1, "{name}");
        let s = &row.scaling[0];
        assert_eq!((s.count, s.steps), (10, 5), "{name}");
        assert_eq!(s.ns_per_fork_step.unwrap().count, 2, "{name}");
    }
    let motor = r.row("rapier-motor-f64").unwrap();
    assert_eq!(motor.ratio.unwrap().count, 3);
    assert_eq!(motor.scaling[0].ratio.unwrap().count, 2);
}

/// A Stats whose fields are given in order (median, min, max, q1, q3, count).
fn stats_of(median: f64, min: f64, max: f64, q1: f64, q3: f64, count: usize) -> Stats {
    Stats {
        median,
        min,
        max,
        q1,
        q3,
        count,
    }
}

#[test]
fn stats_of_an_odd_count_unsorted_is_the_middle_value_not_the_mean() {
    // Sorted: 1 2 3 4 9. Median 3 (the mean is 3.8), quartiles at indices 1 and 3 exactly.
    // Unsorted input read in place would give median 4 and min 9.
    assert_eq!(
        Stats::of(&[9.0, 1.0, 4.0, 2.0, 3.0]),
        Some(stats_of(3.0, 1.0, 9.0, 2.0, 4.0, 5))
    );
}

#[test]
fn stats_of_an_even_count_interpolates_between_the_middle_values() {
    // Sorted: 1 2 3 10. Median at index 1.5: 2.5 (the mean is 4); q1 at 0.75: 1 + 0.75·1 =
    // 1.75; q3 at 2.25: 3 + 0.25·7 = 4.75. Taking the lower (or upper) neighbour fails.
    let s = Stats::of(&[10.0, 1.0, 3.0, 2.0]).unwrap();
    assert_eq!(s, stats_of(2.5, 1.0, 10.0, 1.75, 4.75, 4));
    // The spread printed as ±: (q3 − q1) / median = 3 / 2.5. Against max − min it would be
    // 3.6, against the mean 0.75.
    assert_eq!(s.relative_iqr(), 1.2);
}

#[test]
fn stats_of_one_value_is_that_value_and_of_none_or_a_non_finite_one_nothing() {
    // One value: no neighbour to interpolate with (an index past the end panics).
    assert_eq!(
        Stats::of(&[7.0]),
        Some(stats_of(7.0, 7.0, 7.0, 7.0, 7.0, 1))
    );
    assert_eq!(Stats::of(&[]), None);
    // A NaN or an infinite timing would sort somewhere and give a plausible median.
    assert_eq!(Stats::of(&[1.0, f64::NAN, 2.0]), None);
    assert_eq!(Stats::of(&[1.0, f64::INFINITY, 2.0]), None);
}

#[test]
fn rounds_not_measured_are_left_out_not_counted_as_zero() {
    let rounds: Rounds = vec![Some(4.0), None, Some(1.0), Some(2.0)];
    // Median of 1 2 4: 2. A missing round read as 0 would give 0 1 2 4: median 1.5, min 0.
    assert_eq!(stats(&rounds), Some(stats_of(2.0, 1.0, 4.0, 1.5, 3.0, 3)));
    assert_eq!(stats(&vec![None, None]), None);
}

#[test]
fn ratios_are_per_round_and_skip_a_round_either_side_missed() {
    let a: Rounds = vec![Some(2.0), None, Some(6.0), Some(1.0)];
    let b: Rounds = vec![Some(1.0), Some(3.0), Some(2.0), None];
    // Rounds 0 and 2 only: 2/1, 6/2. Dropping the missing rounds before pairing would pair
    // 2/1, 6/3, 1/2.
    assert_eq!(ratios(&a, &b), [2.0, 3.0]);
    assert_eq!(ratios(&b, &a), [0.5, 2.0 / 6.0]);
}

#[test]
fn the_ratio_is_the_median_of_the_per_round_ratios_not_the_ratio_of_the_medians() {
    // Per round: 2/1, 3/3, 12/4 = 2, 1, 3: median 2. The medians of a and b are 3 and 3:
    // their ratio is 1.
    let a: Rounds = vec![Some(2.0), Some(3.0), Some(12.0)];
    let b: Rounds = vec![Some(1.0), Some(3.0), Some(4.0)];
    let r = ratio_stats(&a, &b).unwrap();
    assert_eq!(r, stats_of(2.0, 1.0, 3.0, 1.5, 2.5, 3));
    assert_eq!(stats(&a).unwrap().median / stats(&b).unwrap().median, 1.0);
    // No round with both: no ratio.
    assert_eq!(
        ratio_stats(&vec![Some(1.0), None], &vec![None, Some(1.0)]),
        None
    );
}

#[test]
fn batch_sizes_follow_the_documented_formulas() {
    let c = BenchConfig {
        rounds: 7,
        scale_rounds: 4,
        steps: 1000,
        warmup: 30,
        min_steps: 20,
        ..BenchConfig::default()
    };
    // max(min_steps, steps / N): 1000, 100, then the floor of 20.
    let steps: Vec<_> = [1, 10, 100, 1000].map(|n| c.steps_for(n)).into();
    assert_eq!(steps, [1000, 100, 20, 20]);
    // max(2, warmup / N): 30, 3, then 2; none if none is asked.
    let warmup: Vec<_> = [1, 10, 100].map(|n| c.warmup_for(n)).into();
    assert_eq!(warmup, [30, 3, 2]);
    assert_eq!(
        BenchConfig {
            warmup: 0,
            ..c.clone()
        }
        .warmup_for(10),
        0
    );
    // One fork: `rounds`; more: `scale_rounds`.
    assert_eq!((c.rounds_for(1), c.rounds_for(10)), (7, 4));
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

#[test]
fn the_record_csv_has_a_row_per_method_and_count_with_the_reports_own_numbers() {
    // Fails if a column is taken from the wrong statistic (a mean, the one-fork measurement,
    // another count) or a bare row's ratio is not exactly 1.
    use nhfork::bench::csv::{CSV_HEADER, render as csv};
    let report = tiny_report(&Scenario::embedded_default());
    let text = csv(&report);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), report.rows.len() * 2);
    for (fields, (row, s)) in rows.iter().zip(
        report
            .rows
            .iter()
            .flat_map(|r| r.scaling.iter().map(move |s| (r, s))),
    ) {
        assert_eq!(fields.len(), 8, "{fields:?}");
        assert_eq!(
            (fields[0], fields[1]),
            (row.name.as_str(), &*s.count.to_string())
        );
        let number = |k: usize| fields[k].parse::<f64>().unwrap();
        assert_eq!(number(2), s.ns_per_fork_step.unwrap().median, "{fields:?}");
        if row.scheme.is_none() && !row.floor {
            assert_eq!([number(3), number(4), number(5)], [1.0; 3], "{fields:?}");
        } else {
            let r = s.ratio.unwrap();
            assert_eq!([number(3), number(4), number(5)], [r.median, r.q1, r.q3]);
        }
        // This test binary has its own allocator, so the heap is not counted here.
        assert_eq!(fields[6], "", "{fields:?}");
        let plugin = matches!(
            row.scheme,
            Some(Scheme::Projection | Scheme::Geometric | Scheme::Chetayev)
        );
        if plugin && !row.floor {
            let w = s.work_over_floor.unwrap().median;
            assert!(w.is_finite(), "{fields:?}");
            assert_eq!(number(7), w, "{fields:?}");
        } else {
            assert_eq!(fields[7], "", "{fields:?}");
        }
    }
}

#[test]
fn the_work_over_the_floor_is_per_round_method_less_floor_over_bare() {
    // Fails if the work is taken as a ratio (method / floor), against another precision's
    // floor or bare world, or from the medians instead of per round: with per-round times
    // bare (1, 2, 1), floor (1.5, 3, 1.5), method (2, 5, 1.75), the per-round work is
    // (0.5, 1, 0.25), median 0.5; the medians' (2 − 1.5) / 1 would also give 0.5, so the
    // method's second round is what tells: (5 − 3) / 2 = 1, not (5 − 1.5) / 1.
    use nhfork::bench::work_over_floor_of;
    let (bare, floor, method) = (
        vec![Some(1.0), Some(2.0), Some(1.0)],
        vec![Some(1.5), Some(3.0), Some(1.5)],
        vec![Some(2.0), Some(5.0), Some(1.75)],
    );
    let w = work_over_floor_of(&method, &floor, &bare).unwrap();
    assert_eq!(w.median, 0.5);
    assert_eq!((w.min, w.max), (0.25, 1.0));
    // A round any of the three missed is left out.
    let missed = vec![Some(2.0), None, Some(1.75)];
    assert_eq!(work_over_floor_of(&missed, &floor, &bare).unwrap().count, 2);
}

#[test]
fn the_record_judges_each_plugin_rows_work_over_the_floor_against_its_goal() {
    // Fails if the table is missing, a motor or bare row is judged, or a verdict is not
    // computed from the row's own largest median.
    use nhfork::bench::markdown::render;
    use nhfork::bench::record::Provenance;
    let report = run_bench(
        &Scenario::embedded_default(),
        &BenchConfig {
            counts: vec![100],
            ..tiny()
        },
        &mut |_| {},
    )
    .unwrap();
    let md = render(&report, &Provenance::detect());
    assert!(
        md.contains("| work over the floor, in bare steps | N = 100 |"),
        "{md}"
    );
    for row in &report.rows {
        let judged = md
            .lines()
            .find(|l| l.starts_with(&format!("| {} | ", row.name)) && l.contains("≤ "));
        let Some(goal) = row.scheme.and_then(nhfork::bench::work_over_floor_goal) else {
            assert!(judged.is_none(), "{}", row.name);
            continue;
        };
        let w = row.scaling[0].work_over_floor.unwrap().median;
        let verdict = if w <= goal { "| met |" } else { "| not met |" };
        let line = judged.unwrap_or_else(|| panic!("no verdict for {}", row.name));
        assert!(line.ends_with(verdict), "{line}");
        assert!(line.contains(&format!("{w:.2} at N = 100")), "{line}");
    }
}

#[test]
fn the_records_date_is_the_civil_date_of_its_day() {
    // Fails on an off-by-one in the day count or a wrong leap-year rule.
    use nhfork::bench::record::civil_date;
    assert_eq!(civil_date(0), "1970-01-01");
    assert_eq!(civil_date(11_016), "2000-02-29");
    assert_eq!(civil_date(20_804), "2026-12-17");
    assert_eq!(civil_date(20_803 - 365), "2025-12-16");
}

#[test]
fn bench_writes_its_record_whole() {
    let dir = std::env::temp_dir().join(format!("nhfork-bench-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, md) = (dir.join("bench.csv"), dir.join("bench.md"));
    let o = nhfork(&[
        "bench",
        "--quick",
        "--methods",
        "rapier-geometric-f64",
        "--counts",
        "1,1000",
        "--csv",
        csv.to_str().unwrap(),
        "--md",
        md.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    let md_text = std::fs::read_to_string(&md).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // The header, then each subject (the bare world, the floor, the method) at N = 1 and 1000.
    // Fails if a file is left partial or a row is missing.
    let names: Vec<&str> = csv_text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert!(
        names.contains(&"bare-f64") && names.contains(&"rapier-geometric-f64"),
        "{names:?}"
    );
    assert_eq!(
        names
            .iter()
            .filter(|n| **n == "rapier-geometric-f64")
            .count(),
        2
    );
    assert!(md_text.starts_with("# nhfork bench, "), "{md_text}");
    // The binary measures each world's peak resident set in a child: the bare world holds
    // pages over the process alone, and the joints hold pages over the bare world (at
    // N = 1000 measured 3.4e3 and 1.3e3 bytes per fork, 3.4 MB and 1.3 MB in all, far above
    // a page; at N = 10 a page is more than the joints, and the sign is noise). Fails if the
    // probe gives no number or measures the wrong world.
    let bytes = |name: &str| -> f64 {
        let line = csv_text
            .lines()
            .find(|l| l.starts_with(&format!("{name},1000,")))
            .unwrap();
        line.split(',').nth(6).unwrap().parse().unwrap()
    };
    assert!(bytes("bare-f64") > 0.0 && bytes("rapier-geometric-f64") > 0.0);
    assert!(md_text.contains("| peak resident bytes per fork, over bare |"));
    assert!(
        md_text.contains("rapier2d-f64 0.36.1") && md_text.contains("| rapier-geometric-f64 |")
    );
}

/// A synthetic row: a method (or with `bare`, a bare world) whose median at each N is `values`
/// (its ratio; a bare row's ns per fork-step).
fn synthetic_row(bare: bool, values: &[(usize, f64)]) -> nhfork::bench::Row {
    let one = |v: f64| Stats::of(&[v, v, v]);
    nhfork::bench::Row {
        name: if bare {
            "bare-f64"
        } else {
            "rapier-geometric-f64"
        }
        .to_string(),
        flavour: Precision::F64,
        scheme: (!bare).then_some(Scheme::Geometric),
        floor: false,
        single: one(1.0),
        ratio: None,
        scaling: values
            .iter()
            .map(|&(count, v)| nhfork::bench::Scaling {
                count,
                steps: 20,
                ns_per_fork_step: one(if bare { v } else { 100.0 }),
                ratio: if bare { None } else { one(v) },
                work_over_floor: None,
                bytes_per_fork: None,
                resident_per_fork: None,
            })
            .collect(),
        rebuilds: 0,
        first_error: None,
        speedup: Vec::new(),
        failure: None,
    }
}

#[test]
fn the_flatness_spread_is_largest_over_smallest_from_n_100_up() {
    // Fails if sizes below 100 count, if a method's spread is taken from its ns instead of its
    // ratio (or a bare row's from a ratio), or if the 1.5 limit is inclusive the wrong way.
    use nhfork::bench::FLAT_FROM;
    let method = synthetic_row(false, &[(10, 9.0), (100, 2.0), (1000, 2.5), (100_000, 3.0)]);
    let s = method.spread_from(FLAT_FROM).unwrap();
    assert_eq!((s.low, s.high), ((100, 2.0), (100_000, 3.0)));
    assert_eq!(s.factor(), 1.5);
    assert!(s.is_flat());
    let bare = synthetic_row(true, &[(100, 200.0), (10_000, 400.0), (100_000, 310.0)]);
    let b = bare.spread_from(FLAT_FROM).unwrap();
    assert_eq!((b.factor(), b.is_flat()), (2.0, false));
    assert!(
        synthetic_row(false, &[(10, 1.0), (100, 1.0)])
            .spread_from(FLAT_FROM)
            .is_none()
    );
}

#[test]
fn the_resident_figures_parse_and_subtract() {
    // Fails on kB taken as bytes, a lost sign, or a probe argument that does not round-trip.
    use nhfork::bench::resident::{ProbeSpec, parse_probe, peak_of_status, per_fork};
    let status = "Name:\tnhfork\nVmPeak:\t  99999 kB\nVmHWM:\t   5708 kB\nVmRSS:\t 5000 kB\n";
    assert_eq!(peak_of_status(status), Some(5708 * 1024));
    assert_eq!(peak_of_status("VmRSS: 1 kB"), None);
    assert_eq!(per_fork(1_000_000, 600_000, 100), 4000.0);
    assert_eq!(per_fork(600_000, 1_000_000, 100), -4000.0);
    let spec = ProbeSpec {
        subject: Some("floor-f32"),
        count: 1000,
        warmup: 2,
        steps: 20,
    };
    assert_eq!(parse_probe(&spec.argument()), Ok(spec));
    let alone = parse_probe("none:5:0:1").unwrap();
    assert_eq!(alone.subject, None);
    assert!(
        parse_probe("bare-f64:10:2")
            .unwrap_err()
            .contains("SUBJECT:COUNT")
    );
    assert!(
        parse_probe("bare-f64:x:2:3")
            .unwrap_err()
            .contains("count `x`")
    );
}

#[test]
fn the_readme_table_is_made_from_the_csv_rows() {
    // Fails if a row or a column is dropped or reordered, a quartile is swapped, or a bad
    // line passes.
    use nhfork::bench::csv::CSV_HEADER;
    use nhfork::bench::markdown::ratio_table_from_csv;
    let text = format!(
        "{CSV_HEADER}\nbare-f64,1,100,1,1,1,,\nbare-f64,10,50,1,1,1,5,\n\
         rapier-motor-f64,1,200,2.004,1.5,2.5,7,\nrapier-motor-f64,10,400,8,7.25,9.375,,\n"
    );
    assert_eq!(
        ratio_table_from_csv(&text).unwrap(),
        "| × bare | N = 1 | N = 10 |\n|---|---|---|\n\
         | bare-f64 | 1.00 [1.00, 1.00] | 1.00 [1.00, 1.00] |\n\
         | rapier-motor-f64 | 2.00 [1.50, 2.50] | 8.00 [7.25, 9.38] |\n"
    );
    let bad = format!("{CSV_HEADER}\nbare-f64,1,100,one,1,1,,\n");
    assert!(
        ratio_table_from_csv(&bad)
            .unwrap_err()
            .starts_with("line 2")
    );
    assert!(ratio_table_from_csv("method,n\n").is_err());
    // A record from before the work column still renders, with its own width only.
    use nhfork::bench::csv::CSV_HEADER_BEFORE_WORK as OLD;
    let old = format!("{OLD}\nbare-f64,1,100,1,1,1,\n");
    assert!(
        ratio_table_from_csv(&old)
            .unwrap()
            .contains("| bare-f64 | 1.00")
    );
    let mixed = format!("{OLD}\nbare-f64,1,100,1,1,1,,\n");
    assert!(
        ratio_table_from_csv(&mixed)
            .unwrap_err()
            .contains("not 7 fields")
    );
}

#[test]
fn the_motor_floor_holds_the_motors_frames_and_so_loses_the_knife_edges() {
    // The motor floor is the motor world without its re-alignment. Fails if holding the
    // frames does nothing (the floor would then be the motor itself): after 1 s of paper.toml
    // the motor's knife-edge residual is 5.0e-4 (its lag of a step) and the held frames'
    // 0.447 (measured); the bounds are 3× and a third of those.
    use nhfork::engine::f64::fork::RapierForks;
    use nhfork::fork::Residuals;
    let s = Scenario::embedded_default();
    let knife_after_1s = |hold: bool| {
        let mut w = RapierForks::new(&s, Some(Scheme::Motor), s.dt, 1);
        if hold {
            w.hold_motor_frames();
        }
        for _ in 0..1000 {
            w.step().unwrap();
        }
        Residuals::of(&w.state(0)).max_knife()
    };
    let (motor, held) = (knife_after_1s(false), knife_after_1s(true));
    assert!(motor < 1.5e-3 && held > 0.15, "motor {motor}, held {held}");
}

#[test]
fn a_bad_memory_probe_is_refused_with_its_reason() {
    // The child's side of the resident-set measurement: a row that does not exist, a world of
    // no forks and a malformed spec each exit 2 with a message naming it; a good one prints a
    // whole number of bytes.
    for (spec, why) in [
        ("nope:10:0:1", "no row `nope`"),
        ("bare-f64:0:0:1", "at least 1 fork"),
        ("bare-f64:10", "SUBJECT:COUNT:WARMUP:STEPS"),
    ] {
        let o = nhfork(&["bench", "--probe-memory", spec]);
        assert_eq!(o.status.code(), Some(2), "{spec}: {}", text(&o));
        assert!(text(&o).contains(why), "{spec}: {}", text(&o));
    }
    let o = nhfork(&["bench", "--probe-memory", "rapier-geometric-f64:10:2:5"]);
    assert!(o.status.success(), "{}", text(&o));
    let bytes: u64 = String::from_utf8_lossy(&o.stdout).trim().parse().unwrap();
    assert!(bytes > 0);
}
mod results;
mod yard;
