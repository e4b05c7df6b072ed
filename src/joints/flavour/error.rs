//! Why a solve could not be made.

use super::NonholonomicJointHandle;
use super::rapier::prelude::{ImpulseJointHandle, RigidBodyHandle};

/// Why [`NonholonomicSolver::project`](super::NonholonomicSolver::project) or
/// [`NonholonomicSolver::step`](super::NonholonomicSolver::step) failed. The bodies keep
/// the velocities they had before the failing group's solve.
#[derive(Clone, Debug, PartialEq)]
pub enum NonholonomicError {
    /// The rows of these joints are (nearly) dependent, so their reactions are undetermined.
    LostRank {
        /// The joints whose rows are dependent: the one found dependent and those it is a
        /// combination of.
        joints: Vec<NonholonomicJointHandle>,
        /// The rapier joints among them (a row per locked axis).
        rapier_joints: Vec<ImpulseJointHandle>,
        /// The dynamic bodies of the dependent rows, the one found dependent first (a group
        /// of held contacts alone has no joint to name: its bodies are named).
        bodies: Vec<RigidBodyHandle>,
        /// The dependent row's pivot in the unit-diagonal J M⁻¹ Jᵀ: the squared sine of its
        /// angle to the span of the others (at most [`RANK_TOLERANCE`](super::RANK_TOLERANCE)).
        /// Where the rank test passed but the projection's second solve could not hold the
        /// rows (masses far apart can hide a dependency from it), the factor's smallest pivot;
        /// 0 where an impact could not stop a contact that the joints drive closed (its row a
        /// combination of theirs: a group pinned to a kinematic body pushed into a floor).
        pivot: f64,
    },
    /// A joint names a body that is not in the rigid-body set. The solver's steps and
    /// projections no longer return it: they drop such joints and step on, and
    /// [`NonholonomicJointSet::drain_dropped`](super::NonholonomicJointSet::drain_dropped)
    /// gives them back.
    MissingBody {
        /// The joint.
        joint: NonholonomicJointHandle,
        /// The body it names.
        body: RigidBodyHandle,
    },
    /// A knife edge's lateral force limit is negative or NaN.
    BadLimit {
        /// The joint.
        joint: NonholonomicJointHandle,
        /// Its limit, in newtons.
        limit: f64,
    },
    /// A dynamic body has no mass yet: rapier applies `additional_mass` in its first step, or
    /// after `recompute_mass_properties_from_colliders`.
    NoMass {
        /// The body.
        body: RigidBodyHandle,
    },
    /// A velocity, a position or a row became non-finite.
    NonFinite {
        /// The body where it showed.
        body: RigidBodyHandle,
    },
    /// Rapier quarantined a body during the step: its state went non-finite, and rapier rolled
    /// it back, zeroed its velocity and disabled it.
    Quarantined {
        /// The body.
        body: RigidBodyHandle,
    },
    /// The geometric step's mid-step equations did not converge.
    NotConverged {
        /// The joints of the group.
        joints: Vec<NonholonomicJointHandle>,
        /// The rapier joints of the group.
        rapier_joints: Vec<ImpulseJointHandle>,
        /// The dynamic bodies of the group (a group of held contacts alone has no joint to
        /// name: its bodies are named).
        bodies: Vec<RigidBodyHandle>,
        /// The largest residual left, in the rows' units (m/s for a knife edge).
        residual: f64,
    },
    /// The impacts of one step accumulate (more than
    /// [`MAX_IMPACTS_PER_STEP`](super::MAX_IMPACTS_PER_STEP)): a body is coming to rest on an
    /// obstacle, a lasting contact that the impact law does not describe.
    ImpactsAccumulate {
        /// The body of the last impact.
        body: RigidBodyHandle,
        /// How many impacts the step met.
        impacts: usize,
    },
    /// A piece of the geometric step stopped where it began and met nothing there (no
    /// impulse, nothing held or passed by): the next piece would repeat it exactly, so the
    /// step is not taken. The time-of-impact search's gap jumped as soon as the bodies moved
    /// (a touch of two corners, which parry names by one body's face and then the other's).
    Stalled {
        /// The body of the deepest contact at the end of the piece.
        body: RigidBodyHandle,
    },
    /// The impact law with friction found no impulses at an impact of this body's: its
    /// Gauss–Seidel solve did not settle to round-off, or a contact had neither a consistent
    /// stick nor a consistent slip. The step is not taken past it.
    FrictionUnsolved {
        /// The body of the first contact of the impact.
        body: RigidBodyHandle,
        /// The last sweep's largest change of a contact's velocity, relative to the size of
        /// its terms (infinite where a contact could neither stick nor slip).
        residual: f64,
    },
    /// The geometric step's drift would move this body faster than rapier's drift moves a
    /// body as told: rapier 0.36 caps a body's speed (at `max_linear_velocity`, 400 m/s by
    /// default) and its turn in a step (at π/4, unless the body allows fast rotation), and the
    /// step corrects its turn only up to 1 rad a substep. Rapier would leave the body short of
    /// the step's prediction and its joints open. Take a smaller step.
    TooFast {
        /// The body.
        body: RigidBodyHandle,
        /// The drift's speed of its centre of mass (m/s).
        speed: f64,
        /// The drift's turn over the step (rad).
        turn: f64,
    },
    /// The joint has no geometric step: an [`Orthogonality`](super::Orthogonality) row depends
    /// on velocities, not on positions. Use the projection integrator for it.
    Unsupported {
        /// The joint.
        joint: NonholonomicJointHandle,
    },
    /// A joint's body is a link of a multibody in rapier's `MultibodyJointSet`: rapier steps a
    /// multibody in its reduced coordinates, which the joints' solve does not see, so it is
    /// refused rather than solved wrong (found by
    /// [`NonholonomicSolver::step_world`](super::NonholonomicSolver::step_world) and
    /// [`NonholonomicSolver::check_multibody_joints`](super::NonholonomicSolver::check_multibody_joints)).
    /// Join such bodies with impulse joints instead.
    MultibodyLink {
        /// The joint.
        joint: NonholonomicJointHandle,
        /// Its body that is a multibody link.
        body: RigidBodyHandle,
    },
}

impl std::fmt::Display for NonholonomicError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::LostRank {
                joints,
                rapier_joints,
                bodies,
                pivot,
            } => write!(
                f,
                "the rows of {} are dependent (pivot {pivot:.2e} in the unit-diagonal J M⁻¹ Jᵀ)",
                named(joints, rapier_joints, bodies)
            ),
            Self::MissingBody { joint, body } => write!(
                f,
                "joint {joint} names body {:?}, which is not in the rigid-body set",
                body.into_raw_parts()
            ),
            Self::BadLimit { joint, limit } => write!(
                f,
                "joint {joint}'s max_lateral_force is {limit}: a lateral force limit must be zero or more (infinity for none)"
            ),
            Self::NoMass { body } => write!(
                f,
                "dynamic body {:?} has no mass yet (rapier applies additional mass in its first step)",
                body.into_raw_parts()
            ),
            Self::NonFinite { body } => {
                write!(f, "body {:?} went non-finite", body.into_raw_parts())
            }
            Self::Quarantined { body } => write!(
                f,
                "rapier quarantined body {:?} (its state went non-finite in the step)",
                body.into_raw_parts()
            ),
            Self::NotConverged {
                joints,
                rapier_joints,
                bodies,
                residual,
            } => write!(
                f,
                "the mid-step equations of {} did not converge (residual {residual:.2e})",
                named(joints, rapier_joints, bodies)
            ),
            Self::ImpactsAccumulate { body, impacts } => write!(
                f,
                "{impacts} impacts in one step, the last of body {:?}: its impacts accumulate (it comes to rest on an obstacle)",
                body.into_raw_parts()
            ),
            Self::Stalled { body } => write!(
                f,
                "a piece of the step stopped where it began with nothing met there, at a contact of body {:?}",
                body.into_raw_parts()
            ),
            Self::FrictionUnsolved { body, residual } => write!(
                f,
                "the impact law with friction found no impulses at an impact of body {:?} \
                 (its contact velocities still moved by {residual:.2e} of their terms in the last sweep)",
                body.into_raw_parts()
            ),
            Self::TooFast { body, speed, turn } => too_fast(f, *body, *speed, *turn),
            Self::Unsupported { joint } => write!(
                f,
                "joint {joint} (v1 · v2 = 0) has no geometric step; use the projection integrator"
            ),
            Self::MultibodyLink { joint, body } => write!(
                f,
                "joint {joint} is on body {:?}, a link of a multibody, which the joints cannot \
                 solve; join it with an impulse joint instead",
                body.into_raw_parts()
            ),
        }
    }
}

/// Joints as a message names them: the set's, then rapier's.
fn ids(js: &[NonholonomicJointHandle], rapier: &[ImpulseJointHandle]) -> String {
    js.iter()
        .map(|j| j.to_string())
        .chain(
            rapier
                .iter()
                .map(|j| format!("rapier {:?}", j.into_raw_parts())),
        )
        .collect::<Vec<_>>()
        .join(", ")
}

/// "joints …", or with none, "the held contacts of bodies …".
fn named(
    js: &[NonholonomicJointHandle],
    rapier: &[ImpulseJointHandle],
    bodies: &[RigidBodyHandle],
) -> String {
    if js.is_empty() && rapier.is_empty() {
        let raw: Vec<_> = bodies.iter().map(|b| b.into_raw_parts()).collect();
        format!("the held contacts of bodies {raw:?}")
    } else {
        format!("joints {}", ids(js, rapier))
    }
}

/// [`NonholonomicError::TooFast`]'s message.
fn too_fast(
    f: &mut std::fmt::Formatter<'_>,
    body: RigidBodyHandle,
    speed: f64,
    turn: f64,
) -> std::fmt::Result {
    write!(
        f,
        "body {:?} would drift at {speed:.2e} m/s and turn by {turn:.2e} rad in the step, \
         faster than rapier's drift moves a body as told: take a smaller step",
        body.into_raw_parts()
    )
}

impl std::error::Error for NonholonomicError {}
