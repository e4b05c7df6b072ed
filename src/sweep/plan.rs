//! What a sweep runs, checked before anything runs: the methods, the dt list and the sampling
//! interval they share, and the tolerances of the adaptive method.

use std::time::Duration;

use crate::methods::{self, MethodInfo, MethodName};
use crate::reference::Adaptive;
use crate::reference::bodies::BodiesChaplygin;
use crate::reference::sleigh::SleighChaplygin;
use crate::scenario::Scenario;

/// The name of the adaptive method, swept over its tolerance instead of dt.
pub const ADAPTIVE: &str = "chaplygin";

/// The default dt list: 1/30 · 2^-k for k = 0..7.
pub fn default_dts() -> Vec<f64> {
    (0..8).map(|k| 1.0 / 30.0 / f64::from(1u32 << k)).collect()
}

/// The default tolerances of the adaptive method: rtol = atol = 1e-4 … 1e-12, a decade apart.
pub fn default_tolerances() -> Vec<f64> {
    TOLERANCES[..9].iter().map(|(t, _)| *t).collect()
}

/// The adaptive method at a tolerance, as a method the run loop can build.
macro_rules! adaptive_table {
    ($($tol:literal),* $(,)?) => {
        [$(
            ($tol, MethodInfo {
                name: ADAPTIVE,
                summary: concat!("Chaplygin equations, adaptive DOP853 at rtol = atol = ", stringify!($tol)),
                fixed_step: false,
                engine: None,
                fork: Some(|s| Box::new(Adaptive::new(s, $tol))),
                sleigh: Some(|s| Box::new(SleighChaplygin::new(s, $tol))),
                bodies: Some(|s| Box::new(BodiesChaplygin::new(s, $tol))),
            }),
        )*]
    };
}

/// Every tolerance the sweep can run the adaptive method at (the last two serve as tight
/// references).
static TOLERANCES: [(f64, MethodInfo); 11] = adaptive_table!(
    1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14
);

/// The tolerance of the reference of the adaptive sweep where the scene's reference is the
/// adaptive method itself (at 1e-12, the sweep's tightest point): two decades tighter.
pub const TIGHT_REFERENCE_TOLERANCE: f64 = 1e-14;

/// The adaptive method at `tolerance`, if the sweep knows that tolerance.
pub fn adaptive_at(tolerance: f64) -> Option<&'static MethodInfo> {
    TOLERANCES
        .iter()
        .find(|(t, _)| (t / tolerance - 1.0).abs() < 1e-9)
        .map(|(_, m)| m)
}

/// The tolerances [`adaptive_at`] knows, for messages.
fn known_tolerances() -> String {
    TOLERANCES
        .iter()
        .map(|(t, _)| format!("{t:e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What to sweep.
#[derive(Clone, Debug)]
pub struct SweepConfig {
    /// The steps of the fixed-step methods, largest first by convention (any order works).
    pub dts: Vec<f64>,
    /// The tolerances (rtol = atol) of the adaptive method.
    pub tolerances: Vec<f64>,
    /// The methods; None: the scenario's fixed-step methods and the adaptive one.
    pub methods: Option<Vec<&'static MethodInfo>>,
    /// Each point is timed until its timed runs add up to at least this.
    pub min_time: Duration,
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            dts: default_dts(),
            tolerances: default_tolerances(),
            methods: None,
            min_time: Duration::from_millis(200),
        }
    }
}

/// One point to run: a method at a step or a tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Precision {
    /// A fixed step, in seconds.
    Dt(f64),
    /// rtol = atol of the adaptive method.
    Tolerance(f64),
}

impl Precision {
    /// `dt` or `tolerance`, as in the CSV.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Dt(_) => "dt",
            Self::Tolerance(_) => "tolerance",
        }
    }

    /// The step or the tolerance.
    pub fn value(&self) -> f64 {
        match self {
            Self::Dt(v) | Self::Tolerance(v) => *v,
        }
    }
}

/// The methods named on the command line, checked against the scenario.
pub fn methods_by_name(
    scenario: &Scenario,
    names: &[String],
) -> Result<Vec<&'static MethodInfo>, String> {
    let mut methods: Vec<&'static MethodInfo> = Vec::new();
    for name in names {
        let m = MethodName::lookup(name.trim()).map_err(|e| format!("--methods: {e}"))?;
        if !(m.fixed_step || m.name == ADAPTIVE) {
            return Err(format!(
                "--methods: `{}` has neither a step nor a tolerance to sweep",
                m.name
            ));
        }
        if let Err(why) = m.check(&scenario.system) {
            return Err(format!(
                "--methods: {} ({}): {why}",
                scenario.name, scenario.origin
            ));
        }
        if !methods.iter().any(|k| k.name == m.name) {
            methods.push(m);
        }
    }
    Ok(methods)
}

/// The sampling interval every dt divides: the largest dt, when each dt divides it.
pub fn sample_interval(dts: &[f64]) -> Result<f64, String> {
    if dts.is_empty() {
        return Err("--dts: the list is empty".into());
    }
    if let Some(bad) = dts.iter().find(|dt| !(dt.is_finite() && **dt > 0.0)) {
        return Err(format!("--dts: {bad} is not a positive finite step"));
    }
    let largest = dts.iter().copied().fold(0.0, f64::max);
    for dt in dts {
        let ratio = largest / dt;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return Err(format!(
                "--dts: {dt} does not divide the largest step {largest}; the samples, at every \
                 {largest} s, must fall on every method's steps (use steps such as 1/30 · 2^-k)"
            ));
        }
    }
    Ok(largest)
}

/// A checked sweep: the scenario at the sweep's sampling interval, and every point in order.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    /// The scenario as loaded.
    pub scenario: Scenario,
    /// The sampling interval of every run, a whole multiple of every dt.
    pub sample_every: f64,
    /// The points, method by method, each method's precisions in the order given.
    pub points: Vec<(&'static MethodInfo, Precision)>,
    /// As configured.
    pub min_time: Duration,
}

impl SweepPlan {
    /// Checks `config` against `scenario`.
    pub fn new(scenario: &Scenario, config: &SweepConfig) -> Result<Self, String> {
        let sample_every = sample_interval(&config.dts)?;
        for dt in &config.dts {
            scenario
                .with_timing(*dt, sample_every)
                .map_err(|e| format!("--dts: {e} ({})", scenario.origin))?;
        }
        for tol in &config.tolerances {
            if adaptive_at(*tol).is_none() {
                return Err(format!(
                    "tolerance {tol:e} is not one the sweep runs at ({})",
                    known_tolerances()
                ));
            }
        }
        let methods = match &config.methods {
            Some(m) => m.clone(),
            None => methods::of(scenario)
                .into_iter()
                .filter(|m| m.fixed_step || m.name == ADAPTIVE)
                .collect(),
        };
        if methods.is_empty() {
            return Err(format!(
                "{} ({}): no method to sweep",
                scenario.name, scenario.origin
            ));
        }
        let mut points = Vec::new();
        for m in methods {
            if m.fixed_step {
                points.extend(config.dts.iter().map(|dt| (m, Precision::Dt(*dt))));
            } else {
                points.extend(
                    config
                        .tolerances
                        .iter()
                        .map(|t| (m, Precision::Tolerance(*t))),
                );
            }
        }
        Ok(Self {
            scenario: scenario.clone(),
            sample_every,
            points,
            min_time: config.min_time,
        })
    }
}
