//! The yard's record: the costs, the two ratios against their goals, and the untimed pass's
//! residuals, gaps and penetration, as markdown (printed, and written by `--md`).

use std::fmt::Write as _;

use super::super::record::Provenance;
use super::{Failure, GOAL_VS_BARE, Variant, Watch, YardReport};
use crate::bench::Stats;
use crate::record::OutputFile;

/// A median with its quartiles.
fn cell(s: Option<Stats>, digits: usize) -> String {
    s.map_or("-".to_string(), |s| {
        format!("{:.d$} [{:.d$}, {:.d$}]", s.median, s.q1, s.q3, d = digits)
    })
}

/// The record: where and when, the yard, the table of variants and the verdicts.
pub fn render(report: &YardReport, provenance: &Provenance) -> String {
    let mut out = String::new();
    let c = &report.config;
    let versions: Vec<String> = (provenance.versions.iter())
        .map(|(c, v)| format!("{c} {v}"))
        .collect();
    let _ = writeln!(out, "# nhfork bench --yard, {}\n", provenance.date);
    let load = match report.load {
        Some(l) if l >= 1.0 => {
            format!("; load average {l:.2} at the start: the machine was shared")
        }
        Some(l) => format!("; load average {l:.2} at the start"),
        None => String::new(),
    };
    let _ = writeln!(
        out,
        "Machine: {} ({} threads; {}{load}). Commit {}; {}.\n",
        report.machine.cpu,
        report.machine.threads,
        super::super::threading(),
        provenance.commit,
        versions.join(", "),
    );
    let _ = writeln!(
        out,
        "A yard with four walls, {} vehicles (tractor and trailer on knife edges, rapier's \
         revolute between them) and {} boxes, dt = {:.6}, {} steps ({:.2} s) watched per \
         variant; {} timed rounds, each variant once per round in a rotating order, every run \
         the first {} steps ({:.2} s) from a fresh world{}. Times are medians over rounds with \
         the quartiles in brackets; ratios are medians of the per-round ratios. Wall time \
         {:.1} s.\n",
        c.vehicles(),
        c.boxes(),
        c.dt,
        c.steps,
        c.steps as f64 * c.dt,
        c.rounds,
        report.timed_steps,
        report.timed_steps as f64 * c.dt,
        if report.timed_steps < c.steps {
            ", the stretch every variant made before the first failure"
        } else {
            ""
        },
        report.wall.as_secs_f64(),
    );
    table(&mut out, report);
    let _ = writeln!(
        out,
        "The untimed pass, after every step of its run: the residual is |n · v| at each knife \
         edge's point, read from the bodies (for bare-f64, how fast its bodies slide sideways; \
         for the motors, how far rapier's solve leaves them from holding); the joint gap is \
         the distance between a hitch's anchors; the penetration is parry's depth of each pair \
         of colliders that rapier's narrow phase holds in contact, at the step's end.\n"
    );
    verdicts(&mut out, report);
    failures(&mut out, report);
    out
}

/// Nanoseconds as microseconds.
fn micro(s: Option<Stats>) -> Option<Stats> {
    s.map(|s| Stats {
        median: s.median / 1e3,
        min: s.min / 1e3,
        max: s.max / 1e3,
        q1: s.q1 / 1e3,
        q3: s.q3 / 1e3,
        ..s
    })
}

/// One row per variant: its cost and ratio to the bare world over the common stretch and over
/// its own run, and the untimed pass's figures.
fn table(out: &mut String, report: &YardReport) {
    let _ = writeln!(
        out,
        "| variant | µs per step, {} steps | × bare | µs per step, own run | × bare, own run | \
         max knife-edge residual (m/s) | max joint gap (m) | deepest penetration (m) | steps \
         watched |",
        report.timed_steps
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    for row in &report.rows {
        let ratio = report.ratio(row.variant, Variant::Bare);
        let whole = report.whole_ratio(row.variant, Variant::Bare);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} ({} steps) | {} | {} |",
            row.variant.name(),
            cell(micro(row.ns_per_step), 0),
            cell(ratio, 2),
            cell(micro(row.own_ns_per_step), 0),
            row.own_steps,
            cell(whole, 2),
            watch_cells(&row.watch).join(" | "),
        );
    }
    out.push('\n');
}

/// The untimed pass's cells of a row: the residual, the gap, the penetration and the steps.
pub fn watch_cells(w: &Watch) -> [String; 4] {
    [
        format!("{:.2e}", w.max_residual),
        format!("{:.2e}", w.max_joint_gap),
        format!("{:.2e}", w.max_penetration),
        w.steps.to_string(),
    ]
}

/// The record's line for a variant whose step failed.
pub fn failure_line(variant: Variant, f: &Failure) -> String {
    format!(
        "- {} failed in step {} (t = {:.4} s): {}.",
        variant.name(),
        f.step,
        f.time,
        f.error
    )
}

/// The two goals of the knife-edge world, for each of the plugin's variants: each ratio over
/// the common stretch and over the whole run (where both made every step), and whether its
/// median meets the goal.
fn verdicts(out: &mut String, report: &YardReport) {
    let plugin = Variant::ALL.into_iter().filter(|v| v.has_plugin());
    let goals = [
        (Variant::Bare, "≤", GOAL_VS_BARE),
        (Variant::Motor, "<", 1.0),
    ];
    for a in plugin {
        for (b, rel, bound) in goals {
            let judged = |r: Option<Stats>| match r {
                Some(r) => {
                    let met = if rel == "≤" {
                        r.median <= bound
                    } else {
                        r.median < bound
                    };
                    let verdict = if met { "met" } else { "not met" };
                    format!("{} ({verdict})", cell(Some(r), 3))
                }
                None => "not measured".to_string(),
            };
            let _ = writeln!(
                out,
                "- {} / {} (goal {rel} {bound}): {} over the {} common steps; {} over the \
                 whole run.",
                a.name(),
                b.name(),
                judged(report.ratio(a, b)),
                report.timed_steps,
                judged(report.whole_ratio(a, b)),
            );
        }
    }
    out.push('\n');
}

/// Each variant whose step failed: the step, the time and the error.
fn failures(out: &mut String, report: &YardReport) {
    for row in &report.rows {
        if let Some(f) = &row.failure {
            let _ = writeln!(out, "{}", failure_line(row.variant, f));
        }
    }
}

/// Writes the record to `out` (whole or absent).
pub fn write_markdown(
    out: OutputFile,
    report: &YardReport,
    provenance: &Provenance,
) -> Result<(), String> {
    out.write_text(&render(report, provenance))
}
