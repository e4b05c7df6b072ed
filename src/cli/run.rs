//! `nhfork run` and the no-argument default run.

use std::path::Path;

use super::{EXIT_FAIL, EXIT_INPUT, EXIT_PASS, RunArgs};
use crate::methods::MethodName;
use crate::record::{OutputFile, csv, rrd, table};
use crate::run::{Metrics, ScenarioRun, run_scenario};
use crate::scenario::{EMBEDDED_ORIGIN, EMBEDDED_PAPER, Scenario};

/// Where the no-argument run writes its recording.
pub const DEFAULT_RRD: &str = "nhfork-paper.rrd";

/// Everything a run needs, checked before anything runs.
struct Plan {
    scenarios: Vec<Scenario>,
    rrd: Option<OutputFile>,
    csv: Option<OutputFile>,
}

fn fail_input(message: &str) -> u8 {
    eprintln!("error: {message}");
    EXIT_INPUT
}

/// The no-argument run: the embedded paper scenario, recorded to [`DEFAULT_RRD`].
pub fn run_default() -> u8 {
    let scenario = match Scenario::parse(EMBEDDED_PAPER, EMBEDDED_ORIGIN) {
        Ok(s) => s,
        Err(e) => return fail_input(&e.to_string()),
    };
    let rrd = match OutputFile::reserve(Path::new(DEFAULT_RRD)) {
        Ok(f) => f,
        Err(e) => return fail_input(&e),
    };
    let code = execute(Plan {
        scenarios: vec![scenario],
        rrd: Some(rrd),
        csv: None,
    });
    if code != EXIT_INPUT {
        println!("Recording written to {DEFAULT_RRD}. To open it:");
        println!("  pip install rerun-sdk==0.36.3");
        println!("  rerun {DEFAULT_RRD}");
    }
    code
}

/// `nhfork run FILE... [--rrd] [--csv] [--methods]`.
pub fn run(args: &RunArgs) -> u8 {
    match plan(args) {
        Ok(p) => execute(p),
        Err(e) => fail_input(&e),
    }
}

fn plan(args: &RunArgs) -> Result<Plan, String> {
    let mut scenarios = Vec::new();
    for path in &args.files {
        let s = Scenario::from_file(path).map_err(|e| e.to_string())?;
        scenarios.push(match &args.methods {
            Some(names) => with_methods(s, names)?,
            None => s,
        });
    }
    if args.csv.is_some() {
        csv::system_of(&scenarios.iter().collect::<Vec<_>>())?;
    }
    let reserve =
        |p: &Option<std::path::PathBuf>| p.as_deref().map(OutputFile::reserve).transpose();
    Ok(Plan {
        scenarios,
        rrd: reserve(&args.rrd)?,
        csv: reserve(&args.csv)?,
    })
}

/// The scenario with the methods named on the command line instead of its own.
fn with_methods(s: Scenario, names: &[String]) -> Result<Scenario, String> {
    let mut methods = Vec::new();
    for name in names {
        let m = MethodName::lookup(name.trim()).map_err(|e| format!("--methods: {e}"))?;
        // The loader's rule: the system, the forces and the walls.
        if let Err(why) = m.check(&s.system) {
            return Err(format!(
                "--methods: {} ({}), a {} scenario: {why}",
                s.name,
                s.origin,
                s.kind()
            ));
        }
        if !methods.contains(&m.name) {
            methods.push(m.name);
        }
    }
    Ok(s.with_methods(methods))
}

fn execute(plan: Plan) -> u8 {
    let mut results: Vec<(ScenarioRun, Vec<Metrics>)> = Vec::new();
    for s in &plan.scenarios {
        let run = run_scenario(s);
        let metrics = run.metrics();
        print!("{}", table::summary(&run, &metrics));
        println!();
        results.push((run, metrics));
    }
    let all_pass = results
        .iter()
        .all(|(_, ms)| ms.iter().all(|m| m.verdict.ok()));
    let mut write_failed = false;
    if let Some(out) = plan.csv
        && let Err(e) = csv::write_csv(out, &results)
    {
        eprintln!("error: {e}");
        write_failed = true;
    }
    if let Some(out) = plan.rrd
        && let Err(e) = rrd::write_rrd(out, &results)
    {
        eprintln!("error: {e}");
        write_failed = true;
    }
    if write_failed {
        EXIT_INPUT
    } else if all_pass {
        EXIT_PASS
    } else {
        EXIT_FAIL
    }
}
