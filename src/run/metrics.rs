//! What is measured from samples: errors against the reference, constraint residuals, energy
//! drift, drift of the first integrals, the reactions against the formula, and the verdict
//! against the scenario's tolerances. The per-sample figures of each system, and their type
//! [`SampleMetrics`], are in [`super::measure`].

use super::MethodRun;
use super::measure::{Measure, SampleMetrics};
use crate::fork::ImpactEvent;
use crate::fork::Integrals;
use crate::scenario::{Scenario, Tolerances};

/// Largest departures of the fork's first integrals from their initial values.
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

/// The position error up to a tolerance's horizon (`position_error_until`), for scenes whose
/// trajectories part from the reference's later on (chaotic ones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HorizonError {
    /// The horizon (s).
    pub until: f64,
    /// Max position error over the samples with t ≤ `until` (None if none has one).
    pub max: Option<f64>,
}

impl HorizonError {
    /// The largest position error of `series` up to `until`.
    pub fn of(series: &[SampleMetrics], until: f64, sample_every: f64) -> Self {
        // A sample at the horizon counts, however its time was rounded.
        let last = until + 1e-9 * sample_every;
        let errors = series
            .iter()
            .filter(|m| m.t <= last)
            .filter_map(|m| m.position_error);
        Self {
            until,
            max: errors.reduce(f64::max),
        }
    }
}

/// A method's metrics over its whole run.
#[derive(Clone, Debug)]
pub struct Metrics {
    /// Per sample.
    pub series: Vec<SampleMetrics>,
    /// Max position error over the samples both have (None if none).
    pub max_position_error: Option<f64>,
    /// The position error up to the horizon of the method's tolerance, where it has one; the
    /// tolerance is checked against this instead of `max_position_error`.
    pub horizon_position_error: Option<HorizonError>,
    /// Max constraint violation ([`SampleMetrics::constraint_violation`]).
    pub max_constraint_violation: f64,
    /// Max relative energy drift.
    pub max_energy_drift: f64,
    /// Drift of the fork's first integrals; None for the sleigh.
    pub drifts: Option<Drifts>,
    /// With walls or colliders: the deepest penetration of a collider into a wall or another
    /// over the samples.
    pub max_penetration: Option<f64>,
    /// The bodies' largest revolute gap over the samples (None for the fork and the sleigh).
    pub max_joint_gap: Option<f64>,
    /// The bodies' largest slip speed |n · v_P| of a skidding blade over the samples: not a
    /// violation, so not in `max_constraint_violation` (None for the fork and the sleigh).
    pub max_slip: Option<f64>,
    /// With walls: the worst impact-time error against the reference's impacts (see
    /// [`impact_time_error`]).
    pub max_impact_time_error: Option<f64>,
    /// Max reaction error against the formula over the samples that have one (None if none).
    pub max_reaction_error: Option<f64>,
    /// Max of the fork's |R1·R2| / max(|R1|, |R2|)² over the samples with reactions (None if
    /// none, and for the sleigh).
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

/// The worst |t − t_ref| over the impacts that match the reference's one for one, in order
/// (the same disk on the same wall), up to the first that does not; None if the first does
/// not (or either has none).
pub fn impact_time_error(ours: &[ImpactEvent], reference: &[ImpactEvent]) -> Option<f64> {
    ours.iter()
        .zip(reference)
        .take_while(|(a, b)| (a.touching, a.wall) == (b.touching, b.wall))
        .map(|(a, b)| (a.t - b.t).abs())
        .reduce(f64::max)
}

/// The largest drifts of the fork's first integrals over the series, None if the series has
/// none (the sleigh's).
fn drifts(series: &[SampleMetrics], i0: Option<Integrals>) -> Option<Drifts> {
    let i0 = i0?;
    let all: Vec<Integrals> = series.iter().filter_map(|m| m.integrals).collect();
    Some(Drifts {
        xi_dot: max_of(all.iter().map(|i| (i.xi_dot - i0.xi_dot).abs())),
        xi_phi_dot: max_of(all.iter().map(|i| (i.xi_phi_dot - i0.xi_phi_dot).abs())),
    })
}

impl Metrics {
    /// Measures `run` against `reference` in `scenario`.
    pub fn of(scenario: &Scenario, run: &MethodRun, reference: &MethodRun) -> Self {
        let measure = Measure::new(&scenario.system, run.method.engine.is_some());
        let series: Vec<SampleMetrics> = run
            .samples
            .iter()
            .enumerate()
            .map(|(k, s)| measure.sample(s, reference.samples.get(k)))
            .collect();
        // ξ̇ and ξφ̇ are first integrals between impacts only: a wall reverses one of them.
        let i0 = match &scenario.system {
            crate::scenario::SystemScene::Fork(f) if f.walls.is_none() => {
                Some(Integrals::of(&f.initial_state()))
            }
            _ => None,
        };
        let errors: Vec<f64> = series.iter().filter_map(|m| m.position_error).collect();
        let max_position_error = (!errors.is_empty()).then(|| max_of(errors.iter().copied()));
        let tolerances = scenario.tolerances_for(run.method.name);
        let horizon_position_error = tolerances
            .position_error_until
            .map(|until| HorizonError::of(&series, until, scenario.sample_every));
        let max_constraint_violation = max_of(series.iter().map(|m| m.constraint_violation()));
        let max_energy_drift = max_of(series.iter().map(|m| m.energy_drift));
        let drifts = drifts(&series, i0);
        let max_penetration = max_present(series.iter().map(|m| m.penetration));
        let max_joint_gap = max_present(series.iter().map(|m| m.residuals.joint_gap()));
        let max_slip = max_present(series.iter().map(|m| m.residuals.slip()));
        let max_impact_time_error = impact_time_error(&run.impacts, &reference.impacts);
        let max_reaction_error = max_present(series.iter().map(|m| m.reaction_error));
        let max_reaction_orthogonality =
            max_present(series.iter().map(|m| m.reaction_orthogonality));
        let mut metrics = Self {
            series,
            max_position_error,
            horizon_position_error,
            max_constraint_violation,
            max_energy_drift,
            drifts,
            max_penetration,
            max_joint_gap,
            max_slip,
            max_impact_time_error,
            max_reaction_error,
            max_reaction_orthogonality,
            verdict: Verdict::Unchecked,
        };
        metrics.verdict = metrics.judge(&tolerances, run, reference, scenario.sample_every);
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
        match self.horizon_position_error {
            Some(h) => check(
                &format!("position error up to t = {} s", h.until),
                h.max,
                tol.max_position_error,
            ),
            None => check(
                "position error",
                self.max_position_error,
                tol.max_position_error,
            ),
        }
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
