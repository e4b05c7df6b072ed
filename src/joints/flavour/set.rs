//! The joint set a user keeps beside rapier's sets: the joints, their generational handles,
//! and the residuals of the joints now (which need no solve).

use nalgebra::Vector2;

use super::joint::{JointImpulse, JointKind, NonholonomicJoint};
use super::rapier::data::{Arena, Index};
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};
use super::snapshot::{BodyState, JointSlots, Pose, RowKind, Vel};
use super::{Real, real};

/// Handle of a joint in a [`NonholonomicJointSet`]: an index with a generation, so that the
/// handle of a removed joint never names a later one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonholonomicJointHandle(pub Index);

impl NonholonomicJointHandle {
    /// Its (index, generation) parts.
    pub fn into_raw_parts(self) -> (u32, u32) {
        self.0.into_raw_parts()
    }

    /// A handle from its (index, generation) parts.
    pub fn from_raw_parts(index: u32, generation: u32) -> Self {
        Self(Index::from_raw_parts(index, generation))
    }

    /// A handle that names no joint.
    pub fn invalid() -> Self {
        Self::from_raw_parts(u32::MAX, u32::MAX)
    }
}

impl std::fmt::Display for NonholonomicJointHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (i, g) = self.into_raw_parts();
        write!(f, "#{i}")?;
        if g > 0 {
            write!(f, "(generation {g})")?;
        }
        Ok(())
    }
}

/// Which set a [`NonholonomicJointSet`] is, and which state of its joints, for the solver's
/// cache of the groups: a fresh number for every set made, cloned or read back, so that a
/// solver never takes the groups of one set for another's.
#[derive(Debug)]
pub(super) struct SetId(u64);

impl Default for SetId {
    fn default() -> Self {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        Self(NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
    }
}

/// A clone is another set: it may change apart from the original.
impl Clone for SetId {
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// The nonholonomic joints of a world, with their handles, as rapier's `ImpulseJointSet` holds
/// its joints; a [`NonholonomicSolver`](super::NonholonomicSolver) applies them. Each joint
/// keeps what belongs to it between steps: its impulse and its warm start. With the `serde`
/// feature it serializes its joints (with their impulses and warm starts, so that a set read
/// back steps as the original).
#[derive(Clone, Debug, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonholonomicJointSet {
    pub(super) joints: Arena<NonholonomicJoint>,
    #[cfg_attr(feature = "serde", serde(skip))]
    id: SetId,
    /// Counts the changes to the joints (added, removed, taken to change).
    #[cfg_attr(feature = "serde", serde(skip))]
    version: u64,
    /// The joints the solver dropped because a body of theirs left the rigid-body set, until
    /// the user drains them ([`Self::drain_dropped`]).
    #[cfg_attr(feature = "serde", serde(skip))]
    dropped: Vec<(NonholonomicJointHandle, NonholonomicJoint)>,
}

impl NonholonomicJointSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Which set this is and which state of its joints: changes with every change to them.
    pub(super) fn revision(&self) -> (u64, u64) {
        (self.id.0, self.version)
    }

    /// Adds a joint and returns its handle.
    pub fn insert(&mut self, joint: impl Into<NonholonomicJoint>) -> NonholonomicJointHandle {
        self.version += 1;
        NonholonomicJointHandle(self.joints.insert(joint.into()))
    }

    /// Removes a joint; None if the handle names none.
    pub fn remove(&mut self, handle: NonholonomicJointHandle) -> Option<NonholonomicJoint> {
        let removed = self.joints.remove(handle.0);
        self.version += u64::from(removed.is_some());
        removed
    }

    /// Removes every joint that names `body` (through its velocity or its blade) and returns
    /// their handles. Call it when removing the body from the rigid-body set.
    pub fn remove_joints_attached_to_rigid_body(
        &mut self,
        body: RigidBodyHandle,
    ) -> Vec<NonholonomicJointHandle> {
        let attached: Vec<_> = self
            .joints
            .iter()
            .filter(|(_, j)| j.kind.bodies().contains(&Some(body)))
            .map(|(i, _)| NonholonomicJointHandle(i))
            .collect();
        for h in &attached {
            self.remove(*h);
        }
        attached
    }

    /// Removes every joint that names a body no longer in `bodies`, keeping them for
    /// [`Self::drain_dropped`]; the number removed. The solver calls it when it meets such a
    /// joint, so that a body removed from rapier's set takes its joints with it.
    pub(super) fn drop_joints_of_missing_bodies(&mut self, bodies: &RigidBodySet) -> usize {
        let missing: Vec<NonholonomicJointHandle> = (self.joints.iter())
            .filter(|(_, j)| {
                j.kind
                    .bodies()
                    .into_iter()
                    .flatten()
                    .any(|b| !bodies.contains(b))
            })
            .map(|(i, _)| NonholonomicJointHandle(i))
            .collect();
        for h in &missing {
            if let Some(j) = self.remove(*h) {
                self.dropped.push((*h, j));
            }
        }
        missing.len()
    }

    /// The joints dropped since the last call, because a body of theirs was removed from the
    /// rigid-body set (as rapier's event collectors give their events: drain them once a
    /// frame, or they pile up).
    pub fn drain_dropped(
        &mut self,
    ) -> impl Iterator<Item = (NonholonomicJointHandle, NonholonomicJoint)> + '_ {
        self.dropped.drain(..)
    }

    /// The joint, if the handle names one.
    pub fn get(&self, handle: NonholonomicJointHandle) -> Option<&NonholonomicJoint> {
        self.joints.get(handle.0)
    }

    /// The joint, to change; the solver rebuilds its groups at its next solve.
    pub fn get_mut(&mut self, handle: NonholonomicJointHandle) -> Option<&mut NonholonomicJoint> {
        self.version += 1;
        self.joints.get_mut(handle.0)
    }

    /// True if the handle names a joint.
    pub fn contains(&self, handle: NonholonomicJointHandle) -> bool {
        self.joints.contains(handle.0)
    }

    /// How many joints the set holds.
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    /// True if the set holds none.
    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// The joints with their handles.
    pub fn iter(&self) -> impl Iterator<Item = (NonholonomicJointHandle, &NonholonomicJoint)> {
        self.joints
            .iter()
            .map(|(i, j)| (NonholonomicJointHandle(i), j))
    }

    /// The residual of a joint now: its blade point's velocity across the blade, or v1 · v2
    /// (computed in f64). None if the joint or one of its bodies is missing.
    pub fn residual(&self, bodies: &RigidBodySet, handle: NonholonomicJointHandle) -> Option<Real> {
        self.residual_in_f64(bodies, handle).map(real)
    }

    fn residual_in_f64(
        &self,
        bodies: &RigidBodySet,
        handle: NonholonomicJointHandle,
    ) -> Option<f64> {
        let joint = self.get(handle)?;
        let mut states = [None, None];
        for (s, h) in states.iter_mut().zip(joint.kind.bodies()) {
            if let Some(h) = h {
                *s = Some(BodyState::of(h, bodies.get(h)?, Vector2::zeros()));
            }
        }
        let states: Vec<BodyState> = states.into_iter().flatten().collect();
        let poses: Vec<Pose> = states.iter().map(|s| s.pose).collect();
        let vel: Vec<Vel> = states.iter().map(|s| s.vel).collect();
        if let JointKind::Orthogonality(_) = joint.kind {
            return Some(vel[0].lin.dot(&vel[1].lin));
        }
        let slots = JointSlots {
            kind: RowKind::Joint(joint.kind),
            slots: [Some(0), (states.len() > 1).then_some(1)],
        };
        Some(slots.row(&states, &poses, &vel).apply(&vel))
    }

    /// The largest |residual| over the enabled joints that hold (a skidding blade slips by
    /// design: [`NonholonomicJoint::skids`]).
    pub fn max_residual(&self, bodies: &RigidBodySet) -> Real {
        let largest = self
            .iter()
            .filter(|(_, j)| j.enabled && !j.skids())
            .filter_map(|(h, _)| self.residual_in_f64(bodies, h))
            .fold(0.0f64, |a, r| a.max(r.abs()));
        real(largest)
    }

    /// The impulses of the last solve, per joint.
    pub fn impulses(&self) -> impl Iterator<Item = (NonholonomicJointHandle, JointImpulse)> + '_ {
        self.iter().map(|(h, j)| (h, j.impulse))
    }
}
