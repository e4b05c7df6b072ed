//! The command line: `nhfork` with no arguments runs the embedded paper scenario; the
//! subcommands are listed by `nhfork --help`.

pub mod bench;
mod claims;
mod run;
pub mod stability;
pub mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status when every method passes.
pub const EXIT_PASS: u8 = 0;
/// Exit status when a tolerance fails.
pub const EXIT_FAIL: u8 = 1;
/// Exit status for unusable input.
pub const EXIT_INPUT: u8 = 2;

/// Nonholonomic velocity joints for rapier2d, checked against the Chaplygin equations.
///
/// With no command, runs the embedded paper scenario as `nhfork run` would with the paper's
/// file and the default recording.
#[derive(Parser, Debug)]
#[command(name = "nhfork", version, about, long_about = long_about())]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run every method of each scenario and print a table of errors against the reference.
    Run(RunArgs),
    // Time each rapier method's step against a bare rapier step (its sizes from the code's).
    #[command(about = bench::about())]
    Bench(bench::BenchArgs),
    // Regenerate the results under a folder (its default from `RESULTS_DIR`).
    #[command(about = results_about())]
    Results(ResultsArgs),
    /// Measure each claim of the paper (listed in the docs of nhfork::fork) on the paper's,
    /// special and random data, and print a table of values, thresholds and verdicts.
    Claims(claims::ClaimsArgs),
    /// Run every scenario × fixed-step method × dt, in f32 and f64, and tabulate where each
    /// passes, diverges, loses rank, meets the masses or exceeds the scene's stability limits.
    Stability(stability::StabilityArgs),
    /// Sweep each fixed-step method over dt (and chaplygin over its tolerance): errors, wall
    /// times, fitted orders, charts.
    Sweep(sweep::SweepArgs),
}

/// Arguments of `nhfork run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scenario files (TOML).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Write a Rerun recording of every scenario to this .rrd file.
    #[arg(long)]
    rrd: Option<PathBuf>,
    /// Write every sample of every method to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Run only these methods (comma-separated), instead of each scenario's list.
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
}

/// Arguments of `nhfork results`.
#[derive(clap::Args, Debug)]
pub struct ResultsArgs {
    /// The folder to write into.
    #[arg(long, default_value = RESULTS_DIR)]
    dir: PathBuf,
    /// The scene of the sweep.
    #[arg(long, default_value = RESULTS_SCENE)]
    scene: PathBuf,
    /// The scene of the walls' sweep (its reference over tolerances, the methods that run walls
    /// over dt).
    #[arg(long, default_value = RESULTS_WALLS)]
    walls: PathBuf,
}

/// Where `nhfork results` writes by default.
pub const RESULTS_DIR: &str = "comparisons/results";
/// The paper scene's file, which the binary embeds.
pub const PAPER_FILE: &str = "comparisons/paper.toml";
/// The scene of the results' sweep by default.
pub const RESULTS_SCENE: &str = PAPER_FILE;
/// The scene of the results' walls sweep by default.
pub const RESULTS_WALLS: &str = "comparisons/box.toml";

/// The long help of `nhfork`: what it runs with no command.
fn long_about() -> String {
    format!(
        "Nonholonomic velocity joints for rapier2d, checked against the Chaplygin equations.\n\n\
         With no command, runs the embedded paper scenario as \
         `nhfork run {PAPER_FILE} --rrd {}` would.",
        run::DEFAULT_RRD
    )
}

/// Steps as `--dts` takes them, comma-separated: each as 1/N where it is exactly that.
pub fn dts_text(dts: &[f64]) -> String {
    let shown: Vec<String> = dts
        .iter()
        .map(|&dt| {
            let n = (1.0 / dt).round();
            if 1.0 / n == dt {
                format!("1/{n}")
            } else {
                format!("{dt}")
            }
        })
        .collect();
    shown.join(",")
}

/// The one line of `nhfork results`, with its default folder.
fn results_about() -> String {
    format!(
        "Regenerate the results under a folder (default {RESULTS_DIR}): the paper scene's sweep \
         (charts and CSV), the stability map (markdown and CSV) and the claims table"
    )
}

/// The methods of the walls' sweep: the reference and the rapier methods (Chetayev's is
/// the projection's with another row).
pub const WALLS_SWEEP: &str = "chaplygin,rapier-motor-f64,rapier-motor-f32,rapier-projection-f64,\
                           rapier-projection-f32,rapier-geometric-f64,rapier-geometric-f32";

/// `nhfork results`: the commands whose outputs the README shows, each run as if typed.
fn results(args: &ResultsArgs) -> u8 {
    if let Err(e) = std::fs::create_dir_all(&args.dir) {
        eprintln!("error: {}: {e}", args.dir.display());
        return EXIT_INPUT;
    }
    let at = |name: &str| args.dir.join(name).display().to_string();
    let stem = args
        .scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let scene = args.scene.display().to_string();
    let walls_stem = args
        .walls
        .file_stem()
        .map_or("walls".into(), |s| s.to_string_lossy().into_owned());
    let commands: [Vec<String>; 4] = [
        vec![
            "sweep".into(),
            args.walls.display().to_string(),
            "--methods".into(),
            WALLS_SWEEP.into(),
            "--svg".into(),
            at(&walls_stem),
            "--csv".into(),
            at(&format!("{walls_stem}-sweep.csv")),
        ],
        vec![
            "sweep".into(),
            scene,
            "--svg".into(),
            at(&stem),
            "--csv".into(),
            at(&format!("{stem}-sweep.csv")),
        ],
        vec![
            "stability".into(),
            "--md".into(),
            at("stability.md"),
            "--csv".into(),
            at("stability.csv"),
        ],
        vec![
            "claims".into(),
            "--md".into(),
            at("claims.md"),
            "--csv".into(),
            at("claims.csv"),
        ],
    ];
    for words in commands {
        eprintln!("nhfork {}", words.join(" "));
        let cli = Cli::parse_from(std::iter::once("nhfork".to_string()).chain(words));
        let code = dispatch(cli);
        if code != EXIT_PASS {
            return code;
        }
    }
    EXIT_PASS
}

fn dispatch(cli: Cli) -> u8 {
    match cli.command {
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Bench(args)) => bench::bench(&args),
        Some(Command::Results(args)) => results(&args),
        Some(Command::Claims(args)) => claims::claims(&args),
        Some(Command::Stability(args)) => stability::stability(&args),
        Some(Command::Sweep(args)) => sweep::sweep(&args),
        None => run::run_default(),
    }
}

/// Parses the command line and runs it.
pub fn main() -> ExitCode {
    ExitCode::from(dispatch(Cli::parse()))
}
