//! One point of a sweep: a method run once to warm up and to be measured (these runs share
//! the machine), then timed (alone).

use std::time::Duration;

use super::{Failure, Measured, Outcome};
use crate::methods::MethodInfo;
use crate::run::{MethodRun, Metrics, run_method};
use crate::scenario::Scenario;

/// The failure of `run`, if it stopped earlier than the reference by more than one sample
/// interval: the rule of [`Metrics`]' verdicts. A stop the reference shares (the meeting of
/// the masses) is not a failure.
pub(super) fn early_stop(
    run: &MethodRun,
    reference: &MethodRun,
    sample_every: f64,
) -> Option<Failure> {
    let stop = run.stop.as_ref()?;
    let reference_end = reference.stop.as_ref().map_or(f64::INFINITY, |s| s.t);
    (stop.t < reference_end - sample_every).then(|| Failure {
        tag: stop.reason.tag().to_string(),
        t: Some(stop.t),
        reason: stop.to_string(),
    })
}

/// The measured numbers, or a failure if one is missing or not finite (so that no NaN reaches
/// a chart or a file).
fn measured(metrics: &Metrics, steps: u64, wall: Duration, repeats: usize) -> Outcome {
    let final_position_error = metrics.series.iter().rev().find_map(|m| m.position_error);
    let (Some(error), Some(final_error)) = (metrics.max_position_error, final_position_error)
    else {
        return Outcome::Failed(Failure {
            tag: "no-reference".into(),
            t: None,
            reason: "no sample to compare with the reference".into(),
        });
    };
    let values = [
        error,
        final_error,
        metrics.max_constraint_violation,
        metrics.max_energy_drift,
    ];
    if !values.iter().all(|v| v.is_finite()) {
        return Outcome::Failed(Failure {
            tag: "non-finite".into(),
            t: None,
            reason: format!(
                "a metric is not finite: error {error}, final error {final_error}, constraint \
                 {}, energy drift {}",
                metrics.max_constraint_violation, metrics.max_energy_drift
            ),
        });
    }
    let seconds = wall.as_secs_f64();
    Outcome::Measured(Measured {
        max_position_error: error,
        final_position_error: final_error,
        max_constraint_violation: metrics.max_constraint_violation,
        max_energy_drift: metrics.max_energy_drift,
        wall,
        repeats,
        steps_per_second: if seconds > 0.0 {
            steps as f64 / seconds
        } else {
            0.0
        },
    })
}

/// What the untimed run of a point found: its steps, and its metrics against the reference
/// or why it failed. Untimed, so these runs may share the machine.
pub(super) struct Accuracy {
    steps: u64,
    metrics: Result<Metrics, Failure>,
}

/// Runs `method` on `scenario` once untimed (the warm-up, whose samples are measured against
/// `reference`).
pub(super) fn accuracy(
    scenario: &Scenario,
    method: &'static MethodInfo,
    reference: &MethodRun,
) -> Accuracy {
    let warm = run_method(scenario, method);
    let metrics = match early_stop(&warm, reference, scenario.sample_every) {
        Some(failure) => Err(failure),
        None => Ok(Metrics::of(scenario, &warm, reference)),
    };
    Accuracy {
        steps: warm.steps,
        metrics,
    }
}

/// Unless the untimed run failed, runs `method` again and again until the timed runs add up
/// to `min_time` (at least once); to be called with nothing else running. Returns the steps
/// and the outcome, with the minimum wall time.
pub(super) fn time(
    scenario: &Scenario,
    method: &'static MethodInfo,
    accuracy: Accuracy,
    min_time: Duration,
) -> (u64, Outcome) {
    let metrics = match accuracy.metrics {
        Ok(m) => m,
        Err(failure) => return (accuracy.steps, Outcome::Failed(failure)),
    };
    let mut fastest = Duration::MAX;
    let mut total = Duration::ZERO;
    let mut repeats = 0;
    while repeats == 0 || total < min_time {
        let timed = run_method(scenario, method);
        fastest = fastest.min(timed.wall);
        total += timed.wall;
        repeats += 1;
    }
    let steps = accuracy.steps;
    (steps, measured(&metrics, steps, fastest, repeats))
}
