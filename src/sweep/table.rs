//! The printed summary of a sweep: per method, its fitted order and one row per point.

use std::fmt::Write as _;

use super::{Outcome, Precision, SweepReport, order};

/// A step as a fraction of 1/30 s where it is one (`1/30·2^-3`), else in seconds.
pub fn dt_text(dt: f64) -> String {
    let k = (1.0 / 30.0 / dt).log2();
    if k >= 0.0 && (k - k.round()).abs() < 1e-9 {
        match k.round() as i64 {
            0 => "1/30".to_string(),
            k => format!("1/30·2^-{k}"),
        }
    } else {
        format!("{dt:.3e}")
    }
}

/// The fitted order as text: `p = 1.98 (5 points)` or `p: too few points in range`.
pub fn order_text(report: &SweepReport, method: &str) -> Option<String> {
    let fit = report.orders.iter().find(|o| o.method == method)?;
    Some(match fit.order {
        Some(p) => format!("p = {p:.2} ({} points)", fit.dts.len()),
        None => format!(
            "p: too few points in the asymptotic range ({})",
            fit.dts.len()
        ),
    })
}

/// The table: a block per method.
pub fn render(report: &SweepReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "sweep of {}: error = max position error over samples (L∞), samples every {:.6} s",
        report.scenario, report.sample_every
    );
    for reference in report.references() {
        let _ = writeln!(out, "reference: {reference}");
    }
    let _ = writeln!(
        out,
        "fitted order p: least-squares slope of log error vs log dt over the points marked \
         `fitted`: {} max(ε √N, τ) L < error < {} L (ε of the method's float, N steps, τ the \
         reference's tolerance, 0 for the closed form, L = {:.3} m)",
        order::ROUND_OFF_FACTOR,
        order::LARGE_ERROR,
        report.length_scale
    );
    for method in &report.methods {
        let _ = writeln!(out);
        match order_text(report, method.name) {
            Some(order) => {
                let _ = writeln!(out, "{}  fitted order {order}", method.name);
            }
            None => {
                let _ = writeln!(out, "{}", method.name);
            }
        }
        let _ = writeln!(
            out,
            "  {:<14} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>6} {:>10}  status",
            "dt/tolerance",
            "steps",
            "error",
            "final err",
            "constraint",
            "energy",
            "wall min",
            "runs",
            "steps/s"
        );
        for p in report.points_of(method.name) {
            let precision = match p.precision {
                Precision::Dt(dt) => dt_text(dt),
                Precision::Tolerance(t) => format!("tol {t:.0e}"),
            };
            let _ = match &p.outcome {
                Outcome::Measured(m) => writeln!(
                    out,
                    "  {:<14} {:>8} {:>10.3e} {:>10.3e} {:>10.3e} {:>10.3e} {:>9.3e}s {:>6} {:>10.3e}  ok{}",
                    precision,
                    p.steps,
                    m.max_position_error,
                    m.final_position_error,
                    m.max_constraint_violation,
                    m.max_energy_drift,
                    m.wall.as_secs_f64(),
                    m.repeats,
                    m.steps_per_second,
                    if order::in_range(p, report.length_scale) {
                        ", fitted"
                    } else {
                        ""
                    }
                ),
                Outcome::Failed(f) => writeln!(
                    out,
                    "  {:<14} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>6} {:>10}  FAILED: {}",
                    precision, p.steps, "-", "-", "-", "-", "-", "-", "-", f.reason
                ),
            };
        }
    }
    out
}
