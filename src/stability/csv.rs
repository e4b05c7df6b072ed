//! The map as CSV: one row per cell, numbers in shortest round-trip f64, an empty field where a
//! number does not apply (never NaN).

use std::fmt::Write;

use super::StabilityReport;
use crate::record::csv::number;

/// The header line.
pub const HEADER: &str = "scenario,method,precision,dt,verdict,ok,t,error,constraint_violation,\
                          energy_drift,exceeded_t,exceeded,steps,reached,sample_every,reason";

/// A number, or an empty field if it is absent or not finite.
fn num(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite()).map(number).unwrap_or_default()
}

/// A text field, quoted when it holds a comma, a quote or a line break.
fn text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The whole CSV.
///
/// Columns: `verdict` is `passed`, `meet`, `rest`, `diverged`, `rank`, `integrator` or
/// `exceeded`; `ok` is true for a pass and for the reference's own meeting of the masses or
/// resting contact; `t` the time the verdict refers to (empty for a pass); `error` the max position error against the reference;
/// `constraint_violation` and `energy_drift` their max over the samples; `exceeded_t` and
/// `exceeded` the first sample at which a limit was passed and what passed it (whatever the
/// verdict); `reached` the last sample time reached; `reason` the verdict in words.
pub fn render(report: &StabilityReport) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{HEADER}");
    for (scene, row, cell) in report.cells() {
        let exceeded: Vec<&str> = cell
            .first_exceeded
            .iter()
            .flat_map(|e| e.crossed.iter().map(|(q, _, _)| q.name()))
            .collect();
        let fields = [
            text(&scene.name),
            text(row.method.name),
            row.precision.label().to_string(),
            num(Some(cell.dt)),
            cell.outcome.tag().to_string(),
            cell.outcome.ok().to_string(),
            num(cell.outcome.time()),
            num(cell.max_position_error),
            num(Some(cell.max_constraint_violation)),
            num(Some(cell.max_energy_drift)),
            num(cell.first_exceeded.as_ref().map(|e| e.t)),
            text(&exceeded.join(";")),
            cell.steps.to_string(),
            num(Some(cell.reached)),
            num(Some(scene.sample_every)),
            text(&cell.reason()),
        ];
        let _ = writeln!(out, "{}", fields.join(","));
    }
    out
}
