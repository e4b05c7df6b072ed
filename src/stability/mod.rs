//! The stability map (`nhfork stability`): every fixed-step method of each scenario at every
//! step size of a list, in f32 and f64 where the method comes in both, each run classified from
//! its own numbers as passed, diverged, lost constraint rank, stopped at the meeting of the
//! masses, or exceeded the scene's stability limits.
//!
//! - [`sampling`]: the one sampling interval per scene that every dt divides;
//! - [`judge`]: the scene's limits and the classification of one run ([`Outcome`]);
//! - [`runner`]: the runs, spread over threads, into a [`StabilityReport`];
//! - [`markdown`] and [`csv`]: the table and the file of numbers made from the report.
//!
//! The limits are stability thresholds, the same at every dt, not the files' `[tolerances]`:
//! those are measured at each file's own dt and would call a first-order method at 30 times
//! that step a failure of accuracy, not of stability. See [`Thresholds`].

pub mod csv;
pub mod judge;
pub mod markdown;
pub mod runner;
pub mod sampling;

use std::time::Duration;

pub use judge::{Exceedance, Limits, Outcome, Quantity, SceneScale, Thresholds, classify};
pub use runner::run_stability;
pub use sampling::common_sample_every;

use crate::method::Stop;

use crate::methods::{MethodInfo, all_methods};

/// The default step sizes: 1/30 · 2^-k for k = 0..7 (1/30 down to 1/3840).
pub fn default_dts() -> Vec<f64> {
    (0..8)
        .map(|k| (1.0 / 30.0) / f64::from(1u32 << k))
        .collect()
}

/// The fixed-step methods of the registry, in its order: the rows of every map by default.
pub fn fixed_step_methods() -> Vec<&'static MethodInfo> {
    all_methods().iter().filter(|m| m.fixed_step).collect()
}

/// What to run and how to judge it.
#[derive(Clone, Debug)]
pub struct StabilityConfig {
    /// Step sizes, the columns of each table, in the given order.
    pub dts: Vec<f64>,
    /// The methods, the rows of each table (fixed-step ones only); a method that needs an
    /// inertial scene is left out of scenes with forces.
    pub methods: Vec<&'static MethodInfo>,
    /// The stability limits.
    pub thresholds: Thresholds,
    /// Worker threads (at least 1).
    pub jobs: usize,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        Self {
            dts: default_dts(),
            methods: fixed_step_methods(),
            thresholds: Thresholds::default(),
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        }
    }
}

/// The precision a method computes in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// Single precision (rapier2d).
    F32,
    /// Double precision (rapier2d-f64, or a reference solver).
    F64,
}

impl Precision {
    /// `f32` or `f64`.
    pub fn label(self) -> &'static str {
        match self {
            Self::F32 => "f32",
            Self::F64 => "f64",
        }
    }
}

/// A method's name without its precision suffix, and its precision: `rapier-motor-f32` is
/// (`rapier-motor`, f32); a reference solver such as `chaplygin-rk4` is f64 only.
pub fn family_and_precision(method: &MethodInfo) -> (&'static str, Precision) {
    let name = method.name;
    match name.rsplit_once('-') {
        Some((family, "f32")) => (family, Precision::F32),
        Some((family, "f64")) => (family, Precision::F64),
        _ => (name, Precision::F64),
    }
}

/// One run of the map: one method at one dt.
#[derive(Clone, Debug)]
pub struct Cell {
    /// The step.
    pub dt: f64,
    /// The verdict.
    pub outcome: Outcome,
    /// Max position error against the reference over the samples both have (None if none).
    pub max_position_error: Option<f64>,
    /// Max constraint violation max(|v1·e_r|, |v2·e_φ|) over the samples.
    pub max_constraint_violation: f64,
    /// Max energy drift |E − E0| / |E0| over the samples.
    pub max_energy_drift: f64,
    /// The first sample at which a quantity passed its limit, whatever the verdict.
    pub first_exceeded: Option<Exceedance>,
    /// Steps taken.
    pub steps: u64,
    /// Time of the last sample the method reached.
    pub reached: f64,
    /// The method's own stop, if any.
    pub stop: Option<Stop>,
}

impl Cell {
    /// The verdict in words, with the stop and the first limit passed where they add to it.
    pub fn reason(&self) -> String {
        let exceeded = self
            .first_exceeded
            .as_ref()
            .map(|e| format!("; limits first passed: {e}"))
            .unwrap_or_default();
        match &self.outcome {
            Outcome::Passed => {
                format!("ran to t = {} within the limits", judge::time(self.reached))
            }
            Outcome::Met { detail, .. }
            | Outcome::Rested { detail, .. }
            | Outcome::Diverged { detail, .. }
            | Outcome::LostRank { detail, .. }
            | Outcome::Integrator { detail, .. } => format!("{detail}{exceeded}"),
            Outcome::Exceeded(e) => match &self.stop {
                Some(stop) => format!("{e}; later {stop}"),
                None => e.to_string(),
            },
        }
    }
}

/// One row of a table: a method in its precision, with one cell per dt.
#[derive(Clone, Debug)]
pub struct Row {
    /// The method.
    pub method: &'static MethodInfo,
    /// Its name without the precision suffix.
    pub family: &'static str,
    /// Its precision.
    pub precision: Precision,
    /// One per dt, in the order of [`StabilityReport::dts`].
    pub cells: Vec<Cell>,
}

/// The map of one scenario.
#[derive(Clone, Debug)]
pub struct SceneMap {
    /// The scenario's name.
    pub name: String,
    /// Where it came from.
    pub origin: String,
    /// Its description.
    pub description: String,
    /// Simulated seconds.
    pub duration: f64,
    /// The common sampling interval of every run of this scene.
    pub sample_every: f64,
    /// The reference every run is compared with.
    pub reference: &'static MethodInfo,
    /// The reference's own stop (e.g. the meeting of the masses), if any.
    pub reference_stop: Option<Stop>,
    /// The scene's scales, from the reference motion.
    pub scale: SceneScale,
    /// The limits derived from them.
    pub limits: Limits,
    /// One per method that applies, in the configuration's order.
    pub rows: Vec<Row>,
}

/// The whole map.
#[derive(Clone, Debug)]
pub struct StabilityReport {
    /// The columns.
    pub dts: Vec<f64>,
    /// The thresholds the limits came from.
    pub thresholds: Thresholds,
    /// One per scenario, in the given order.
    pub scenes: Vec<SceneMap>,
    /// Wall time of the whole computation.
    pub wall: Duration,
}

impl StabilityReport {
    /// Every cell, with its scene and row.
    pub fn cells(&self) -> impl Iterator<Item = (&SceneMap, &Row, &Cell)> {
        self.scenes.iter().flat_map(|s| {
            s.rows
                .iter()
                .flat_map(move |r| r.cells.iter().map(move |c| (s, r, c)))
        })
    }
}
