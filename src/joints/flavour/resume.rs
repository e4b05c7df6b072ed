//! Saving a world mid-run and resuming it bit for bit (feature `serde`): rapier's world, the
//! joint set and what the solver carries from one step to the next, under a format tag that
//! a snapshot of another layout or precision fails to match.
//!
//! The solver keeps between steps its groups (with the rapier joints it holds out of rapier's
//! solve), the warm starts of the rows that are not the set's joints (rapier's locked axes and
//! the contacts held at rest), the contacts held at rest, the drift velocities a geometric
//! end hands the next start (`carry.rs`), and the solver groups of the colliders it holds.
//! The rest is rebuilt by every step before it is read: the bodies as loaded, the kicks, the
//! impulses, the pairs in reach, the scratch buffers, and the impacts of the last step (so a
//! resumed solver reports none until it steps).

use std::ops::Range;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::contacts::ContactId;
use super::groups::{Group, Groups, RowOwner};
use super::plain::is_plain;
use super::rapier::prelude::{
    ColliderHandle, ImpulseJointHandle, InteractionGroups, PhysicsWorld, RigidBodyHandle,
};
use super::rapier_joints::{RapierJoints, Taken};
use super::resting::HeldContact;
use super::snapshot::JointSlots;
use super::solver::{Carried, Integrator, NonholonomicSolver};
use super::{JointKind, NonholonomicJointHandle, NonholonomicJointSet, Real};

/// The layout of [`SolverState`] and [`WorldSnapshot`]: raised whenever either changes, so
/// that an older snapshot is refused rather than misread.
pub const SNAPSHOT_FORMAT: u32 = 1;

/// The tag a snapshot of this build and flavour carries: its format and its precision.
fn format_tag() -> String {
    let bits = 8 * size_of::<Real>();
    format!("nhfork snapshot format {SNAPSHOT_FORMAT}, f{bits}")
}

/// Why a snapshot was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SnapshotError {
    /// It carries another format's tag: an older layout, or the other precision's flavour
    /// (raised while it is deserialized, in the format's own error).
    Format {
        /// The tag the snapshot carries.
        found: String,
        /// The tag this build and flavour write and read.
        expected: String,
    },
    /// Its solver's state does not hold together (edited, or damaged): what is wrong.
    Inconsistent(&'static str),
}

impl std::fmt::Display for SnapshotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Format { found, expected } => write!(
                f,
                "the snapshot says `{found}`, but this build reads `{expected}` only: resume it \
                 with the build that saved it"
            ),
            Self::Inconsistent(what) => write!(f, "the snapshot's solver state is damaged: {what}"),
        }
    }
}

impl std::error::Error for SnapshotError {}

/// The format tag, first in a snapshot: read before the rest, so that another layout is
/// refused by its tag rather than by whatever field it fails on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Format;

impl Serialize for Format {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format_tag())
    }
}

impl<'de> Deserialize<'de> for Format {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let found = String::deserialize(d)?;
        let expected = format_tag();
        if found == expected {
            Ok(Format)
        } else {
            let error = SnapshotError::Format { found, expected };
            Err(serde::de::Error::custom(error))
        }
    }
}

/// One group, as [`Group`].
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GroupState {
    joints: Range<usize>,
    bodies: Range<usize>,
    diagonal: bool,
}

/// A row's owner, as [`RowOwner`].
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
enum RowOwnerState {
    Joint(NonholonomicJointHandle),
    Rapier(ImpulseJointHandle),
    Contact(ContactId),
    Friction(ContactId),
}

/// The groups, as [`Groups`] without the set they were built for (a read-back set is
/// another set: [`SolverState::resume`] binds them to it).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GroupsState {
    /// Built for the saved set as it was saved (else the next step regroups).
    current: bool,
    /// The saved set is the one they were last built for (its warm starts are this solver's).
    of_the_set: bool,
    /// The saved set's joints (handle, kind, enabled): bound to a set whose joints differ,
    /// the groups are rebuilt at its first step, as for a set changed after the snapshot.
    set_joints: Vec<(NonholonomicJointHandle, JointKind, bool)>,
    list: Vec<GroupState>,
    handles: Vec<RowOwnerState>,
    joints: Vec<JointSlots>,
    bodies: Vec<RigidBodyHandle>,
    dynamic: Vec<bool>,
    any_locked: bool,
    reach: Vec<[RigidBodyHandle; 2]>,
    held: Vec<ContactId>,
}

/// A contact held at rest, as [`HeldContact`] (its vectors as `[x, y]`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct HeldState {
    id: ContactId,
    bodies: [RigidBodyHandle; 2],
    anchor: [f64; 2],
    normal: [f64; 2],
    inner: [f64; 2],
    in_world: [bool; 2],
    distance: f64,
    rounding: f64,
    friction: f64,
}

/// What a [`NonholonomicSolver`] carries from one step to the next, for a snapshot: made by
/// [`NonholonomicSolver::save`] with the joint set it steps, and given back by
/// [`SolverState::resume`] with that set read back. [`WorldSnapshot`] bundles it with the
/// set and rapier's world.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverState {
    integrator: Integrator,
    rapier_joints: RapierJoints,
    every_contact: bool,
    /// With the `parallel` feature, the fewest groups solved on rayon's pool (kept in every
    /// build, so that the layout does not depend on the features).
    parallel_from: Option<usize>,
    taken: Taken,
    groups: GroupsState,
    /// The rows' warm starts (the set's joints keep their own too).
    mus: Vec<f64>,
    carried: Vec<Option<Carried>>,
    /// The colliders held out of rapier's solver with their own groups, sorted by handle.
    held: Vec<(ColliderHandle, InteractionGroups)>,
    resting: Vec<HeldState>,
    resting_pairs: Vec<ContactId>,
    /// Empty between two steps that succeeded (the end holds them); kept for a snapshot
    /// taken after one that failed.
    new_resting: Vec<HeldState>,
    newly_held: bool,
}

impl From<RowOwner> for RowOwnerState {
    fn from(owner: RowOwner) -> Self {
        match owner {
            RowOwner::Joint(h) => Self::Joint(h),
            RowOwner::Rapier(h) => Self::Rapier(h),
            RowOwner::Contact(id) => Self::Contact(id),
            RowOwner::Friction(id) => Self::Friction(id),
        }
    }
}

impl From<RowOwnerState> for RowOwner {
    fn from(owner: RowOwnerState) -> Self {
        match owner {
            RowOwnerState::Joint(h) => Self::Joint(h),
            RowOwnerState::Rapier(h) => Self::Rapier(h),
            RowOwnerState::Contact(id) => Self::Contact(id),
            RowOwnerState::Friction(id) => Self::Friction(id),
        }
    }
}

impl From<&HeldContact> for HeldState {
    fn from(c: &HeldContact) -> Self {
        Self {
            id: c.id,
            bodies: c.bodies,
            anchor: c.anchor.into(),
            normal: c.normal.into(),
            inner: c.inner.into(),
            in_world: c.in_world,
            distance: c.distance,
            rounding: c.rounding,
            friction: c.friction,
        }
    }
}

impl From<&HeldState> for HeldContact {
    fn from(c: &HeldState) -> Self {
        Self {
            id: c.id,
            bodies: c.bodies,
            anchor: c.anchor.into(),
            normal: c.normal.into(),
            inner: c.inner.into(),
            in_world: c.in_world,
            distance: c.distance,
            rounding: c.rounding,
            friction: c.friction,
        }
    }
}

/// What of a joint set its groups depend on.
fn fingerprint(joints: &NonholonomicJointSet) -> Vec<(NonholonomicJointHandle, JointKind, bool)> {
    joints.iter().map(|(h, j)| (h, j.kind, j.enabled)).collect()
}

impl GroupsState {
    /// `groups` as a snapshot of them with `joints`, the set they step.
    fn of(groups: &Groups, joints: &NonholonomicJointSet) -> Self {
        let revision = joints.revision();
        let list = groups.list.iter().map(|g| GroupState {
            joints: g.joints.clone(),
            bodies: g.bodies.clone(),
            diagonal: g.diagonal,
        });
        Self {
            current: groups.built_for == Some(revision),
            of_the_set: groups.set == Some(revision.0),
            set_joints: fingerprint(joints),
            list: list.collect(),
            handles: groups.handles.iter().map(|&o| o.into()).collect(),
            joints: groups.joints.clone(),
            bodies: groups.bodies.clone(),
            dynamic: groups.dynamic.clone(),
            any_locked: groups.any_locked,
            reach: groups.reach.clone(),
            held: groups.held.clone(),
        }
    }

    /// An error if the lists do not fit together (the solver would index out of them), with
    /// `mus` warm starts and `carried` drift velocities beside them.
    fn check(&self, mus: usize, carried: usize) -> Result<(), SnapshotError> {
        let fail = |what| Err(SnapshotError::Inconsistent(what));
        if self.handles.len() != self.joints.len() || mus != self.joints.len() {
            return fail("the groups' rows, their owners and their warm starts differ in number");
        }
        if self.dynamic.len() != self.bodies.len() || ![0, self.bodies.len()].contains(&carried) {
            return fail("the groups' bodies and what is kept for each differ in number");
        }
        for g in &self.list {
            let (rows, bodies) = (&g.joints, &g.bodies);
            if rows.start > rows.end || rows.end > self.joints.len() {
                return fail("a group's rows lie outside the groups' rows");
            }
            if bodies.start > bodies.end || bodies.end > self.bodies.len() {
                return fail("a group's bodies lie outside the groups' bodies");
            }
            let slots = self.joints[rows.clone()].iter().flat_map(|j| j.slots);
            if slots.flatten().any(|k| k >= bodies.len()) {
                return fail("a row names a body outside its group");
            }
        }
        Ok(())
    }

    /// The groups again, bound to `joints` (the saved set read back).
    fn into_groups(self, joints: &NonholonomicJointSet) -> Groups {
        let revision = joints.revision();
        let list = self.list.into_iter().map(|g| Group {
            plain: is_plain(&self.joints[g.joints.clone()], g.bodies.len()),
            joints: g.joints,
            bodies: g.bodies,
            diagonal: g.diagonal,
        });
        Groups {
            built_for: (self.current && self.set_joints == fingerprint(joints)).then_some(revision),
            set: self.of_the_set.then_some(revision.0),
            list: list.collect(),
            handles: self.handles.into_iter().map(RowOwner::from).collect(),
            joints: self.joints,
            bodies: self.bodies,
            dynamic: self.dynamic,
            any_locked: self.any_locked,
            reach: self.reach,
            held: self.held,
        }
    }
}

impl NonholonomicSolver {
    /// What the solver carries to its next step of `joints`, for a snapshot (see
    /// [`WorldSnapshot`], which saves it with the set and rapier's world).
    pub fn save(&self, joints: &NonholonomicJointSet) -> SolverState {
        let held: Vec<_> = self.held.iter().collect();
        #[cfg(feature = "parallel")]
        let parallel_from = self.parallel_from;
        #[cfg(not(feature = "parallel"))]
        let parallel_from = None;
        SolverState {
            integrator: self.integrator(),
            rapier_joints: self.rapier_joints(),
            every_contact: self.every_contact,
            parallel_from,
            taken: self.taken.clone(),
            groups: GroupsState::of(&self.groups, joints),
            mus: self.mus.clone(),
            carried: self.carried.clone(),
            held,
            resting: self.resting.iter().map(HeldState::from).collect(),
            resting_pairs: self.resting_pairs.clone(),
            new_resting: self.new_resting.iter().map(HeldState::from).collect(),
            newly_held: self.newly_held,
        }
    }
}

impl SolverState {
    /// The solver again, to step `joints`: the set saved with this state, read back (a set
    /// read back is another set to the solver; this binds its groups to it). Given the set
    /// with its joints changed, the solver regroups at its first step, as it would had they
    /// been changed after the snapshot. A state
    /// whose lists do not fit together is refused ([`SnapshotError::Inconsistent`]).
    pub fn resume(
        self,
        joints: &NonholonomicJointSet,
    ) -> Result<NonholonomicSolver, SnapshotError> {
        (self.groups).check(self.mus.len(), self.carried.len())?;
        let mut solver = NonholonomicSolver::with_integrator(self.integrator);
        solver.set_rapier_joints(self.rapier_joints);
        solver.set_every_contact(self.every_contact);
        #[cfg(feature = "parallel")]
        {
            solver.parallel_from = self.parallel_from;
        }
        solver.taken = self.taken;
        solver.groups = self.groups.into_groups(joints);
        // Set by every step before it is read; sized here as a regroup sizes it.
        solver.active = vec![false; solver.groups.list.len()];
        solver.mus = self.mus;
        solver.carried = self.carried;
        for (h, groups) in self.held {
            solver.held.insert(h, groups);
        }
        solver.resting = self.resting.iter().map(HeldContact::from).collect();
        solver.resting_pairs = self.resting_pairs;
        solver.new_resting = self.new_resting.iter().map(HeldContact::from).collect();
        solver.newly_held = self.newly_held;
        Ok(solver)
    }
}

/// A world to save mid-run, borrowed: rapier's [`PhysicsWorld`] (its sets, broad and narrow
/// phases and islands, as rapier serializes them: its pipeline and CCD solver are workspace),
/// the joint set, and the solver's [`SolverState`], after the [`SNAPSHOT_FORMAT`] tag.
/// Serialize it with any serde format; read it back as a [`SavedWorld`].
///
/// ```
/// use nhfork::joints::f64::prelude::*;
/// use nhfork::joints::f64::{SNAPSHOT_FORMAT, SavedWorld, WorldSnapshot};
///
/// let mut world = PhysicsWorld { gravity: Vector::ZERO, ..Default::default() };
/// let sleigh = world.bodies.insert(
///     RigidBodyBuilder::dynamic()
///         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
///         .linvel(Vector::new(1.0, 0.25)),
/// );
/// let mut joints = NonholonomicJointSet::new();
/// let blade = KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0));
/// joints.insert(blade);
/// let mut solver = NonholonomicSolver::new();
/// for _ in 0..30 {
///     solver.step_world(&mut joints, &mut world, &())?;
/// }
/// let saved = serde_json::to_string(&WorldSnapshot::new(&world, &joints, &solver)).unwrap();
/// let read: SavedWorld = serde_json::from_str(&saved).unwrap();
/// let mut resumed = read.resume().unwrap();
/// for _ in 0..30 {
///     solver.step_world(&mut joints, &mut world, &())?;
///     resumed.solver.step_world(&mut resumed.joints, &mut resumed.world, &())?;
/// }
/// // The resumed world went on as the original, bit for bit.
/// let (a, b) = (&world.bodies[sleigh], &resumed.world.bodies[sleigh]);
/// assert_eq!((a.translation(), a.linvel()), (b.translation(), b.linvel()));
///
/// // Another format's snapshot is refused by its tag.
/// let older = saved.replacen(&format!("format {SNAPSHOT_FORMAT},"), "format 0,", 1);
/// let refused = serde_json::from_str::<SavedWorld>(&older).err().unwrap();
/// assert!(refused.to_string().contains("this build reads"), "{refused}");
/// # Ok::<(), NonholonomicError>(())
/// ```
#[derive(Serialize)]
pub struct WorldSnapshot<'a> {
    format: Format,
    world: &'a PhysicsWorld,
    joints: &'a NonholonomicJointSet,
    solver: SolverState,
}

impl<'a> WorldSnapshot<'a> {
    /// `world`, `joints` and `solver` between two steps, to serialize.
    pub fn new(
        world: &'a PhysicsWorld,
        joints: &'a NonholonomicJointSet,
        solver: &NonholonomicSolver,
    ) -> Self {
        Self {
            format: Format,
            world,
            joints,
            solver: solver.save(joints),
        }
    }
}

/// A [`WorldSnapshot`] read back: deserializing it refuses a snapshot of another format or
/// precision ([`SnapshotError::Format`], in the format's own error), or with a field missing or
/// one it does not know.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SavedWorld {
    #[serde(rename = "format")]
    _format: Format,
    world: PhysicsWorld,
    joints: NonholonomicJointSet,
    solver: SolverState,
}

/// A world resumed from a [`SavedWorld`]: step it as the one saved.
pub struct ResumedWorld {
    /// Rapier's world, with a fresh pipeline and CCD solver.
    pub world: PhysicsWorld,
    /// The joint set.
    pub joints: NonholonomicJointSet,
    /// The solver, bound to `joints`.
    pub solver: NonholonomicSolver,
}

impl SavedWorld {
    /// The world, the set and the solver, to step on from where they were saved; an error if
    /// the solver's state does not hold together ([`SnapshotError::Inconsistent`]).
    pub fn resume(self) -> Result<ResumedWorld, SnapshotError> {
        let solver = self.solver.resume(&self.joints)?;
        Ok(ResumedWorld {
            world: self.world,
            joints: self.joints,
            solver,
        })
    }
}
