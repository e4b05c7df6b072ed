//! `nhfork sweep`: fitted orders, charts and CSV, failures, and the command line.

mod charts;
mod cli;
mod failures;
mod orders;
mod results;

use std::path::Path;
use std::time::Duration;

use nhfork::methods::MethodName;
use nhfork::scenario::Scenario;
use nhfork::sweep::{SweepConfig, SweepPlan, SweepReport, run_sweep};

/// A file of comparisons/.
pub fn comparisons(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons")
        .join(name);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A sweep of these methods at these steps (and the adaptive one at these tolerances), each
/// point run once (no timing repeats: nothing here checks a time).
pub fn sweep(
    scenario: &Scenario,
    methods: &[&str],
    dts: &[f64],
    tolerances: &[f64],
) -> SweepReport {
    let config = SweepConfig {
        dts: dts.to_vec(),
        tolerances: tolerances.to_vec(),
        methods: Some(
            methods
                .iter()
                .map(|m| MethodName::find(m).unwrap_or_else(|| panic!("no method {m}")))
                .collect(),
        ),
        min_time: Duration::ZERO,
    };
    let plan = SweepPlan::new(scenario, &config).unwrap_or_else(|e| panic!("{e}"));
    run_sweep(&plan, &|_, _, _| {})
}

/// The CSV of a report, as text.
pub fn csv_text(report: &SweepReport) -> String {
    let mut bytes = Vec::new();
    nhfork::sweep::csv::write_rows(&mut bytes, report).unwrap();
    String::from_utf8(bytes).unwrap()
}

/// A parsed SVG's elements of one tag, with their attributes.
pub fn elements<'a>(doc: &'a roxmltree::Document<'a>, tag: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == tag)
        .collect()
}

/// All the text of a parsed SVG, one `<text>` element per line.
pub fn texts(doc: &roxmltree::Document) -> String {
    elements(doc, "text")
        .iter()
        .map(|n| n.text().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The point counts of the polylines drawn in `color`.
pub fn polylines(doc: &roxmltree::Document, color: &str) -> Vec<usize> {
    elements(doc, "polyline")
        .iter()
        .filter(|n| n.attribute("stroke") == Some(color))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
        })
        .collect()
}

/// How many elements of `tag` have `attr` = `color`.
pub fn count(doc: &roxmltree::Document, tag: &str, attr: &str, color: &str) -> usize {
    elements(doc, tag)
        .iter()
        .filter(|n| n.attribute(attr) == Some(color))
        .count()
}
