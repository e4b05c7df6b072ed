//! `nhfork sweep`: arguments, output paths, the progress bar and the printed table; the
//! measuring is [`crate::sweep`], the drawing [`crate::chart`].

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use super::{EXIT_INPUT, EXIT_PASS};
use crate::chart::{self, ChartKind};
use crate::record::OutputFile;
use crate::scenario::Scenario;
use crate::sweep::{self, SweepConfig, SweepPlan, SweepReport, run_sweep};

/// Arguments of `nhfork sweep`.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Scenario file (TOML).
    file: PathBuf,
    // Steps of the fixed-step methods, by default `sweep::default_dts()`.
    #[arg(long, value_delimiter = ',', value_name = "DT", help = dts_help())]
    dts: Option<Vec<String>>,
    // Only these methods; chaplygin over `sweep::default_tolerances()`.
    #[arg(long, value_delimiter = ',', help = methods_help())]
    methods: Option<Vec<String>>,
    /// Write three SVG charts: PATH is a prefix (`--svg out/paper` writes
    /// out/paper-work-precision.svg, out/paper-convergence.svg, out/paper-energy.svg) or an
    /// existing directory (or one ending in `/`), which gets `<scenario>-work-precision.svg` etc.
    #[arg(long, value_name = "PATH")]
    svg: Option<PathBuf>,
    /// Write every point (failures included, with their reasons) to this CSV file.
    #[arg(long, value_name = "PATH")]
    csv: Option<PathBuf>,
    /// Write the same series to this Rerun recording.
    #[arg(long, value_name = "PATH")]
    rrd: Option<PathBuf>,
    /// Time each point until its timed runs add up to at least this many seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = default_min_time())]
    min_time: f64,
}

/// The help of `--dts`, with the steps the sweep uses by default.
fn dts_help() -> String {
    format!(
        "Steps of the fixed-step methods (comma-separated; numbers or fractions such as 1/240). \
         Every step must divide the largest, which is the sampling interval of every run \
         [default: {}]",
        super::dts_text(&sweep::default_dts())
    )
}

/// The help of `--methods`, with the tolerances the adaptive method is swept over.
fn methods_help() -> String {
    let tolerances = sweep::default_tolerances();
    let (first, last) = (tolerances.first(), tolerances.last());
    let show = |t: Option<&f64>| t.map_or("-".to_string(), |t| format!("{t:e}"));
    format!(
        "Sweep only these methods (comma-separated): fixed-step methods over the dts, \
         `chaplygin` over rtol = atol = {} … {} [default: the scenario's fixed-step methods and \
         chaplygin]",
        show(first),
        show(last)
    )
}

/// The seconds each point is timed for by default: [`SweepConfig`]'s.
fn default_min_time() -> f64 {
    SweepConfig::default().min_time.as_secs_f64()
}

/// Everything a sweep needs, checked before anything runs.
struct Plan {
    sweep: SweepPlan,
    svg: Vec<(ChartKind, OutputFile)>,
    csv: Option<OutputFile>,
    rrd: Option<OutputFile>,
}

fn fail_input(message: &str) -> u8 {
    eprintln!("error: {message}");
    EXIT_INPUT
}

/// `nhfork sweep FILE [--dts] [--methods] [--svg] [--csv] [--rrd] [--min-time]`.
pub fn sweep(args: &SweepArgs) -> u8 {
    let plan = match plan(args) {
        Ok(p) => p,
        Err(e) => return fail_input(&e),
    };
    let bar = progress_bar(2 * plan.sweep.points.len());
    let report = run_sweep(&plan.sweep, &|done, _, label| {
        bar.set_position(done as u64);
        bar.set_message(label.to_string());
    });
    bar.finish_and_clear();
    print!("{}", sweep::table::render(&report));
    match write_outputs(plan, &report) {
        Ok(()) => EXIT_PASS,
        Err(e) => fail_input(&e),
    }
}

/// A bar on stderr, hidden when stderr is not a terminal.
fn progress_bar(len: usize) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) =
        ProgressStyle::with_template("sweep {bar:30} {pos}/{len} [{elapsed} / ~{eta}] {msg}")
    {
        bar.set_style(style);
    }
    bar
}

/// A step: a number or a fraction p/q.
fn parse_dt(text: &str) -> Result<f64, String> {
    let text = text.trim();
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("--dts: `{text}` is not a number or a fraction"))
    };
    match text.split_once('/') {
        Some((p, q)) => Ok(number(p)? / number(q)?),
        None => number(text),
    }
}

/// The three chart paths for `--svg PATH`.
pub fn svg_paths(path: &Path, scenario: &str) -> Vec<(ChartKind, PathBuf)> {
    let as_dir = path.is_dir() || path.as_os_str().to_string_lossy().ends_with('/');
    ChartKind::ALL
        .iter()
        .map(|kind| {
            let file = if as_dir {
                path.join(format!("{scenario}-{}.svg", kind.suffix()))
            } else {
                let mut p = path.as_os_str().to_owned();
                p.push(format!("-{}.svg", kind.suffix()));
                PathBuf::from(p)
            };
            (*kind, file)
        })
        .collect()
}

fn plan(args: &SweepArgs) -> Result<Plan, String> {
    let scenario = Scenario::from_file(&args.file).map_err(|e| e.to_string())?;
    let mut config = SweepConfig::default();
    if let Some(dts) = &args.dts {
        config.dts = dts.iter().map(|d| parse_dt(d)).collect::<Result<_, _>>()?;
    }
    if let Some(names) = &args.methods {
        config.methods = Some(sweep::methods_by_name(&scenario, names)?);
    }
    if !(args.min_time.is_finite() && args.min_time >= 0.0) {
        return Err(format!(
            "--min-time: {} is not a duration in seconds",
            args.min_time
        ));
    }
    config.min_time = Duration::from_secs_f64(args.min_time);
    let sweep = SweepPlan::new(&scenario, &config)?;
    let reserve = |p: &Option<PathBuf>| p.as_deref().map(OutputFile::reserve).transpose();
    let mut svg = Vec::new();
    if let Some(path) = &args.svg {
        for (kind, file) in svg_paths(path, &scenario.name) {
            svg.push((kind, OutputFile::reserve(&file)?));
        }
    }
    Ok(Plan {
        sweep,
        svg,
        csv: reserve(&args.csv)?,
        rrd: reserve(&args.rrd)?,
    })
}

/// Writes every requested file; all are attempted, the first error is returned.
fn write_outputs(plan: Plan, report: &SweepReport) -> Result<(), String> {
    let mut errors = Vec::new();
    for (kind, out) in plan.svg {
        let written = chart::draw(kind, report).and_then(|svg| chart::write_svg(out, &svg));
        errors.extend(written.err());
    }
    if let Some(out) = plan.csv {
        errors.extend(sweep::csv::write_csv(out, report).err());
    }
    if let Some(out) = plan.rrd {
        errors.extend(sweep::rrd::write_rrd(out, report).err());
    }
    for e in errors.iter().skip(1) {
        eprintln!("error: {e}");
    }
    match errors.into_iter().next() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
