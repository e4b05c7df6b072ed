//! The run loop: every method of a scenario is advanced through the same sample times, and
//! what comes out is a [`ScenarioRun`] of samples. Metrics and all outputs are made from it.

mod measure;
mod metrics;

use crate::fork::ImpactEvent;
use std::time::{Duration, Instant};

pub use measure::{ConstraintResiduals, SampleMetrics};
pub use metrics::{Drifts, HorizonError, Metrics, Verdict, impact_time_error};

use crate::method::{Sample, Stop};

use crate::methods::{self, MethodInfo};
use crate::scenario::Scenario;

/// The samples of one method over one scenario.
#[derive(Clone, Debug)]
pub struct MethodRun {
    /// Which method.
    pub method: &'static MethodInfo,
    /// One per sample time, up to the stop if there was one.
    pub samples: Vec<Sample>,
    /// The early stop, if any.
    pub stop: Option<Stop>,
    /// Steps the method took.
    pub steps: u64,
    /// Wall time spent inside the method.
    pub wall: Duration,
    /// The impacts on walls the method located (the reference's; none without walls).
    pub impacts: Vec<ImpactEvent>,
}

/// Every method's samples over one scenario, with the reference's.
#[derive(Clone)]
pub struct ScenarioRun {
    /// The scenario.
    pub scenario: Scenario,
    /// The reference's samples (also in `runs` if the reference is among the methods).
    pub reference: MethodRun,
    /// The scenario's methods, in its order.
    pub runs: Vec<MethodRun>,
}

/// Runs one method through every sample time of the scenario.
///
/// # Panics
///
/// If the method does not run the scenario's system ([`MethodInfo::build`]), or reports a
/// sample of another system.
pub fn run_method(scenario: &Scenario, method: &'static MethodInfo) -> MethodRun {
    let n = scenario.sample_intervals();
    let mut samples = Vec::with_capacity(n + 1);
    let start = Instant::now();
    let mut solver = method.build(scenario);
    let mut stop = None;
    for k in 0..=n {
        match solver.advance_to(scenario.sample_time(k)) {
            Ok(s) if s.state.is_finite() => {
                assert!(
                    s.state.kind() == scenario.kind() && s.is_consistent(),
                    "{} reported a sample of another system in the {} scenario {}",
                    method.name,
                    scenario.kind(),
                    scenario.name
                );
                samples.push(s);
            }
            Ok(s) => {
                stop = Some(Stop {
                    t: s.t,
                    reason: crate::method::StopReason::Diverged {
                        detail: "non-finite state reported".into(),
                    },
                });
                break;
            }
            Err(s) => {
                stop = Some(s);
                break;
            }
        }
    }
    let wall = start.elapsed();
    MethodRun {
        method,
        samples,
        stop,
        steps: solver.steps(),
        wall,
        impacts: solver.impacts(),
    }
}

/// Runs the scenario's methods and its reference.
pub fn run_scenario(scenario: &Scenario) -> ScenarioRun {
    let runs: Vec<MethodRun> = methods::of(scenario)
        .into_iter()
        .map(|m| run_method(scenario, m))
        .collect();
    let reference = match runs.iter().find(|r| r.method.name == scenario.reference) {
        Some(r) => r.clone(),
        None => run_method(scenario, methods::reference_of(scenario)),
    };
    ScenarioRun {
        scenario: scenario.clone(),
        reference,
        runs,
    }
}

impl ScenarioRun {
    /// Metrics of every method against the reference, in the order of `runs`.
    pub fn metrics(&self) -> Vec<Metrics> {
        self.runs
            .iter()
            .map(|r| Metrics::of(&self.scenario, r, &self.reference))
            .collect()
    }
}
