//! `nhfork bench`: argument checking and the printed tables; the measuring is
//! [`crate::bench`].

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;

use super::{EXIT_INPUT, EXIT_PASS};
use crate::bench::record::{self, Provenance};
use crate::bench::resident::{ResidentProbe, parse_probe};
use crate::bench::{
    BenchConfig, BenchReport, FLAT_FROM, FLAT_WITHIN, Stats, engine_methods, probe_world, run_bench,
};
use crate::record::OutputFile;
use crate::scenario::Scenario;
use crate::scenario::SystemKind;

/// Arguments of `nhfork bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Scenario file (TOML) whose fork, dt and [rapier] settings are measured; default: the
    /// embedded paper scenario.
    file: Option<PathBuf>,
    /// Measure only these rapier methods (comma-separated); default: every rapier method.
    #[arg(long, value_delimiter = ',')]
    methods: Option<Vec<String>>,
    /// Rounds of the one-fork measurement [default: 15].
    #[arg(long, value_name = "K")]
    samples: Option<usize>,
    /// Rounds of each measurement with more than one fork [default: 15].
    #[arg(long, value_name = "K")]
    scale_samples: Option<usize>,
    /// Timed steps per batch with one fork; with N forks, max(20, S / N) [default: 20000].
    #[arg(long, value_name = "S")]
    steps: Option<usize>,
    /// Numbers of forks per world for the scaling table (comma-separated)
    /// [default: 1,10,100,1000,10000].
    #[arg(long, value_delimiter = ',', value_name = "N")]
    counts: Option<Vec<usize>>,
    /// A short run (3 rounds of 50 steps, 1 and 10 forks), for tests; other options override.
    #[arg(long)]
    quick: bool,
    /// Write the scaling table as CSV (a row per method and N) to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the tables as markdown, with the machine, date, commit and crate versions.
    #[arg(long)]
    md: Option<PathBuf>,
    /// The child's side of the resident-set measurement: build one world
    /// (SUBJECT:COUNT:WARMUP:STEPS), step it, print the peak resident bytes.
    #[arg(long, hide = true, value_name = "SPEC")]
    probe_memory: Option<String>,
}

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
            print!("{}", render(&r));
            let written = [
                csv.map(|out| out.write_text(&record::csv(&r))),
                md.map(|out| out.write_text(&record::markdown(&r, &Provenance::detect()))),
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

/// A cost in nanoseconds: whole above 100, else with one decimal.
fn ns(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn ratio(x: f64) -> String {
    format!("{x:.2}")
}

fn or_dash(s: Option<Stats>, f: impl Fn(&Stats) -> String) -> String {
    s.as_ref().map_or_else(|| "-".to_string(), f)
}

/// Section 4: each row's spread from [`FLAT_FROM`] forks up, and its verdict.
fn flatness(r: &BenchReport, w: usize) -> String {
    let mut out = format!(
        "4. Flat per-fork cost from N = {FLAT_FROM}: largest / smallest median over the sizes \
         (of the ratio to bare; of ns per step for a bare row, rapier's own), flat if at most \
         {FLAT_WITHIN}\n"
    );
    for row in &r.rows {
        let line = match row.spread_from(FLAT_FROM) {
            Some(s) => format!(
                "{:.2} ({:.2} at N = {}, {:.2} at N = {}): {}",
                s.factor(),
                s.low.1,
                s.low.0,
                s.high.1,
                s.high.0,
                if s.is_flat() { "flat" } else { "not flat" }
            ),
            None => "- (fewer than two sizes measured)".to_string(),
        };
        let _ = writeln!(out, "{:<w$}  {line}", row.name);
    }
    out.push('\n');
    out
}

/// Section 5: peak resident bytes per fork, if measured.
fn resident(r: &BenchReport, w: usize, units: &str) -> String {
    let measured = r
        .rows
        .iter()
        .any(|row| row.scaling.iter().any(|s| s.resident_per_fork.is_some()));
    if !measured {
        return String::new();
    }
    let mut out = format!(
        "5. N {units} per world: peak resident bytes per fork over the bare world's (a bare \
         row: over the process without a world), a child process per world\n"
    );
    for row in &r.rows {
        let _ = write!(out, "{:<w$}", row.name);
        for s in &row.scaling {
            let cell = s
                .resident_per_fork
                .map_or("-".to_string(), |b| format!("{b:.0}"));
            let _ = write!(out, "  {cell:>8}");
        }
        let _ = writeln!(out);
    }
    out.push('\n');
    out
}

/// Section 6, with the `parallel` feature: one thread's time over all threads'.
fn speedup(r: &BenchReport, w: usize) -> String {
    if r.rows.iter().all(|row| row.speedup.is_empty()) {
        return String::new();
    }
    let mut out = format!(
        "6. Speedup on {} threads (feature `parallel`): one thread's time over all threads', \
         median of per-round ratios\n",
        r.machine.threads
    );
    for row in &r.rows {
        let _ = write!(out, "{:<w$}", row.name);
        for (n, s) in &row.speedup {
            let _ = write!(out, "  N = {n}: {:>5}", or_dash(*s, |s| ratio(s.median)));
        }
        let _ = writeln!(out);
    }
    out.push('\n');
    out
}

/// The report as plain text tables.
pub fn render(r: &BenchReport) -> String {
    let c = &r.config;
    let (unit, units, bodies) = match r.system {
        SystemKind::Fork => ("fork", "forks", "two bodies"),
        SystemKind::Sleigh => ("sleigh", "sleighs", "one body"),
    };
    let mut out = String::new();
    let w = r
        .rows
        .iter()
        .map(|row| row.name.len())
        .chain(
            r.geometric_vs_motor
                .iter()
                .map(|p| 3 + p.numerator.len() + p.denominator.len()),
        )
        .max()
        .unwrap_or(0)
        .max(8);
    let _ = writeln!(
        out,
        "nhfork bench: cost per step of the rapier methods and of a bare rapier step"
    );
    let _ = writeln!(
        out,
        "machine:  {} ({} threads available; {})",
        r.machine.cpu,
        r.machine.threads,
        crate::bench::threading()
    );
    let _ = writeln!(out, "scenario: {}, dt = {}", r.scenario, r.dt);
    let _ = writeln!(
        out,
        "one {unit}: {} rounds of {} timed steps after {} untimed",
        c.rounds,
        c.steps_for(1),
        c.warmup_for(1).min(r.world_life / 2)
    );
    let _ = writeln!(
        out,
        "N {units}: {} rounds of max({}, {} / N) timed steps after max(2, {} / N) untimed",
        c.scale_rounds, c.min_steps, c.steps, c.warmup
    );
    let _ = writeln!(
        out,
        "Each measurement builds its world afresh (not timed); a world that reaches the \
         scenario's duration ({} steps) is rebuilt and warmed up again, off the clock.",
        r.world_life
    );
    let _ = writeln!(
        out,
        "Each round measures every row once, in an order rotating from round to round; a ratio \
         is the median over rounds of that round's ratio."
    );
    let _ = writeln!(
        out,
        "floor-*: the bare world with each body's velocity written back unchanged through \
         RigidBodySet::get_mut before every step: what rapier charges any plugin that sets \
         velocities (it handles each such body as a user change)."
    );
    let _ = writeln!(
        out,
        "motor-floor-*: the motor world with its frames never re-aligned, so rapier never \
         rebuilds its joints: what rapier's own solve of the motors costs (not a valid scheme: \
         the knife edges keep their first directions)."
    );
    let _ = writeln!(out);

    let _ = writeln!(
        out,
        "1. One {unit} ({bodies}) per world: ns per step over {} rounds",
        c.rounds
    );
    let _ = writeln!(
        out,
        "{:<w$}  {:>9}  {:>9}  {:>19}  {:>9}  {:>13}",
        "method", "median", "min", "q1-q3 (IQR/median)", "x bare", "q1-q3"
    );
    for row in &r.rows {
        let spread = or_dash(row.single, |s| {
            format!(
                "{}-{} ({:.0}%)",
                ns(s.q1),
                ns(s.q3),
                100.0 * s.relative_iqr()
            )
        });
        let (x, xq) = match (row.scheme.is_some() || row.floor, row.ratio) {
            (false, _) => ("1".to_string(), String::new()),
            (true, s) => (
                or_dash(s, |s| ratio(s.median)),
                or_dash(s, |s| format!("{}-{}", ratio(s.q1), ratio(s.q3))),
            ),
        };
        let _ = writeln!(
            out,
            "{:<w$}  {:>9}  {:>9}  {:>19}  {:>9}  {:>13}",
            row.name,
            or_dash(row.single, |s| ns(s.median)),
            or_dash(row.single, |s| ns(s.min)),
            spread,
            x,
            xq
        );
    }
    let _ = writeln!(out);
    for p in &r.geometric_vs_motor {
        let _ = writeln!(
            out,
            "{} / {} = {} per step (q1-q3 {})",
            p.numerator,
            p.denominator,
            or_dash(p.single, |s| ratio(s.median)),
            or_dash(p.single, |s| format!("{}-{}", ratio(s.q1), ratio(s.q3)))
        );
    }
    if !r.geometric_vs_motor.is_empty() {
        let _ = writeln!(out);
    }

    let header = |out: &mut String, title: &str| {
        let _ = writeln!(out, "{title}");
        let _ = write!(out, "{:<w$}", format!("N {units}"));
        for s in &c.counts {
            let _ = write!(out, "  {:>8}", s);
        }
        let _ = writeln!(out);
        let _ = write!(out, "{:<w$}", "steps/batch");
        for &n in &c.counts {
            let _ = write!(out, "  {:>8}", c.steps_for(n));
        }
        let _ = writeln!(out);
    };
    header(
        &mut out,
        &format!(
            "2. N {units} per world: ns per {unit}-step (batch time / (steps * N)), median over rounds"
        ),
    );
    for row in &r.rows {
        let _ = write!(out, "{:<w$}", row.name);
        for s in &row.scaling {
            let _ = write!(
                out,
                "  {:>8}",
                or_dash(s.ns_per_fork_step, |s| ns(s.median))
            );
        }
        let _ = writeln!(out);
    }
    let _ = writeln!(out);
    header(
        &mut out,
        &format!(
            "3. N {units} per world: ratio to the bare world of the same precision, median over rounds"
        ),
    );
    for row in r
        .rows
        .iter()
        .filter(|row| row.scheme.is_some() || row.floor)
    {
        let _ = write!(out, "{:<w$}", row.name);
        for s in &row.scaling {
            let _ = write!(out, "  {:>8}", or_dash(s.ratio, |s| ratio(s.median)));
        }
        let _ = writeln!(out);
    }
    for p in &r.geometric_vs_motor {
        let _ = write!(
            out,
            "{:<w$}",
            format!("{} / {}", p.numerator, p.denominator)
        );
        for (_, s) in &p.scaling {
            let _ = write!(out, "  {:>8}", or_dash(*s, |s| ratio(s.median)));
        }
        let _ = writeln!(out);
    }

    let _ = writeln!(out);
    out.push_str(&flatness(r, w));
    out.push_str(&resident(r, w, units));
    out.push_str(&speedup(r, w));

    let notes: Vec<String> = r
        .rows
        .iter()
        .flat_map(|row| {
            let rebuilt = (row.rebuilds > 0).then(|| {
                format!(
                    "{}: world rebuilt {} time(s) after a failed step (not timed); first: {}",
                    row.name,
                    row.rebuilds,
                    row.first_error.as_deref().unwrap_or("?")
                )
            });
            let failed = row
                .failure
                .as_ref()
                .map(|f| format!("{}: not measured from then on: {f}", row.name));
            rebuilt.into_iter().chain(failed)
        })
        .collect();
    let _ = writeln!(out);
    if notes.is_empty() {
        let _ = writeln!(out, "No step failed; no world was rebuilt.");
    } else {
        for n in notes {
            let _ = writeln!(out, "note: {n}");
        }
    }
    let _ = writeln!(
        out,
        "Wall time: {:.2} s (construction and warm-up included).",
        r.wall.as_secs_f64()
    );
    out
}
