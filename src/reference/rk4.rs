//! The Chaplygin equations with classical RK4 at the scenario's fixed step.

use super::equations::Chaplygin;
use super::sample_of;
use crate::fork::{MEETING_FRACTION, PaperCoords, meeting_or_unresolved};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::Scenario;

/// Classical fourth-order Runge–Kutta at a fixed step.
pub struct Rk4 {
    eq: Chaplygin,
    y: [f64; 6],
    dt: f64,
    step: u64,
    xi_meet: f64,
}

fn axpy(y: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| y[i] + h * k[i])
}

impl Rk4 {
    /// At the scenario's initial state and step.
    pub fn new(scenario: &Scenario) -> Self {
        Self::with_dt(scenario, scenario.dt)
    }

    /// At the scenario's initial state, with another step (for convergence studies).
    pub fn with_dt(scenario: &Scenario, dt: f64) -> Self {
        Self {
            eq: Chaplygin {
                masses: scenario.fork().masses,
                forces: scenario.fork().forces,
            },
            y: scenario.fork().initial.to_array(),
            dt,
            step: 0,
            xi_meet: scenario.fork().initial.xi * MEETING_FRACTION,
        }
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// One RK4 step, refused (None) if any stage reaches the meeting distance.
    fn try_step(&self) -> Option<[f64; 6]> {
        let (y, h) = (&self.y, self.dt);
        let ok = |s: &[f64; 6]| s[2] > self.xi_meet;
        let k1 = self.eq.rhs(y);
        let y2 = axpy(y, 0.5 * h, &k1);
        if !ok(&y2) {
            return None;
        }
        let k2 = self.eq.rhs(&y2);
        let y3 = axpy(y, 0.5 * h, &k2);
        if !ok(&y3) {
            return None;
        }
        let k3 = self.eq.rhs(&y3);
        let y4 = axpy(y, h, &k3);
        if !ok(&y4) {
            return None;
        }
        let k4 = self.eq.rhs(&y4);
        let next: [f64; 6] =
            std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        ok(&next).then_some(next)
    }
}

impl Method for Rk4 {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let target = (t / self.dt).round() as u64;
        while self.step < target {
            let now = self.time();
            match self.try_step() {
                None => {
                    let (xi, xi_dot) = (self.y[2], self.y[4]);
                    let t_meet = if xi_dot < 0.0 {
                        now + (xi - self.xi_meet) / -xi_dot
                    } else {
                        now + self.dt
                    };
                    let xi0 = self.xi_meet / MEETING_FRACTION;
                    let reason = meeting_or_unresolved(xi, xi0, t_meet, xi_dot.abs() * self.dt);
                    return Err(Stop {
                        t: now,
                        reason: reason.into(),
                    });
                }
                Some(next) if next.iter().all(|v| v.is_finite()) => {
                    self.y = next;
                    self.step += 1;
                }
                Some(_) => {
                    return Err(Stop {
                        t: now,
                        reason: StopReason::Diverged {
                            detail: format!("non-finite state in the step after t = {now}"),
                        },
                    });
                }
            }
        }
        Ok(sample_of(
            &self.eq,
            self.time(),
            PaperCoords::from_array(self.y),
        ))
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
