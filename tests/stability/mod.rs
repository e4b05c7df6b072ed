//! `nhfork stability` and [`nhfork::stability`]: every verdict class from real scenes, the
//! verdicts against their thresholds, the common sampling, and the outputs (never a NaN).

mod bodies;
mod classes;
mod cli;
mod quarantine;
mod results;
mod sampling;
mod sleigh;
mod thresholds;

use nhfork::methods::{MethodInfo, MethodName};
use nhfork::stability::{StabilityConfig, StabilityReport, Thresholds, run_stability};

use crate::common::comparison;

/// The methods of these names.
pub fn methods(names: &[&str]) -> Vec<&'static MethodInfo> {
    names
        .iter()
        .map(|n| MethodName::find(n).unwrap_or_else(|| panic!("{n}")))
        .collect()
}

/// The map of the comparison files `files` for `methods` at `dts`.
pub fn map(
    files: &[&str],
    methods: Vec<&'static MethodInfo>,
    dts: &[f64],
    thresholds: Thresholds,
) -> StabilityReport {
    let scenarios: Vec<_> = files.iter().map(|f| comparison(f)).collect();
    let config = StabilityConfig {
        dts: dts.to_vec(),
        methods,
        thresholds,
        jobs: 2,
    };
    run_stability(&scenarios, &config, &|_, _, _| {}).unwrap_or_else(|e| panic!("{e}"))
}

/// No token of `text` is a NaN or an infinity, however spelled.
pub fn assert_no_nan(text: &str) {
    for token in text.split(|c: char| !c.is_alphanumeric()) {
        assert!(
            !matches!(
                token.to_ascii_lowercase().as_str(),
                "nan" | "inf" | "infinity"
            ),
            "`{token}` in:\n{text}"
        );
    }
}

/// The fields of one CSV line (quoted fields may hold commas and doubled quotes).
pub fn csv_fields(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            _ => field.push(c),
        }
    }
    fields.push(field);
    fields
}
