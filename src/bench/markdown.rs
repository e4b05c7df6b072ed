//! The bench's tables as markdown, with where and when the numbers were measured.

use std::fmt::Write as _;

use super::csv::{CSV_HEADER, CSV_HEADER_BEFORE_WORK, ratio_of};
use super::record::Provenance;
use super::{BenchReport, Row};
use crate::record::OutputFile;

/// The markdown: where and when, then one column per world size of the ratio table (median,
/// with the quartiles beside it), the nanoseconds per fork-step, the heap and the peak
/// resident bytes per fork; then the flatness verdicts and, with `parallel`, the speedups.
pub fn render(report: &BenchReport, provenance: &Provenance) -> String {
    let mut out = String::new();
    let versions: Vec<String> = provenance
        .versions
        .iter()
        .map(|(c, v)| format!("{c} {v}"))
        .collect();
    let _ = writeln!(out, "# nhfork bench, {}\n", provenance.date);
    let _ = writeln!(
        out,
        "Machine: {} ({} threads; {}). Commit {}; {}. Scenario {}, \
         dt = {}. Ratios are medians over rounds of each round's ratio to the bare world of the \
         same precision, with the quartiles in brackets.\n",
        report.machine.cpu,
        report.machine.threads,
        super::threading(),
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
    let ratio = |row: &Row, s: &super::Scaling| ratio_cell(ratio_of(row, s.ratio));
    let ns = |_: &Row, s: &super::Scaling| {
        s.ns_per_fork_step
            .map_or("-".to_string(), |x| format!("{:.0}", x.median))
    };
    table(&mut out, "× bare", &counts, report, ratio);
    out.push('\n');
    work_over_floor(&mut out, &counts, report);
    out.push('\n');
    table(&mut out, "ns per fork-step", &counts, report, ns);
    let heap = |_: &Row, s: &super::Scaling| {
        s.bytes_per_fork
            .map_or("-".to_string(), |b| format!("{:.0}", b.median))
    };
    out.push('\n');
    table(&mut out, "heap bytes per fork", &counts, report, heap);
    let resident = |_: &Row, s: &super::Scaling| {
        s.resident_per_fork
            .map_or("-".to_string(), |b| format!("{b:.0}"))
    };
    out.push('\n');
    table(
        &mut out,
        "peak resident bytes per fork, over bare",
        &counts,
        report,
        resident,
    );
    out.push('\n');
    flatness(&mut out, report);
    speedup(&mut out, report);
    out
}

/// With the `parallel` feature: each row's one-thread time over its all-threads time.
fn speedup(out: &mut String, report: &BenchReport) {
    let Some(first) = report.rows.iter().find(|r| !r.speedup.is_empty()) else {
        return;
    };
    let heads: Vec<String> = first
        .speedup
        .iter()
        .map(|(n, _)| format!("N = {n}"))
        .collect();
    let title = format!(
        "speedup on {} threads (one thread's time / all threads')",
        report.machine.threads
    );
    out.push('\n');
    let rows = report.rows.iter().map(|row| {
        let cells = row.speedup.iter();
        let cells = cells.map(|(_, s)| ratio_cell(s.map(|s| (s.median, s.q1, s.q3))));
        (row.name.clone(), cells.collect())
    });
    write_table(out, &title, &heads, rows);
}

/// The plugin's rows' work over the floor, (method − floor) / bare per round, and each row's
/// largest median from [`super::FLAT_FROM`] forks up against its goal.
fn work_over_floor(out: &mut String, counts: &[usize], report: &BenchReport) {
    let plugin = |r: &&Row| r.scaling.iter().any(|s| s.work_over_floor.is_some());
    let rows: Vec<&Row> = report.rows.iter().filter(plugin).collect();
    let heads: Vec<String> = counts.iter().map(|n| format!("N = {n}")).collect();
    let cells = rows.iter().map(|row| {
        let cell =
            |s: &super::Scaling| ratio_cell(s.work_over_floor.map(|w| (w.median, w.q1, w.q3)));
        (row.name.clone(), row.scaling.iter().map(cell).collect())
    });
    write_table(out, "work over the floor, in bare steps", &heads, cells);
    let _ = writeln!(
        out,
        "\n| work over the floor from N = {} | largest median | goal | verdict |\n|---|---|---|---|",
        super::FLAT_FROM
    );
    for row in rows {
        let Some(goal) = row.scheme.and_then(super::work_over_floor_goal) else {
            continue;
        };
        let from = row.scaling.iter().filter(|s| s.count >= super::FLAT_FROM);
        let largest = from
            .map(|s| s.work_over_floor.map(|w| (w.median, s.count)))
            .collect::<Option<Vec<_>>>()
            .and_then(|v| v.into_iter().max_by(|a, b| a.0.total_cmp(&b.0)));
        let (cell, verdict) = match largest {
            Some((w, n)) if w <= goal => (format!("{w:.2} at N = {n}"), "met"),
            Some((w, n)) => (format!("{w:.2} at N = {n}"), "not met"),
            None => ("-".to_string(), "not measured from N = 100 at every size"),
        };
        let _ = writeln!(out, "| {} | {cell} | ≤ {goal} | {verdict} |", row.name);
    }
}

/// Each row's spread of per-fork cost from [`super::FLAT_FROM`] forks up, with its verdict.
fn flatness(out: &mut String, report: &BenchReport) {
    let _ = writeln!(
        out,
        "| flat from N = {} (largest / smallest median; bare rows: ns per fork-step) | spread | \
         smallest | largest | verdict |",
        super::FLAT_FROM
    );
    let _ = writeln!(out, "|---|---|---|---|---|");
    for row in &report.rows {
        let Some(s) = row.spread_from(super::FLAT_FROM) else {
            continue;
        };
        let verdict = if s.is_flat() {
            format!("flat (≤ {})", super::FLAT_WITHIN)
        } else {
            format!("not flat (> {})", super::FLAT_WITHIN)
        };
        let _ = writeln!(
            out,
            "| {} | {:.2} | {:.2} at N = {} | {:.2} at N = {} | {verdict} |",
            row.name,
            s.factor(),
            s.low.1,
            s.low.0,
            s.high.1,
            s.high.0
        );
    }
}

/// One markdown table: a row per method, a column per world size, cells by `cell`.
fn table(
    out: &mut String,
    title: &str,
    counts: &[usize],
    report: &BenchReport,
    cell: impl Fn(&Row, &super::Scaling) -> String,
) {
    let heads: Vec<String> = counts.iter().map(|n| format!("N = {n}")).collect();
    let rows = report.rows.iter().map(|row| {
        let cells = row.scaling.iter().map(|s| cell(row, s)).collect();
        (row.name.clone(), cells)
    });
    write_table(out, title, &heads, rows);
}

/// A markdown table of `title` and the column `heads`, a line per (name, cells).
fn write_table(
    out: &mut String,
    title: &str,
    heads: &[String],
    rows: impl Iterator<Item = (String, Vec<String>)>,
) {
    let _ = writeln!(out, "| {title} | {} |", heads.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(heads.len()));
    for (name, cells) in rows {
        let _ = writeln!(out, "| {name} | {} |", cells.join(" | "));
    }
}

/// A ratio's cell: the median with the quartiles in brackets, or "-".
fn ratio_cell(ratio: Option<(f64, f64, f64)>) -> String {
    ratio.map_or("-".to_string(), |(m, q1, q3)| {
        format!("{m:.2} [{q1:.2}, {q3:.2}]")
    })
}

/// The ratio table of a CSV that [`super::csv::render`] wrote, as [`render`] renders it (median, quartiles
/// in brackets; a row per method in the file's order, a column per world size): the README's
/// table, made from the committed file. An error names the line that does not parse.
pub fn ratio_table_from_csv(text: &str) -> Result<String, String> {
    let mut lines = text.lines();
    let header = lines.next();
    if header != Some(CSV_HEADER) && header != Some(CSV_HEADER_BEFORE_WORK) {
        return Err(format!("line 1: not the header `{CSV_HEADER}`"));
    }
    let mut counts: Vec<String> = Vec::new();
    let mut rows: Vec<(String, Vec<String>)> = Vec::new();
    for (k, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        let width = if header == Some(CSV_HEADER) { 8 } else { 7 };
        let ([method, n, _, median, q1, q3, _] | [method, n, _, median, q1, q3, _, _]) = fields[..]
        else {
            return Err(format!("line {}: not {width} fields: {line}", k + 2));
        };
        if fields.len() != width {
            return Err(format!("line {}: not {width} fields: {line}", k + 2));
        }
        let number = |s: &str| {
            s.parse::<f64>()
                .map_err(|e| format!("line {}: `{s}`: {e}", k + 2))
        };
        let cell = if median.is_empty() {
            ratio_cell(None)
        } else {
            ratio_cell(Some((number(median)?, number(q1)?, number(q3)?)))
        };
        if !counts.iter().any(|c| c == n) {
            counts.push(n.to_string());
        }
        match rows.iter_mut().find(|(name, _)| name == method) {
            Some((_, cells)) => cells.push(cell),
            None => rows.push((method.to_string(), vec![cell])),
        }
    }
    let heads: Vec<String> = counts.iter().map(|n| format!("N = {n}")).collect();
    let mut out = String::new();
    write_table(&mut out, "× bare", &heads, rows.into_iter());
    Ok(out)
}

/// Writes the markdown to `out` (whole or absent).
pub fn write_markdown(
    out: OutputFile,
    report: &BenchReport,
    provenance: &Provenance,
) -> Result<(), String> {
    out.write_text(&render(report, provenance))
}
