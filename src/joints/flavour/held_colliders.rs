//! The colliders whose contacts the joints solve, kept out of rapier's solver: each is in no
//! solver group while held, and its own groups are kept to give back. They are stored by the
//! collider's arena slot, so the contact search reads a collider's own groups without hashing,
//! and a step finds what changed without allocating.

use super::rapier::prelude::{Collider, ColliderHandle, ColliderSet, InteractionGroups};
use super::world_contacts::slot;

/// The held colliders and their own solver groups (see the module's doc).
#[derive(Clone, Debug, Default)]
pub(super) struct HeldColliders {
    /// By arena slot: the collider held there, and its own groups.
    slots: Vec<Option<(ColliderHandle, InteractionGroups)>>,
    /// The held colliders in slot order (the order they are given back in).
    list: Vec<ColliderHandle>,
    /// The colliders a step holds, in the order it gives them.
    wanted: Vec<ColliderHandle>,
    /// By arena slot: the collider of `wanted` there, while [`Self::hold`] runs.
    marks: Vec<Option<ColliderHandle>>,
}

impl HeldColliders {
    /// The solver groups `c` (the collider `h`) has of its own: those kept if it is held.
    pub fn own_groups(&self, h: ColliderHandle, c: &Collider) -> InteractionGroups {
        match self.slots.get(slot(h)) {
            Some(Some((held, groups))) if *held == h => *groups,
            _ => c.solver_groups(),
        }
    }

    /// Whether `h` is held.
    fn holds(&self, h: ColliderHandle) -> bool {
        matches!(self.slots.get(slot(h)), Some(Some((held, _))) if *held == h)
    }

    /// Holds the colliders of `wanted` (consecutive repeats once) and gives back the others'
    /// groups, in slot order. Rapier's contact order follows the order in which colliders are
    /// changed, so each held one is taken through `get_mut` in `wanted`'s order, as the step
    /// has always taken it: a run must repeat itself exactly.
    pub fn hold(
        &mut self,
        wanted: impl Iterator<Item = ColliderHandle>,
        colliders: &mut ColliderSet,
    ) {
        self.wanted.clear();
        self.wanted.extend(wanted);
        self.wanted.dedup();
        for &h in &self.wanted {
            let k = slot(h);
            if self.marks.len() <= k {
                self.marks.resize(k + 1, None);
            }
            self.marks[k] = Some(h);
        }
        let (slots, marks) = (&mut self.slots, &self.marks);
        self.list.retain(|&h| {
            let kept = marks.get(slot(h)).copied().flatten() == Some(h);
            if !kept {
                let own = slots[slot(h)].take().map(|(_, g)| g);
                if let (Some(c), Some(groups)) = (colliders.get_mut(h), own) {
                    c.set_solver_groups(groups);
                }
            }
            kept
        });
        let mut added = false;
        for i in 0..self.wanted.len() {
            let h = self.wanted[i];
            self.marks[slot(h)] = None;
            let held = self.holds(h);
            if let Some(c) = colliders.get_mut(h).filter(|_| !held) {
                self.insert(h, c.solver_groups());
                c.set_solver_groups(InteractionGroups::none());
                added = true;
            }
        }
        if added {
            self.list.sort_unstable_by_key(|&h| slot(h));
        }
    }

    /// `h` held with its own `groups` (a collider is held once).
    pub fn insert(&mut self, h: ColliderHandle, groups: InteractionGroups) {
        let k = slot(h);
        if self.slots.len() <= k {
            self.slots.resize(k + 1, None);
        }
        if let Some((old, _)) = self.slots[k].replace((h, groups)) {
            self.list.retain(|&o| o != old);
        }
        self.list.push(h);
    }

    /// The held colliders and their own groups, in slot order (for a snapshot).
    #[cfg(feature = "serde")]
    pub fn iter(&self) -> impl Iterator<Item = (ColliderHandle, InteractionGroups)> + '_ {
        (self.list.iter()).filter_map(|&h| self.slots[slot(h)])
    }
}
