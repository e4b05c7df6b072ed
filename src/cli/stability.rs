//! `nhfork stability`: arguments, output files and progress; the map itself is
//! [`crate::stability`].

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use super::{EXIT_INPUT, EXIT_PASS};
use crate::methods::{MethodInfo, MethodName};
use crate::record::OutputFile;
use crate::scenario::Scenario;
use crate::stability::{StabilityConfig, Thresholds, csv, markdown, run_stability};

/// Where the scenario files are looked for when none are given.
pub const DEFAULT_DIR: &str = "comparisons";

/// The stability limit when `--threshold` is not given.
const DEFAULT_THRESHOLD: f64 = crate::stability::judge::DEFAULT_THRESHOLD;

/// Arguments of `nhfork stability`.
///
/// Runs every scenario × fixed-step method × dt, in f32 and f64, and prints one markdown table
/// per scenario whose cells say: passed (with its error), diverged, lost constraint rank,
/// stopped at the meeting of the masses, or exceeded the scene's stability limits, each at its
/// time. Exit status 0 when the map is made (failing cells are findings, not errors), 2 for
/// unusable input or an output that cannot be written.
#[derive(clap::Args, Debug)]
pub struct StabilityArgs {
    // Scenario files (TOML), by default every `DEFAULT_DIR/*.toml`.
    #[arg(help = format!("Scenario files (TOML) [default: every {DEFAULT_DIR}/*.toml]"))]
    files: Vec<PathBuf>,
    // Step sizes, by default `stability::default_dts()`.
    #[arg(long, value_delimiter = ',', value_parser = parse_dt, help = dts_help())]
    dts: Option<Vec<f64>>,
    /// Only these fixed-step methods (comma-separated) [default: every fixed-step method].
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    /// The stability limits as one fraction: position error > F × the scene's extent,
    /// constraint violation > F × its top speed, energy drift > F.
    #[arg(long, value_name = "F", default_value_t = DEFAULT_THRESHOLD)]
    threshold: f64,
    /// Write the tables as markdown to this file.
    #[arg(long)]
    md: Option<PathBuf>,
    /// Write one row per cell, with its numbers, to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Worker threads [default: the number of CPUs].
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
}

/// The help of `--dts`, with the steps the map uses by default.
fn dts_help() -> String {
    format!(
        "Step sizes, comma-separated; each a number or a fraction such as 1/240 [default: {}]",
        super::dts_text(&crate::stability::default_dts())
    )
}

/// A step: a positive finite number, or a fraction a/b of two.
fn parse_dt(text: &str) -> Result<f64, String> {
    let value = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|e| format!("`{s}` is not a number: {e}"))
    };
    let dt = match text.split_once('/') {
        Some((a, b)) => value(a)? / value(b)?,
        None => value(text)?,
    };
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(format!("`{text}` is not a positive finite step"))
    }
}

fn fail_input(message: &str) -> u8 {
    eprintln!("error: {message}");
    EXIT_INPUT
}

/// Every `*.toml` in `dir`, sorted.
fn default_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        format!(
            "no FILES given and {} cannot be read: {e}",
            dir.join("*.toml").display()
        )
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!(
            "no FILES given and {} matches nothing",
            dir.join("*.toml").display()
        ));
    }
    Ok(files)
}

fn methods(names: &[String]) -> Result<Vec<&'static MethodInfo>, String> {
    let mut out: Vec<&'static MethodInfo> = Vec::new();
    for name in names {
        let m = MethodName::lookup(name.trim()).map_err(|e| format!("--methods: {e}"))?;
        if !m.fixed_step {
            return Err(format!(
                "--methods: `{}` takes no dt; the map is over dt, so only fixed-step methods \
                 can be rows",
                m.name
            ));
        }
        if !out.iter().any(|k| k.name == m.name) {
            out.push(m);
        }
    }
    Ok(out)
}

struct Plan {
    scenarios: Vec<Scenario>,
    config: StabilityConfig,
    md: Option<OutputFile>,
    csv: Option<OutputFile>,
}

fn plan(args: &StabilityArgs) -> Result<Plan, String> {
    let files = if args.files.is_empty() {
        default_files(Path::new(DEFAULT_DIR))?
    } else {
        args.files.clone()
    };
    let scenarios = files
        .iter()
        .map(|p| Scenario::from_file(p).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let mut config = StabilityConfig::default();
    if let Some(dts) = &args.dts {
        config.dts = dts.clone();
    }
    if let Some(names) = &args.methods {
        config.methods = methods(names)?;
    }
    if !(args.threshold.is_finite() && args.threshold > 0.0) {
        return Err(format!(
            "--threshold: must be a positive finite fraction, got {}",
            args.threshold
        ));
    }
    config.thresholds = Thresholds::uniform(args.threshold);
    if let Some(n) = args.jobs {
        if n == 0 {
            return Err("--jobs: must be at least 1".into());
        }
        config.jobs = n;
    }
    // Every scene's sampling is checked again (and first) by the run; checking here as well
    // refuses before any output file is created.
    for s in &scenarios {
        crate::stability::common_sample_every(s, &config.dts)?;
    }
    let reserve = |p: &Option<PathBuf>| p.as_deref().map(OutputFile::reserve).transpose();
    Ok(Plan {
        scenarios,
        config,
        md: reserve(&args.md)?,
        csv: reserve(&args.csv)?,
    })
}

/// Writes `text` to `out` and moves it into place.
fn write_whole(out: OutputFile, text: &str) -> Result<(), String> {
    let mut file = std::fs::File::create(out.partial_path())
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    file.write_all(text.as_bytes())
        .and_then(|()| file.sync_all())
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    out.commit()
}

/// `nhfork stability [FILES] [--dts] [--methods] [--threshold] [--md] [--csv] [--jobs]`.
pub fn stability(args: &StabilityArgs) -> u8 {
    let plan = match plan(args) {
        Ok(p) => p,
        Err(e) => return fail_input(&e),
    };
    let terminal = std::io::stderr().is_terminal();
    let progress = |done: usize, total: usize, what: &str| {
        if terminal {
            eprint!("\r\x1b[2Kstability: {done}/{total} {what}");
        }
    };
    let report = run_stability(&plan.scenarios, &plan.config, &progress);
    if terminal {
        eprint!("\r\x1b[2K");
    }
    let report = match report {
        Ok(r) => r,
        Err(e) => return fail_input(&e),
    };
    let md = markdown::render(&report);
    print!("{md}");
    eprintln!(
        "stability: {} cells in {:.1} s",
        report.cells().count(),
        report.wall.as_secs_f64()
    );
    let mut failed = false;
    if let Some(out) = plan.md
        && let Err(e) = write_whole(out, &md)
    {
        eprintln!("error: {e}");
        failed = true;
    }
    if let Some(out) = plan.csv
        && let Err(e) = write_whole(out, &csv::render(&report))
    {
        eprintln!("error: {e}");
        failed = true;
    }
    if failed { EXIT_INPUT } else { EXIT_PASS }
}
