//! The kinematic bodies' drift as the geometric start predicts it: where rapier's step will
//! put them. A rapier joint to a kinematic body is held at the step's end, Φ(q₁) = 0, with
//! the kinematic body where the start predicts it; a prediction off rapier's opened the
//! joint (issue 22: by up to 2e-3 m at the first step, a body spinning at 4.6 rad/s). And
//! the groups a moving kinematic body drives, kept awake.

use super::apply::Drift;
use super::rapier::prelude::{RigidBody, RigidBodySet, RigidBodyType};
use super::solver::NonholonomicSolver;
use super::wide;

impl NonholonomicSolver {
    /// The velocities of the grouped kinematic bodies (their states', and `out`) that drift them, over the
    /// step, where rapier will: a velocity-based one turns by atan(ω h/k) in each of rapier's
    /// k substeps, as a dynamic body (`rapier_spin`), and its centre moves by v h; a
    /// position-based one moves to its next position.
    pub(super) fn predict_kinematic_drift(&mut self, bodies: &RigidBodySet, drift: &Drift) {
        let h = drift.h;
        for (k, (&handle, &dynamic)) in (self.groups.bodies.iter())
            .zip(&self.groups.dynamic)
            .enumerate()
        {
            let Some(rb) = bodies.get(handle).filter(|_| !dynamic && h > 0.0) else {
                continue;
            };
            match rb.body_type() {
                RigidBodyType::KinematicVelocityBased => {
                    let substeps = (drift.substeps + rb.additional_solver_iterations()).max(1);
                    let k_f = substeps as f64;
                    let w = self.states[k].vel.ang;
                    self.states[k].vel.ang = (w * h / k_f).atan() * k_f / h;
                }
                RigidBodyType::KinematicPositionBased => {
                    let (p, q) = (rb.position(), rb.next_position());
                    let local = rb.mass_properties().local_mprops.local_com;
                    let (c0, c1) = (
                        p.translation + p.rotation * local,
                        q.translation + q.rotation * local,
                    );
                    let (a, b) = (p.rotation, q.rotation);
                    let (cos, sin) = (
                        wide(a.cos()) * wide(b.cos()) + wide(a.sin()) * wide(b.sin()),
                        wide(a.cos()) * wide(b.sin()) - wide(a.sin()) * wide(b.cos()),
                    );
                    let v = &mut self.states[k].vel;
                    v.lin.x = (wide(c1.x) - wide(c0.x)) / h;
                    v.lin.y = (wide(c1.y) - wide(c0.y)) / h;
                    v.ang = sin.atan2(cos) / h;
                }
                _ => continue,
            }
            self.out[k] = self.states[k].vel;
        }
    }

    /// Keeps awake the dynamic bodies of each group that a moving kinematic body drives, as
    /// a group's bodies sleep and wake as one (`sleep.rs`): rapier links no island through a
    /// joint the solver takes, and put such a body to sleep, leaving it where it was while
    /// the kinematic body moved on, and their joint opened (a revolute by 2.3e-3 m in one
    /// step: world 1,907 of seed 1798185030942218544). Before rapier's step, each step.
    pub(super) fn keep_driven_groups_awake(&self, bodies: &mut RigidBodySet) {
        let groups = &self.groups;
        if groups.dynamic.iter().all(|&d| d) {
            return;
        }
        for group in &groups.list {
            let driven = (group.bodies.clone())
                .filter(|&k| !groups.dynamic[k])
                .any(|k| bodies.get(groups.bodies[k]).is_some_and(drives));
            if !driven {
                continue;
            }
            for k in group.bodies.clone().filter(|&k| groups.dynamic[k]) {
                if let Some(rb) = bodies.get_mut(groups.bodies[k]) {
                    rb.wake_up(true);
                }
            }
        }
    }
}

/// Whether `rb` is a kinematic body that moves in the coming step.
fn drives(rb: &RigidBody) -> bool {
    match rb.body_type() {
        RigidBodyType::KinematicVelocityBased => rb.is_moving(),
        RigidBodyType::KinematicPositionBased => rb.next_position() != rb.position(),
        _ => false,
    }
}
