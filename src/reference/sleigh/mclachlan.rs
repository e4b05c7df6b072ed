//! McLachlan & Perlmutter's (4.18) on the sleigh, at a fixed step.

use nalgebra::{Vector1, Vector2, Vector3};

use super::ConstrainedSleigh;
use crate::method::{Method, Sample, Stop, StopReason};
use crate::reference::mclachlan::{MAX_NEWTON_ITERATIONS, StepFailure, mclachlan_step};
use crate::scenario::Scenario;

/// The sleigh integrated by (4.18) at a fixed step: the generic
/// [`mclachlan_step`] on [`ConstrainedSleigh`]. Second order; the knife edge is held at each
/// step's end to Newton's round-off.
///
/// A sample's reaction is λ n(θ½) of the last step: the blade's force over the step, which
/// acts at its midpoint, so against the formula at the sample's time it differs by O(dt)
/// (none at t = 0, before any step).
pub struct SleighMcLachlan {
    system: ConstrainedSleigh,
    q: Vector3<f64>,
    v: Vector3<f64>,
    lambda: Vector1<f64>,
    reaction: Option<Vector2<f64>>,
    dt: f64,
    step: u64,
}

impl SleighMcLachlan {
    /// At the scenario's initial state and step.
    ///
    /// # Panics
    ///
    /// On a fork scenario.
    pub fn new(scenario: &Scenario) -> Self {
        Self::with_dt(scenario, scenario.dt)
    }

    /// At the scenario's initial state, with another step (for convergence studies).
    ///
    /// # Panics
    ///
    /// On a fork scenario.
    pub fn with_dt(scenario: &Scenario, dt: f64) -> Self {
        let scene = scenario.sleigh();
        let (q, v) = ConstrainedSleigh::coordinates(&scene.initial_state());
        Self {
            system: ConstrainedSleigh {
                params: scene.params,
                forces: scene.forces,
            },
            q,
            v,
            lambda: Vector1::zeros(),
            reaction: None,
            dt,
            step: 0,
        }
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The stop for a step Newton could not take.
    fn failure_stop(&self, failure: StepFailure) -> Stop {
        let now = self.time();
        let reason = match failure {
            StepFailure::NotConverged { update } => StopReason::Integrator {
                detail: format!(
                    "Newton for λ did not converge in {MAX_NEWTON_ITERATIONS} iterations in the \
                     step after t = {now} (last update {update:.3e} of |v1|)"
                ),
            },
            // The one row never vanishes (|n| = 1), so only a step too long for the motion
            // makes the Newton Jacobian singular.
            StepFailure::Singular { iteration } => StopReason::Integrator {
                detail: format!(
                    "singular Newton Jacobian of A(q1) v1 in λ at iteration {iteration}, in the \
                     step after t = {now}"
                ),
            },
            StepFailure::NonFinite { iteration } => StopReason::Diverged {
                detail: format!(
                    "non-finite value at Newton iteration {iteration}, in the step after t = {now}"
                ),
            },
        };
        Stop { t: now, reason }
    }

    fn try_step(&mut self) -> Result<(), Stop> {
        let next = mclachlan_step(&self.system, &self.q, &self.v, &self.lambda, self.dt)
            .map_err(|f| self.failure_stop(f))?;
        if !(next.q.iter().chain(next.v.iter()).all(|x| x.is_finite())) {
            return Err(self.failure_stop(StepFailure::NonFinite {
                iteration: next.iterations,
            }));
        }
        self.q = next.q;
        self.v = next.v;
        self.lambda = next.lambda;
        self.reaction = Some(self.system.reaction(&next.q_half, next.lambda[0]));
        self.step += 1;
        Ok(())
    }
}

impl Method for SleighMcLachlan {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let target = (t / self.dt).round() as u64;
        while self.step < target {
            self.try_step()?;
        }
        Ok(Sample::sleigh(
            self.time(),
            ConstrainedSleigh::state(&self.q, &self.v),
            self.reaction,
        ))
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
