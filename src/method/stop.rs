use std::fmt;

use crate::fork::MeetingAhead;

/// Why a method stopped before the end of the run.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    /// The masses met (ξ reached the meeting distance), where the equations are singular.
    MassesMeet {
        /// ξ when the method stopped.
        xi: f64,
        /// Estimated time at which ξ reaches the meeting distance.
        t_meet: f64,
    },
    /// A value became non-finite or grew without bound.
    Diverged {
        /// What was found.
        detail: String,
    },
    /// A constraint matrix lost rank, so the constraint forces are undetermined.
    LostRank {
        /// What was found.
        detail: String,
    },
    /// The integrator itself gave up (step size too small, too many steps, stiffness).
    Integrator {
        /// The integrator's message.
        detail: String,
    },
    /// A disk's impacts on a wall accumulate (it comes to rest on it): the motion after is a
    /// contact the impact law does not describe.
    RestingContact {
        /// Which mass, which wall, when.
        detail: String,
    },
    /// Two impacts at once: the law of one wall at a time does not decide them.
    SimultaneousImpacts {
        /// Which masses and walls, when.
        detail: String,
    },
}

/// An early stop: when and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// Simulated time of the last valid state.
    pub t: f64,
    /// Why.
    pub reason: StopReason,
}

impl StopReason {
    /// A short tag for tables and CSV: `meet`, `diverged`, `rank`, `integrator`, `resting`,
    /// `simultaneous`.
    pub fn tag(&self) -> &'static str {
        match self {
            Self::MassesMeet { .. } => "meet",
            Self::Diverged { .. } => "diverged",
            Self::LostRank { .. } => "rank",
            Self::Integrator { .. } => "integrator",
            Self::RestingContact { .. } => "resting",
            Self::SimultaneousImpacts { .. } => "simultaneous",
        }
    }
}

/// The meeting, or the diverged motion, that a lookahead of the fork's model found.
impl From<MeetingAhead> for StopReason {
    fn from(ahead: MeetingAhead) -> Self {
        match ahead {
            MeetingAhead::Meet { xi, t_meet } => Self::MassesMeet { xi, t_meet },
            MeetingAhead::Unresolved { detail } => Self::Diverged { detail },
        }
    }
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::MassesMeet { xi, t_meet } => {
                write!(f, "masses meet: ξ = {xi:.3e}, meeting at t ≈ {t_meet:.6}")
            }
            Self::Diverged { detail } => write!(f, "diverged: {detail}"),
            Self::LostRank { detail } => write!(f, "lost constraint rank: {detail}"),
            Self::Integrator { detail } => write!(f, "integrator stopped: {detail}"),
            Self::RestingContact { detail } | Self::SimultaneousImpacts { detail } => {
                write!(f, "{detail}")
            }
        }
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "stopped at t = {:.6}: {}", self.t, self.reason)
    }
}
