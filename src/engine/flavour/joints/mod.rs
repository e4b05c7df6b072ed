//! Nonholonomic velocity joints for rapier: a set a user keeps beside rapier's own sets.
//! (Guide below is being written.)

mod apply;
mod error;
mod forces;
mod group;
mod groups;
mod joint;
mod set;
mod snapshot;

pub use error::NonholonomicError;
pub use forces::{BodyPoses, ForceField};
pub use joint::{Blade, JointImpulse, JointKind, KnifeEdge, NonholonomicJoint, Orthogonality};
pub use set::{Integrator, NonholonomicJointHandle, NonholonomicJointSet, RANK_TOLERANCE};
