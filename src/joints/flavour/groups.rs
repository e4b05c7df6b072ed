//! Joints grouped by the dynamic bodies they share: each group is solved on its own. Kept
//! until the set changes (a joint added, removed or changed, or another set), or a body
//! changes type.

use std::ops::Range;

use super::NonholonomicJointHandle;
use super::contacts::ContactId;
use super::error::NonholonomicError;
use super::holonomic::{LockedAxes, LockedAxis};
use super::joint::{NonholonomicJoint, lateral_limit};
use super::plain::is_plain;
use super::rapier::data::Arena;
use super::rapier::prelude::{ImpulseJointHandle, RigidBodyHandle, RigidBodySet};
use super::snapshot::{JointSlots, RowKind};

/// One group: its joints and its bodies, as ranges into [`Groups`]' lists.
#[derive(Clone, Debug)]
pub(super) struct Group {
    pub joints: Range<usize>,
    pub bodies: Range<usize>,
    /// Every row is a knife edge on a body of its own: J M⁻¹ Jᵀ is diagonal, and the rows
    /// are independent.
    pub diagonal: bool,
    /// One or two bodies and rows of the set's own joints (see [`super::plain`]).
    pub plain: bool,
}

/// The groups of a joint set.
#[derive(Clone, Debug, Default)]
pub(super) struct Groups {
    /// The set's revision (its id and version) they were built for; None before the first.
    pub built_for: Option<(u64, u64)>,
    /// The set they were last built for (or tried to be): a change of it resets its joints'
    /// warm starts, another set keeps its own.
    pub set: Option<u64>,
    pub list: Vec<Group>,
    /// Each row's joint (one of the set's, or a rapier joint with a row per locked axis),
    /// and its slots, group by group.
    pub handles: Vec<RowOwner>,
    pub joints: Vec<JointSlots>,
    /// Each group's bodies (its slots), group by group, and whether each was dynamic.
    pub bodies: Vec<RigidBodyHandle>,
    pub dynamic: Vec<bool>,
    /// Some group holds a rapier joint.
    pub any_locked: bool,
    /// The pairs of bodies in reach of each other they were built with (see
    /// [`ContactField::pairs_in_reach`](super::ContactField::pairs_in_reach)).
    pub reach: Vec<[RigidBodyHandle; 2]>,
    /// The pairs of the contacts held at rest they were built with.
    pub held: Vec<ContactId>,
}

/// Whose row it is: a joint of the set, or a rapier joint (one row per locked axis).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum RowOwner {
    Joint(NonholonomicJointHandle),
    Rapier(ImpulseJointHandle),
    /// A contact held at rest.
    Contact(ContactId),
    /// The friction of a contact held at rest.
    Friction(ContactId),
}

/// Something that adds rows to a group: one of the set's joints, or one of rapier's joints
/// with its locked axes.
// Members live only while the groups are rebuilt.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub(super) enum Member<'a> {
    Joint(NonholonomicJointHandle, &'a NonholonomicJoint),
    Rapier {
        handle: ImpulseJointHandle,
        bodies: [RigidBodyHandle; 2],
        axes: LockedAxes,
    },
    /// Two bodies that may touch in the step (no rows: their contacts are solved in the
    /// group).
    Contact([RigidBodyHandle; 2]),
    /// Contacts held at rest (the face's body, then the point's): a locked row each, and
    /// their friction's row after them if they have friction (one for the pair, whose points'
    /// slips are one row once the normals hold it). A contact flagged `true` is on the other
    /// body's face (a box tilted on a box, a corner of each on the other's face): its row
    /// names the two bodies the other way round.
    Held {
        held: Vec<(ContactId, LockedAxis, bool)>,
        bodies: [RigidBodyHandle; 2],
        friction: Option<LockedAxis>,
    },
}

impl Member<'_> {
    pub fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        match self {
            Member::Joint(_, j) => j.kind.bodies(),
            Member::Rapier { bodies, .. }
            | Member::Contact(bodies)
            | Member::Held { bodies, .. } => bodies.map(Some),
        }
    }

    /// The rapier joint's handle, if it is one.
    pub fn rapier_handle(&self) -> Option<ImpulseJointHandle> {
        match self {
            Member::Rapier { handle, .. } => Some(*handle),
            Member::Joint(..) | Member::Contact(_) | Member::Held { .. } => None,
        }
    }

    /// Its rows, as (owner, kind, whether the row names the member's bodies the other way
    /// round).
    fn rows(&self) -> Vec<(RowOwner, RowKind, bool)> {
        match self {
            Member::Joint(h, j) => vec![(RowOwner::Joint(*h), RowKind::Joint(j.kind), false)],
            Member::Rapier { handle, axes, .. } => axes
                .iter()
                .map(|a| (RowOwner::Rapier(*handle), RowKind::Locked(*a), false))
                .collect(),
            Member::Contact(_) => Vec::new(),
            Member::Held { held, friction, .. } => {
                let normals = held
                    .iter()
                    .map(|(id, a, swap)| (RowOwner::Contact(*id), RowKind::Locked(*a), *swap));
                let tangent =
                    friction.map(|t| (RowOwner::Friction(held[0].0), RowKind::Locked(t), false));
                normals.chain(tangent).collect()
            }
        }
    }
}

fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl Groups {
    /// The enabled joints of the set whose bodies are all enabled; a missing body is an
    /// error.
    pub fn members<'a>(
        joints: &'a Arena<NonholonomicJoint>,
        bodies: &RigidBodySet,
    ) -> Result<Vec<Member<'a>>, NonholonomicError> {
        let mut active = Vec::new();
        for (i, j) in joints.iter().filter(|(_, j)| j.enabled) {
            if let Some(limit) = lateral_limit(&j.kind).filter(|l| l.is_nan() || *l < 0.0) {
                let joint = NonholonomicJointHandle(i);
                return Err(NonholonomicError::BadLimit { joint, limit });
            }
            let mut enabled = true;
            for body in j.kind.bodies().into_iter().flatten() {
                let Some(b) = bodies.get(body) else {
                    return Err(NonholonomicError::MissingBody {
                        joint: NonholonomicJointHandle(i),
                        body,
                    });
                };
                enabled &= b.is_enabled();
            }
            if enabled {
                active.push(Member::Joint(NonholonomicJointHandle(i), j));
            }
        }
        Ok(active)
    }

    /// Groups `members` by the dynamic bodies they share (union–find).
    pub fn rebuild(&mut self, members: &[Member], bodies: &RigidBodySet) {
        let mut parent: Vec<usize> = (0..members.len()).collect();
        let mut owner = std::collections::HashMap::new();
        for (k, m) in members.iter().enumerate() {
            for body in m.bodies().into_iter().flatten() {
                if !bodies[body].is_dynamic() {
                    continue;
                }
                if let Some(&first) = owner.get(&body) {
                    let (a, b) = (root(&mut parent, k), root(&mut parent, first));
                    parent[a] = b;
                } else {
                    owner.insert(body, k);
                }
            }
        }
        let mut by_root: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for k in 0..members.len() {
            by_root.entry(root(&mut parent, k)).or_default().push(k);
        }
        self.list.clear();
        self.joints.clear();
        self.handles.clear();
        self.bodies.clear();
        self.dynamic.clear();
        self.any_locked = false;
        for group in by_root.into_values() {
            self.push_group(group.into_iter().map(|k| &members[k]), bodies);
        }
    }

    /// Adds one group of members, its bodies in the order its rows name them.
    fn push_group<'m, 'a: 'm>(
        &mut self,
        members: impl Iterator<Item = &'m Member<'a>>,
        bodies: &RigidBodySet,
    ) {
        let (j0, b0) = (self.joints.len(), self.bodies.len());
        for m in members {
            let mut slots = [None, None];
            for (slot, body) in slots.iter_mut().zip(m.bodies()) {
                *slot = body.map(|h| self.slot_of(h, b0, bodies));
            }
            for (owner, kind, swap) in m.rows() {
                self.handles.push(owner);
                let slots = if swap { [slots[1], slots[0]] } else { slots };
                self.joints.push(JointSlots { kind, slots });
            }
        }
        let rows = &self.joints[j0..];
        let diagonal = rows.iter().enumerate().all(|(i, j)| {
            matches!(j.kind, RowKind::Joint(_))
                && j.is_geometric()
                && j.slots[0].is_some()
                && rows[..i].iter().all(|k| k.slots[0] != j.slots[0])
        });
        self.any_locked |= rows.iter().any(|j| matches!(j.kind, RowKind::Locked(_)));
        self.list.push(Group {
            joints: j0..self.joints.len(),
            bodies: b0..self.bodies.len(),
            diagonal,
            plain: is_plain(rows, self.bodies.len() - b0),
        });
    }

    /// The slot of `body` in the group whose bodies start at `first`, adding it if new.
    fn slot_of(&mut self, body: RigidBodyHandle, first: usize, bodies: &RigidBodySet) -> usize {
        if let Some(k) = self.bodies[first..].iter().position(|h| *h == body) {
            return k;
        }
        self.bodies.push(body);
        self.dynamic.push(bodies[body].is_dynamic());
        self.bodies.len() - 1 - first
    }
}
