//! Scenario files: loaded, validated, and turned into the one [`Scenario`] every method starts
//! from. Nothing runs until a file has passed every check here.

mod error;
mod load;
mod rapier;
mod schema;
mod system;

use std::collections::BTreeMap;

pub use error::ScenarioError;
pub use rapier::RapierSettings;
pub use system::{ForkScene, SleighScene, SystemKind, SystemScene};

use crate::methods::MethodInfo;

/// The default scenario, compiled into the binary.
pub const EMBEDDED_PAPER: &str = include_str!("../../comparisons/paper.toml");

/// Where the embedded scenario says it comes from in messages.
pub const EMBEDDED_ORIGIN: &str = "<embedded paper.toml>";

/// Per-method limits from `[tolerances.<method>]`; an absent key is not checked.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tolerances {
    /// Max over samples of the position error ([`crate::run::SampleMetrics::position_error`]).
    pub max_position_error: Option<f64>,
    /// Max over samples of the constraint violation
    /// ([`crate::run::SampleMetrics::constraint_violation`]).
    pub max_constraint_violation: Option<f64>,
    /// Max over samples of |E − E0| / |E0|.
    pub max_energy_drift: Option<f64>,
}

/// A validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Name (the file's stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The file it came from, for messages.
    pub origin: String,
    /// Simulated seconds.
    pub duration: f64,
    /// Step of the fixed-step methods.
    pub dt: f64,
    /// Sampling interval, a whole multiple of `dt`.
    pub sample_every: f64,
    /// The methods to run, in the file's order.
    pub methods: Vec<&'static MethodInfo>,
    /// The method every other is compared with.
    pub reference: &'static MethodInfo,
    /// The system (`system = "fork"` or `"sleigh"`) with its bodies, initial data and forces.
    pub system: SystemScene,
    /// Tolerances by method name.
    pub tolerances: BTreeMap<String, Tolerances>,
    /// Engine settings for the rapier methods.
    pub rapier: RapierSettings,
}

impl Scenario {
    /// Loads and validates a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        load::from_file(path)
    }

    /// Validates scenario text; `origin` names it in messages, and its stem is the default name.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        load::parse(text, origin)
    }

    /// The embedded paper scenario.
    pub fn embedded_default() -> Self {
        Self::parse(EMBEDDED_PAPER, EMBEDDED_ORIGIN).expect("the embedded paper.toml is valid")
    }

    /// Number of sampling intervals; samples are at k · sample_every for k = 0..=count.
    pub fn sample_intervals(&self) -> usize {
        (self.duration / self.sample_every).round() as usize
    }

    /// Time of sample k.
    pub fn sample_time(&self, k: usize) -> f64 {
        k as f64 * self.sample_every
    }

    /// Fixed steps per sampling interval.
    pub fn steps_per_sample(&self) -> usize {
        (self.sample_every / self.dt).round() as usize
    }

    /// Which system the scenario runs.
    pub fn kind(&self) -> SystemKind {
        self.system.kind()
    }

    /// True when no force acts, so that a closed form applies.
    pub fn is_inertial(&self) -> bool {
        self.system.is_inertial()
    }

    /// The fork of a fork scenario.
    ///
    /// # Panics
    ///
    /// On a sleigh scenario: a fork method built on one is a bug of its caller, since the
    /// registry and the loader only pair methods with the systems they apply to.
    pub fn fork(&self) -> &ForkScene {
        match &self.system {
            SystemScene::Fork(f) => f,
            SystemScene::Sleigh(_) => panic!("{} is a sleigh scenario, not a fork", self.name),
        }
    }

    /// The fork of a fork scenario, to change.
    ///
    /// # Panics
    ///
    /// On a sleigh scenario, as [`Scenario::fork`].
    pub fn fork_mut(&mut self) -> &mut ForkScene {
        match &mut self.system {
            SystemScene::Fork(f) => f,
            SystemScene::Sleigh(_) => panic!("{} is a sleigh scenario, not a fork", self.name),
        }
    }

    /// The sleigh of a sleigh scenario.
    ///
    /// # Panics
    ///
    /// On a fork scenario, as [`Scenario::fork`] on a sleigh.
    pub fn sleigh(&self) -> &SleighScene {
        match &self.system {
            SystemScene::Sleigh(s) => s,
            SystemScene::Fork(_) => panic!("{} is a fork scenario, not a sleigh", self.name),
        }
    }

    /// The same scenario running other methods.
    pub fn with_methods(&self, methods: Vec<&'static MethodInfo>) -> Self {
        Self {
            methods,
            ..self.clone()
        }
    }

    /// The same scenario with another step and sampling interval (for sweeps and stability
    /// maps); refused unless `sample_every` is a whole multiple of `dt` and the duration of
    /// `sample_every`, as a scenario file must be.
    pub fn with_timing(&self, dt: f64, sample_every: f64) -> Result<Self, String> {
        if !(dt > 0.0 && dt.is_finite() && sample_every.is_finite()) {
            return Err(format!("dt = {dt} must be positive and finite"));
        }
        if load::whole_multiple(sample_every, dt).is_none() {
            return Err(format!(
                "sample_every = {sample_every} is not a whole multiple of dt = {dt}"
            ));
        }
        if load::whole_multiple(self.duration, sample_every).is_none() {
            return Err(format!(
                "duration {} is not a whole multiple of sample_every = {sample_every}",
                self.duration
            ));
        }
        Ok(Self {
            dt,
            sample_every,
            ..self.clone()
        })
    }

    /// Tolerances for a method (all unchecked if the file gives none).
    pub fn tolerances_for(&self, method: &str) -> Tolerances {
        self.tolerances.get(method).copied().unwrap_or_default()
    }
}
