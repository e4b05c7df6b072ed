//! The joint set a user keeps beside rapier's sets: storage with generational handles, and the
//! two ways of applying the joints (a projection after a step the user makes, or a whole step).

use nalgebra::Vector2;

use super::Real;
use super::rapier::data::{Arena, Index};
use super::rapier::math::Vector;
use super::rapier::prelude::{RigidBody, RigidBodyHandle, RigidBodySet};
use super::group::Scratch;
use super::groups::Groups;
use super::joint::{JointImpulse, JointKind, NonholonomicJoint};
use super::snapshot::{BodyState, JointSlots, Pose, Vel};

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

/// How [`NonholonomicJointSet::step`] advances the bodies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// Rapier's step, then the velocities projected onto the joints: first order, and each
    /// step's turn of the blades costs kinetic energy.
    Projection,
    /// The geometric step, McLachlan & Perlmutter's (4.18) (second order; see the module's
    /// guide): half kicks with the forces and the reactions at the predicted mid-step,
    /// around rapier's drift of the bodies.
    #[default]
    Geometric,
}

/// Smallest pivot of the unit-diagonal J M⁻¹ Jᵀ (the squared sine of a row's angle to the span
/// of the rows before it) below which the rows count as dependent.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Per grouped body, the forces the geometric step sets aside for rapier's drift.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Saved {
    /// The gravity scale, if it was set aside (under a non-zero gravity).
    gravity_scale: Option<Real>,
    /// The user force and torque, if they were set aside (if either is non-zero).
    forces: Option<(Vector, Real)>,
    /// How much faster rapier was told to spin the body than the drift's angular velocity
    /// (see [`super::apply`]'s `rapier_spin`); taken off again after the drift.
    pub spin: f64,
}

impl Saved {
    /// Takes the body's gravity scale (if `gravity` acts) and its user force and torque (if it
    /// has any) away, and keeps them.
    pub fn set_aside(rb: &mut RigidBody, gravity: bool) -> Self {
        let scale = rb.gravity_scale();
        let (force, torque) = (rb.user_force(), rb.user_torque());
        let saved = Self {
            gravity_scale: (gravity && scale != 0.0).then_some(scale),
            forces: (force != Vector::ZERO || torque != 0.0).then_some((force, torque)),
            spin: 0.0,
        };
        if saved.gravity_scale.is_some() {
            rb.set_gravity_scale(0.0, false);
        }
        if saved.forces.is_some() {
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
        saved
    }

    /// Gives back what was set aside (as it was, whatever the body holds now).
    pub fn restore(&self, rb: &mut RigidBody) {
        if let Some(scale) = self.gravity_scale {
            rb.set_gravity_scale(scale, false);
        }
        if let Some((force, torque)) = self.forces {
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(force, false);
            rb.add_torque(torque, false);
        }
    }
}

/// The nonholonomic joints of a world. With the `serde` feature it serializes its joints and
/// its integrator; the caches of the solve are left out and rebuilt at the next solve.
#[derive(Clone, Debug, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonholonomicJointSet {
    pub(super) joints: Arena<NonholonomicJoint>,
    integrator: Integrator,
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) groups: Groups,
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) solver: Scratch,
    /// Per grouped body, group by group: the body as loaded for the current stage, and
    /// whether it sleeps.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) states: Vec<BodyState>,
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) sleeping: Vec<bool>,
    /// Per grouped body: the new velocity, written once every group has succeeded.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) out: Vec<Vel>,
    /// Per grouped body: the step's half kick, and the forces it set aside for rapier's drift.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) kicks: Vec<Vel>,
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) saved: Vec<Saved>,
    /// True between a geometric start and its end: `saved` holds forces to give back.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) forces_aside: bool,
    /// Per grouped joint: its impulse over the step, stored once every group has succeeded.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) impulses: Vec<JointImpulse>,
    /// Per grouped joint: the geometric step's multiplier λ of the last step, where the next
    /// step's Newton iteration starts.
    pub(super) mus: Vec<f64>,
    /// The impacts of the last step or projection with contacts.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) impacts: Vec<super::Impact>,
    /// Per group: false when all its bodies sleep (it is left alone).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) active: Vec<bool>,
    /// With the `parallel` feature: the fewest groups solved on rayon's pool (None: the
    /// default, [`Self::DEFAULT_PARALLEL_FROM`]).
    #[cfg(feature = "parallel")]
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) parallel_from: Option<usize>,
    /// With the `parallel` feature: a scratch per chunk of groups solved on the pool.
    #[cfg(feature = "parallel")]
    #[cfg_attr(feature = "serde", serde(skip))]
    pub(super) scratches: Vec<Scratch>,
}

impl NonholonomicJointSet {
    /// An empty set; its integrator is [`Integrator::Geometric`].
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set that steps with `integrator`.
    pub fn with_integrator(integrator: Integrator) -> Self {
        Self {
            integrator,
            ..Self::default()
        }
    }

    /// How [`Self::step`] advances the bodies.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Sets how [`Self::step`] advances the bodies.
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.integrator = integrator;
    }

    /// With the `parallel` feature, the fewest groups that a stage solves on rayon's pool
    /// (the current one: see `rayon::ThreadPool::install`); fewer stay on the caller's thread,
    /// where spreading them would cost more than it saves.
    #[cfg(feature = "parallel")]
    pub const DEFAULT_PARALLEL_FROM: usize = 256;

    /// With the `parallel` feature, sets the fewest groups solved on rayon's pool
    /// ([`Self::DEFAULT_PARALLEL_FROM`] unless set; `usize::MAX` keeps every solve on the
    /// caller's thread). Contacts are always solved on the caller's thread. The results are
    /// the same bit for bit either way.
    #[cfg(feature = "parallel")]
    pub fn set_parallel_from(&mut self, groups: usize) {
        self.parallel_from = Some(groups);
    }

    /// Adds a joint and returns its handle.
    pub fn insert(&mut self, joint: impl Into<NonholonomicJoint>) -> NonholonomicJointHandle {
        self.groups.valid = false;
        NonholonomicJointHandle(self.joints.insert(joint.into()))
    }

    /// Removes a joint; None if the handle names none.
    pub fn remove(&mut self, handle: NonholonomicJointHandle) -> Option<NonholonomicJoint> {
        let removed = self.joints.remove(handle.0);
        self.groups.valid &= removed.is_none();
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

    /// The joint, if the handle names one.
    pub fn get(&self, handle: NonholonomicJointHandle) -> Option<&NonholonomicJoint> {
        self.joints.get(handle.0)
    }

    /// The joint, to change; the groups are rebuilt at the next solve.
    pub fn get_mut(&mut self, handle: NonholonomicJointHandle) -> Option<&mut NonholonomicJoint> {
        self.groups.valid = false;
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

    /// The residual of a joint now: its blade point's velocity across the blade, or v1 · v2.
    /// None if the joint or one of its bodies is missing.
    pub fn residual(&self, bodies: &RigidBodySet, handle: NonholonomicJointHandle) -> Option<f64> {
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
            kind: joint.kind,
            slots: [Some(0), (states.len() > 1).then_some(1)],
        };
        Some(slots.row(&states, &poses, &vel).apply(&vel))
    }

    /// The largest |residual| over the enabled joints.
    pub fn max_residual(&self, bodies: &RigidBodySet) -> f64 {
        self.iter()
            .filter(|(_, j)| j.enabled)
            .filter_map(|(h, _)| self.residual(bodies, h))
            .fold(0.0, |a, r| a.max(r.abs()))
    }

    /// The impulses of the last solve, per joint.
    pub fn impulses(&self) -> impl Iterator<Item = (NonholonomicJointHandle, JointImpulse)> + '_ {
        self.iter().map(|(h, j)| (h, j.impulse))
    }
}
