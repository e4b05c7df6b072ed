//! One log–log chart as SVG: curves with gaps, failure markers, and a legend panel on the
//! right.
//!
//! - A curve is a list of points in the sweep's order; a failed point is a gap (the line
//!   stops before it and starts again after it).
//! - A failure with a known x (a dt) is a cross in the method's colour in a strip above the
//!   plot, at that x, one row per method, the first of each run of like failures labelled.
//! - Every failure is also named in the legend, under its method, with the points it hit.
//! - Values at or below [`DISPLAY_FLOOR`] (an exact 0 among them) are drawn at the floor, and
//!   the legend says so.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{FONT, method_rgb, triangle_marker};

/// Pixels of the whole chart.
const WIDTH: u32 = 1150;
const HEIGHT: u32 = 680;
/// Pixels of the plot panel; the rest is the legend.
const PLOT_WIDTH: u32 = 760;
/// Height of one row of the failure strip: a line of labels over a line of crosses.
const STRIP_ROW: u32 = 34;
/// Characters per legend line before it wraps.
const LEGEND_CHARS: usize = 46;

/// The room left around the data on a log axis, as a factor.
const PAD: f64 = 1.6;

/// The smallest value drawn; below it, a value is drawn at it.
pub const DISPLAY_FLOOR: f64 = 1e-17;

/// A failed point, as drawn.
#[derive(Clone, Debug)]
pub struct Mark {
    /// Its x, where the chart's x is known for it (a dt).
    pub x: Option<f64>,
    /// What happened, e.g. `lost rank at t = 0.000`.
    pub label: String,
    /// Which point, e.g. `dt = 1/30`.
    pub at: String,
}

/// A measured point, as drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dot {
    /// Its x.
    pub x: f64,
    /// Its y.
    pub y: f64,
    /// Drawn as an open marker (e.g. left out of a fit) rather than a filled one.
    pub hollow: bool,
}

/// One method's curve.
#[derive(Clone, Debug)]
pub struct Curve {
    /// The method, for its colour and marker.
    pub method: String,
    /// Its legend text.
    pub legend: String,
    /// Its points in order; None for a failed point (a gap).
    pub points: Vec<Option<Dot>>,
    /// Its failures.
    pub failures: Vec<Mark>,
}

/// A whole chart.
#[derive(Clone, Debug)]
pub struct Spec {
    /// The title.
    pub title: String,
    /// The x axis' description.
    pub x_desc: String,
    /// The y axis' description.
    pub y_desc: String,
    /// The curves, in legend order.
    pub curves: Vec<Curve>,
    /// Lines of text under the legend.
    pub notes: Vec<String>,
}

fn err(e: impl std::fmt::Display) -> String {
    format!("chart: {e}")
}

/// A range that holds `values` (all positive) with a factor of [`PAD`] to spare on each side,
/// and at least one power of ten; a default when there are none.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi > 0.0) {
        return 1e-16..1.0;
    }
    let (mut lo, mut hi) = (lo / PAD, hi * PAD);
    // Widen to the nearest power of ten below, so that some tick is labelled.
    if hi.log10().floor() < lo.log10().ceil() {
        lo = 10f64.powf(lo.log10().floor());
        hi = hi.max(lo * 10.0);
    }
    lo..hi
}

/// Powers of ten in a range: the number of labels that puts a label on each and no light
/// ticks among the labelled ones.
fn decades(range: &std::ops::Range<f64>) -> usize {
    ((range.end / range.start).log10().floor() as usize).max(1) + 1
}

/// A power of ten as `10⁻⁶`; other ticks unlabelled.
fn tick(v: &f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() > 1e-6 {
        return String::new();
    }
    const SUPER: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let e = e.round() as i64;
    let digits: String = e
        .unsigned_abs()
        .to_string()
        .chars()
        .map(|c| SUPER[c.to_digit(10).unwrap_or(0) as usize])
        .collect();
    format!("10{}{digits}", if e < 0 { "⁻" } else { "" })
}

/// Splits text into lines of at most [`LEGEND_CHARS`] characters, at spaces.
fn wrap(text: &str) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("never empty");
        if !last.is_empty() && last.chars().count() + 1 + word.chars().count() > LEGEND_CHARS {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

fn color(method: &str) -> RGBColor {
    let (r, g, b) = method_rgb(method);
    RGBColor(r, g, b)
}

/// A method's marker at a pixel: a triangle (f32) or a circle, filled or open (white inside).
fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    method: &str,
    at: (i32, i32),
    hollow: bool,
) -> Result<(), String> {
    let c = color(method);
    let outline = c.stroke_width(2);
    if triangle_marker(method) {
        if hollow {
            area.draw(&TriangleMarker::new(at, 6, WHITE.filled()))
                .map_err(err)?;
            area.draw(&TriangleMarker::new(at, 6, outline)).map_err(err)
        } else {
            area.draw(&TriangleMarker::new(at, 6, c.filled()))
                .map_err(err)
        }
    } else if hollow {
        area.draw(&Circle::new(at, 4, WHITE.filled()))
            .map_err(err)?;
        area.draw(&Circle::new(at, 4, outline)).map_err(err)
    } else {
        area.draw(&Circle::new(at, 4, c.filled())).map_err(err)
    }
}

/// The runs of present points (the gaps split them).
fn segments(points: &[Option<Dot>]) -> Vec<Vec<Dot>> {
    points
        .split(|p| p.is_none())
        .filter(|s| !s.is_empty())
        .map(|s| s.iter().flatten().copied().collect())
        .collect()
}

/// The chart as SVG text.
pub fn render(spec: &Spec) -> Result<String, String> {
    let clamp = |d: &Dot| (d.x.max(DISPLAY_FLOOR), d.y.max(DISPLAY_FLOOR));
    let all = || spec.curves.iter().flat_map(|c| c.points.iter().flatten());
    let clamped = all().any(|d| d.x <= DISPLAY_FLOOR || d.y <= DISPLAY_FLOOR);
    let marks = |c: &Curve| c.failures.iter().filter_map(|m| m.x).collect::<Vec<_>>();
    let xs = all()
        .map(|d| clamp(d).0)
        .chain(spec.curves.iter().flat_map(marks));
    let x_range = log_range(xs);
    let y_range = log_range(all().map(|d| clamp(d).1));
    let strip_rows: Vec<&Curve> = spec
        .curves
        .iter()
        .filter(|c| c.failures.iter().any(|m| m.x.is_some()))
        .collect();
    let strip = STRIP_ROW * strip_rows.len() as u32;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        root.draw(&Text::new(
            spec.title.clone(),
            (20, 12),
            (FONT, 26)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Left, VPos::Top)),
        ))
        .map_err(err)?;
        let (plot, legend) = root.split_horizontally(PLOT_WIDTH);
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .margin_top(48 + strip)
            .x_label_area_size(60)
            .y_label_area_size(92)
            .build_cartesian_2d(x_range.clone().log_scale(), y_range.clone().log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(spec.x_desc.clone())
            .y_desc(spec.y_desc.clone())
            .x_labels(decades(&x_range))
            .y_labels(decades(&y_range))
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FONT, 17))
            .axis_desc_style((FONT, 18))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(242, 242, 242))
            .draw()
            .map_err(err)?;
        for curve in &spec.curves {
            let style = color(&curve.method).stroke_width(2);
            for segment in segments(&curve.points) {
                let pts: Vec<(f64, f64)> = segment.iter().map(clamp).collect();
                chart
                    .draw_series(LineSeries::new(pts.clone(), style))
                    .map_err(err)?;
                for (p, dot) in pts.iter().zip(&segment) {
                    marker(&root, &curve.method, chart.backend_coord(p), dot.hollow)?;
                }
            }
        }
        let top = chart.plotting_area().get_pixel_range().1.start;
        let to_px = |x: f64| chart.backend_coord(&(x, y_range.end)).0;
        for (row, curve) in strip_rows.iter().enumerate() {
            let y = top - 10 - (STRIP_ROW as i32) * row as i32;
            draw_strip_row(&root, &to_px, curve, y)?;
        }
        draw_legend(&legend, spec, clamped)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// One method's row of crosses in the failure strip, at pixel height `y`.
fn draw_strip_row<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    to_px: &dyn Fn(f64) -> i32,
    curve: &Curve,
    y: i32,
) -> Result<(), String> {
    let c = color(&curve.method);
    let mut previous: Option<&str> = None;
    for m in &curve.failures {
        let Some(x) = m.x else { continue };
        let px = to_px(x);
        root.draw(&Cross::new((px, y), 5, c.stroke_width(2)))
            .map_err(err)?;
        if previous != Some(m.label.as_str()) {
            let text = format!("{}: {}", curve.method, m.label);
            // Over the crosses, running away from the nearer edge of the plot.
            let h = if px > (PLOT_WIDTH as i32) / 2 {
                HPos::Right
            } else {
                HPos::Left
            };
            let style = (FONT, 14)
                .into_font()
                .color(&c.mix(1.0))
                .pos(Pos::new(h, VPos::Center));
            root.draw(&Text::new(text, (px, y - 15), style))
                .map_err(err)?;
        }
        previous = Some(&m.label);
    }
    Ok(())
}

/// The failures of a curve as legend text, like failures together: `× failed at <points>:`,
/// then the label on a line of its own.
fn failure_lines(curve: &Curve) -> Vec<[String; 2]> {
    let mut groups: Vec<(&str, Vec<&str>)> = Vec::new();
    for m in &curve.failures {
        match groups.iter_mut().find(|(l, _)| *l == m.label) {
            Some((_, ats)) => ats.push(&m.at),
            None => groups.push((&m.label, vec![&m.at])),
        }
    }
    groups
        .into_iter()
        .map(|(label, ats)| {
            let at = match ats.as_slice() {
                [one] => one.to_string(),
                [first, .., last] => {
                    let last = last.split_once("= ").map_or(*last, |(_, v)| v);
                    format!("{} points, {first} … {last}", ats.len())
                }
                [] => String::new(),
            };
            [format!("× failed at {at}:"), label.to_string()]
        })
        .collect()
}

/// The legend panel: each curve's line, marker and text, its failures, then the notes.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spec: &Spec,
    clamped: bool,
) -> Result<(), String> {
    let text_style = |c: &RGBColor| {
        (FONT, 16)
            .into_font()
            .color(&c.mix(1.0))
            .pos(Pos::new(HPos::Left, VPos::Center))
    };
    let black = RGBColor(0, 0, 0);
    let mut y = 70;
    for curve in &spec.curves {
        let c = color(&curve.method);
        area.draw(&PathElement::new(vec![(8, y), (44, y)], c.stroke_width(2)))
            .map_err(err)?;
        marker(area, &curve.method, (26, y), false)?;
        for (i, line) in wrap(&curve.legend).into_iter().enumerate() {
            let indent = if i == 0 { 52 } else { 64 };
            area.draw(&Text::new(line, (indent, y), text_style(&black)))
                .map_err(err)?;
            y += 19;
        }
        for line in failure_lines(curve).iter().flatten().flat_map(|l| wrap(l)) {
            area.draw(&Text::new(line, (64, y), text_style(&c)))
                .map_err(err)?;
            y += 19;
        }
        y += 3;
    }
    let mut notes = spec.notes.clone();
    if clamped {
        notes.push(format!(
            "values ≤ {DISPLAY_FLOOR:e} (exact 0 too) are drawn at {DISPLAY_FLOOR:e}"
        ));
    }
    y += 8;
    for line in notes.iter().flat_map(|n| wrap(n)) {
        area.draw(&Text::new(line, (8, y), text_style(&RGBColor(80, 80, 80))))
            .map_err(err)?;
        y += 19;
    }
    Ok(())
}
