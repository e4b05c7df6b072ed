//! The one interface that every method implements, reference and engine alike.
//!
//! A method is built from a [`Scenario`](crate::scenario::Scenario), then asked to advance to
//! each sample time in turn. It answers with a [`Sample`] or, once, with a [`Stop`].

mod colour;
mod name;
mod sample;
mod stop;

pub use colour::method_rgb;
pub use name::{MethodInfo, MethodName, all_methods};
pub use sample::Sample;
pub use stop::{Stop, StopReason};

/// A solver of the fork's motion.
pub trait Method {
    /// Advance to simulated time `t` (never earlier than the last time reached) and report the
    /// state there, or the reason the method cannot go on. After a `Stop`, the method is done.
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop>;

    /// Steps taken so far: integrator steps, or engine pipeline steps (accepted steps for an
    /// adaptive integrator).
    fn steps(&self) -> u64;
}
