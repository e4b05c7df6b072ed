//! The bench as a record: its scaling table as CSV (one row per method and world size) and as
//! markdown, with where and when the numbers were measured.

use std::fmt::Write as _;

use super::{BenchReport, Row, Stats};

/// The CSV's columns. Bare rows are `bare-f64` and `bare-f32`, their ratios 1.
/// `bytes_per_fork` is the world's live heap per fork after its warm-up (the median over
/// rounds), empty where the heap is not counted ([`super::memory`]).
pub const CSV_HEADER: &str =
    "method,n_forks,ns_per_fork_step,ratio_to_bare,ratio_q1,ratio_q3,bytes_per_fork";

/// Where and when: the date (UTC), the commit and the versions of the crates measured.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Provenance {
    /// YYYY-MM-DD, UTC.
    pub date: String,
    /// `git rev-parse HEAD` in the working directory, or "unknown".
    pub commit: String,
    /// (crate, version) of nhfork and the rapier it measures.
    pub versions: Vec<(&'static str, &'static str)>,
}

impl Provenance {
    /// Now, here.
    pub fn detect() -> Self {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let commit = std::process::Command::new("git")
            .args(["rev-parse", "HEAD"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map_or_else(|| "unknown".to_string(), |s| s.trim().to_string());
        Self {
            date: civil_date(secs / 86_400),
            commit,
            versions: vec![
                ("nhfork", env!("CARGO_PKG_VERSION")),
                ("rapier2d", rapier2d::VERSION),
                ("rapier2d-f64", rapier2d_f64::VERSION),
            ],
        }
    }
}

/// The date `days` after 1970-01-01 (Howard Hinnant's days-to-civil algorithm).
pub fn civil_date(days: u64) -> String {
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

/// A row's ratio to the bare world at one world size: its own, or exactly 1 for a bare row.
fn ratio_of(row: &Row, ratio: Option<Stats>) -> Option<(f64, f64, f64)> {
    if row.scheme.is_none() && !row.floor {
        return Some((1.0, 1.0, 1.0));
    }
    ratio.map(|s| (s.median, s.q1, s.q3))
}

/// The CSV: [`CSV_HEADER`], then a row per method and world size of the scaling table.
/// A cell the bench could not measure (a method that failed) is empty.
pub fn csv(report: &BenchReport) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for row in &report.rows {
        for s in &row.scaling {
            let ns = s.ns_per_fork_step.map(|x| x.median);
            let ratio = ratio_of(row, s.ratio);
            let field = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{}",
                row.name,
                s.count,
                field(ns),
                field(ratio.map(|r| r.0)),
                field(ratio.map(|r| r.1)),
                field(ratio.map(|r| r.2)),
                field(s.bytes_per_fork.map(|b| b.median)),
            );
        }
    }
    out
}

/// The markdown: where and when, then the ratio table (median, with the quartiles beside it),
/// the nanoseconds per fork-step and the heap bytes per fork, one column per world size.
pub fn markdown(report: &BenchReport, provenance: &Provenance) -> String {
    let mut out = String::new();
    let versions: Vec<String> = provenance
        .versions
        .iter()
        .map(|(c, v)| format!("{c} {v}"))
        .collect();
    let _ = writeln!(out, "# nhfork bench, {}\n", provenance.date);
    let _ = writeln!(
        out,
        "Machine: {} ({} threads; rapier runs single-threaded). Commit {}; {}. Scenario {}, \
         dt = {}. Ratios are medians over rounds of each round's ratio to the bare world of the \
         same precision, with the quartiles in brackets.\n",
        report.machine.cpu,
        report.machine.threads,
        provenance.commit,
        versions.join(", "),
        report.scenario,
        report.dt
    );
    let counts: Vec<usize> = report
        .rows
        .first()
        .map(|r| r.scaling.iter().map(|s| s.count).collect())
        .unwrap_or_default();
    let ratio = |row: &Row, s: &super::Scaling| match ratio_of(row, s.ratio) {
        Some((m, q1, q3)) => format!("{m:.2} [{q1:.2}, {q3:.2}]"),
        None => "-".to_string(),
    };
    let ns = |_: &Row, s: &super::Scaling| {
        s.ns_per_fork_step
            .map_or("-".to_string(), |x| format!("{:.0}", x.median))
    };
    table(&mut out, "× bare", &counts, report, ratio);
    out.push('\n');
    table(&mut out, "ns per fork-step", &counts, report, ns);
    let heap = |_: &Row, s: &super::Scaling| {
        s.bytes_per_fork
            .map_or("-".to_string(), |b| format!("{:.0}", b.median))
    };
    out.push('\n');
    table(&mut out, "heap bytes per fork", &counts, report, heap);
    out
}

/// One markdown table: a row per method, a column per world size, cells by `cell`.
fn table(
    out: &mut String,
    title: &str,
    counts: &[usize],
    report: &BenchReport,
    cell: impl Fn(&Row, &super::Scaling) -> String,
) {
    let head: Vec<String> = counts.iter().map(|n| format!("N = {n}")).collect();
    let _ = writeln!(out, "| {title} | {} |", head.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(counts.len()));
    for row in &report.rows {
        let cells: Vec<String> = row.scaling.iter().map(|s| cell(row, s)).collect();
        let _ = writeln!(out, "| {} | {} |", row.name, cells.join(" | "));
    }
}
