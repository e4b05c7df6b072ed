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
    /// Measure each claim of the paper (physics.md's list) on the paper's, special and random
    /// data, and print a table of values, thresholds and verdicts.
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

/// Parses the command line and runs it.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Bench(args)) => bench::bench(&args),
        Some(Command::Claims(args)) => claims::claims(&args),
        Some(Command::Stability(args)) => stability::stability(&args),
        Some(Command::Sweep(args)) => sweep::sweep(&args),
        None => run::run_default(),
    };
    ExitCode::from(code)
}
