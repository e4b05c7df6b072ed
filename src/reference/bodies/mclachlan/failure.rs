//! Why the bodies' (4.18) could not start or take a step: values, never panics.

use std::fmt;

use crate::bodies::RankLoss;
use crate::method::StopReason;

/// Newton iterations allowed per step before the step is given up.
pub const MAX_NEWTON_ITERATIONS: usize = 50;

/// Why [`super::BodiesMcLachlan`] refused a scene or a step.
#[derive(Clone, Debug, PartialEq)]
pub enum BodiesStepFailure {
    /// The step is not positive and finite.
    Step {
        /// The value given.
        dt: f64,
    },
    /// The scene has disks that can meet walls or each other: the step has no impact law.
    Contacts {
        /// How many contacts the scene could make.
        count: usize,
    },
    /// The scene has knife edges with a lateral force limit: the step here holds every blade.
    LateralLimits {
        /// How many knife edges have one.
        count: usize,
    },
    /// The rows at q½ (where λ acts) or at q₁ (the end projection) are dependent.
    RankLoss(RankLoss),
    /// Newton did not settle within [`MAX_NEWTON_ITERATIONS`]; `update` is its last velocity
    /// update relative to |v₁|.
    NotConverged {
        /// The last relative update.
        update: f64,
    },
    /// Newton's Jacobian in λ was singular (a step too long for the motion).
    Singular {
        /// The Newton iteration, from 1.
        iteration: usize,
    },
    /// A non-finite value appeared (`iteration` 0: after Newton, in the step's end).
    NonFinite {
        /// The Newton iteration, from 1.
        iteration: usize,
    },
}

impl BodiesStepFailure {
    /// The stop the run loop would report for this failure in the step after `now`.
    pub fn stop_reason(&self, now: f64) -> StopReason {
        let detail = format!("{self}, in the step after t = {now}");
        match self {
            Self::RankLoss(_) => StopReason::LostRank { detail },
            Self::NonFinite { .. } => StopReason::Diverged { detail },
            _ => StopReason::Integrator { detail },
        }
    }
}

impl fmt::Display for BodiesStepFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Step { dt } => write!(f, "the step {dt} is not positive and finite"),
            Self::Contacts { count } => write!(
                f,
                "the scene has {count} possible contact(s); (4.18) here has no impact law"
            ),
            Self::LateralLimits { count } => write!(
                f,
                "the scene has {count} knife edge(s) with a max_lateral_force; (4.18) here \
                 holds every blade"
            ),
            Self::RankLoss(loss) => write!(f, "{loss}"),
            Self::NotConverged { update } => write!(
                f,
                "Newton for λ did not converge in {MAX_NEWTON_ITERATIONS} iterations (last \
                 update {update:.3e} of |v1|)"
            ),
            Self::Singular { iteration } => {
                write!(f, "singular Newton Jacobian in λ at iteration {iteration}")
            }
            Self::NonFinite { iteration } => {
                write!(f, "non-finite value at Newton iteration {iteration}")
            }
        }
    }
}

impl std::error::Error for BodiesStepFailure {}

impl From<RankLoss> for BodiesStepFailure {
    fn from(loss: RankLoss) -> Self {
        Self::RankLoss(loss)
    }
}
