//! The Chaplygin equations with adaptive DOP853, sampled by its dense output.

use super::dop853::{Dop853, StepError, System};
use super::equations::Chaplygin;
use super::sample_of;
use crate::fork::{MEETING_FRACTION, PaperCoords};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::Scenario;

/// rtol = atol of the `chaplygin` reference method.
pub const REFERENCE_TOLERANCE: f64 = 1e-12;

impl System<6> for Chaplygin {
    fn rhs(&self, y: &[f64; 6]) -> [f64; 6] {
        Chaplygin::rhs(self, y)
    }
}

/// DOP853 (8th order, dense output of order 7) at rtol = atol = `tolerance`.
pub struct Adaptive {
    eq: Chaplygin,
    solver: Dop853<6>,
    xi_meet: f64,
    /// A stop found ahead of the last requested time, reported once that time is reached.
    pending: Option<Stop>,
}

impl Adaptive {
    /// At the scenario's initial state.
    pub fn new(scenario: &Scenario, tolerance: f64) -> Self {
        let eq = Chaplygin {
            masses: scenario.masses,
            forces: scenario.forces,
        };
        Self {
            eq,
            solver: Dop853::new(&eq, 0.0, scenario.initial.to_array(), tolerance, tolerance),
            xi_meet: scenario.initial.xi * MEETING_FRACTION,
            pending: None,
        }
    }

    /// Rejected steps so far.
    pub fn rejected(&self) -> u64 {
        self.solver.rejected()
    }

    /// The time in the last step where ξ falls to the meeting distance (bisection on the dense
    /// output).
    fn meeting_in_last_step(&self) -> f64 {
        let (mut lo, mut hi) = (self.solver.t_prev(), self.solver.t());
        while hi - lo > 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            let mid = 0.5 * (lo + hi);
            if self.solver.interpolate(mid)[2] > self.xi_meet {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Steps until the solver has passed `t`, or finds the meeting of the masses.
    fn cover(&mut self, t: f64) -> Result<(), Stop> {
        while self.solver.t() < t {
            // A step is never longer than ξ / |ξ̇| so that it cannot jump over the meeting.
            let y = *self.solver.y();
            let h_max = if y[4] < 0.0 {
                (0.5 * y[2] / -y[4]).max(1e-300)
            } else {
                f64::INFINITY
            };
            self.solver.step(&self.eq, h_max).map_err(|e| match e {
                StepError::StepTooSmall { t } => Stop {
                    t,
                    reason: StopReason::Integrator {
                        detail: format!("step size too small at t = {t}"),
                    },
                },
                StepError::NonFinite { t } => Stop {
                    t,
                    reason: StopReason::Diverged {
                        detail: format!("non-finite state in the step after t = {t}"),
                    },
                },
            })?;
            if self.solver.y()[2] <= self.xi_meet {
                let t_meet = self.meeting_in_last_step();
                let xi = self.solver.interpolate(t_meet)[2];
                let stop = Stop {
                    t: t_meet,
                    reason: StopReason::MassesMeet { xi, t_meet },
                };
                if t_meet <= t {
                    return Err(stop);
                }
                self.pending = Some(stop);
                return Ok(());
            }
        }
        Ok(())
    }
}

impl Method for Adaptive {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        if let Some(stop) = self.pending.take_if(|s| t >= s.t) {
            return Err(stop);
        }
        if self.pending.is_none() {
            self.cover(t)?;
        }
        let y = if t == self.solver.t() {
            *self.solver.y()
        } else {
            self.solver.interpolate(t)
        };
        Ok(sample_of(&self.eq, t, PaperCoords::from_array(y)))
    }

    fn steps(&self) -> u64 {
        self.solver.accepted()
    }
}
