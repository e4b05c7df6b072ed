//! comparisons/results/{paper,box}-sweep.csv stay what the sweeps compute: the sweeps of
//! `nhfork results` are run again (and the roller racer's, roller-racer-sweep.csv), one run
//! per point (the timings are left out: they are the machine's), and every other field of
//! every point is compared with the committed row, numbers to 1e-9 of their size. The fitted
//! orders follow from those points.

use std::time::Duration;

use nhfork::methods::MethodName;
use nhfork::sweep::{SweepConfig, SweepPlan, run_sweep};

use super::{comparisons, csv_text};
use crate::common::same_field as same;
use crate::stability::csv_fields;

/// Columns that time a point, which no rerun repeats.
const TIMINGS: [&str; 3] = ["wall_min_s", "repeats", "steps_per_s"];

/// The differences between the sweep of `file` (with `methods`, None for the file's own) and
/// the committed `committed`.
fn differences(file: &str, methods: Option<&str>, committed: &str) -> Vec<String> {
    let config = SweepConfig {
        methods: methods.map(|m| m.split(',').map(|n| MethodName::find(n).unwrap()).collect()),
        min_time: Duration::ZERO,
        ..SweepConfig::default()
    };
    let plan = SweepPlan::new(&comparisons(file), &config).unwrap_or_else(|e| panic!("{e}"));
    let fresh = csv_text(&run_sweep(&plan, &|_, _, _| {}));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons/results")
        .join(committed);
    let old = std::fs::read_to_string(path).expect(committed);
    let (mut new_lines, mut old_lines) = (fresh.lines(), old.lines());
    let header = old_lines.next().expect("a header");
    assert_eq!(
        new_lines.next(),
        Some(header),
        "{committed}: the columns changed"
    );
    let names = csv_fields(header);
    let mut out = Vec::new();
    let (new_rows, old_rows): (Vec<_>, Vec<_>) = (new_lines.collect(), old_lines.collect());
    if new_rows.len() != old_rows.len() {
        out.push(format!(
            "{} rows now, {} committed",
            new_rows.len(),
            old_rows.len()
        ));
    }
    for (a, b) in new_rows.iter().zip(&old_rows) {
        let (fa, fb) = (csv_fields(a), csv_fields(b));
        for ((name, x), y) in names.iter().zip(&fa).zip(&fb) {
            if !TIMINGS.contains(&name.as_str()) && !same(x, y) {
                out.push(format!(
                    "{} {} {}: {x} now, {y} committed",
                    fa[1], fa[3], name
                ));
            }
        }
    }
    out
}

#[test]
fn the_committed_paper_sweep_is_what_the_sweep_computes() {
    let d = differences("paper.toml", None, "paper-sweep.csv");
    assert!(
        d.is_empty(),
        "run `nhfork results` and commit:\n{}",
        d.join("\n")
    );
}

#[test]
fn the_committed_walls_sweep_is_what_the_sweep_computes() {
    // The methods `nhfork results` gives the walls' sweep.
    let d = differences("box.toml", Some(nhfork::cli::WALLS_SWEEP), "box-sweep.csv");
    assert!(
        d.is_empty(),
        "run `nhfork results` and commit:\n{}",
        d.join("\n")
    );
}

#[test]
fn the_committed_roller_racer_sweep_is_what_the_sweep_computes() {
    let d = differences("roller-racer.toml", None, "roller-racer-sweep.csv");
    assert!(
        d.is_empty(),
        "run `nhfork sweep comparisons/roller-racer.toml --svg comparisons/results/ --csv \
         comparisons/results/roller-racer-sweep.csv` and commit:\n{}",
        d.join("\n")
    );
}
