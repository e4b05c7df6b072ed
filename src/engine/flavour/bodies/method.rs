//! Planar bodies in rapier built from a [`Scenario`], and as a method of the run loop.

use super::super::joints::NonholonomicError;
use super::RapierBodies;
use crate::engine::Scheme;
use crate::method::{Sample, Stepped, Stepper, StopReason};
use crate::scenario::Scenario;

/// The largest speed or angular speed the run trusts: past it the state has blown up.
const BLOW_UP: f64 = 1e12;

impl RapierBodies {
    /// `count` copies of the scenario's bodies, side by side, stepping at `dt`.
    ///
    /// # Panics
    ///
    /// On a scenario of another system.
    pub fn of_scenario(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
        let b = scenario.bodies();
        Self::new(&b.scene, &b.start, &scenario.rapier, scheme, dt, count)
    }
}

/// The bodies in rapier as a method: [`RapierBodies`] stepped by [`Stepped`].
pub type RapierBodiesMethod = Stepped<RapierBodies>;

impl RapierBodies {
    /// The scenario's bodies with `scheme`, as a method at the scenario's `dt`.
    pub fn method(scenario: &Scenario, scheme: Scheme) -> RapierBodiesMethod {
        Stepped::new(
            Self::of_scenario(scenario, Some(scheme), scenario.dt, 1),
            scenario.dt,
        )
    }
}

/// Why the bodies' step could not go on.
#[derive(Clone, Debug, PartialEq)]
pub enum BodiesStepError {
    /// The joints' solve or rapier's step failed.
    Joint(NonholonomicError),
    /// The state became non-finite or too large to trust (a speed above 1e12).
    BlewUp,
}

impl Stepper for RapierBodies {
    type Error = BodiesStepError;

    fn step(&mut self) -> Result<(), BodiesStepError> {
        RapierBodies::step(self).map_err(BodiesStepError::Joint)?;
        let s = self.state();
        let wild = s
            .bodies
            .iter()
            .any(|b| b.velocity.norm() > BLOW_UP || b.omega.abs() > BLOW_UP);
        if !s.is_finite() || wild {
            return Err(BodiesStepError::BlewUp);
        }
        Ok(())
    }

    fn sample(&self, t: f64) -> Sample {
        Sample::bodies(t, self.state()).with_skidding(self.skidding())
    }

    fn stop_reason(&self, error: BodiesStepError, t: f64) -> StopReason {
        match error {
            BodiesStepError::Joint(e @ NonholonomicError::LostRank { .. }) => {
                StopReason::LostRank {
                    detail: format!("{e} in the step after t = {t}"),
                }
            }
            BodiesStepError::Joint(e @ NonholonomicError::ImpactsAccumulate { .. }) => {
                StopReason::RestingContact {
                    detail: format!("{e} in the step after t = {t}"),
                }
            }
            BodiesStepError::Joint(e) => StopReason::Diverged {
                detail: format!("{e} in the step after t = {t}"),
            },
            BodiesStepError::BlewUp => StopReason::Diverged {
                detail: format!("state blew up in the step after t = {t}"),
            },
        }
    }
}
