//! Joints grouped by the dynamic bodies they share: each group is solved on its own. Kept
//! until the set changes (a joint added, removed or changed, or another set), or a body
//! changes type.

use std::ops::Range;

use super::rapier::data::{Arena, Index};
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};
use super::NonholonomicJointHandle;
use super::error::NonholonomicError;
use super::joint::NonholonomicJoint;
use super::snapshot::JointSlots;

/// One group: its joints and its bodies, as ranges into [`Groups`]' lists.
#[derive(Clone, Debug)]
pub(super) struct Group {
    pub joints: Range<usize>,
    pub bodies: Range<usize>,
    /// Every row is a knife edge on a body of its own: J M⁻¹ Jᵀ is diagonal, and the rows
    /// are independent.
    pub diagonal: bool,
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
    /// Each grouped joint's handle, and its slots, group by group.
    pub handles: Vec<NonholonomicJointHandle>,
    pub joints: Vec<JointSlots>,
    /// Each group's bodies (its slots), group by group, and whether each was dynamic.
    pub bodies: Vec<RigidBodyHandle>,
    pub dynamic: Vec<bool>,
}

fn root(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl Groups {
    /// Groups the enabled joints whose bodies are all enabled; a missing body is an error.
    pub fn rebuild(
        &mut self,
        joints: &Arena<NonholonomicJoint>,
        bodies: &RigidBodySet,
    ) -> Result<(), NonholonomicError> {
        let mut active: Vec<(Index, &NonholonomicJoint)> = Vec::new();
        for (i, j) in joints.iter().filter(|(_, j)| j.enabled) {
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
                active.push((i, j));
            }
        }
        // Union–find over the joints, through the dynamic bodies they share.
        let mut parent: Vec<usize> = (0..active.len()).collect();
        let mut owner = std::collections::HashMap::new();
        for (k, (_, j)) in active.iter().enumerate() {
            for body in j.kind.bodies().into_iter().flatten() {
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
        for k in 0..active.len() {
            by_root.entry(root(&mut parent, k)).or_default().push(k);
        }
        self.list.clear();
        self.joints.clear();
        self.handles.clear();
        self.bodies.clear();
        self.dynamic.clear();
        for members in by_root.into_values() {
            let (j0, b0) = (self.joints.len(), self.bodies.len());
            for k in members {
                let (i, j) = active[k];
                let mut slots = [None, None];
                for (slot, body) in slots.iter_mut().zip(j.kind.bodies()) {
                    *slot = body.map(|h| self.slot_of(h, b0, bodies));
                }
                self.handles.push(NonholonomicJointHandle(i));
                self.joints.push(JointSlots {
                    kind: j.kind,
                    slots,
                });
            }
            let rows = &self.joints[j0..];
            let diagonal = rows.iter().enumerate().all(|(i, j)| {
                j.is_geometric()
                    && j.slots[0].is_some()
                    && rows[..i].iter().all(|k| k.slots[0] != j.slots[0])
            });
            self.list.push(Group {
                joints: j0..self.joints.len(),
                bodies: b0..self.bodies.len(),
                diagonal,
            });
        }
        Ok(())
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
