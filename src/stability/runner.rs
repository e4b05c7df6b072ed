//! The runs of the map: every scene is checked before anything runs, its reference is run once
//! at the scene's common sampling interval, then every (method, dt) cell is run and judged,
//! spread over worker threads (the longest runs first).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use super::judge::{Limits, SceneScale, classify};
use super::sampling::common_sample_every;
use super::{Cell, Row, SceneMap, StabilityConfig, StabilityReport, family_and_precision};
use crate::methods::MethodInfo;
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
    Ok(run_method(&at, s.reference))
}

/// Runs the map of every scenario under `config`. `progress` is called after each cell with
/// (cells done, cells in all, what was done). Refused before anything runs if a scene has no
/// common sampling interval or a method takes no dt.
pub fn run_stability(
    scenarios: &[Scenario],
    config: &StabilityConfig,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<StabilityReport, String> {
    let start = Instant::now();
    let planned = plan(scenarios, config)?;
    let references: Vec<MethodRun> = planned
        .iter()
        .map(|p| reference_run(p, &config.dts))
        .collect::<Result<_, _>>()?;
    let scales: Vec<SceneScale> = planned
        .iter()
        .zip(&references)
        .map(|(p, r)| SceneScale::of(&p.scenario, r))
        .collect();
    let limits: Vec<Limits> = scales
        .iter()
        .map(|s| Limits::of(&config.thresholds, s))
        .collect();

    let mut jobs: Vec<Job> = Vec::new();
    for (scene, p) in planned.iter().enumerate() {
        for row in 0..p.methods.len() {
            for (column, dt) in config.dts.iter().enumerate() {
                jobs.push(Job {
                    scene,
                    row,
                    column,
                    cost: p.scenario.duration / dt,
                });
            }
        }
    }
    // Longest first, so that no long run starts last on an otherwise idle machine.
    jobs.sort_by(|a, b| b.cost.total_cmp(&a.cost));

    let total = jobs.len();
    let next = AtomicUsize::new(0);
    let mut results: Vec<Option<Cell>> = vec![None; total];
    let workers = config.jobs.clamp(1, total.max(1));
    let (send, receive) = mpsc::channel::<(usize, Cell)>();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let send = send.clone();
            let (jobs, planned, references, limits, next) =
                (&jobs, &planned, &references, &limits, &next);
            let dts = &config.dts;
            scope.spawn(move || {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(i) else { break };
                    let p = &planned[job.scene];
                    let cell = run_cell(
                        p,
                        p.methods[job.row],
                        dts[job.column],
                        &references[job.scene],
                        &limits[job.scene],
                    );
                    if send.send((i, cell)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(send);
        for (done, (i, cell)) in receive.iter().enumerate() {
            let job = &jobs[i];
            let p = &planned[job.scene];
            let what = format!(
                "{} {} dt = {}",
                p.scenario.name, p.methods[job.row].name, config.dts[job.column]
            );
            results[i] = Some(cell);
            progress(done + 1, total, &what);
        }
    });

    // Per scene, per row, per dt.
    let mut grid: Vec<Vec<Vec<Option<Cell>>>> = planned
        .iter()
        .map(|p| vec![vec![None; config.dts.len()]; p.methods.len()])
        .collect();
    for (job, cell) in jobs.iter().zip(results) {
        grid[job.scene][job.row][job.column] = cell;
    }
    let scenes = planned
        .iter()
        .zip(references)
        .zip(scales.into_iter().zip(limits))
        .zip(grid)
        .map(|(((p, reference), (scale, limits)), rows)| {
            let s = &p.scenario;
            SceneMap {
                name: s.name.clone(),
                origin: s.origin.clone(),
                description: s.description.clone(),
                duration: s.duration,
                sample_every: p.sample_every,
                reference: s.reference,
                reference_stop: reference.stop.clone(),
                scale,
                limits,
                rows: p
                    .methods
                    .iter()
                    .zip(rows)
                    .map(|(&method, cells)| {
                        let (family, precision) = family_and_precision(method);
                        Row {
                            method,
                            family,
                            precision,
                            cells: cells
                                .into_iter()
                                .map(|c| c.expect("every cell was run"))
                                .collect(),
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    Ok(StabilityReport {
        dts: config.dts.clone(),
        thresholds: config.thresholds,
        scenes,
        wall: start.elapsed(),
    })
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
