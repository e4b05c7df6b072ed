use nalgebra::Vector2;

use crate::fork::ForkState;

/// What a method reports at a sample time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Simulated time.
    pub t: f64,
    /// Positions and velocities of the masses.
    pub state: ForkState,
    /// The constraint reactions (R1, R2) the method applied over its last step, where it
    /// computes them.
    pub reactions: Option<(Vector2<f64>, Vector2<f64>)>,
}
