//! Forces that depend on where the bodies are, evaluated by the geometric step at its own
//! stages (the predicted mid-step, and halfway through the step).

use nalgebra::Vector2;

use super::rapier::prelude::RigidBodyHandle;
use super::snapshot::{BodyState, Pose};

/// Where the bodies of a group are at one stage of a step.
#[derive(Clone, Copy, Debug)]
pub struct BodyPoses<'a> {
    states: &'a [BodyState],
    poses: &'a [Pose],
}

impl<'a> BodyPoses<'a> {
    pub(super) fn new(states: &'a [BodyState], poses: &'a [Pose]) -> Self {
        Self { states, poses }
    }

    fn find(&self, body: RigidBodyHandle) -> Option<&Pose> {
        let i = self.states.iter().position(|s| s.handle == body)?;
        Some(&self.poses[i])
    }

    /// The body's centre of mass at this stage, if the body belongs to the group.
    pub fn center_of_mass(&self, body: RigidBodyHandle) -> Option<Vector2<f64>> {
        self.find(body).map(|p| p.com)
    }

    /// Every body of the group with its centre of mass at this stage.
    pub fn bodies(&self) -> impl Iterator<Item = (RigidBodyHandle, Vector2<f64>)> + '_ {
        self.states
            .iter()
            .zip(self.poses)
            .map(|(s, p)| (s.handle, p.com))
    }

    /// The body's frame at this stage (its origin, as rapier's translation, and its rotation
    /// as (cos, sin)), if the body belongs to the group.
    pub fn frame(&self, body: RigidBodyHandle) -> Option<(Vector2<f64>, f64, f64)> {
        let i = self.states.iter().position(|s| s.handle == body)?;
        let p = &self.poses[i];
        Some((p.com - p.rotate(self.states[i].local_com), p.cos, p.sin))
    }

    /// The body's rotation angle at this stage, if the body belongs to the group.
    pub fn angle(&self, body: RigidBodyHandle) -> Option<f64> {
        self.find(body).map(|p| p.sin.atan2(p.cos))
    }
}

/// Forces on the bodies of the joints that depend on the bodies' positions (springs, fields),
/// which the geometric step evaluates where its scheme needs them. Rapier's gravity and the
/// bodies' own user forces and torques are taken as constant over a step and need no field.
///
/// A field sees the bodies of one group at a time (the bodies that share joints), so a force
/// between two bodies belongs here only if they share a group; otherwise apply it through
/// rapier as usual.
///
/// A field is `Sync`: with the `parallel` feature the groups are solved on several threads.
pub trait ForceField: Sync {
    /// The force on `body`'s centre of mass and the torque on it, with the group's bodies at
    /// `at`.
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64);
}

/// No forces beyond rapier's gravity and the bodies' user forces.
impl ForceField for () {
    fn force(&self, _: RigidBodyHandle, _: &BodyPoses) -> (Vector2<f64>, f64) {
        (Vector2::zeros(), 0.0)
    }
}

/// Any function of the body and the poses.
impl<F> ForceField for F
where
    F: Fn(RigidBodyHandle, &BodyPoses) -> (Vector2<f64>, f64) + Sync,
{
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64) {
        self(body, at)
    }
}
