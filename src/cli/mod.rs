//! The command line: `nhfork` with no arguments runs the embedded paper scenario; the
//! subcommands are listed by `nhfork --help`.

mod bench;
mod claims;
mod run;
mod stability;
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
/// With no command, runs the embedded paper scenario as
/// `nhfork run comparisons/paper.toml --rrd nhfork-paper.rrd` would.
#[derive(Parser, Debug)]
#[command(name = "nhfork", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run every method of each scenario and print a table of errors against the reference.
    Run(RunArgs),
    /// Time each rapier method's step against a bare rapier step, with 1 to 10000 forks.
    Bench(bench::BenchArgs),
    /// Regenerate the results under a folder (default comparisons/results): the paper scene's
    /// sweep (charts and CSV), the stability map (markdown and CSV) and the claims table.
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
    #[arg(long, default_value = "comparisons/results")]
    dir: PathBuf,
    /// The scene of the sweep.
    #[arg(long, default_value = "comparisons/paper.toml")]
    scene: PathBuf,
    /// The scene of the walls' sweep (its reference over tolerances, the methods that run walls
    /// over dt).
    #[arg(long, default_value = "comparisons/box.toml")]
    walls: PathBuf,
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
