//! The CSV of a sweep: one row per point, failures included.
//!
//! A measured point has every number (shortest round-trip f64) and `status` `ok`; a failed
//! point has `status` `failed`, its steps up to the stop, the failure's tag and whole reason,
//! and empty fields where a measured point has numbers (never NaN).

use std::io::Write;

use super::{Outcome, SweepReport};
use crate::record::OutputFile;
use crate::record::csv::number;

/// The header.
pub const COLUMNS: &str = "scenario,method,precision,value,reference,steps,max_position_error,\
final_position_error,max_constraint_violation,max_energy_drift,wall_min_s,repeats,\
steps_per_s,status,failure,reason";

/// A field quoted where it must be (commas, quotes, line breaks).
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// Writes the rows of `report`.
pub fn write_rows(w: &mut impl Write, report: &SweepReport) -> std::io::Result<()> {
    writeln!(w, "{COLUMNS}")?;
    for p in &report.points {
        write!(
            w,
            "{},{},{},{},{},{}",
            field(&report.scenario),
            field(p.method.name),
            p.precision.kind(),
            number(p.precision.value()),
            field(&p.reference),
            p.steps
        )?;
        match &p.outcome {
            Outcome::Measured(m) => writeln!(
                w,
                ",{},{},{},{},{},{},{},ok,,",
                number(m.max_position_error),
                number(m.final_position_error),
                number(m.max_constraint_violation),
                number(m.max_energy_drift),
                number(m.wall.as_secs_f64()),
                m.repeats,
                number(m.steps_per_second),
            )?,
            Outcome::Failed(f) => {
                writeln!(w, ",,,,,,,,failed,{},{}", field(&f.tag), field(&f.reason))?
            }
        }
    }
    Ok(())
}

/// Writes the CSV to `out` (whole or absent).
pub fn write_csv(out: OutputFile, report: &SweepReport) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("{}: {e}", out.path().display());
    let file = std::fs::File::create(out.partial_path()).map_err(fail)?;
    let mut w = std::io::BufWriter::new(file);
    write_rows(&mut w, report).map_err(fail)?;
    w.into_inner()
        .map_err(|e| fail(e.into_error()))?
        .sync_all()
        .map_err(fail)?;
    out.commit()
}
