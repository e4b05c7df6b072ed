//! A game-sized world (`nhfork bench --yard`): a yard with four walls, 100 vehicles (the
//! roller racer's tractor and trailer, with cuboid colliders and rapier's revolute between
//! them) and 1,000 plain dynamic boxes, at dt = 1/60 for 10 s of play, in one `rapier2d-f64`
//! world. The same world is stepped in five variants:
//!
//! - `rapier-geometric-f64`: the plugin's knife edges, one at each body's centre along its x
//!   axis, stepped by [`NonholonomicSolver::step_pipeline`] with the geometric step (the
//!   plugin finds the contacts of the knife edges' bodies and solves them with the joints);
//! - `rapier-projection-f64`: the same with the projection integrator;
//! - `rapier-geometric-f64, rapier's contacts`: the geometric step by
//!   [`NonholonomicSolver::step`], which leaves every contact to rapier's solver and carries
//!   its impulses through the step's end projection (what the plugin costs without its impact
//!   law); the hitches are left to rapier too ([`RapierJoints::None`]), whose contact solve
//!   must share each push between tractor and trailer;
//! - `rapier-motor-f64`: each knife edge as rapier's own velocity motor to the ground,
//!   re-aligned every frame (the engine's motor scheme), rapier solving everything;
//! - `bare-f64`: the knife edges removed: the same bodies, colliders, hitches and drive.
//!
//! Each tractor is driven, as a game would drive it each frame from its state: a cruise
//! control's force along its heading (to 1.5 m/s) and a steering torque that swings with a
//! period of 4 s, each vehicle at its own phase. The vehicles start in rows, each under a band
//! of boxes in a grid, heading 20° into it, and spend the 10 s pushing boxes, each other and
//! the walls. The boxes are damped (the ground's drag seen from above); the vehicles are not.
//!
//! # How it measures
//!
//! As [`super::run_bench`] does: every round steps each variant once, in an order rotating from
//! round to round ([`super::rotated`]); each timed run builds its world afresh off the clock and
//! times the whole 10 s, and the ratios are the medians of the per-round ratios, with their
//! quartiles ([`super::ratio_stats`]). Before the rounds, an untimed pass steps each variant
//! through the 10 s once and watches, after every step, the knife edges' residuals, the hitches'
//! gaps and the deepest penetration of two colliders ([`Watch`]).
//!
//! A variant whose step fails (the plugin returns an error) is reported with the step, the
//! time and the error, and its world stops there. Then every variant is timed only over the
//! steps all of them made ([`YardReport::timed_steps`]), so that the ratios still compare the
//! same stretch of play; the record says so.
//!
//! The goals: the knife-edge world (geometric) costs at most [`GOAL_VS_BARE`] × the world with
//! the knife edges removed, and less than the world on rapier's motors.
//!
//! ```
//! use nhfork::bench::yard::{Variant, YardConfig, run_yard};
//!
//! let config = YardConfig::tiny();
//! let report = run_yard(&config, &mut |_| {}).unwrap();
//! let geometric = report.row(Variant::Geometric).unwrap();
//! assert!(geometric.failure.is_none(), "{:?}", geometric.failure);
//! assert_eq!(geometric.watch.steps, config.steps);
//! assert!(report.ratio(Variant::Geometric, Variant::Bare).unwrap().median.is_finite());
//! ```
//!
//! [`NonholonomicSolver::step_pipeline`]: crate::joints::f64::NonholonomicSolver::step_pipeline
//! [`NonholonomicSolver::step`]: crate::joints::f64::NonholonomicSolver::step
//! [`RapierJoints::None`]: crate::joints::f64::RapierJoints::None

pub mod layout;
pub mod markdown;
mod watch;
mod world;

use std::time::{Duration, Instant};

use super::{Machine, Rounds, Stats, ratio_stats, rotated, stats};
pub use layout::Layout;
pub use watch::Watch;
use world::YardWorld;

/// The goal for the knife-edge world's cost over the bare world's.
pub const GOAL_VS_BARE: f64 = 1.5;

/// One variant of the yard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The knife edges removed.
    Bare,
    /// The plugin's knife edges, geometric step.
    Geometric,
    /// The plugin's knife edges, projection integrator.
    Projection,
    /// The plugin's knife edges, geometric step, with every contact and the hitches left to
    /// rapier (`NonholonomicSolver::step`: rapier's contact impulses carried through the
    /// step's end projection, not the plugin's impact law).
    GeometricRapierContacts,
    /// Rapier's own velocity motors as the knife edges.
    Motor,
}

impl Variant {
    /// Every variant, in the report's order.
    pub const ALL: [Variant; 5] = [
        Self::Bare,
        Self::Geometric,
        Self::Projection,
        Self::GeometricRapierContacts,
        Self::Motor,
    ];

    /// The name in the report, the registry's name of the rapier method it steps.
    pub fn name(self) -> &'static str {
        match self {
            Self::Bare => "bare-f64",
            Self::Geometric => "rapier-geometric-f64",
            Self::Projection => "rapier-projection-f64",
            Self::GeometricRapierContacts => "rapier-geometric-f64, rapier's contacts",
            Self::Motor => "rapier-motor-f64",
        }
    }

    /// True for the plugin's variants.
    pub fn has_plugin(self) -> bool {
        matches!(
            self,
            Self::Geometric | Self::Projection | Self::GeometricRapierContacts
        )
    }
}

/// The yard's size and how long it is measured.
#[derive(Clone, Debug, PartialEq)]
pub struct YardConfig {
    /// Rows of vehicles, each with its band of boxes.
    pub rows: usize,
    /// Vehicles per row.
    pub per_row: usize,
    /// Steps of each run (the untimed pass's and every timed run's).
    pub steps: usize,
    /// Timed rounds.
    pub rounds: usize,
    /// The step.
    pub dt: f64,
}

/// The default timed rounds.
pub const DEFAULT_YARD_ROUNDS: usize = 11;

impl Default for YardConfig {
    /// The game-sized yard: 10 rows of 10 vehicles, 1,000 boxes, 600 steps of 1/60 s,
    /// [`DEFAULT_YARD_ROUNDS`] rounds.
    fn default() -> Self {
        Self {
            rows: 10,
            per_row: 10,
            steps: 600,
            rounds: DEFAULT_YARD_ROUNDS,
            dt: 1.0 / 60.0,
        }
    }
}

impl YardConfig {
    /// A tiny yard for tests: 2 vehicles, 20 boxes, 2 rounds of 150 steps (2.5 s: the first
    /// tractor reaches a box at 2.4 s).
    pub fn tiny() -> Self {
        Self {
            rows: 1,
            per_row: 2,
            steps: 150,
            rounds: 2,
            ..Self::default()
        }
    }

    /// The vehicles in the yard.
    pub fn vehicles(&self) -> usize {
        self.rows * self.per_row
    }

    /// The boxes in the yard.
    pub fn boxes(&self) -> usize {
        self.vehicles() * layout::BOXES_PER_VEHICLE
    }

    /// Refuses a yard that cannot be measured.
    fn check(&self) -> Result<(), String> {
        if self.rows == 0 || self.per_row == 0 {
            return Err("the yard needs at least one vehicle".to_string());
        }
        if self.steps == 0 || self.rounds == 0 {
            return Err("rounds and steps must be at least 1".to_string());
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(format!("dt must be positive and finite, not {}", self.dt));
        }
        Ok(())
    }
}

/// A step that failed: which, when, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The step that failed, from 0.
    pub step: usize,
    /// The time at its start (s).
    pub time: f64,
    /// What failed.
    pub error: String,
}

/// One variant's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct VariantRow {
    /// The variant.
    pub variant: Variant,
    /// Nanoseconds per step over the common stretch ([`YardReport::timed_steps`]), one value
    /// per round (None where it was not timed).
    pub rounds: Rounds,
    /// The statistics of `rounds`.
    pub ns_per_step: Option<Stats>,
    /// Nanoseconds per step over the variant's own run (to its failure, or the whole run),
    /// one value per round.
    pub own_rounds: Rounds,
    /// The statistics of `own_rounds`.
    pub own_ns_per_step: Option<Stats>,
    /// The steps of the variant's own run.
    pub own_steps: usize,
    /// The untimed pass's worst figures.
    pub watch: Watch,
    /// The first failed step, if one failed.
    pub failure: Option<Failure>,
}

/// Everything one run of the yard measured.
#[derive(Clone, Debug)]
pub struct YardReport {
    /// Where it ran.
    pub machine: Machine,
    /// What was asked.
    pub config: YardConfig,
    /// One row per variant, in [`Variant::ALL`]'s order.
    pub rows: Vec<VariantRow>,
    /// The common stretch: the steps every variant made before its failure (all of them if
    /// none failed), over which every variant is timed and the ratios are taken.
    pub timed_steps: usize,
    /// The machine's one-minute load average as the run began (from /proc/loadavg; None where
    /// unreadable): above 1, something else was running.
    pub load: Option<f64>,
    /// Wall time of the whole run.
    pub wall: Duration,
}

/// The one-minute load average, from /proc/loadavg.
fn load_average() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

impl YardReport {
    /// The row of `variant`.
    pub fn row(&self, variant: Variant) -> Option<&VariantRow> {
        self.rows.iter().find(|r| r.variant == variant)
    }

    /// Over the common stretch: the median and quartiles over rounds of `a`'s time over `b`'s
    /// in the same round.
    pub fn ratio(&self, a: Variant, b: Variant) -> Option<Stats> {
        ratio_stats(&self.row(a)?.rounds, &self.row(b)?.rounds)
    }

    /// Over the whole run, for two variants that both made every step: as [`Self::ratio`].
    pub fn whole_ratio(&self, a: Variant, b: Variant) -> Option<Stats> {
        let (a, b) = (self.row(a)?, self.row(b)?);
        let whole = |r: &VariantRow| r.failure.is_none() && r.own_steps == self.config.steps;
        if !(whole(a) && whole(b)) {
            return None;
        }
        ratio_stats(&a.own_rounds, &b.own_rounds)
    }
}

/// Runs the yard: the untimed pass, then the timed rounds. `progress` is told what runs.
pub fn run_yard(config: &YardConfig, progress: &mut dyn FnMut(&str)) -> Result<YardReport, String> {
    let started = Instant::now();
    config.check()?;
    let load = load_average();
    let layout = Layout::new(config.rows, config.per_row);
    let mut rows: Vec<VariantRow> = (Variant::ALL.iter())
        .map(|&variant| {
            progress(&format!("watching {}", variant.name()));
            let (watch, failure) = watched(&layout, variant, config);
            VariantRow {
                variant,
                rounds: Vec::with_capacity(config.rounds),
                ns_per_step: None,
                own_rounds: Vec::with_capacity(config.rounds),
                own_ns_per_step: None,
                own_steps: failure.as_ref().map_or(config.steps, |f| f.step),
                watch,
                failure,
            }
        })
        .collect();
    let span = common_span(&rows);
    for round in 0..config.rounds {
        for i in rotated(rows.len(), round) {
            let row = &mut rows[i];
            let name = row.variant.name();
            progress(&format!("round {}/{}: {name}", round + 1, config.rounds));
            let (value, own) = time_row(row, &layout, config.dt, span);
            row.rounds.push(value);
            row.own_rounds.push(own);
        }
    }
    for row in &mut rows {
        row.ns_per_step = stats(&row.rounds);
        row.own_ns_per_step = stats(&row.own_rounds);
    }
    Ok(YardReport {
        machine: Machine::detect(),
        config: config.clone(),
        rows,
        timed_steps: span,
        load,
        wall: started.elapsed(),
    })
}

/// The steps every variant makes before its first failure (a variant that fails on its very
/// first step is left out: it cannot be timed at all).
fn common_span(rows: &[VariantRow]) -> usize {
    (rows.iter())
        .map(|r| r.own_steps)
        .filter(|&made| made > 0)
        .min()
        .unwrap_or(0)
}

/// One timed run of a row's variant: its ns per step over the common stretch and over its
/// own run. A failure the untimed pass did not meet is kept in the row.
fn time_row(
    row: &mut VariantRow,
    layout: &Layout,
    dt: f64,
    span: usize,
) -> (Option<f64>, Option<f64>) {
    if row.own_steps == 0 || span == 0 {
        return (None, None);
    }
    match timed(layout, row.variant, dt, (span, row.own_steps)) {
        Ok((common, own)) => (Some(common), Some(own)),
        Err(failure) => {
            row.failure.get_or_insert(failure);
            (None, None)
        }
    }
}

/// The untimed pass of one variant alone, as [`run_yard`] makes it first: its worst figures,
/// and its first failure. Deterministic: the same build gives the same figures bit for bit.
pub fn watch_variant(
    config: &YardConfig,
    variant: Variant,
) -> Result<(Watch, Option<Failure>), String> {
    config.check()?;
    let layout = Layout::new(config.rows, config.per_row);
    Ok(watched(&layout, variant, config))
}

/// The untimed pass of one variant: its worst figures, and its first failure.
fn watched(layout: &Layout, variant: Variant, config: &YardConfig) -> (Watch, Option<Failure>) {
    let mut world = YardWorld::new(layout, variant, config.dt);
    let mut watch = Watch::default();
    for step in 0..config.steps {
        let done = world.step().and_then(|()| watch.after_step(&world));
        if let Err(error) = done {
            let time = step as f64 * config.dt;
            return (watch, Some(Failure { step, time, error }));
        }
    }
    (watch, None)
}

/// One timed run of a variant: its world built off the clock, then `own` steps on it, the
/// clock read after the first `span` too; the nanoseconds per step over each, or the step that
/// failed.
fn timed(
    layout: &Layout,
    variant: Variant,
    dt: f64,
    (span, own): (usize, usize),
) -> Result<(f64, f64), Failure> {
    let mut world = YardWorld::new(layout, variant, dt);
    let mut at_span = Duration::ZERO;
    let start = Instant::now();
    for step in 0..own {
        world.step().map_err(|error| Failure {
            step,
            time: step as f64 * dt,
            error: format!("{error} (in a timed run)"),
        })?;
        if step + 1 == span {
            at_span = start.elapsed();
        }
    }
    let elapsed = start.elapsed();
    drop(world);
    let per_step = |d: Duration, n: usize| d.as_nanos() as f64 / n as f64;
    Ok((per_step(at_span, span), per_step(elapsed, own)))
}
