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
