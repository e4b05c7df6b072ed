//! The Chaplygin equations with adaptive DOP853, sampled by its dense output.

use super::dop853::System;
use super::equations::Chaplygin;
use super::sample_of;
use super::track::Track;
use crate::fork::PaperCoords;
use crate::method::{Method, Sample, Stop};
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
    track: Track<6, Chaplygin>,
}

impl Adaptive {
    /// At the scenario's initial state.
    pub fn new(scenario: &Scenario, tolerance: f64) -> Self {
        let eq = Chaplygin {
            masses: scenario.fork().masses,
            forces: scenario.fork().forces,
        };
        Self {
            track: Track::new(eq, scenario.fork().initial.to_array(), tolerance, |_, y| {
                (y[2], y[4])
            }),
        }
    }
}

impl Method for Adaptive {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let y = self.track.advance_to(t)?;
        Ok(sample_of(
            self.track.system(),
            t,
            PaperCoords::from_array(y),
        ))
    }

    fn steps(&self) -> u64 {
        self.track.steps()
    }
}
