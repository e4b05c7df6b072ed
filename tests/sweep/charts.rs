//! A short sweep's charts and CSV.

use nhfork::chart::{self, ChartKind, method_svg_color};
use nhfork::sweep::{Outcome, SweepReport, csv::COLUMNS};

use super::{comparisons, count, csv_text, polylines, sweep, texts};

const DTS: [f64; 3] = [1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0];
const TOLERANCES: [f64; 3] = [1e-4, 1e-6, 1e-8];
const METHODS: [&str; 4] = [
    "chaplygin-rk4",
    "rapier-geometric-f64",
    "rapier-motor-f32",
    "chaplygin",
];

fn short() -> SweepReport {
    sweep(&comparisons("paper.toml"), &METHODS, &DTS, &TOLERANCES)
}

#[test]
fn a_short_sweep_has_every_point_measured() {
    let report = short();
    assert_eq!(report.points.len(), 3 * DTS.len() + TOLERANCES.len());
    assert!((report.sample_every - 1.0 / 30.0).abs() < 1e-15);
    for p in &report.points {
        let m = p.measured().unwrap_or_else(|| panic!("{p:?}"));
        // A method measured against itself reads 0.
        assert!(m.max_position_error > 0.0 && m.max_position_error.is_finite());
        // The final error is the last sample's, not the first's (0: the runs start together).
        assert!(m.final_position_error > 0.0, "{p:?}");
        // min_time = 0: exactly one timed run (a loop that overruns its time counts more).
        assert_eq!(m.repeats, 1, "{p:?}");
        assert!(m.steps_per_second > 0.0);
        assert_eq!(p.reference, "closed-form");
    }
    // Halving dt halves the steps' spacing: 150, 300, 600 steps over 5 s.
    let steps: Vec<u64> = report.points_of("chaplygin-rk4").map(|p| p.steps).collect();
    assert_eq!(steps, [150, 300, 600]);
}

/// A point's errors are those of its own run at its dt, against the reference run at the
/// smallest dt, and the final one is the error at the last sample: a point measured at another
/// dt, against another reference, or whose final error is the max or the first sample's fails.
#[test]
fn a_points_errors_are_its_runs_against_the_reference_at_the_last_sample() {
    use nhfork::run::{Metrics, run_method};
    use nhfork::sweep::Precision;
    let report = short();
    let paper = comparisons("paper.toml");
    let sample_every = report.sample_every;
    let reference = run_method(
        &paper.with_timing(DTS[2], sample_every).unwrap(),
        nhfork::methods::reference_of(&paper),
    );
    let mut final_is_not_max = false;
    for p in &report.points {
        // The adaptive points run at the smallest dt's sampling, by the method of their
        // tolerance (p.method).
        let dt = match p.precision {
            Precision::Dt(dt) => dt,
            Precision::Tolerance(_) => DTS[2],
        };
        let s = paper.with_timing(dt, sample_every).unwrap();
        let metrics = Metrics::of(&s, &run_method(&s, p.method), &reference);
        let last = metrics.series.iter().rev().find_map(|m| m.position_error);
        let m = p.measured().unwrap();
        let at = format!(
            "{} {} {:e}",
            p.method.name,
            p.precision.kind(),
            p.precision.value()
        );
        assert_eq!(
            Some(m.max_position_error),
            metrics.max_position_error,
            "{at}"
        );
        assert_eq!(Some(m.final_position_error), last, "{at}");
        final_is_not_max |= m.final_position_error < m.max_position_error;
    }
    // Else the check above cannot tell the final error from the max (the fixed-step errors
    // grow to the end; the adaptive ones do not).
    assert!(final_is_not_max);
}

/// Each chart parses as XML and holds, for each of its methods, one polyline in the method's
/// colour through all its points, a marker per point, and the method's name in the legend.
#[test]
fn each_chart_is_xml_with_one_curve_per_method() {
    let report = short();
    for kind in ChartKind::ALL {
        let svg = chart::draw(kind, &report).unwrap();
        let doc = roxmltree::Document::parse(&svg)
            .unwrap_or_else(|e| panic!("{}: not XML: {e}", kind.suffix()));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let text = texts(&doc);
        for method in METHODS {
            let color = method_svg_color(method);
            let curves: Vec<usize> = polylines(&doc, &color)
                .into_iter()
                .filter(|&n| n > 2)
                .collect();
            let on_chart = kind == ChartKind::WorkPrecision || method != "chaplygin";
            if on_chart {
                let n = report.points_of(method).count();
                assert_eq!(curves, [n], "{}: {method} ({color})", kind.suffix());
                assert!(
                    text.contains(method),
                    "{}: no legend for {method}",
                    kind.suffix()
                );
                if !method.ends_with("-f32") {
                    // One circle per point (filled, or outlined where left out of the fit),
                    // and one in the legend.
                    let circles = count(&doc, "circle", "fill", &color)
                        + count(&doc, "circle", "stroke", &color);
                    assert_eq!(circles, n + 1, "{}: {method}", kind.suffix());
                }
            } else {
                assert!(curves.is_empty(), "{}: {method}", kind.suffix());
                let named = text
                    .lines()
                    .any(|l| l.split_whitespace().next() == Some(method));
                assert!(!named, "{}: {method} in\n{text}", kind.suffix());
            }
        }
        match kind {
            ChartKind::WorkPrecision => {
                assert!(text.contains("max position error over samples (L∞), vs closed-form"));
                assert!(text.contains("wall time"));
            }
            ChartKind::Convergence => {
                assert!(text.contains("max position error over samples (L∞), vs closed-form"));
                for method in ["chaplygin-rk4", "rapier-geometric-f64", "rapier-motor-f32"] {
                    let p = report.order_of(method).unwrap();
                    assert!(
                        text.contains(&format!("{method}   p = {p:.2}")),
                        "no order for {method} in\n{text}"
                    );
                }
            }
            ChartKind::Energy => assert!(text.contains("energy drift")),
        }
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "{}",
            kind.suffix()
        );
    }
}

/// One CSV row per point, in order, with the report's values (shortest round-trip f64, so
/// they read back exactly).
#[test]
fn the_csv_has_one_row_per_point_with_its_values() {
    let report = short();
    let csv = csv_text(&report);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(COLUMNS));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), report.points.len());
    let columns = COLUMNS.split(',').count();
    for (row, p) in rows.iter().zip(&report.points) {
        assert_eq!(row.len(), columns, "{row:?}");
        let number = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(row[0], "paper");
        assert_eq!(row[1], p.method.name);
        assert_eq!(row[2], p.precision.kind());
        assert_eq!(number(3), p.precision.value());
        assert_eq!(row[4], p.reference);
        assert_eq!(row[5].parse::<u64>().unwrap(), p.steps);
        let Outcome::Measured(m) = &p.outcome else {
            panic!("{p:?}")
        };
        assert_eq!(number(6), m.max_position_error);
        assert_eq!(number(7), m.final_position_error);
        assert_eq!(number(8), m.max_constraint_violation);
        assert_eq!(number(9), m.max_energy_drift);
        assert_eq!(number(10), m.wall.as_secs_f64());
        assert_eq!(row[11].parse::<usize>().unwrap(), m.repeats);
        assert_eq!(number(12), m.steps_per_second);
        assert_eq!(&row[13..], ["ok", "", ""]);
    }
    let kinds: Vec<&str> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(kinds.iter().filter(|k| **k == "tolerance").count(), 3);
}
