//! The charts of a sweep, as SVG drawn with plotters:
//!
//! - [`ChartKind::WorkPrecision`]: wall time of a run (y, log) against its error (x, log), one
//!   curve per method, `chaplygin` over its tolerances included;
//! - [`ChartKind::Convergence`]: error against dt (log–log), one curve per fixed-step method,
//!   its fitted order p in the legend;
//! - [`ChartKind::Energy`]: max relative energy drift against dt (log–log).
//!
//! The error metric and its reference are named on the axis. A failed point is a gap in its
//! curve, named in the legend; where its dt is on the x axis, also a cross above the plot (see
//! [`plot`]).
//!
//! No font is loaded: plotters is built without its font features, and the SVG holds `<text>`
//! elements in the generic `sans-serif` family, which the viewer draws. Text extents are
//! plotters' estimate, which only matters for the placement of tick labels.

pub mod plot;
mod style;

pub use style::{FONT, method_rgb, method_svg_color, triangle_marker};

use crate::record::OutputFile;
use crate::sweep::{Outcome, Precision, SweepPoint, SweepReport, table};
use plot::{Curve, Dot, Mark, Spec};

/// One of the three charts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChartKind {
    /// Time against error.
    WorkPrecision,
    /// Error against dt.
    Convergence,
    /// Energy drift against dt.
    Energy,
}

impl ChartKind {
    /// All three, in the order they are written.
    pub const ALL: [ChartKind; 3] = [Self::WorkPrecision, Self::Convergence, Self::Energy];

    /// The end of its file name: `work-precision`, `convergence`, `energy`.
    pub fn suffix(&self) -> &'static str {
        match self {
            Self::WorkPrecision => "work-precision",
            Self::Convergence => "convergence",
            Self::Energy => "energy",
        }
    }
}

/// The SVG text of a chart of `report`.
pub fn draw(kind: ChartKind, report: &SweepReport) -> Result<String, String> {
    plot::render(&spec(kind, report))
}

/// Writes SVG text to `out` (whole or absent).
pub fn write_svg(out: OutputFile, svg: &str) -> Result<(), String> {
    std::fs::write(out.partial_path(), svg)
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    out.commit()
}

/// The error axis' name: the metric and its reference.
fn error_desc(report: &SweepReport) -> String {
    let main = report
        .points
        .iter()
        .find(|p| matches!(p.precision, Precision::Dt(_)))
        .or(report.points.first())
        .map_or("the reference", |p| p.reference.as_str());
    format!("max position error over samples (L∞), vs {main}")
}

/// Notes for references other than the one on the axis.
fn reference_notes(report: &SweepReport, kind: ChartKind) -> Vec<String> {
    let axis = error_desc(report);
    let mut notes = vec![format!(
        "samples every {} s; scenario {}",
        table::dt_text(report.sample_every),
        report.scenario
    )];
    for p in &report.points {
        let note = format!("{} points: error vs {}", p.method.name, p.reference);
        let shown = kind == ChartKind::WorkPrecision || p.method.fixed_step;
        if shown && !axis.ends_with(&p.reference) && !notes.contains(&note) {
            notes.push(note);
        }
    }
    notes
}

/// Where a point sits in words: `dt = 1/30` or `tol = 1e-6`.
fn at(p: &SweepPoint) -> String {
    match p.precision {
        Precision::Dt(dt) => format!("dt = {}", table::dt_text(dt)),
        Precision::Tolerance(t) => format!("tol = {t:.0e}"),
    }
}

/// The failures of a method's points; `x_is_dt` puts them at their dt.
fn marks<'a>(points: impl Iterator<Item = &'a SweepPoint>, x_is_dt: bool) -> Vec<Mark> {
    points
        .filter_map(|p| {
            let f = p.failure()?;
            let x = match p.precision {
                Precision::Dt(dt) if x_is_dt => Some(dt),
                _ => None,
            };
            Some(Mark {
                x,
                label: f.label(),
                at: at(p),
            })
        })
        .collect()
}

fn spec(kind: ChartKind, report: &SweepReport) -> Spec {
    let by_dt = kind != ChartKind::WorkPrecision;
    let curves = report
        .methods
        .iter()
        .filter(|m| !by_dt || m.fixed_step)
        .map(|m| Curve {
            method: m.name.to_string(),
            legend: legend(kind, report, m),
            points: report
                .points_of(m.name)
                .map(|p| dot(kind, report, p))
                .collect(),
            failures: marks(report.points_of(m.name), by_dt),
        })
        .collect();
    let mut notes = reference_notes(report, kind);
    let (title, x_desc, y_desc) = match kind {
        ChartKind::WorkPrecision => (
            format!("{}: work against precision", report.scenario),
            error_desc(report),
            "wall time of a run (s), min over repeats after a warm-up".to_string(),
        ),
        ChartKind::Convergence => {
            notes.push(order_note(report));
            (
                format!("{}: convergence in dt", report.scenario),
                "dt (s)".to_string(),
                error_desc(report),
            )
        }
        ChartKind::Energy => (
            format!("{}: energy drift against dt", report.scenario),
            "dt (s)".to_string(),
            "max relative energy drift |E − E0| / |E0| over samples".to_string(),
        ),
    };
    Spec {
        title,
        x_desc,
        y_desc,
        curves,
        notes,
    }
}

/// A measured point's dot on the chart of `kind`; None for a failed point (a mark instead).
fn dot(kind: ChartKind, report: &SweepReport, p: &SweepPoint) -> Option<Dot> {
    let measured = match &p.outcome {
        Outcome::Measured(v) => v,
        Outcome::Failed(_) => return None,
    };
    let (x, y) = match kind {
        ChartKind::WorkPrecision => (measured.max_position_error, measured.wall.as_secs_f64()),
        ChartKind::Convergence => (p.precision.value(), measured.max_position_error),
        ChartKind::Energy => (p.precision.value(), measured.max_energy_drift),
    };
    // On the convergence chart, the points left out of the order fit are open.
    let hollow =
        kind == ChartKind::Convergence && !crate::sweep::order::in_range(p, report.length_scale);
    Some(Dot { x, y, hollow })
}

/// A method's legend: with its fitted order on the convergence chart.
fn legend(kind: ChartKind, report: &SweepReport, m: &crate::methods::MethodInfo) -> String {
    match kind {
        ChartKind::Convergence => match report.order_of(m.name) {
            Some(p) => format!("{}   p = {p:.2}", m.name),
            None => format!("{}   p: n/a", m.name),
        },
        _ if !m.fixed_step => {
            format!("{} (over rtol = atol)", m.name)
        }
        _ => m.name.to_string(),
    }
}

/// How the convergence chart's orders are fitted.
fn order_note(report: &SweepReport) -> String {
    format!(
        "p: least-squares slope of log error vs log dt over the points with \
         {:.0} max(ε √N, τ) L < error < {} L (ε: the method's float, N: steps, τ: the \
         reference's tolerance, L = {:.3} m); \
         n/a: fewer than {} such points; open markers: points left out",
        crate::sweep::order::ROUND_OFF_FACTOR,
        crate::sweep::order::LARGE_ERROR,
        report.length_scale,
        crate::sweep::order::MIN_POINTS
    )
}
