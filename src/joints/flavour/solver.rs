//! The solver that applies a joint set: its integrator, its caches and scratch buffers, and
//! where it is in a step. Kept apart from the joints, as rapier keeps its solver apart from
//! `ImpulseJointSet`.

use super::Real;
use super::contacts::{ContactId, Impact, ImpactInF64};
use super::group::Scratch;
use super::groups::Groups;
use super::held_colliders::HeldColliders;
use super::joint::JointImpulse;
use super::rapier::math::Vector;
use super::rapier::prelude::{RigidBody, RigidBodyHandle};
use super::rapier_joints::{RapierJoints, Taken};
use super::resting::HeldContact;
use super::snapshot::{BodyState, Pose, Vel};
use super::transaction::Transaction;
use super::world_contacts::{SearchScratch, WorldContacts};

/// How [`NonholonomicSolver::step`] advances the bodies.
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

    /// Whether anything was set aside: a body without it is not touched again (`get_mut`
    /// costs rapier a changed body's update).
    pub fn holds_any(&self) -> bool {
        self.gravity_scale.is_some() || self.forces.is_some()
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

/// Where the solver is in a step. Each variant holds the buffer of the saved forces, so that a
/// step allocates nothing; only between the geometric step's start and end does it hold any.
#[derive(Clone, Debug)]
pub(super) enum StepStage {
    /// No step under way: nothing is set aside (the buffer is empty).
    Idle(Vec<Saved>),
    /// Rapier's drift inside the geometric step: per body of the start's groups, what the
    /// start set aside (given back at the end, or when the step fails).
    Drifting(Vec<Saved>),
}

impl Default for StepStage {
    fn default() -> Self {
        Self::Idle(Vec::new())
    }
}

/// One grouped body's velocity as the last geometric end wrote it, and the one the next
/// start drifts with instead (`carry.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Carried {
    /// As rapier holds it.
    pub written: Vel,
    /// Before the projection, on the knife edges alone.
    pub drift: Vel,
}

/// Per grouped body, whether it slept when rapier's drift began; per group, whether the
/// drift changed its sleep (`sleep.rs`).
#[derive(Clone, Debug, Default)]
pub(super) struct SleepWatch {
    pub asleep_at_drift: Vec<bool>,
    pub changed: Vec<bool>,
}

/// Applies a [`NonholonomicJointSet`](super::NonholonomicJointSet) to rapier's bodies, as
/// rapier's own solver applies its `ImpulseJointSet`: its [`Integrator`], the joints' groups
/// (rebuilt when the set changes), its scratch buffers, and the impacts of its last step. One
/// solver may serve any set; it regroups when it is given another.
#[derive(Clone, Debug, Default)]
pub struct NonholonomicSolver {
    integrator: Integrator,
    rapier_joints: RapierJoints,
    /// The rapier joints in the groups, and whether the solver holds them out of rapier's.
    pub(super) taken: Taken,
    /// The joints grouped by the dynamic bodies they share, and the set they were built for.
    pub(super) groups: Groups,
    pub(super) scratch: Scratch,
    /// Per grouped body, group by group: the body as loaded for the current stage, and
    /// whether it sleeps. A stage by the fused pass (`fused.rs`) reads the bodies onto the
    /// stack and leaves these (and `poses`) as the last gather left them: read them only
    /// after a gather.
    pub(super) states: Vec<BodyState>,
    pub(super) sleeping: Vec<bool>,
    /// Per grouped body: the new velocity, written once every group has succeeded.
    pub(super) out: Vec<Vel>,
    /// Per grouped body: its pose after the stage (a projection moves it onto rapier's
    /// joints).
    pub(super) poses: Vec<Pose>,
    /// Per grouped body: the geometric step's half kick, from its start to its end (after the
    /// end, its velocity before the projection).
    pub(super) kicks: Vec<Vel>,
    /// Per grouped body of a group with rapier's joints: the velocity the last geometric end
    /// wrote and the one the next start drifts from instead (see `carry.rs`).
    pub(super) carried: Vec<Option<Carried>>,
    /// Per grouped joint: its impulse over the step, stored once every group has succeeded.
    pub(super) impulses: Vec<JointImpulse>,
    /// Per grouped joint: the geometric step's multiplier λ, loaded from the joints at the
    /// start and stored back into them after it.
    pub(super) mus: Vec<f64>,
    /// The impacts of the last step or projection with contacts.
    pub(super) impacts: Vec<ImpactInF64>,
    /// The pairs of bodies that may touch in the current step (sorted, each pair once): each
    /// pair is grouped together.
    pub(super) reach: Vec<[RigidBodyHandle; 2]>,
    /// The colliders [`Self::step_world`] holds in no solver group (the joints solve their
    /// contacts), with the groups the user gave them.
    pub(super) held: HeldColliders,
    /// The contacts held at rest (rows of their groups), and those the current step's
    /// impacts left at rest (held from the next step on).
    pub(super) resting: Vec<HeldContact>,
    pub(super) resting_pairs: Vec<ContactId>,
    pub(super) new_resting: Vec<HeldContact>,
    /// The last step held a contact it had not held: the step after it does not hand on its
    /// drift velocity.
    pub(super) newly_held: bool,
    /// `step_pipeline` solves every awake dynamic body's contacts.
    pub(super) every_contact: bool,
    /// The last search's contacts, whose lists the next fills, and the search's marks.
    pub(super) found_contacts: WorldContacts,
    pub(super) contact_search: SearchScratch,
    /// Per group: false when all its bodies sleep (it is left alone).
    pub(super) active: Vec<bool>,
    /// Which groups' sleep rapier's drift changed (`sleep.rs`).
    pub(super) sleep: SleepWatch,
    pub(super) stage: StepStage,
    /// The world as it was before the step under way, put back if the step fails.
    pub(super) transaction: Transaction,
    /// With the `parallel` feature: the fewest groups solved on rayon's pool (None: the
    /// default, [`Self::DEFAULT_PARALLEL_FROM`]).
    #[cfg(feature = "parallel")]
    pub(super) parallel_from: Option<usize>,
    /// With the `parallel` feature: a scratch per chunk of groups solved on the pool.
    #[cfg(feature = "parallel")]
    pub(super) scratches: Vec<Scratch>,
}

impl NonholonomicSolver {
    /// A solver with the [`Integrator::Geometric`] step.
    pub fn new() -> Self {
        Self::default()
    }

    /// A solver that steps with `integrator`.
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

    /// Which of rapier's impulse joints the solver solves with the knife edges.
    pub fn rapier_joints(&self) -> RapierJoints {
        self.rapier_joints
    }

    /// Sets which of rapier's impulse joints the solver solves with the knife edges (from
    /// the next step on).
    pub fn set_rapier_joints(&mut self, which: RapierJoints) {
        if which != self.rapier_joints {
            self.rapier_joints = which;
            self.groups.built_for = None;
        }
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

    /// The impacts of the last step or projection with contacts, in the order they were met.
    pub fn impacts(&self) -> impl ExactSizeIterator<Item = Impact> + '_ {
        self.impacts.iter().map(ImpactInF64::narrowed)
    }

    /// [`Self::impacts`] as the solver found them, in f64 whatever the flavour (for the engine).
    #[cfg(feature = "f64")]
    pub(crate) fn impacts_in_f64(&self) -> &[ImpactInF64] {
        &self.impacts
    }
}
