//! The bench's scaling table as CSV: one row per method and world size.

use std::fmt::Write as _;

use super::{BenchReport, Row, Stats};
use crate::record::OutputFile;

/// The columns of a record from before `work_over_floor` (issue 21), which the README's
/// table still renders.
pub const CSV_HEADER_BEFORE_WORK: &str =
    "method,n_forks,ns_per_fork_step,ratio_to_bare,ratio_q1,ratio_q3,bytes_per_fork";

/// The CSV's columns. Bare rows are `bare-f64` and `bare-f32`, their ratios 1.
/// `bytes_per_fork` is the world's peak resident set per fork over the bare world's of the
/// same size (a bare row's: over the process without a world), measured in a child process
/// ([`super::resident`]); empty where it was not measured. `work_over_floor` is a plugin
/// method's (method − floor) / bare, the median over rounds ([`super::Scaling::work_over_floor`]);
/// empty for the other rows.
pub const CSV_HEADER: &str = "method,n_forks,ns_per_fork_step,ratio_to_bare,ratio_q1,ratio_q3,\
                              bytes_per_fork,work_over_floor";

/// A row's ratio to the bare world at one world size: its own, or exactly 1 for a bare row.
pub(super) fn ratio_of(row: &Row, ratio: Option<Stats>) -> Option<(f64, f64, f64)> {
    if row.scheme.is_none() && !row.floor {
        return Some((1.0, 1.0, 1.0));
    }
    ratio.map(|s| (s.median, s.q1, s.q3))
}

/// The CSV: [`CSV_HEADER`], then a row per method and world size of the scaling table.
/// A cell the bench could not measure (a method that failed) is empty.
pub fn render(report: &BenchReport) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for row in &report.rows {
        for s in &row.scaling {
            let ns = s.ns_per_fork_step.map(|x| x.median);
            let ratio = ratio_of(row, s.ratio);
            let field = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{}",
                row.name,
                s.count,
                field(ns),
                field(ratio.map(|r| r.0)),
                field(ratio.map(|r| r.1)),
                field(ratio.map(|r| r.2)),
                field(s.resident_per_fork),
                field(s.work_over_floor.map(|w| w.median)),
            );
        }
    }
    out
}

/// Writes the CSV to `out` (whole or absent).
pub fn write_csv(out: OutputFile, report: &BenchReport) -> Result<(), String> {
    out.write_text(&render(report))
}
