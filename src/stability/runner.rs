//! The runs of the map: every scene is checked before anything runs, its reference is run once
//! at the scene's common sampling interval, then every (method, dt) cell is run and judged
//! on rayon's threads (the longest runs started first).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use super::judge::{Limits, SceneScale, classify};
use super::sampling::common_sample_every;
use super::{Cell, Row, SceneMap, StabilityConfig, StabilityReport, family_and_precision};
use crate::methods::{self, MethodInfo};
use crate::run::{MethodRun, Metrics, run_method};
use crate::scenario::Scenario;

/// A scene, checked: its timing at the common sampling interval and the methods that apply.
struct Planned {
    scenario: Scenario,
    sample_every: f64,
    methods: Vec<&'static MethodInfo>,
}

/// One cell to run.
struct Job {
    scene: usize,
    row: usize,
    column: usize,
    cost: f64,
}

fn plan(scenarios: &[Scenario], config: &StabilityConfig) -> Result<Vec<Planned>, String> {
    if config.dts.is_empty() {
        return Err("no dt given".into());
    }
    if let Some(m) = config.methods.iter().find(|m| !m.fixed_step) {
        return Err(format!(
            "`{}` takes no dt (it is not a fixed-step method), so it has no place in a map over dt",
            m.name
        ));
    }
    scenarios
        .iter()
        .map(|s| {
            let sample_every = common_sample_every(s, &config.dts)?;
            let methods = config
                .methods
                .iter()
                .copied()
                .filter(|m| m.check(&s.system).is_ok())
                .collect();
            Ok(Planned {
                scenario: s.clone(),
                sample_every,
                methods,
            })
        })
        // A scene that no method of the map runs (today, the walls') has no row to show.
        .filter(|p| p.as_ref().map_or(true, |p| !p.methods.is_empty()))
        .collect()
}

/// The reference's run at the scene's sampling interval: at its own dt when that divides the
/// interval, else at the smallest dt of the map (a reference takes a dt only if it is a
/// fixed-step method; the references of the files are not).
fn reference_run(p: &Planned, dts: &[f64]) -> Result<MethodRun, String> {
    let s = &p.scenario;
    let at = s
        .with_timing(s.dt, p.sample_every)
        .or_else(|_| {
            let finest = dts.iter().copied().fold(f64::INFINITY, f64::min);
            s.with_timing(finest, p.sample_every)
        })
        .map_err(|e| format!("{} ({}): reference: {e}", s.name, s.origin))?;
    Ok(run_method(&at, methods::reference_of(s)))
}

/// A planned scene with its reference run and the limits its cells are judged by.
struct Judged {
    planned: Planned,
    reference: MethodRun,
    scale: SceneScale,
    limits: Limits,
}

/// Runs the map of every scenario under `config`. `progress` is called after each cell, from
/// the thread that ran it, with (cells done, cells in all, what was done). Refused before
/// anything runs if a scene has no common sampling interval or a method takes no dt.
pub fn run_stability(
    scenarios: &[Scenario],
    config: &StabilityConfig,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<StabilityReport, String> {
    let start = Instant::now();
    let scenes: Vec<Judged> = plan(scenarios, config)?
        .into_iter()
        .map(|planned| {
            let reference = reference_run(&planned, &config.dts)?;
            let scale = SceneScale::of(&planned.scenario, &reference);
            let limits = Limits::of(&config.thresholds, &scale);
            Ok(Judged {
                planned,
                reference,
                scale,
                limits,
            })
        })
        .collect::<Result<_, String>>()?;
    let jobs = jobs(&scenes, &config.dts);
    let cells = run_cells(&scenes, &jobs, config, progress)?;
    let grid = grid(&scenes, &jobs, cells, config.dts.len());
    let maps = scenes
        .into_iter()
        .zip(grid)
        .map(|(scene, rows)| scene_map(scene, rows))
        .collect();
    Ok(StabilityReport {
        dts: config.dts.clone(),
        thresholds: config.thresholds,
        scenes: maps,
        wall: start.elapsed(),
    })
}

/// Every cell of every scene, the longest runs first, so that no long run starts last on an
/// otherwise idle machine.
fn jobs(scenes: &[Judged], dts: &[f64]) -> Vec<Job> {
    let mut jobs: Vec<Job> = Vec::new();
    for (scene, s) in scenes.iter().enumerate() {
        for row in 0..s.planned.methods.len() {
            for (column, dt) in dts.iter().enumerate() {
                let cost = s.planned.scenario.duration / dt;
                jobs.push(Job {
                    scene,
                    row,
                    column,
                    cost,
                });
            }
        }
    }
    jobs.sort_by(|a, b| b.cost.total_cmp(&a.cost));
    jobs
}

/// Runs every job on a pool of `config.jobs` threads; the cells in the jobs' order. The jobs
/// are handed out in their order (`par_bridge` takes them one at a time as threads free up).
fn run_cells(
    scenes: &[Judged],
    jobs: &[Job],
    config: &StabilityConfig,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Vec<Cell>, String> {
    let threads = config.jobs.clamp(1, jobs.len().max(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
    let done = AtomicUsize::new(0);
    let run = |(i, job): (usize, &Job)| {
        let s = &scenes[job.scene];
        let (method, dt) = (s.planned.methods[job.row], config.dts[job.column]);
        let cell = run_cell(&s.planned, method, dt, &s.reference, &s.limits);
        let what = format!("{} {} dt = {dt}", s.planned.scenario.name, method.name);
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, jobs.len(), &what);
        (i, cell)
    };
    let mut ran: Vec<(usize, Cell)> =
        pool.install(|| jobs.iter().enumerate().par_bridge().map(run).collect());
    ran.sort_by_key(|(i, _)| *i);
    Ok(ran.into_iter().map(|(_, cell)| cell).collect())
}

/// The cells per scene, per row, per dt.
fn grid(scenes: &[Judged], jobs: &[Job], cells: Vec<Cell>, dts: usize) -> Vec<Vec<Vec<Cell>>> {
    let mut grid: Vec<Vec<Vec<Option<Cell>>>> = scenes
        .iter()
        .map(|s| vec![vec![None; dts]; s.planned.methods.len()])
        .collect();
    for (job, cell) in jobs.iter().zip(cells) {
        grid[job.scene][job.row][job.column] = Some(cell);
    }
    let whole = |row: Vec<Option<Cell>>| -> Vec<Cell> {
        row.into_iter()
            .map(|c| c.expect("every cell was run"))
            .collect()
    };
    grid.into_iter()
        .map(|rows| rows.into_iter().map(whole).collect())
        .collect()
}

/// One scene's map: its reference, scale and limits, and a row per method.
fn scene_map(scene: Judged, rows: Vec<Vec<Cell>>) -> SceneMap {
    let Judged {
        planned: p,
        reference,
        scale,
        limits,
    } = scene;
    let s = &p.scenario;
    let rows = p
        .methods
        .iter()
        .zip(rows)
        .map(|(&method, cells)| {
            let (family, precision) = family_and_precision(method);
            Row {
                method,
                family,
                precision,
                cells,
            }
        })
        .collect();
    SceneMap {
        name: s.name.clone(),
        origin: s.origin.clone(),
        description: s.description.clone(),
        duration: s.duration,
        sample_every: p.sample_every,
        reference: methods::reference_of(s),
        reference_stop: reference.stop.clone(),
        scale,
        limits,
        rows,
    }
}

/// Runs and judges one method at one dt.
fn run_cell(
    p: &Planned,
    method: &'static MethodInfo,
    dt: f64,
    reference: &MethodRun,
    limits: &Limits,
) -> Cell {
    let s = p
        .scenario
        .with_timing(dt, p.sample_every)
        .expect("the timing was checked when the scene was planned");
    let run = run_method(&s, method);
    let metrics = Metrics::of(&s, &run, reference);
    let (outcome, first_exceeded) = classify(&run, &metrics, reference, limits, p.sample_every);
    Cell {
        dt,
        outcome,
        max_position_error: metrics.max_position_error,
        max_constraint_violation: metrics.max_constraint_violation,
        max_energy_drift: metrics.max_energy_drift,
        first_exceeded,
        steps: run.steps,
        reached: run.samples.last().map_or(0.0, |s| s.t),
        stop: run.stop,
    }
}
