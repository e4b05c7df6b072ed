//! The exact inertial motion for any initial data: the formulas of
//! [the closed form](crate::fork#inertial-motion-the-closed-form).

use nalgebra::Vector2;

use crate::fork::{
    Forces, ForkState, MEETING_FRACTION, Masses, PaperCoords, e_phi, e_r, reactions,
};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::Scenario;

/// ln(1 + x) / x, continuous through x = 0.
fn ln1p_over_x(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - 0.5 * x
    } else {
        x.ln_1p() / x
    }
}

/// The inertial closed form: ξ̇ = C1 and ξφ̇ = C2 stay constant.
#[derive(Clone, Debug)]
pub struct ClosedForm {
    start: PaperCoords,
    masses: Masses,
}

impl ClosedForm {
    /// At the scenario's initial state. Scenario validation refuses forces for this method.
    pub fn new(scenario: &Scenario) -> Self {
        Self {
            start: scenario.fork().initial,
            masses: scenario.fork().masses,
        }
    }

    /// Time at which ξ reaches the meeting distance, if the masses approach
    /// ([the meeting](crate::fork#the-meeting-of-the-masses)).
    pub fn meeting_time(&self) -> Option<f64> {
        let c1 = self.start.xi_dot;
        (c1 < 0.0).then(|| self.start.xi * (1.0 - MEETING_FRACTION) / -c1)
    }

    /// The paper coordinates at time `t` (valid while ξ(t) > 0).
    pub fn coords_at(&self, t: f64) -> PaperCoords {
        let PaperCoords {
            x1,
            y1,
            xi: xi0,
            phi: phi0,
            xi_dot: c1,
            u: c2,
        } = self.start;
        let xi = xi0 + c1 * t;
        let phi = phi0 + c2 * t / xi0 * ln1p_over_x(c1 * t / xi0);
        let norm = c1 * c1 + c2 * c2;
        let r1 = if norm == 0.0 {
            Vector2::new(x1, y1)
        } else {
            let (s, c) = phi.sin_cos();
            let (s0, c0) = phi0.sin_cos();
            let k = c2 / norm;
            Vector2::new(
                x1 + k * (xi * (c1 * s - c2 * c) - xi0 * (c1 * s0 - c2 * c0)),
                y1 + k * (-xi * (c1 * c + c2 * s) + xi0 * (c1 * c0 + c2 * s0)),
            )
        };
        PaperCoords {
            x1: r1.x,
            y1: r1.y,
            xi,
            phi,
            xi_dot: c1,
            u: c2,
        }
    }

    /// The Cartesian state at time `t`.
    pub fn state_at(&self, t: f64) -> ForkState {
        let p = self.coords_at(t);
        let r1 = Vector2::new(p.x1, p.y1);
        ForkState {
            r1,
            r2: r1 + p.xi * e_r(p.phi),
            v1: -p.u * e_phi(p.phi),
            v2: p.xi_dot * e_r(p.phi),
        }
    }
}

impl Method for ClosedForm {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        if let Some(t_meet) = self.meeting_time().filter(|&tm| t >= tm) {
            let xi = self.start.xi * MEETING_FRACTION;
            return Err(Stop {
                t: t_meet,
                reason: StopReason::MassesMeet { xi, t_meet },
            });
        }
        let state = self.state_at(t);
        if !state.is_finite() {
            return Err(Stop {
                t,
                reason: StopReason::Diverged {
                    detail: "non-finite closed-form state".into(),
                },
            });
        }
        Ok(Sample::fork(
            t,
            state,
            Some(reactions(&self.masses, &Forces::default(), &state)),
        ))
    }

    fn steps(&self) -> u64 {
        0
    }
}
