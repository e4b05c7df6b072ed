//! `nhfork bench`: argument checking and the printed tables; the measuring is
//! [`crate::bench`].

use std::io::IsTerminal;
use std::path::PathBuf;

use super::{EXIT_INPUT, EXIT_PASS};
use crate::bench::record::Provenance;
use crate::bench::resident::{ResidentProbe, parse_probe};
use crate::bench::yard::{self, YardConfig, run_yard};
use crate::bench::{BenchConfig, csv, engine_methods, markdown, probe_world, run_bench, text};
use crate::record::OutputFile;
use crate::scenario::Scenario;

/// Arguments of `nhfork bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Scenario file (TOML) whose fork, dt and [rapier] settings are measured; default: the
    /// embedded paper scenario.
    file: Option<PathBuf>,
    /// Measure only these rapier methods (comma-separated); default: every rapier method.
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    // The help of these five formats in the defaults the code uses (see `help_text`).
    #[arg(long, value_name = "K", help = help_text::samples())]
    samples: Option<usize>,
    #[arg(long, value_name = "K", help = help_text::scale_samples())]
    scale_samples: Option<usize>,
    #[arg(long, value_name = "S", help = help_text::steps())]
    steps: Option<usize>,
    #[arg(long, value_delimiter = ',', value_name = "N", help = help_text::counts())]
    counts: Option<Vec<usize>>,
    #[arg(long, help = help_text::quick())]
    quick: bool,
    /// Write the scaling table as CSV (a row per method and N) to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the tables as markdown, with the machine, date, commit and crate versions.
    #[arg(long)]
    md: Option<PathBuf>,
    #[arg(long, help = help_text::yard())]
    yard: bool,
    /// The child's side of the resident-set measurement: build one world
    /// (SUBJECT:COUNT:WARMUP:STEPS), step it, print the peak resident bytes.
    #[arg(long, hide = true, value_name = "SPEC")]
    probe_memory: Option<String>,
}

/// The help of the options whose defaults are the code's: each default formatted in from the
/// value [`BenchConfig`] uses.
mod help_text {
    use crate::bench::{
        BenchConfig, DEFAULT_COUNTS, DEFAULT_MIN_STEPS, DEFAULT_ROUNDS, DEFAULT_SCALE_ROUNDS,
        DEFAULT_STEPS,
    };

    pub fn samples() -> String {
        format!("Rounds of the one-fork measurement [default: {DEFAULT_ROUNDS}]")
    }

    pub fn scale_samples() -> String {
        format!(
            "Rounds of each measurement with more than one fork [default: {DEFAULT_SCALE_ROUNDS}]"
        )
    }

    /// A list of counts as `--counts` takes it: comma-separated.
    pub fn list(counts: &[usize]) -> String {
        let counts: Vec<String> = counts.iter().map(usize::to_string).collect();
        counts.join(",")
    }

    pub fn steps() -> String {
        format!(
            "Timed steps per batch with one fork; with N forks, max({DEFAULT_MIN_STEPS}, S / N) \
             [default: {DEFAULT_STEPS}]"
        )
    }

    pub fn counts() -> String {
        format!(
            "Numbers of forks per world for the scaling table (comma-separated) [default: {}]",
            list(DEFAULT_COUNTS)
        )
    }

    pub fn quick() -> String {
        let q = BenchConfig::quick();
        let forks: Vec<String> = q.counts.iter().map(usize::to_string).collect();
        format!(
            "A short run ({} rounds of {} steps, {} forks), for tests; other options override",
            q.rounds,
            q.steps,
            forks.join(" and ")
        )
    }

    pub fn yard() -> String {
        let c = crate::bench::yard::YardConfig::default();
        format!(
            "Instead, the game-sized yard: {} vehicles on knife edges and {} boxes in four \
             walls, dt = 1/{:.0}, {} steps, in the plugin's geometric and projection steps (and \
             the geometric with rapier's contacts), on rapier's knife-edge motors and with the \
             knife edges removed; costs, ratios, \
             residuals, joint gaps and penetration ({} rounds unless --samples; --quick: a tiny \
             yard; --md writes the record)",
            c.vehicles(),
            c.boxes(),
            1.0 / c.dt,
            c.steps,
            c.rounds,
        )
    }

    /// The subcommand's one line: the range of world sizes it measures by default.
    pub fn about() -> String {
        let smallest = DEFAULT_COUNTS.iter().min().unwrap_or(&1);
        let largest = DEFAULT_COUNTS.iter().max().unwrap_or(&1);
        format!(
            "Time each rapier method's step against a bare rapier step, with {smallest} to \
             {largest} forks; --yard: a game-sized world"
        )
    }
}

pub use help_text::about;

fn fail_input(message: &str) -> u8 {
    eprintln!("error: {message}");
    EXIT_INPUT
}

/// `nhfork bench [FILE] [--methods] [--samples] [--scale-samples] [--steps] [--counts] [--quick]
/// [--csv PATH] [--md PATH]`.
pub fn bench(args: &BenchArgs) -> u8 {
    if let Some(spec) = &args.probe_memory {
        return probe(args, spec);
    }
    if args.yard {
        return yard(args);
    }
    let (scenario, config) = match plan(args) {
        Ok(p) => p,
        Err(e) => return fail_input(&e),
    };
    let reserve = |p: &Option<PathBuf>| p.as_deref().map(OutputFile::reserve).transpose();
    let (csv, md) = match (reserve(&args.csv), reserve(&args.md)) {
        (Ok(c), Ok(m)) => (c, m),
        (Err(e), _) | (_, Err(e)) => return fail_input(&e),
    };
    let terminal = std::io::stderr().is_terminal();
    let mut progress = |what: &str| {
        if terminal {
            eprint!("\r\x1b[2Kbench: {what}");
        }
    };
    let report = run_bench(&scenario, &config, &mut progress);
    if terminal {
        eprint!("\r\x1b[2K");
    }
    match report {
        Ok(r) => {
            print!("{}", text::render(&r));
            let written = [
                csv.map(|out| csv::write_csv(out, &r)),
                md.map(|out| markdown::write_markdown(out, &r, &Provenance::detect())),
            ];
            match written.into_iter().flatten().find_map(Result::err) {
                Some(e) => fail_input(&e),
                None => EXIT_PASS,
            }
        }
        Err(e) => fail_input(&e),
    }
}

/// `nhfork bench [FILE] --probe-memory SPEC`: one world's peak resident bytes on stdout.
fn probe(args: &BenchArgs, spec: &str) -> u8 {
    let peak = scenario_of(args).and_then(|s| probe_world(&s, parse_probe(spec)?));
    match peak {
        Ok(bytes) => {
            println!("{bytes}");
            EXIT_PASS
        }
        Err(e) => fail_input(&e),
    }
}

/// The scenario file given, or the embedded one.
fn scenario_of(args: &BenchArgs) -> Result<Scenario, String> {
    match &args.file {
        Some(path) => Scenario::from_file(path).map_err(|e| e.to_string()),
        None => Ok(Scenario::embedded_default()),
    }
}

fn plan(args: &BenchArgs) -> Result<(Scenario, BenchConfig), String> {
    let scenario = scenario_of(args)?;
    let mut config = if args.quick {
        BenchConfig::quick()
    } else {
        BenchConfig::default()
    };
    // The rapier methods that run the scenario (the sleigh has no Chetayev formulation, and
    // walls only run where `MethodInfo::handles_walls` says so).
    config.methods.retain(|m| m.check(&scenario.system).is_ok());
    if let Some(names) = &args.methods {
        config.methods = engine_methods(names)?;
    }
    if config.methods.is_empty() {
        let why = BenchConfig::default()
            .methods
            .iter()
            .find_map(|m| m.check(&scenario.system).err())
            .unwrap_or_default();
        return Err(format!(
            "{} ({}): no rapier method runs this scenario: {why}",
            scenario.name, scenario.origin
        ));
    }
    let at_least_one = |v: Option<usize>, what: &str| match v {
        Some(0) => Err(format!("--{what} must be at least 1")),
        _ => Ok(v),
    };
    if let Some(k) = at_least_one(args.samples, "samples")? {
        config.rounds = k;
    }
    if let Some(k) = at_least_one(args.scale_samples, "scale-samples")? {
        config.scale_rounds = k;
    }
    if let Some(s) = at_least_one(args.steps, "steps")? {
        config.steps = s;
    }
    if let Some(counts) = &args.counts {
        if counts.is_empty() || counts.contains(&0) {
            return Err("--counts: each count must be at least 1".to_string());
        }
        config.counts = counts.clone();
    }
    // The resident set is measured in children of this same binary.
    config.resident = std::env::current_exe().ok().map(|exe| ResidentProbe {
        exe,
        scenario: args.file.clone(),
    });
    Ok((scenario, config))
}

/// `nhfork bench --yard [--quick] [--samples K] [--steps S] [--md PATH]`: the game-sized
/// yard ([`crate::bench::yard`]), its record printed and, with `--md`, written.
fn yard(args: &BenchArgs) -> u8 {
    let config = match yard_plan(args) {
        Ok(c) => c,
        Err(e) => return fail_input(&e),
    };
    let md = match args.md.as_deref().map(OutputFile::reserve).transpose() {
        Ok(m) => m,
        Err(e) => return fail_input(&e),
    };
    let terminal = std::io::stderr().is_terminal();
    let mut progress = |what: &str| {
        if terminal {
            eprint!("\r\x1b[2Kbench --yard: {what}");
        }
    };
    let report = run_yard(&config, &mut progress);
    if terminal {
        eprint!("\r\x1b[2K");
    }
    match report {
        Ok(r) => {
            let provenance = Provenance::detect();
            print!("{}", yard::markdown::render(&r, &provenance));
            match md.map(|out| yard::markdown::write_markdown(out, &r, &provenance)) {
                Some(Err(e)) => fail_input(&e),
                _ => EXIT_PASS,
            }
        }
        Err(e) => fail_input(&e),
    }
}

/// The yard's configuration from the arguments; the options that measure forks are refused.
fn yard_plan(args: &BenchArgs) -> Result<YardConfig, String> {
    let refused = [
        (args.file.is_some(), "a scenario file"),
        (args.methods.is_some(), "--methods"),
        (args.scale_samples.is_some(), "--scale-samples"),
        (args.counts.is_some(), "--counts"),
        (args.csv.is_some(), "--csv"),
    ];
    if let Some((_, what)) = refused.iter().find(|(given, _)| *given) {
        return Err(format!(
            "--yard measures its own world, in every variant: {what} does not apply to it"
        ));
    }
    let mut config = if args.quick {
        YardConfig::tiny()
    } else {
        YardConfig::default()
    };
    match args.samples {
        Some(0) => return Err("--samples must be at least 1".to_string()),
        Some(k) => config.rounds = k,
        None => {}
    }
    match args.steps {
        Some(0) => return Err("--steps must be at least 1".to_string()),
        Some(s) => config.steps = s,
        None => {}
    }
    Ok(config)
}
