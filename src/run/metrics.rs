//! What is measured from samples: errors against the reference, constraint residuals, energy
//! drift, drift of the first integrals, the reactions against the formula, and the verdict
//! against the scenario's tolerances.

use nalgebra::Vector2;

use super::MethodRun;
use crate::fork::{ForkState, Integrals, Residuals};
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
    /// The reactions (R1, R2) the method reports at this sample, if any (as reported; the two
    /// reaction metrics leave out an engine method's sample at t = 0, before any step).
    pub reactions: Option<(Vector2<f64>, Vector2<f64>)>,
    /// max(|R1 − R1f|, |R2 − R2f|), where (R1f, R2f) are the formula's reactions
    /// ([`crate::fork::reactions`]) at the reference's state of this sample; None where the
    /// method reports no reactions or the reference has no such sample.
    pub reaction_error: Option<f64>,
    /// |R1·R2| / max(|R1|, |R2|)²: R1·R2 relative to the larger reaction, steady where one
    /// reaction passes through zero (the cosine is not); 0 when both are zero; None where the
    /// method reports no reactions.
    pub reaction_orthogonality: Option<f64>,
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
    /// Max reaction error against the formula over the samples that have one (None if none).
    pub max_reaction_error: Option<f64>,
    /// Max |cos| of the angle between R1 and R2 over the samples with reactions (None if none).
    pub max_reaction_orthogonality: Option<f64>,
    /// Against the tolerances.
    pub verdict: Verdict,
}

fn max_of(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, f64::max)
}

/// The max of the values present, or None if there are none. A NaN is kept (it must not pass a
/// check as a small number).
fn max_present(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    values.flatten().fold(None, |acc, v| match acc {
        None => Some(v),
        Some(a) if a.is_nan() || v.is_nan() => Some(f64::NAN),
        Some(a) => Some(a.max(v)),
    })
}

/// |R1·R2| / max(|R1|, |R2|)², or 0 when both reactions are zero.
fn orthogonality((r1, r2): (Vector2<f64>, Vector2<f64>)) -> f64 {
    let scale = r1.norm().max(r2.norm()).powi(2);
    if scale == 0.0 {
        0.0
    } else {
        r1.dot(&r2).abs() / scale
    }
}

/// max(|R1 − R1f|, |R2 − R2f|) against the formula's reactions at the reference state.
fn reaction_error(
    scenario: &Scenario,
    (r1, r2): (Vector2<f64>, Vector2<f64>),
    reference: &ForkState,
) -> f64 {
    let (f1, f2) = crate::fork::reactions(&scenario.masses, &scenario.forces, reference);
    (r1 - f1).norm().max((r2 - f2).norm())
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
                // An engine method has applied no step at t = 0: nothing to compare there.
                let compared = s
                    .reactions
                    .filter(|_| !(run.method.engine.is_some() && s.t == 0.0));
                let reaction_error = compared.and_then(|rs| {
                    let r = reference.samples.get(k)?;
                    Some(reaction_error(scenario, rs, &r.state))
                });
                SampleMetrics {
                    t: s.t,
                    position_error,
                    residuals: Residuals::of(&s.state),
                    energy,
                    energy_drift: (energy - e0).abs() / scale,
                    integrals: Integrals::of(&s.state),
                    reactions: s.reactions,
                    reaction_error,
                    reaction_orthogonality: compared.map(orthogonality),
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
        let max_reaction_error = max_present(series.iter().map(|m| m.reaction_error));
        let max_reaction_orthogonality =
            max_present(series.iter().map(|m| m.reaction_orthogonality));
        let mut metrics = Self {
            series,
            max_position_error,
            max_constraint_violation,
            max_energy_drift,
            drifts,
            max_reaction_error,
            max_reaction_orthogonality,
            verdict: Verdict::Unchecked,
        };
        metrics.verdict = metrics.judge(
            &scenario.tolerances_for(run.method.name),
            run,
            reference,
            scenario.sample_every,
        );
        metrics
    }

    fn judge(
        &self,
        tol: &Tolerances,
        run: &MethodRun,
        reference: &MethodRun,
        sample_every: f64,
    ) -> Verdict {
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
        // A method must run as far as the reference does, to within one sample interval.
        if let Some(stop) = &run.stop {
            let reference_end = reference.stop.as_ref().map_or(f64::INFINITY, |s| s.t);
            if stop.t < reference_end - sample_every {
                let until = match &reference.stop {
                    Some(s) => format!("the reference ran to {:.6}", s.t),
                    None => "the reference ran to the end".to_string(),
                };
                failures.push(format!(
                    "stopped at t = {:.6} ({}); {until}",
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
