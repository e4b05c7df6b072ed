//! Which of rapier's joints the solver takes into its solve, and keeping them out of rapier's
//! own: a joint the solver steps is disabled in rapier's set for as long as it does.

use super::groups::Member;
use super::holonomic::locked_axes;
use std::collections::HashSet;

use super::rapier::prelude::{
    ImpulseJoint, ImpulseJointHandle, ImpulseJointSet, RigidBodyHandle, RigidBodySet,
};

/// Which of rapier's impulse joints [`NonholonomicSolver`](super::NonholonomicSolver) solves
/// with the knife edges. A joint it takes is solved exactly (its softness is not used) and at
/// the integrator's order; one it leaves acts inside rapier's step, at first order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RapierJoints {
    /// The joints that link a knife edge's body to another body, directly or through other
    /// such joints (a trailer, and the trailer behind it).
    #[default]
    Attached,
    /// Every joint with a dynamic body (a pendulum, with no knife edge anywhere).
    All,
    /// None: rapier solves its joints itself.
    None,
}

/// The rapier joints in a solver's groups, whether it took them out of rapier's solve, and
/// how rapier's set looked then.
#[derive(Clone, Debug, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Taken {
    /// The joints in the groups, sorted.
    held: Vec<ImpulseJointHandle>,
    /// Whether the solver disabled them in rapier's set to solve them itself.
    owning: bool,
    /// The number of joints in rapier's set then: another number means joints came or went.
    set_len: usize,
}

/// A handle's order in the sorted lists (handles have no order of their own).
fn key(h: ImpulseJointHandle) -> (u32, u32) {
    h.into_raw_parts()
}

/// A joint the solver can take: both bodies there and enabled, one of them dynamic, enabled in
/// rapier's set (or disabled by the solver itself, among `owned`), locking only plain axes.
fn candidate(
    handle: ImpulseJointHandle,
    joint: &ImpulseJoint,
    bodies: &RigidBodySet,
    owned: &[ImpulseJointHandle],
) -> Option<Member<'static>> {
    if !joint.data.is_enabled()
        && owned
            .binary_search_by_key(&key(handle), |h| key(*h))
            .is_err()
    {
        return None;
    }
    let pair = [joint.body1(), joint.body2()];
    let (b1, b2) = (bodies.get(pair[0])?, bodies.get(pair[1])?);
    if !(b1.is_enabled() && b2.is_enabled()) || !(b1.is_dynamic() || b2.is_dynamic()) {
        return None;
    }
    let axes = locked_axes(&joint.data).ok()?;
    Some(Member::Rapier {
        handle,
        bodies: pair,
        axes,
    })
}

impl Taken {
    /// The joints the solver disabled itself.
    fn owned(&self) -> &[ImpulseJointHandle] {
        if self.owning { &self.held } else { &[] }
    }

    /// Whether the solver holds its joints out of rapier's solve.
    pub fn owning(&self) -> bool {
        self.owning
    }

    /// The rapier joints to solve under `policy`, with the set's `seeds` (the dynamic bodies
    /// of its joints) for [`RapierJoints::Attached`].
    pub fn members(
        &self,
        policy: RapierJoints,
        impulse_joints: &ImpulseJointSet,
        bodies: &RigidBodySet,
        seeds: impl Iterator<Item = RigidBodyHandle>,
    ) -> Vec<Member<'static>> {
        let owned = self.owned();
        match policy {
            RapierJoints::None => Vec::new(),
            RapierJoints::All => impulse_joints
                .iter()
                .filter_map(|(h, j)| candidate(h, j, bodies, owned))
                .collect(),
            RapierJoints::Attached => {
                let mut queue: Vec<RigidBodyHandle> = seeds.collect();
                let mut seen: HashSet<RigidBodyHandle> = queue.iter().copied().collect();
                let mut visited = HashSet::new();
                let mut out = Vec::new();
                while let Some(body) = queue.pop() {
                    for (b1, b2, h, j) in impulse_joints.attached_joints(body) {
                        if !visited.insert(h) {
                            continue;
                        }
                        let Some(member) = candidate(h, j, bodies, owned) else {
                            continue;
                        };
                        for other in [b1, b2] {
                            if bodies[other].is_dynamic() && seen.insert(other) {
                                queue.push(other);
                            }
                        }
                        out.push(member);
                    }
                }
                out
            }
        }
    }

    /// Holds `now` (the rapier joints of the new groups): when `owning`, disabled in rapier's
    /// set, and the bodies of those it disables woken; those the solver disabled and no longer
    /// holds (or no longer owns) are enabled again, if they are still there.
    pub fn hold(
        &mut self,
        mut now: Vec<ImpulseJointHandle>,
        owning: bool,
        impulse_joints: &mut ImpulseJointSet,
    ) {
        now.sort_unstable_by_key(|h| key(*h));
        now.dedup();
        let keep: &[ImpulseJointHandle] = if owning { &now } else { &[] };
        for h in self.owned() {
            if keep.binary_search_by_key(&key(*h), |k| key(*k)).is_err()
                && let Some(j) = impulse_joints.get_mut(*h, true)
            {
                j.data.set_enabled(true);
            }
        }
        for h in keep {
            // A joint newly taken wakes its bodies, as rapier wakes them for a joint it is
            // given: the solver then closes it or fails, where a sleeping group would leave
            // it as rapier left it (open, if rapier could not hold it).
            let newly = impulse_joints.get(*h).is_some_and(|j| j.data.is_enabled());
            if newly && let Some(j) = impulse_joints.get_mut(*h, true) {
                j.data.set_enabled(false);
            }
        }
        (self.held, self.owning) = (now, owning);
        self.set_len = impulse_joints.len();
    }

    /// Gives back to rapier's solve every joint the solver disabled.
    pub fn release(&mut self, impulse_joints: &mut ImpulseJointSet) {
        self.hold(Vec::new(), false, impulse_joints);
    }

    /// False if joints came or went since the solver took its own, or one of them changed
    /// bodies or can no longer be taken.
    pub fn unchanged(&self, impulse_joints: &ImpulseJointSet, bodies: &RigidBodySet) -> bool {
        impulse_joints.len() == self.set_len
            && self.held.iter().all(|h| {
                impulse_joints
                    .get(*h)
                    .is_some_and(|j| candidate(*h, j, bodies, self.owned()).is_some())
            })
    }
}
