//! Resting and sliding contact in the bodies' reference: a contact held active while it
//! pushes, its release located where its normal force crosses 0, and its gap watched.

use crate::bodies::{BodiesState, Contact, contact_gap, normal_forces_skidding};
use crate::reference::events::clear_bracket;

use super::BodiesReference;

/// What ends an integration of the bodies' reference: a contact's gap closing, an active
/// contact's normal force turning negative, or a blade's mode ending.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodiesEvent {
    /// The contact's gap turned negative: an impact.
    Touch(Contact),
    /// The active contact would pull from the bracket's second end on.
    Release {
        /// The contact.
        contact: Contact,
        /// The bracket's first end, where the normal force is still positive (the event's time
        /// is its second end).
        pushing_until: f64,
    },
    /// A limited blade's mode ends from the bracket's second end on: a holding blade's force
    /// reaches its limit, or a skidding one's slip reaches 0.
    Blade {
        /// The knife edge.
        knife_edge: usize,
        /// The bracket's first end, where the mode still holds.
        consistent_until: f64,
    },
    /// A schedule's row, where the integration restarts (a drive's kink, a jump of δ̈).
    Kink,
}

/// One release of an active contact.
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesRelease {
    /// The contact.
    pub contact: Contact,
    /// The bracket of the normal force's zero: positive at the first end, not at the second,
    /// at most [`IMPACT_TIME_TOLERANCE`](crate::reference::bounce::IMPACT_TIME_TOLERANCE)
    /// apart. The integration restarts at the second, without the contact's row.
    pub bracket: [f64; 2],
    /// The states at the bracket's ends, on the dense output of the integration with the row.
    pub states: [BodiesState; 2],
    /// The contacts held active up to the release, `contact` among them.
    pub active: Vec<Contact>,
}

impl BodiesReference {
    /// The normal force of active contact `c` at `s` (NaN on a rank loss: no push).
    fn normal_force(&self, s: &BodiesState, c: Contact) -> f64 {
        let active = self.system.active();
        let k = active
            .iter()
            .position(|&o| o == c)
            .expect("an active contact");
        normal_forces_skidding(self.scene(), s, active, self.system.modes())
            .map_or(f64::NAN, |mu| mu[k])
    }

    /// The first active contact whose normal force turns from positive to not in the last
    /// step, with the bracket of that turn on the dense output.
    pub(super) fn find_release(&self) -> Option<(BodiesEvent, f64)> {
        let force_at =
            |t: f64, c: Contact| self.normal_force(&self.state_of(&self.solver.interpolate(t)), c);
        let event = |contact, pushing_until| BodiesEvent::Release {
            contact,
            pushing_until,
        };
        self.first_turn(self.system.active().iter().copied(), force_at, event)
    }

    /// The first of `items` whose `value` (at a time of the last step, on the dense output)
    /// turns from positive to not in the last step: its `event` (given the item and the
    /// bracket's first end) and the bracket's second end.
    pub(super) fn first_turn<T: Copy>(
        &self,
        items: impl Iterator<Item = T>,
        value: impl Fn(f64, T) -> f64,
        event: impl Fn(T, f64) -> BodiesEvent,
    ) -> Option<(BodiesEvent, f64)> {
        let (t0, t1) = (self.solver.t_prev(), self.solver.t());
        items
            .filter(|&item| pushes(value(t0, item)) && !pushes(value(t1, item)))
            .map(|item| {
                let (lo, hi) = clear_bracket(t0, t1, |t| value(t, item));
                (event(item, lo), hi)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// Lets contact `c` go at `at` (its force not positive since `pushing_until`): the
    /// integration restarts there without its row.
    pub(super) fn release(&mut self, c: Contact, pushing_until: f64, at: f64) {
        let states = [pushing_until, at].map(|t| self.state_of(&self.solver.interpolate(t)));
        self.releases.push(BodiesRelease {
            contact: c,
            bracket: [pushing_until, at],
            states: states.clone(),
            active: self.system.active().to_vec(),
        });
        self.system.release(c);
        let [_, after] = states;
        self.restart(at, &after);
    }

    /// Holds contact `c` active from `t` if, held, it pushes at `s` (its normal speed 0):
    /// true when it does.
    pub(super) fn hold_if_pushing(&mut self, c: Contact, t: f64, s: &BodiesState) -> bool {
        let mut active = self.system.active().to_vec();
        active.push(c);
        let pushing = normal_forces_skidding(self.scene(), s, &active, self.system.modes())
            .is_ok_and(|mu| mu.last().is_some_and(|&m| pushes(m)));
        if pushing {
            self.system.activate(c);
            self.activations.push((c, t));
        }
        pushing
    }

    /// Notes the active contacts' gaps at `s` in [`BodiesReference::max_contact_gap`].
    pub(super) fn note_contact_gaps(&mut self, s: &BodiesState) {
        for &c in self.system.active() {
            let gap = contact_gap(self.scene(), s, c).abs();
            self.max_contact_gap = self.max_contact_gap.max(gap);
        }
    }
}

/// A normal force that pushes: positive (a NaN, from a rank loss, does not).
fn pushes(force: f64) -> bool {
    force > 0.0
}
