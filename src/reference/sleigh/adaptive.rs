//! The sleigh's reference motion: its equations by adaptive DOP853, sampled by dense output.

use crate::method::Stop;
use crate::reference::dop853::System;
use crate::reference::track::Track;
use crate::sleigh::{SleighEquations, SleighForces, SleighParams, SleighState};

/// The model's equations as the integrator's system.
impl System<6> for SleighEquations {
    fn rhs(&self, y: &[f64; 6]) -> [f64; 6] {
        SleighEquations::rhs(self, y)
    }
}

/// The six Lagrange–d'Alembert equations ([`SleighEquations`]) by DOP853 at
/// rtol = atol = `tolerance`, sampled by its 7th-order dense output, as the fork's
/// [`crate::reference::Adaptive`] is (use [`crate::reference::REFERENCE_TOLERANCE`] for the
/// reference).
pub struct SleighReference {
    track: Track<6, SleighEquations>,
}

impl SleighReference {
    /// At state `start` (t = 0).
    pub fn new(
        params: SleighParams,
        forces: SleighForces,
        start: SleighState,
        tolerance: f64,
    ) -> Self {
        let eq = SleighEquations { params, forces };
        Self {
            track: Track::unstopped(eq, start.to_array(), tolerance),
        }
    }

    /// The state at `t` (never earlier than the last time asked for), or why the integrator
    /// could not reach it.
    pub fn advance_to(&mut self, t: f64) -> Result<SleighState, Stop> {
        self.track.advance_to(t).map(SleighState::from_array)
    }

    /// The equations integrated.
    pub fn equations(&self) -> &SleighEquations {
        self.track.system()
    }

    /// Accepted steps so far.
    pub fn steps(&self) -> u64 {
        self.track.steps()
    }
}
