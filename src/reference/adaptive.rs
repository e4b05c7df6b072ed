//! The Chaplygin equations with adaptive DOP853, sampled by its dense output.

use super::bounce::Bouncing;
use super::dop853::System;
use super::equations::Chaplygin;
use super::sample_of;
use super::track::Track;
use crate::fork::ImpactEvent;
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

/// DOP853 (8th order, dense output of order 7) at rtol = atol = `tolerance`; with walls,
/// from impact to impact ([`Bouncing`]).
pub struct Adaptive {
    motion: Motion,
}

enum Motion {
    Free(Track<6, Chaplygin>),
    Walls(Bouncing),
}

impl Adaptive {
    /// At the scenario's initial state.
    pub fn new(scenario: &Scenario, tolerance: f64) -> Self {
        let eq = Chaplygin {
            masses: scenario.fork().masses,
            forces: scenario.fork().forces,
        };
        let y0 = scenario.fork().initial.to_array();
        let motion = match &scenario.fork().walls {
            Some(walls) => Motion::Walls(Bouncing::new(eq, walls.clone(), y0, tolerance)),
            None => Motion::Free(Track::new(eq, y0, tolerance, |_, y| (y[2], y[4]))),
        };
        Self { motion }
    }

    /// The impacts so far (none without walls).
    pub fn impacts(&self) -> &[ImpactEvent] {
        match &self.motion {
            Motion::Free(_) => &[],
            Motion::Walls(b) => b.impacts(),
        }
    }

    fn system(&self) -> &Chaplygin {
        match &self.motion {
            Motion::Free(t) => t.system(),
            Motion::Walls(b) => b.system(),
        }
    }
}

impl Method for Adaptive {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let y = match &mut self.motion {
            Motion::Free(track) => track.advance_to(t)?,
            Motion::Walls(bouncing) => bouncing.advance_to(t)?,
        };
        Ok(sample_of(self.system(), t, PaperCoords::from_array(y)))
    }

    fn steps(&self) -> u64 {
        match &self.motion {
            Motion::Free(t) => t.steps(),
            Motion::Walls(b) => b.steps(),
        }
    }

    fn impacts(&self) -> Vec<ImpactEvent> {
        Adaptive::impacts(self).to_vec()
    }
}
