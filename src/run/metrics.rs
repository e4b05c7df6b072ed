//! What is measured from samples: errors against the reference, constraint residuals, energy
//! drift and drift of the first integrals, and the verdict against the scenario's tolerances.

use super::MethodRun;
use crate::fork::{Integrals, Residuals};
use crate::method::StopReason;
use crate::scenario::{Scenario, Tolerances};

/// The metrics at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleMetrics {
    /// Simulated time.
    pub t: f64,
    /// max(|r1 − r1_ref|, |r2 − r2_ref|), where the reference has this sample.
    pub position_error: Option<f64>,
    /// The constraint residuals.
    pub residuals: Residuals,
    /// Total energy.
    pub energy: f64,
    /// |E − E0| / |E0| (absolute where E0 = 0).
    pub energy_drift: f64,
    /// ξ̇, ξφ̇ and ξ²φ̇.
    pub integrals: Integrals,
}

/// Largest departures of the first integrals from their initial values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drifts {
    /// max |ξ̇ − ξ̇0|.
    pub xi_dot: f64,
    /// max |ξφ̇ − (ξφ̇)0|.
    pub xi_phi_dot: f64,
}

/// Pass or fail against the scenario's tolerances.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Every given tolerance holds and the method ran as far as the reference.
    Pass,
    /// The reasons it failed.
    Fail(Vec<String>),
    /// No tolerance is given for this method and it ran as far as the reference.
    Unchecked,
}

impl Verdict {
    /// True unless failed.
    pub fn ok(&self) -> bool {
        !matches!(self, Verdict::Fail(_))
    }
}

/// A method's metrics over its whole run.
#[derive(Clone, Debug)]
pub struct Metrics {
    /// Per sample.
    pub series: Vec<SampleMetrics>,
    /// Max position error over the samples both have (None if none).
    pub max_position_error: Option<f64>,
    /// Max of max(|v1·e_r|, |v2·e_φ|).
    pub max_constraint_violation: f64,
    /// Max relative energy drift.
    pub max_energy_drift: f64,
    /// Drift of the first integrals.
    pub drifts: Drifts,
    /// Against the tolerances.
    pub verdict: Verdict,
}

fn max_of(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, f64::max)
}

impl Metrics {
    /// Measures `run` against `reference` in `scenario`.
    pub fn of(scenario: &Scenario, run: &MethodRun, reference: &MethodRun) -> Self {
        let initial = scenario.initial_state();
        let e0 = scenario.forces.energy(&scenario.masses, &initial);
        let scale = if e0 != 0.0 { e0.abs() } else { 1.0 };
        let i0 = Integrals::of(&initial);
        let series: Vec<SampleMetrics> = run
            .samples
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let position_error = reference.samples.get(k).map(|r| {
                    debug_assert_eq!(r.t, s.t);
                    (s.state.r1 - r.state.r1)
                        .norm()
                        .max((s.state.r2 - r.state.r2).norm())
                });
                let energy = scenario.forces.energy(&scenario.masses, &s.state);
                SampleMetrics {
                    t: s.t,
                    position_error,
                    residuals: Residuals::of(&s.state),
                    energy,
                    energy_drift: (energy - e0).abs() / scale,
                    integrals: Integrals::of(&s.state),
                }
            })
            .collect();
        let errors: Vec<f64> = series.iter().filter_map(|m| m.position_error).collect();
        let max_position_error = (!errors.is_empty()).then(|| max_of(errors.iter().copied()));
        let max_constraint_violation = max_of(series.iter().map(|m| m.residuals.max_knife()));
        let max_energy_drift = max_of(series.iter().map(|m| m.energy_drift));
        let drifts = Drifts {
            xi_dot: max_of(
                series
                    .iter()
                    .map(|m| (m.integrals.xi_dot - i0.xi_dot).abs()),
            ),
            xi_phi_dot: max_of(
                series
                    .iter()
                    .map(|m| (m.integrals.xi_phi_dot - i0.xi_phi_dot).abs()),
            ),
        };
        let mut metrics = Self {
            series,
            max_position_error,
            max_constraint_violation,
            max_energy_drift,
            drifts,
            verdict: Verdict::Unchecked,
        };
        metrics.verdict = metrics.judge(&scenario.tolerances_for(run.method.name), run, reference);
        metrics
    }

    fn judge(&self, tol: &Tolerances, run: &MethodRun, reference: &MethodRun) -> Verdict {
        let mut failures = Vec::new();
        let mut check = |name: &str, value: Option<f64>, limit: Option<f64>| {
            // NaN never passes: `v <= l` is false for it.
            if let (Some(v), Some(l)) = (value, limit)
                && !matches!(
                    v.partial_cmp(&l),
                    Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
                )
            {
                failures.push(format!("{name} {v:.3e} > {l:.3e}"));
            }
        };
        check(
            "position error",
            self.max_position_error,
            tol.max_position_error,
        );
        check(
            "constraint violation",
            Some(self.max_constraint_violation),
            tol.max_constraint_violation,
        );
        check(
            "energy drift",
            Some(self.max_energy_drift),
            tol.max_energy_drift,
        );
        if let Some(stop) = &run.stop {
            let reference_met = matches!(
                reference.stop.as_ref().map(|s| &s.reason),
                Some(StopReason::MassesMeet { .. })
            );
            let met = matches!(stop.reason, StopReason::MassesMeet { .. });
            if !(met && reference_met) {
                failures.push(format!(
                    "stopped at t = {:.6} ({}) where the reference did not",
                    stop.t,
                    stop.reason.tag()
                ));
            }
        }
        let checked = tol.max_position_error.is_some()
            || tol.max_constraint_violation.is_some()
            || tol.max_energy_drift.is_some();
        match (failures.is_empty(), checked) {
            (false, _) => Verdict::Fail(failures),
            (true, true) => Verdict::Pass,
            (true, false) => Verdict::Unchecked,
        }
    }
}
