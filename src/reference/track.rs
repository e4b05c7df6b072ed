//! A DOP853 integration advanced to requested sample times by its dense output, stopping where
//! the masses meet: what [`super::Adaptive`], the vakonomic motions and the sleigh's reference
//! ([`crate::reference::sleigh::SleighReference`], which never meets anything) share.

use super::dop853::{Dop853, StepError, System};
use crate::fork::MEETING_FRACTION;
use crate::method::{Stop, StopReason};

/// A DOP853 integration advanced to requested times, stopping where the masses meet (ξ falls
/// to [`MEETING_FRACTION`] · ξ0), for any system whose state gives
/// (ξ, ξ̇).
pub struct Track<const N: usize, S: System<N>> {
    sys: S,
    solver: Dop853<N>,
    xi_of: fn(&S, &[f64; N]) -> (f64, f64),
    xi_meet: f64,
    pending: Option<Stop>,
}

impl<const N: usize, S: System<N>> Track<N, S> {
    /// Starts at y0 (t = 0); `xi_of` gives (ξ, ξ̇) of a state.
    pub fn new(
        sys: S,
        y0: [f64; N],
        tolerance: f64,
        xi_of: fn(&S, &[f64; N]) -> (f64, f64),
    ) -> Self {
        let xi0 = xi_of(&sys, &y0).0;
        let solver = Dop853::new(&sys, 0.0, y0, tolerance, tolerance);
        Self {
            sys,
            solver,
            xi_of,
            xi_meet: xi0 * MEETING_FRACTION,
            pending: None,
        }
    }

    /// Starts at y0 (t = 0) for a system with no meeting: it stops only when the integrator
    /// gives up.
    pub fn unstopped(sys: S, y0: [f64; N], tolerance: f64) -> Self {
        Self::new(sys, y0, tolerance, |_, _| (1.0, 0.0))
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// Accepted steps.
    pub fn steps(&self) -> u64 {
        self.solver.accepted()
    }

    fn meeting_in_last_step(&self) -> f64 {
        let (mut lo, mut hi) = (self.solver.t_prev(), self.solver.t());
        while hi - lo > 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            let mid = 0.5 * (lo + hi);
            if (self.xi_of)(&self.sys, &self.solver.interpolate(mid)).0 > self.xi_meet {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    fn cover(&mut self, t: f64) -> Result<(), Stop> {
        while self.solver.t() < t {
            let (xi, xi_dot) = (self.xi_of)(&self.sys, self.solver.y());
            let h_max = if xi_dot < 0.0 {
                (0.5 * xi / -xi_dot).max(1e-300)
            } else {
                f64::INFINITY
            };
            self.solver
                .step(&self.sys, h_max)
                .map_err(|e| integrator_stop(&e))?;
            if (self.xi_of)(&self.sys, self.solver.y()).0 <= self.xi_meet {
                let t_meet = self.meeting_in_last_step();
                let xi = (self.xi_of)(&self.sys, &self.solver.interpolate(t_meet)).0;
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

    /// The state at `t` (never earlier than the last time asked for).
    pub fn advance_to(&mut self, t: f64) -> Result<[f64; N], Stop> {
        if let Some(stop) = self.pending.take_if(|s| t >= s.t) {
            return Err(stop);
        }
        if self.pending.is_none() {
            self.cover(t)?;
        }
        Ok(self.solver.state_at(t))
    }
}

/// The stop a failed DOP853 step makes: the integrator's, or a divergence.
pub fn integrator_stop(e: &StepError) -> Stop {
    match *e {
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
    }
}
