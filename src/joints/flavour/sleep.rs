//! A group's bodies sleep and wake as one, as rapier's islands do. Rapier links no island
//! through a knife edge, nor through a joint the solver takes (disabled in rapier's set), so
//! its drift may put one body of a moving group to sleep (rapier then leaves it where it
//! was, and the group's rapier joints open: a weld by 2.2e-3 rad in one step of 0.1 s; knife
//! edges alone hold velocities, which the end sets wherever the bodies are). Such a group
//! ends as the projection ends a step: its poses onto rapier's joints and its velocities
//! onto the rows where the drift left it (first order, for that step). A group the start
//! left asleep that rapier wakes in its drift (a contact of an awake body) is ended too, its
//! kick zero: unsolved, a knife edge kept all of rapier's 0.15 m/s across it. (Ended as the
//! projection ends, the yard's 1 × 9 lost rank in step 520.) Its rapier joints, which the
//! drift moved open (it moves only the bodies it woke), the end settles (`group.rs`).
//!
//! The projection's kick by the field before rapier's step wakes a sleeping body of an awake
//! group that it moves: left asleep, rapier kept the kick's velocity on it, and when its
//! drift put the group's other bodies to sleep the projection left the group (all asleep)
//! unsolved, a knife edge 0.49 m/s off (issue 22).

use super::rapier::math::Vector;
use super::rapier::prelude::{RigidBody, RigidBodySet};
use super::real;
use super::snapshot::Vel;
use super::solver::{NonholonomicSolver, SleepWatch};

impl SleepWatch {
    /// Whether rapier's last drift changed group `gi`'s sleep (see the module's guide).
    pub fn changed(&self, gi: usize) -> bool {
        self.changed.get(gi).copied().unwrap_or(false)
    }

    /// Whether it changed any group's.
    #[cfg(feature = "parallel")]
    pub fn any_changed(&self) -> bool {
        self.changed.contains(&true)
    }
}

impl NonholonomicSolver {
    /// Before rapier's drift: which grouped bodies sleep.
    pub(super) fn note_sleep_before_drift(&mut self, bodies: &RigidBodySet) {
        let watch = &mut self.sleep;
        watch.asleep_at_drift.clear();
        let asleep = |h| bodies.get(h).is_some_and(|b| b.is_sleeping());
        (watch.asleep_at_drift).extend(self.groups.bodies.iter().map(|&h| asleep(h)));
        watch.changed.clear();
    }

    /// At the geometric end, after its gather: the active groups in which rapier's drift put
    /// a body of a rapier joint to sleep, to end as the projection ends; and the groups it
    /// woke, made active.
    pub(super) fn find_sleep_changes(&mut self) {
        let watch = &mut self.sleep;
        watch.changed.clear();
        for (gi, group) in self.groups.list.iter().enumerate() {
            let was = |k: usize| watch.asleep_at_drift.get(k).copied().unwrap_or(false);
            let fell_asleep = |slot: usize| {
                let k = group.bodies.start + slot;
                self.groups.dynamic[k] && self.sleeping[k] && !was(k)
            };
            let joints = &self.groups.joints[group.joints.clone()];
            let opened = (joints.iter().filter_map(|j| j.locked()))
                .any(|(_, slots)| slots.into_iter().any(fell_asleep));
            watch.changed.push(self.active[gi] && opened);
            // A group the start left asleep and the drift woke is solved by the end too (its
            // kick is zero: the end projects rapier's velocities).
            let woke = group
                .bodies
                .clone()
                .any(|k| self.groups.dynamic[k] && !self.sleeping[k]);
            self.active[gi] |= woke;
        }
    }
}

/// Gives a dynamic body the velocity `v` of the projection's field kick, waking it if it
/// sleeps and `v` moves it (an awake body's sleep timer is left alone).
pub(super) fn set_kicked(rb: &mut RigidBody, v: Vel) {
    let wake = rb.is_sleeping();
    rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), wake);
    rb.set_angvel(real(v.ang), wake);
}
