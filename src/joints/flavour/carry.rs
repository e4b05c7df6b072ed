//! The drift velocity a geometric step hands the next one, for the groups with rapier's
//! joints: the end's velocity before its projection.
//!
//! The step holds a locked axis at position level, Φ(q₁) = 0, and then projects the
//! velocities onto its row at q₁. The projection moves them along that row, and the next
//! step's reaction (along the rows at its own q½) does not take the move back: the step is
//! then not symmetric, and on a pendulum its error carries an odd term, a h² (1 − 61 h), that
//! keeps the order below 3.5 per halving from 1/60 (5.34, 3.79, 3.43). Drifting from the
//! unprojected velocity instead, the step is SHAKE on the locked axes, symmetric (4.01, 4.00,
//! 4.00), and the projected velocity is what the bodies show between steps. A body whose
//! velocity was changed since (by the user, or by another solve) starts from that velocity.
//!
//! In f64 only. In f32 (rapier2d) the carried velocity made the knife-edge scenes' errors 50
//! to 140 times larger at dt = 1e-3 (train 2.8e-3 m against 5.8e-5; the cause is not found),
//! so f32 drifts from the projected velocity, as before.

use super::Real;
use super::rapier::prelude::RigidBodySet;
use super::snapshot::v64_of;
use super::solver::{Carried, NonholonomicSolver};

impl NonholonomicSolver {
    /// After a geometric end (no contacts): for each dynamic body of an active group with a
    /// locked axis (but one whose sleep the drift changed), the velocity rapier now holds and the unprojected one (in `kicks`).
    pub(super) fn keep_drift_velocities(&mut self, bodies: &RigidBodySet) {
        self.carried.clear();
        if !self.groups.any_locked || size_of::<Real>() < size_of::<f64>() {
            return;
        }
        self.carried.resize(self.groups.bodies.len(), None);
        for (gi, (g, &active)) in self.groups.list.iter().zip(&self.active).enumerate() {
            let joints = &self.groups.joints[g.joints.clone()];
            // A group that ended as the projection ends has no unprojected velocity.
            let projected = self.sleep.changed(gi);
            if !active || projected || !joints.iter().any(|j| j.locked().is_some()) {
                continue;
            }
            for k in g.bodies.clone().filter(|&k| self.groups.dynamic[k]) {
                let Some(rb) = bodies.get(self.groups.bodies[k]) else {
                    continue;
                };
                let written = v64_of(rb);
                self.carried[k] = Some(Carried {
                    written,
                    drift: self.kicks[k],
                });
            }
        }
    }

    /// At a geometric start, grouped as at the last end: each body that still has the
    /// velocity the end wrote starts from the unprojected one. Used once.
    pub(super) fn use_drift_velocities(&mut self) {
        let carried = std::mem::take(&mut self.carried);
        for (k, c) in carried.iter().enumerate() {
            let Some(c) = c else { continue };
            if let Some(st) = self.states.get_mut(k)
                && st.vel == c.written
            {
                st.vel = c.drift;
                self.out[k] = c.drift;
            }
        }
        self.carried = carried;
        self.carried.clear();
    }
}
