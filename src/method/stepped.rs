//! A solver that takes one fixed step at a time, made a [`Method`] by [`Stepped`]: the step
//! count, the sample times and the stops are kept here, once, for every such solver.

use super::{Method, Sample, Stop, StopReason};

/// A fixed-step solver: one step of its own `dt` at a time, and the sample at its state.
///
/// An engine world for the sleigh implements it in a few lines, e.g. for a `RapierSleigh` with
/// `step() -> Result<(), NonholonomicError>`, `state()` and `reaction()`:
///
/// ```text
/// impl Stepper for RapierSleigh {
///     type Error = NonholonomicError;
///     fn step(&mut self) -> Result<(), NonholonomicError> { RapierSleigh::step(self) }
///     fn sample(&self, t: f64) -> Sample { Sample::sleigh(t, self.state(), self.reaction()) }
///     fn stop_reason(&self, e: NonholonomicError, t: f64) -> StopReason { … }
/// }
/// ```
///
/// and its registry entry builds `Stepped::new(RapierSleigh::new(…), scenario.dt)`.
pub trait Stepper {
    /// Why a step could not be taken.
    type Error;

    /// One step.
    fn step(&mut self) -> Result<(), Self::Error>;

    /// The sample of the current state, which is at time `t`.
    fn sample(&self, t: f64) -> Sample;

    /// The reason to report for a step that failed after time `t` (the last valid state).
    fn stop_reason(&self, error: Self::Error, t: f64) -> StopReason;
}

/// A [`Stepper`] as a [`Method`]: advanced by whole steps of `dt` to each sample time
/// (t / dt rounded), stopped at the first step that fails.
pub struct Stepped<S> {
    stepper: S,
    dt: f64,
    step: u64,
}

impl<S: Stepper> Stepped<S> {
    /// A stepper at t = 0 that steps by `dt`.
    pub fn new(stepper: S, dt: f64) -> Self {
        Self {
            stepper,
            dt,
            step: 0,
        }
    }

    /// The stepper.
    pub fn stepper(&self) -> &S {
        &self.stepper
    }

    /// The time of the current state.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }
}

impl<S: Stepper> Method for Stepped<S> {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let target = (t / self.dt).round() as u64;
        while self.step < target {
            if let Err(e) = self.stepper.step() {
                let now = self.time();
                return Err(Stop {
                    t: now,
                    reason: self.stepper.stop_reason(e, now),
                });
            }
            self.step += 1;
        }
        Ok(self.stepper.sample(self.time()))
    }

    fn steps(&self) -> u64 {
        self.step
    }
}
