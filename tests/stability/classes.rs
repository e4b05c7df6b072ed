//! Every verdict class is found in a real scene, and the outputs hold only finite numbers.

use nhfork::stability::{Outcome, Quantity, Thresholds, csv, markdown};

use super::{assert_no_nan, csv_fields, map, methods};

const DT30: f64 = 1.0 / 30.0;
const DT60: f64 = 1.0 / 60.0;

/// The tag of the cell of `scene`, `method` at column `column`.
fn cell<'a>(
    report: &'a nhfork::stability::StabilityReport,
    scene: &str,
    method: &str,
    column: usize,
) -> &'a nhfork::stability::Cell {
    let s = report.scenes.iter().find(|s| s.name == scene).unwrap();
    let r = s.rows.iter().find(|r| r.method.name == method).unwrap();
    &r.cells[column]
}

#[test]
fn the_geometric_step_runs_on_through_the_references_resting_contact() {
    // resting.toml: the reference's bounces accumulate at t = 3.0375, where it stops; the
    // geometric step holds the contact there and runs to the end, judged up to the
    // reference's stop (ok, not rested: 4.0e-7 at both). The projection runs on, the disk
    // bouncing on the floor each step (at 1/30 beyond the map's position limit at t = 2.47).
    let report = map(
        &["resting.toml"],
        methods(&["rapier-geometric-f64", "rapier-projection-f64"]),
        &[DT30, DT60],
        Thresholds::default(),
    );
    for column in [0, 1] {
        let c = cell(&report, "resting", "rapier-geometric-f64", column);
        assert!(c.outcome.ok() && c.outcome.tag() == "passed", "{c:?}");
        assert!(c.max_position_error.unwrap() < 1e-6, "{c:?}");
        let c = cell(&report, "resting", "rapier-projection-f64", column);
        assert!(!matches!(c.outcome, Outcome::Rested { .. }), "{c:?}");
    }
}

#[test]
fn every_class_is_detected_in_some_scene_and_no_output_holds_a_nan() {
    let report = map(
        &[
            "stiff-spring.toml",
            "line.toml",
            "collapse.toml",
            "near-rest.toml",
            "paper.toml",
        ],
        methods(&[
            "chaplygin-rk4",
            "mclachlan-perlmutter",
            "rapier-motor-f64",
            "rapier-projection-f64",
            "rapier-projection-f32",
            "rapier-chetayev-f64",
            "rapier-chetayev-f32",
            "rapier-geometric-f64",
        ]),
        &[DT30, DT60],
        Thresholds::default(),
    );

    // Diverged: the projection blows up on the stiff spring at dt = 1/30 (ω dt = 20).
    let c = cell(&report, "stiff-spring", "rapier-projection-f64", 0);
    assert!(matches!(c.outcome, Outcome::Diverged { .. }), "{c:?}");
    assert!(c.outcome.time().unwrap() > 0.0 && c.reason().contains("diverged"));
    // Lost rank: Chetayev's rows are dependent where v1 = 0, from the start.
    for m in ["rapier-chetayev-f64", "rapier-chetayev-f32"] {
        let c = cell(&report, "line", m, 1);
        assert!(
            matches!(c.outcome, Outcome::LostRank { t, .. } if t == 0.0),
            "{c:?}"
        );
    }
    // The meeting of the masses, where the reference has it too (t* = 2).
    for m in [
        "chaplygin-rk4",
        "mclachlan-perlmutter",
        "rapier-geometric-f64",
    ] {
        for column in [0, 1] {
            let c = cell(&report, "collapse", m, column);
            match &c.outcome {
                Outcome::Met { t, expected, .. } => {
                    assert!(*expected && (1.9..2.0).contains(t), "{m}: {c:?}")
                }
                o => panic!("{m}: {o:?}"),
            }
            assert!(c.outcome.ok());
        }
    }
    // The motor's blow-up on the stiff spring: the lookahead sees the masses cross the fork
    // in one step while ξ is still large, which is a motion the step no longer resolves, not a
    // meeting; the samples show the blow-up before the stop.
    let c = cell(&report, "stiff-spring", "rapier-motor-f64", 0);
    assert!(
        matches!(c.outcome, Outcome::Diverged { .. }) && !c.outcome.ok(),
        "{c:?}"
    );
    assert!(c.reason().contains("no longer resolves"), "{c:?}");
    let e = c
        .first_exceeded
        .as_ref()
        .expect("the blow-up shows in the samples");
    assert!(e.t < c.outcome.time().unwrap() + 1e-12, "{c:?}");
    // Exceeded: f32 bodies do not move at 1e-8 speeds, so their position error is the whole
    // motion, past 10 % of it.
    let c = cell(&report, "near-rest", "rapier-projection-f32", 0);
    match &c.outcome {
        Outcome::Exceeded(e) => {
            assert!(
                e.crossed
                    .iter()
                    .any(|(q, _, _)| *q == Quantity::PositionError)
            );
            assert!(e.t > 0.0 && e.t < 5.0, "{e:?}");
        }
        o => panic!("{o:?}"),
    }
    // Passed, with its error.
    let c = cell(&report, "paper", "rapier-geometric-f64", 0);
    assert_eq!(c.outcome, Outcome::Passed);
    // Measured 3.8e-4 (a margin of 2.6, left as it was).
    assert!(c.max_position_error.unwrap() > 0.0 && c.max_position_error.unwrap() < 1e-3);

    let tags: std::collections::BTreeSet<&str> =
        report.cells().map(|(_, _, c)| c.outcome.tag()).collect();
    for tag in ["passed", "diverged", "rank", "meet", "exceeded"] {
        assert!(tags.contains(tag), "{tag} missing from {tags:?}");
    }

    // The outputs: no NaN or infinity anywhere, one CSV row per cell, numbers where numbers go.
    let md = markdown::render(&report);
    assert_no_nan(&md);
    for s in &report.scenes {
        assert!(md.contains(&format!("## {}", s.name)));
        // One table line per row, with one cell per dt.
        for r in &s.rows {
            assert!(
                md.lines()
                    .any(|l| l.starts_with(&format!("| `{}` |", r.family))
                        && l.matches(" | ").count() == 1 + report.dts.len()),
                "{}",
                r.method.name
            );
        }
    }
    let text = csv::render(&report);
    assert_no_nan(&text);
    let mut lines = text.lines();
    let header = csv_fields(lines.next().unwrap());
    assert_eq!(header.join(","), csv::HEADER);
    let rows: Vec<Vec<String>> = lines.map(csv_fields).collect();
    assert_eq!(rows.len(), report.cells().count());
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
        for name in [
            "dt",
            "t",
            "error",
            "constraint_violation",
            "energy_drift",
            "exceeded_t",
            "steps",
            "reached",
            "sample_every",
        ] {
            let v = &r[column(name)];
            assert!(
                v.is_empty() || v.parse::<f64>().is_ok_and(f64::is_finite),
                "{name} = {v} in {r:?}"
            );
        }
        assert!(!r[column("reason")].is_empty(), "{r:?}");
        // A verdict with a time has one; a pass has none.
        assert_eq!(
            r[column("t")].is_empty(),
            r[column("verdict")] == "passed",
            "{r:?}"
        );
    }
}

#[test]
fn a_stop_outranks_the_limits_and_the_pass_needs_every_sample_within_them() {
    // The projection on the stiff spring at 1/30: the energy passes its limit at the first
    // sample, the state blows up after; the verdict is the stop, with the first limit kept.
    let report = map(
        &["stiff-spring.toml"],
        methods(&["rapier-projection-f64"]),
        &[DT30],
        Thresholds::default(),
    );
    let c = &report.scenes[0].rows[0].cells[0];
    assert!(matches!(c.outcome, Outcome::Diverged { .. }), "{c:?}");
    let e = c.first_exceeded.as_ref().unwrap();
    assert!(e.t <= c.outcome.time().unwrap());
    assert!(c.reason().contains("limits first passed"), "{}", c.reason());
    assert!(markdown::cell_text(c).starts_with("diverged t="));
    assert!(markdown::cell_text(c).contains("(exceeded t="));
}

#[test]
fn labels_are_short_and_never_a_nan() {
    use nhfork::stability::markdown::{short_number, step_label};
    assert_eq!(step_label(1.0 / 30.0), "1/30");
    assert_eq!(step_label(1.0 / 3840.0), "1/3840");
    assert_eq!(step_label(1.0), "1");
    assert_eq!(step_label(2.0), "2");
    assert_eq!(step_label(0.3), "0.3");
    assert_eq!(short_number(1.0 / 30.0), "0.03333");
    assert_eq!(short_number(175.03), "175");
    assert_eq!(short_number(5e-8), "5.00e-8");
    assert_eq!(short_number(0.0), "0");
    assert_eq!(short_number(f64::NAN), "–");
    assert_eq!(short_number(f64::INFINITY), "–");
}
