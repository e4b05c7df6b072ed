//! The one interface that every method implements, reference and engine alike.
//!
//! A method is built from a [`Scenario`](crate::scenario::Scenario), then asked to advance to
//! each sample time in turn. It answers with a [`Sample`] or, once, with a [`Stop`].
//!
//! One interface serves both systems: a [`Sample`] holds a [`SystemState`] (the fork's or the
//! sleigh's) and the matching [`Reactions`]. The registry of the methods that implement it, with
//! a builder for each system a method applies to, is [`crate::methods`], above them.

mod colour;
mod sample;
mod stepped;
mod stop;

pub use colour::method_rgb;
pub use sample::{Reactions, Sample, SystemState};
pub use stepped::{Stepped, Stepper};
pub use stop::{Stop, StopReason};

use crate::fork::ImpactEvent;

/// A solver of a system's motion (the fork's or the sleigh's).
pub trait Method {
    /// Advance to simulated time `t` (never earlier than the last time reached) and report the
    /// state there, or the reason the method cannot go on. After a `Stop`, the method is done.
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop>;

    /// Steps taken so far: integrator steps, or engine pipeline steps (accepted steps for an
    /// adaptive integrator).
    fn steps(&self) -> u64;

    /// The impacts on walls so far, for the methods that locate them (none by default).
    fn impacts(&self) -> Vec<ImpactEvent> {
        Vec::new()
    }
}
