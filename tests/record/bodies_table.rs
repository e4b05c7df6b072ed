//! The bodies' summary table: its system line and its columns, the joint gap among them.

use nhfork::record::table;
use nhfork::run::run_scenario;

use crate::common::comparison;

#[test]
fn the_bodies_table_has_a_joint_gap_column_from_the_metrics() {
    let mut s = comparison("train.toml");
    s.duration = 0.2;
    let run = run_scenario(&s);
    let metrics = run.metrics();
    let out = table::summary(&run, &metrics);
    let line = "system bodies: 4 bodies (0 fixed), 4 knife edges, 3 revolutes, 1 springs, 0 walls";
    assert!(out.contains(line), "{out}");
    let header = out.lines().find(|l| l.contains("pos err")).unwrap();
    let heads: Vec<&str> = header
        .split("  ")
        .map(str::trim)
        .filter(|h| !h.is_empty())
        .collect();
    assert_eq!(
        heads,
        [
            "method",
            "steps",
            "wall ms",
            "pos err",
            "constraint",
            "joint gap",
            "energy",
            "verdict"
        ]
    );
    for (r, m) in run.runs.iter().zip(&metrics) {
        let row = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(r.method.name))
            .unwrap();
        let cells: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(cells.len(), 8, "{row}");
        let gap = m.max_joint_gap.unwrap();
        assert_eq!(cells[5], format!("{gap:.2e}"), "{row}");
        assert_eq!(
            cells[4],
            format!("{:.2e}", m.max_constraint_violation),
            "{row}"
        );
    }
    let geometric = metrics[run
        .runs
        .iter()
        .position(|r| r.method.name == "rapier-geometric-f64")
        .unwrap()]
    .max_joint_gap
    .unwrap();
    assert!(geometric < 1e-12, "{geometric:e}");
}

#[test]
fn a_horizon_shows_in_the_position_error_cell_and_the_whole_run_in_a_note() {
    // The pileup's motor is checked up to 0.5 s; over 1 s its error has grown past that.
    let mut s = comparison("pileup.toml").with_methods(vec!["rapier-motor-f64"]);
    s.duration = 1.0;
    let run = run_scenario(&s);
    let metrics = run.metrics();
    let out = table::summary(&run, &metrics);
    let m = &metrics[0];
    let horizon = m.horizon_position_error.unwrap();
    let (until, up_to, whole) = (
        horizon.until,
        horizon.max.unwrap(),
        m.max_position_error.unwrap(),
    );
    assert!(up_to < whole, "{up_to:e} {whole:e}");
    let row = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some("rapier-motor-f64"))
        .unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells[3], format!("{up_to:.2e}(t≤{until}s)"), "{row}");
    let note = format!(
        "rapier-motor-f64: pos err up to t = {until} s only (its tolerance's horizon); over the \
         whole run {whole:.2e}"
    );
    assert!(out.contains(&note), "{out}");
}

#[test]
fn a_skidding_blades_slip_shows_in_a_note_not_in_the_constraint_cell() {
    // The skate launched across its blade (F = 0.5) skids for the whole second.
    let text = crate::reference::bodies_skid::Skate {
        mass: 2.0,
        inertia: 0.3,
        velocity: [1.0, 0.81],
        limit: 0.5,
        duration: 1.0,
        ..Default::default()
    }
    .text();
    let s = crate::common::scenario(&text).with_methods(vec!["chaplygin", "rapier-geometric-f64"]);
    let run = run_scenario(&s);
    let metrics = run.metrics();
    let out = table::summary(&run, &metrics);
    for (r, m) in run.runs.iter().zip(&metrics) {
        let slip = m.max_slip.unwrap();
        // The slip at t = 0, the file's 0.81 m/s, for both.
        assert_eq!(slip, 0.81, "{}", r.method.name);
        let note = format!(
            "{}: a skidding blade slipped at up to {slip:.2e} m/s (its limit lets it; not in \
             `constraint`)",
            r.method.name
        );
        assert!(out.contains(&note), "{out}");
        let row = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(r.method.name))
            .unwrap();
        assert_eq!(row.split_whitespace().nth(4), Some("0.00e0"), "{row}");
    }
    // A scene whose blades hold has no such note.
    let mut plain = comparison("train.toml");
    plain.duration = 0.2;
    let run = run_scenario(&plain);
    assert!(!table::summary(&run, &run.metrics()).contains("skidding"));
}
