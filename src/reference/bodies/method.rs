//! The bodies' reference and (4.18) as methods of the run loop, built from a scenario.

use super::{BodiesMcLachlan, BodiesReference, BodiesStepFailure};
use crate::method::{Method, Sample, Stepped, Stepper, Stop, StopReason};
use crate::scenario::Scenario;

/// `chaplygin` on a bodies scenario: [`BodiesReference`] from the scenario's start (its
/// velocities projected by the loader) at `tolerance`.
pub struct BodiesChaplygin(BodiesReference);

impl BodiesChaplygin {
    /// At the scenario's start.
    ///
    /// # Panics
    ///
    /// On a scenario of another system.
    pub fn new(scenario: &Scenario, tolerance: f64) -> Self {
        let b = scenario.bodies();
        Self(BodiesReference::new(b.scene.clone(), &b.start, tolerance))
    }

    /// The reference itself (its revolute drift, its impacts).
    pub fn reference(&self) -> &BodiesReference {
        &self.0
    }
}

impl Method for BodiesChaplygin {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let state = self.0.advance_to(t)?;
        Ok(Sample::bodies(t, state).with_skidding(self.0.skidding()))
    }

    fn steps(&self) -> u64 {
        self.0.steps()
    }
}

/// `mclachlan-perlmutter` on a bodies scenario: [`BodiesMcLachlan`] at the scenario's `dt`, or
/// the reason it cannot start, reported as a stop at t = 0.
pub enum BodiesMcLachlanMethod {
    /// Stepping (boxed: the stepper is large beside a refusal).
    Running(Box<Stepped<BodiesMcLachlan>>),
    /// The scene or the step was refused.
    Refused(Option<BodiesStepFailure>),
}

impl BodiesMcLachlanMethod {
    /// At the scenario's start and step.
    ///
    /// # Panics
    ///
    /// On a scenario of another system.
    pub fn new(scenario: &Scenario) -> Self {
        let b = scenario.bodies();
        match BodiesMcLachlan::new(b.scene.clone(), &b.start, scenario.dt) {
            Ok(m) => Self::Running(Box::new(Stepped::new(m, scenario.dt))),
            Err(e) => Self::Refused(Some(e)),
        }
    }
}

impl Method for BodiesMcLachlanMethod {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        match self {
            Self::Running(m) => m.advance_to(t),
            Self::Refused(e) => Err(Stop {
                t: 0.0,
                reason: match e.take() {
                    Some(e) => StopReason::Integrator {
                        detail: format!("{e}, at t = 0"),
                    },
                    None => StopReason::Integrator {
                        detail: "the method was refused at t = 0".into(),
                    },
                },
            }),
        }
    }

    fn steps(&self) -> u64 {
        match self {
            Self::Running(m) => m.steps(),
            Self::Refused(_) => 0,
        }
    }
}

impl Stepper for BodiesMcLachlan {
    type Error = BodiesStepFailure;

    fn step(&mut self) -> Result<(), BodiesStepFailure> {
        BodiesMcLachlan::step(self)
    }

    fn sample(&self, t: f64) -> Sample {
        Sample::bodies(t, self.state())
    }

    fn stop_reason(&self, failure: BodiesStepFailure, now: f64) -> StopReason {
        failure.stop_reason(now)
    }
}
