//! Failures: gaps with a marker naming them, never numbers.

use nhfork::chart::{self, ChartKind, method_svg_color};
use nhfork::sweep::table;

use super::{comparisons, count, csv_text, polylines, sweep, texts};

const DTS: [f64; 3] = [1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0];
const CHETAYEV: &str = "rapier-chetayev-f64";

/// On line.toml (v1 = 0) the Chetayev scheme loses rank at t = 0, at every dt: each point is a
/// failure with its reason, in the CSV, on the charts and in the table, and no NaN appears.
#[test]
fn a_run_that_loses_rank_is_a_failure_point_everywhere() {
    let report = sweep(
        &comparisons("line.toml"),
        &[CHETAYEV, "rapier-projection-f64"],
        &DTS,
        &[],
    );
    for p in report.points_of(CHETAYEV) {
        let f = p.failure().unwrap_or_else(|| panic!("{p:?}"));
        assert_eq!(f.tag, "rank");
        assert_eq!(f.t, Some(0.0));
        assert!(f.reason.contains("lost constraint rank"), "{}", f.reason);
    }
    assert!(
        report
            .points_of("rapier-projection-f64")
            .all(|p| p.measured().is_some())
    );
    assert_eq!(report.order_of(CHETAYEV), None);

    let csv = csv_text(&report);
    let failed: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.splitn(16, ',').collect())
        .filter(|r: &Vec<&str>| r[1] == CHETAYEV)
        .collect();
    assert_eq!(failed.len(), DTS.len());
    for r in &failed {
        assert!(r[6..13].iter().all(|v| v.is_empty()), "{r:?}");
        assert_eq!(&r[13..15], ["failed", "rank"], "{r:?}");
        assert!(r[15].contains("lost constraint rank"), "{r:?}");
    }

    let color = method_svg_color(CHETAYEV);
    for kind in ChartKind::ALL {
        let svg = chart::draw(kind, &report).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let text = texts(&doc);
        // No curve and no data marker: only the legend's sample line and circle.
        assert_eq!(polylines(&doc, &color), [2], "{}", kind.suffix());
        assert_eq!(
            count(&doc, "circle", "fill", &color),
            1,
            "{}",
            kind.suffix()
        );
        // Named in the legend, under the method.
        assert!(
            text.contains("× failed at 3 points, dt = 1/30 … 1/30·2^-2:")
                && text.contains("\nlost rank at t = 0.000"),
            "{}: {text}",
            kind.suffix()
        );
        if kind != ChartKind::WorkPrecision {
            // A cross (two lines) above the plot at each failed dt, and its label.
            assert_eq!(count(&doc, "line", "stroke", &color), 2 * DTS.len());
            assert!(text.contains(&format!("{CHETAYEV}: lost rank at t = 0.000")));
        }
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "{}",
            kind.suffix()
        );
    }
    let printed = table::render(&report);
    assert_eq!(
        printed.matches("FAILED: stopped at t = 0.000000").count(),
        3
    );
    for text in [&csv, &printed] {
        assert!(!text.contains("NaN") && !text.contains("inf"));
    }
}

/// A stop that the reference shares (the meeting of the masses at t = 2) is no failure: the
/// point is measured over the samples both have.
#[test]
fn a_stop_the_reference_shares_is_not_a_failure() {
    let report = sweep(
        &comparisons("collapse.toml"),
        &["chaplygin-rk4", "chaplygin"],
        &DTS,
        &[1e-6, 1e-8],
    );
    for p in &report.points {
        let m = p.measured().unwrap_or_else(|| panic!("{p:?}"));
        // Fails if a point's error is more than the step's own over the samples both have:
        // measured at most 1.68e-4 (rk4 at 1/30); bound 6e-4.
        assert!(m.max_position_error < 6e-4, "{p:?}");
    }
    // RK4 stopped near t = 2 of 3 s: fewer steps than the whole duration takes.
    for (p, dt) in report.points_of("chaplygin-rk4").zip(DTS) {
        let whole = (3.0 / dt).round() as u64;
        assert!(p.steps < whole * 3 / 4, "{p:?}");
    }
}
