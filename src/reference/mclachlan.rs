//! McLachlan & Perlmutter's discrete Lagrange–d'Alembert integrator (2006, their (4.18)) on the
//! fork in Cartesian coordinates, at a fixed step.
//!
//! The step ([`mclachlan_step`]) is generic over a [`super::ConstrainedSystem`]; the fork is
//! [`CartesianFork`]. It is second order and keeps A(q1) v1 = 0 at the end of every step (to
//! Newton's round-off); the energy is not imposed, so its drift is a measure of the scheme.

mod step;

pub use step::{MAX_NEWTON_ITERATIONS, StepFailure, StepResult, mclachlan_step};

use nalgebra::{Vector2, Vector4};

use super::CartesianFork;
use crate::fork::{
    MEETING_FRACTION, UNRESOLVED_FRACTION, contact_ahead, meeting_ahead, meeting_or_unresolved,
};
use crate::method::{Method, Sample, Stop};
use crate::scenario::Scenario;

/// The fork integrated by (4.18) at a fixed step.
///
/// A sample's reactions are A(q½)ᵀλ of the last step, per mass (λ1 e_r on M1, λ2 e_φ on M2):
/// the constraint forces over the step, which act at its midpoint, so against the formula at
/// the sample's time they differ by O(dt) (none at t = 0, before any step).
pub struct McLachlan {
    system: CartesianFork,
    q: Vector4<f64>,
    v: Vector4<f64>,
    lambda: Vector2<f64>,
    reactions: Option<(Vector2<f64>, Vector2<f64>)>,
    dt: f64,
    step: u64,
    xi_meet: f64,
    most_iterations: usize,
}

impl McLachlan {
    /// At the scenario's initial state and step.
    pub fn new(scenario: &Scenario) -> Self {
        Self::with_dt(scenario, scenario.dt)
    }

    /// At the scenario's initial state, with another step (for convergence studies).
    pub fn with_dt(scenario: &Scenario, dt: f64) -> Self {
        let (q, v) = CartesianFork::coordinates(&scenario.fork().initial_state());
        Self {
            system: CartesianFork {
                masses: scenario.fork().masses,
                forces: scenario.fork().forces,
            },
            q,
            v,
            lambda: Vector2::zeros(),
            reactions: None,
            dt,
            step: 0,
            xi_meet: scenario.fork().initial.xi * MEETING_FRACTION,
            most_iterations: 0,
        }
    }

    /// The most Newton iterations any step has taken so far.
    pub fn most_newton_iterations(&self) -> usize {
        self.most_iterations
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The stop when the lookahead fires: the meeting, or a motion the step no longer resolves
    /// (as [`meeting_or_unresolved`] tells them apart).
    fn meeting_stop(&self) -> Stop {
        let now = self.time();
        let state = CartesianFork::state(&self.q, &self.v);
        let (xi, xi_dot) = (state.xi(), state.xi_dot());
        let t_meet = if xi_dot < 0.0 {
            now + (xi - self.xi_meet) / -xi_dot
        } else {
            now + self.dt
        };
        let xi0 = self.xi_meet / MEETING_FRACTION;
        let swept = (state.v2 - state.v1).norm() * self.dt;
        let reason = meeting_or_unresolved(xi, xi0, t_meet, swept);
        Stop {
            t: now,
            reason: reason.into(),
        }
    }

    /// True when the next step could reach the meeting distance, or could carry the masses
    /// across a fork that is still long (a step that no longer resolves the motion).
    ///
    /// The meeting is predicted as for the reduced equations (ξ closing at ξ̇ for one step): the
    /// Cartesian step moves M1 straight along its blade, which lengthens ξ, so near the meeting
    /// ξ itself would not reach the meeting distance but pass M2 at a distance of order h·|v1|.
    /// Where ξ is still above [`UNRESOLVED_FRACTION`] ξ0, a step whose relative displacement
    /// reaches ξ ([`contact_ahead`]) resolves nothing: a blow-up, reported as such.
    fn meeting_or_unresolved_ahead(&self) -> bool {
        let state = CartesianFork::state(&self.q, &self.v);
        let (xi, xi_dot) = (state.xi(), state.xi_dot());
        let xi0 = self.xi_meet / MEETING_FRACTION;
        let v_rel = (state.v2 - state.v1).norm();
        let unresolved = xi > UNRESOLVED_FRACTION * xi0
            && contact_ahead(xi, xi_dot, v_rel, self.xi_meet, self.dt).is_some();
        unresolved || meeting_ahead(xi, xi_dot, self.xi_meet, self.dt).is_some()
    }

    /// The stop for a step Newton could not take.
    fn failure_stop(&self, failure: StepFailure) -> Stop {
        let now = self.time();
        Stop {
            t: now,
            reason: failure.stop_reason(now),
        }
    }

    /// One step, or the reason it cannot be taken.
    fn try_step(&mut self) -> Result<(), Stop> {
        if self.meeting_or_unresolved_ahead() {
            return Err(self.meeting_stop());
        }
        let next = mclachlan_step(&self.system, &self.q, &self.v, &self.lambda, self.dt)
            .map_err(|f| self.failure_stop(f))?;
        if CartesianFork::xi(&next.q) <= self.xi_meet {
            return Err(self.meeting_stop());
        }
        if !(next.q.iter().chain(next.v.iter()).all(|x| x.is_finite())) {
            return Err(self.failure_stop(StepFailure::NonFinite {
                iteration: next.iterations,
            }));
        }
        self.q = next.q;
        self.v = next.v;
        self.lambda = next.lambda;
        self.reactions = Some(CartesianFork::reactions(&next.q_half, &next.lambda));
        self.most_iterations = self.most_iterations.max(next.iterations);
        self.step += 1;
        Ok(())
    }
}

impl Method for McLachlan {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let target = (t / self.dt).round() as u64;
        while self.step < target {
            self.try_step()?;
        }
        Ok(Sample::fork(
            self.time(),
            CartesianFork::state(&self.q, &self.v),
            self.reactions,
        ))
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
