//! Forces that depend on where the bodies are, evaluated by the geometric step at its own
//! stages (the predicted mid-step, and halfway through the step).

use std::sync::Mutex;

use nalgebra::Vector2;

use super::rapier::math::{Pose, Rotation, Vector};
use super::rapier::prelude::RigidBodyHandle;
use super::snapshot::{self, BodyState, v64};
use super::{Real, real, wide};

fn vector(v: Vector2<f64>) -> Vector {
    Vector::new(real(v.x), real(v.y))
}

/// Where the bodies of a group are at one stage of a step.
#[derive(Clone, Copy, Debug)]
pub struct BodyPoses<'a> {
    states: &'a [BodyState],
    poses: &'a [snapshot::Pose],
}

impl<'a> BodyPoses<'a> {
    pub(super) fn new(states: &'a [BodyState], poses: &'a [snapshot::Pose]) -> Self {
        Self { states, poses }
    }

    fn find(&self, body: RigidBodyHandle) -> Option<(&BodyState, &snapshot::Pose)> {
        let i = self.states.iter().position(|s| s.handle == body)?;
        Some((&self.states[i], &self.poses[i]))
    }

    /// The body's centre of mass at this stage, if the body belongs to the group.
    pub fn center_of_mass(&self, body: RigidBodyHandle) -> Option<Vector> {
        self.center_of_mass_in_f64(body).map(vector)
    }

    /// [`Self::center_of_mass`] as the solver holds it, in f64 whatever the flavour.
    pub(crate) fn center_of_mass_in_f64(&self, body: RigidBodyHandle) -> Option<Vector2<f64>> {
        self.find(body).map(|(_, p)| p.com)
    }

    /// Every body of the group with its centre of mass at this stage.
    pub fn bodies(&self) -> impl Iterator<Item = (RigidBodyHandle, Vector)> + '_ {
        self.bodies_in_f64().map(|(h, com)| (h, vector(com)))
    }

    /// [`Self::bodies`] as the solver holds them, in f64 whatever the flavour.
    pub(crate) fn bodies_in_f64(
        &self,
    ) -> impl Iterator<Item = (RigidBodyHandle, Vector2<f64>)> + '_ {
        self.states
            .iter()
            .zip(self.poses)
            .map(|(s, p)| (s.handle, p.com))
    }

    /// The body's frame at this stage (its origin, as rapier's translation, and its
    /// rotation), if the body belongs to the group.
    pub fn frame(&self, body: RigidBodyHandle) -> Option<Pose> {
        let (state, p) = self.find(body)?;
        let origin = p.com - p.rotate(state.local_com);
        let rotation = Rotation::from_cos_sin_unchecked(real(p.cos), real(p.sin));
        Some(Pose::from_parts(vector(origin), rotation))
    }

    /// The body's rotation angle at this stage, if the body belongs to the group.
    pub fn angle(&self, body: RigidBodyHandle) -> Option<Real> {
        self.angle_in_f64(body).map(real)
    }

    /// [`Self::angle`] as the solver holds it, in f64 whatever the flavour.
    pub(crate) fn angle_in_f64(&self, body: RigidBodyHandle) -> Option<f64> {
        self.find(body).map(|(_, p)| p.sin.atan2(p.cos))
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
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector, Real);
}

/// No forces beyond rapier's gravity and the bodies' user forces.
impl ForceField for () {
    fn force(&self, _: RigidBodyHandle, _: &BodyPoses) -> (Vector, Real) {
        (Vector::ZERO, 0.0)
    }
}

/// Any function of the body and the poses.
impl<F> ForceField for F
where
    F: Fn(RigidBodyHandle, &BodyPoses) -> (Vector, Real) + Sync,
{
    fn force(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector, Real) {
        self(body, at)
    }
}

/// A field as the solver evaluates it, in f64 whatever the flavour: the crate's own models
/// (the fork's spring) give their forces so, from the poses in f64, as the science computes
/// them; a user's [`ForceField`] is widened from the flavour's scalar ([`Widened`]).
pub(crate) trait ForceFieldInF64: Sync {
    /// As [`ForceField::force`], in f64.
    fn force_in_f64(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64);

    /// The body (the least handle) to which the field gave a NaN or infinite force or torque
    /// so far: the step fails with it named (the NaN would show wherever it reached first,
    /// a different body under each integrator). The crate's own fields give none.
    fn non_finite(&self) -> Option<RigidBodyHandle> {
        None
    }
}

/// No forces.
impl ForceFieldInF64 for () {
    fn force_in_f64(&self, _: RigidBodyHandle, _: &BodyPoses) -> (Vector2<f64>, f64) {
        (Vector2::zeros(), 0.0)
    }
}

/// A user's [`ForceField`] as the solver evaluates it, with the body of the first non-finite
/// force it gave.
pub(super) struct Widened<'f> {
    field: &'f dyn ForceField,
    /// The least body (by handle) whose force or torque came back NaN or infinite; a lock
    /// because the groups may be solved on several threads (taken only for such a force).
    non_finite: Mutex<Option<RigidBodyHandle>>,
}

impl<'f> Widened<'f> {
    pub fn new(field: &'f dyn ForceField) -> Self {
        Self {
            field,
            non_finite: Mutex::new(None),
        }
    }
}

impl ForceFieldInF64 for Widened<'_> {
    fn force_in_f64(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64) {
        let (force, torque) = self.field.force(body, at);
        let (force, torque) = (v64(force), wide(torque));
        if !(force.x.is_finite() && force.y.is_finite() && torque.is_finite()) {
            let mut least = self.non_finite.lock().unwrap_or_else(|e| e.into_inner());
            if least.is_none_or(|b| body.into_raw_parts() < b.into_raw_parts()) {
                *least = Some(body);
            }
        }
        (force, torque)
    }

    fn non_finite(&self) -> Option<RigidBodyHandle> {
        *self.non_finite.lock().unwrap_or_else(|e| e.into_inner())
    }
}
