//! `nhfork claims`: the paper's claims measured ([`crate::claims`]), printed as a table, and
//! optionally written as Markdown, CSV and a Rerun recording of section 4's motions.

use std::path::PathBuf;

use super::{EXIT_INPUT, EXIT_PASS};
use crate::claims::{evaluate, record, render};
use crate::record::{OutputFile, rrd};

/// Arguments of `nhfork claims`.
#[derive(clap::Args, Debug)]
pub struct ClaimsArgs {
    /// Write the report (the printed tables and notes) to this Markdown file.
    #[arg(long)]
    md: Option<PathBuf>,
    /// Write one line per row (claim, data, quantity, value, threshold, verdicts) to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write a Rerun recording of the actual and the vakonomic motions on the paper's data, the
    /// circle and the line.
    #[arg(long)]
    rrd: Option<PathBuf>,
}

/// `nhfork claims [--md PATH] [--csv PATH] [--rrd PATH]`: exit status 0, or 2 when an output
/// cannot be written. A claim that does not hold is a finding, not a failure.
pub fn claims(args: &ClaimsArgs) -> u8 {
    let reserve = |p: &Option<PathBuf>| p.as_deref().map(OutputFile::reserve).transpose();
    let (md, csv, rrd_out) = match (reserve(&args.md), reserve(&args.csv), reserve(&args.rrd)) {
        (Ok(a), Ok(b), Ok(c)) => (a, b, c),
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => {
            eprintln!("error: {e}");
            return EXIT_INPUT;
        }
    };
    let report = evaluate();
    let text = render::markdown(&report);
    print!("{text}");
    let mut failed = false;
    let mut fail = |e: String| {
        eprintln!("error: {e}");
        failed = true;
    };
    if let Some(out) = md
        && let Err(e) = out.write_text(&text)
    {
        fail(e);
    }
    if let Some(out) = csv
        && let Err(e) = out.write_text(&render::csv(&report))
    {
        fail(e);
    }
    if let Some(out) = rrd_out
        && let Err(e) = rrd::write_rrd(out, &record::runs())
    {
        fail(e);
    }
    if failed { EXIT_INPUT } else { EXIT_PASS }
}
