//! The schedules' rows in the bodies' reference: a drive's force has a kink there and a
//! steering's δ̈ a jump, so that a step across one would fall to first order. Each step ends
//! at the next row and the integration restarts there.

use super::{BodiesEvent, BodiesReference};

/// A row nearer than this (relative to max(1, t)) to where the integration stands is taken as
/// passed: a step to it would be below the stepper's smallest (10 ε t), and skipping it moves
/// the solution by the step times the jump, below round-off of the tolerance.
const KINK_SLACK: f64 = 1e-12;

impl BodiesReference {
    /// The first schedule row after `t` (by more than [`KINK_SLACK`]).
    pub(super) fn next_kink(&self, t: f64) -> Option<f64> {
        let after = t + KINK_SLACK * t.abs().max(1.0);
        self.kinks.iter().copied().find(|&k| k > after)
    }

    /// After a step bounded by the row `kink`: when it reached the row and no event came
    /// first, the row is the event, at which the integration restarts.
    pub(super) fn note_kink(&mut self, kink: Option<f64>) {
        let Some(k) = kink else { return };
        let reached = self.solver.t() >= k - KINK_SLACK * k.abs().max(1.0);
        if reached && self.touch.is_none_or(|(_, at)| at > k) {
            self.touch = Some((BodiesEvent::Kink, k));
        }
    }

    /// Restarts the integration at the row `at` from the step's end.
    pub(super) fn restart_at_kink(&mut self, at: f64) {
        let s = self.state_of(self.solver.y());
        self.restart(at, &s);
    }
}
