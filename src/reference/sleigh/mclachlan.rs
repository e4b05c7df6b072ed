//! McLachlan & Perlmutter's (4.18) on the sleigh, at a fixed step.

use nalgebra::{Vector1, Vector2, Vector3};

use super::ConstrainedSleigh;
use crate::method::{Sample, Stepped, Stepper, StopReason};
use crate::reference::mclachlan::{StepFailure, mclachlan_step};
use crate::scenario::Scenario;

/// The sleigh integrated by (4.18) at a fixed step: the generic [`mclachlan_step`] on
/// [`ConstrainedSleigh`]. Second order; the knife edge is held at each step's end to Newton's
/// round-off. A [`Stepper`]: the method is [`SleighMcLachlan::method`].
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
}

impl SleighMcLachlan {
    /// At the scenario's initial state, stepping by `dt`.
    ///
    /// # Panics
    ///
    /// On a fork scenario.
    pub fn new(scenario: &Scenario, dt: f64) -> Self {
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
        }
    }

    /// The method at the scenario's initial state and step.
    ///
    /// # Panics
    ///
    /// On a fork scenario.
    pub fn method(scenario: &Scenario) -> Stepped<Self> {
        Stepped::new(Self::new(scenario, scenario.dt), scenario.dt)
    }
}

impl Stepper for SleighMcLachlan {
    type Error = StepFailure;

    fn step(&mut self) -> Result<(), StepFailure> {
        let next = mclachlan_step(&self.system, &self.q, &self.v, &self.lambda, self.dt)?;
        if !(next.q.iter().chain(next.v.iter()).all(|x| x.is_finite())) {
            return Err(StepFailure::NonFinite {
                iteration: next.iterations,
            });
        }
        self.q = next.q;
        self.v = next.v;
        self.lambda = next.lambda;
        self.reaction = Some(self.system.reaction(&next.q_half, next.lambda[0]));
        Ok(())
    }

    fn sample(&self, t: f64) -> Sample {
        Sample::sleigh(t, ConstrainedSleigh::state(&self.q, &self.v), self.reaction)
    }

    fn stop_reason(&self, failure: StepFailure, now: f64) -> StopReason {
        failure.stop_reason(now)
    }
}
