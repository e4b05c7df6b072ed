//! Applying the joints: the projection after a step the user makes, and the whole step in the
//! order each integrator needs.

use nalgebra::Vector2;

use super::super::rapier::math::Vector;
use super::super::rapier::prelude::{IntegrationParameters, RigidBodySet};
use super::super::{real, wide};
use super::error::NonholonomicError;
use super::forces::ForceField;
use super::group::GroupFailure;
use super::joint::JointImpulse;
use super::set::{Integrator, NonholonomicJointSet, Saved};
use super::snapshot::{BodyState, Vel};

/// Which stage of a step a group solve makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    Project,
    Start,
    End,
}

impl NonholonomicJointSet {
    /// Projects the velocities onto the joints in the metric of the masses: solves
    /// J M⁻¹ Jᵀ λ = −J v per group and applies Δv = M⁻¹ Jᵀ λ, the least kinetic-energy change
    /// that satisfies every joint (Gauss's principle). Call it after each
    /// [`PhysicsPipeline::step`](super::super::rapier::prelude::PhysicsPipeline::step) if you
    /// drive the pipeline yourself; [`Self::step`] does both in the right order.
    /// On an error no velocity is changed.
    pub fn project(&mut self, bodies: &mut RigidBodySet) -> Result<(), NonholonomicError> {
        self.solve_all(bodies, Stage::Project, 0.0, Vector2::zeros(), &())?;
        self.write_back(bodies, true);
        Ok(())
    }

    /// Advances the bodies by one step of `params.dt`, the joints and rapier together:
    /// `rapier_step` must make one `PhysicsPipeline::step` with the gravity it is given (the
    /// `gravity` passed here) and the rigid-body set it is given. `field` adds forces that
    /// depend on the bodies' positions (`&()` for none).
    ///
    /// With [`Integrator::Geometric`], the bodies of the joints are drifted by rapier with
    /// their gravity scale and user forces set aside for the step (and restored after it):
    /// the step applies those forces itself, in its two half kicks. With
    /// [`Integrator::Projection`], rapier applies them, `field` is a kick before the step, and
    /// the velocities are projected after it.
    ///
    /// On an error before rapier's step, nothing has moved; after it, the bodies have moved
    /// and keep rapier's velocities.
    pub fn step(
        &mut self,
        bodies: &mut RigidBodySet,
        params: &IntegrationParameters,
        gravity: Vector,
        field: &dyn ForceField,
        rapier_step: impl FnOnce(&mut RigidBodySet, Vector),
    ) -> Result<(), NonholonomicError> {
        let h = wide(params.dt);
        let g = Vector2::new(wide(gravity.x), wide(gravity.y));
        match self.integrator() {
            Integrator::Projection => {
                self.kick_field(bodies, h, field)?;
                rapier_step(bodies, gravity);
                self.check_quarantine(bodies)?;
                self.project(bodies)
            }
            Integrator::Geometric => {
                self.solve_all(bodies, Stage::Start, h, g, field)?;
                self.write_back(bodies, false);
                self.set_forces_aside(bodies);
                rapier_step(bodies, gravity);
                self.restore_forces(bodies);
                self.check_quarantine(bodies)?;
                self.solve_all(bodies, Stage::End, h, g, field)?;
                self.write_back(bodies, true);
                Ok(())
            }
        }
    }
}

impl NonholonomicJointSet {
    /// One stage for every group, into `out` and `impulses`; nothing is written to the bodies.
    fn solve_all(
        &mut self,
        bodies: &RigidBodySet,
        stage: Stage,
        h: f64,
        gravity: Vector2<f64>,
        field: &dyn ForceField,
    ) -> Result<(), NonholonomicError> {
        self.regroup_if_needed(bodies)?;
        let (nb, nj) = (self.groups.bodies.len(), self.groups.joints.len());
        self.out.resize(nb, Vel::default());
        if stage != Stage::End {
            self.kicks.resize(nb, Vel::default());
            self.impulses.clear();
            self.impulses.resize(nj, JointImpulse::default());
            self.active.clear();
            self.active.resize(self.groups.list.len(), true);
        }
        for (gi, group) in self.groups.list.iter().enumerate() {
            let states = &mut self.solver.states;
            states.clear();
            let mut awake = false;
            for &h_body in &self.groups.bodies[group.bodies.clone()] {
                let rb = &bodies[h_body];
                let st = BodyState::of(h_body, rb, gravity);
                if st.massless() {
                    return Err(NonholonomicError::NoMass { body: h_body });
                }
                awake |= st.dynamic && !rb.is_sleeping();
                states.push(st);
            }
            if stage != Stage::End {
                self.active[gi] = awake;
            }
            let flat = group.bodies.clone();
            if !self.active[gi] {
                for (o, st) in self.out[flat].iter_mut().zip(states.iter()) {
                    *o = st.vel;
                }
                continue;
            }
            let joints = &self.groups.joints[group.joints.clone()];
            let result = match stage {
                Stage::Project => self.solver.project(joints),
                Stage::Start => {
                    self.solver
                        .start(joints, h, field, &mut self.mus[group.joints.clone()])
                }
                Stage::End => self.solver.end(joints, &self.kicks[flat.clone()]),
            };
            result.map_err(|f| self.failure(gi, f))?;
            if stage == Stage::Start {
                self.kicks[flat.clone()].copy_from_slice(&self.solver.kick);
            }
            self.out[flat].copy_from_slice(&self.solver.vel);
            for (k, imp) in self.impulses[group.joints.clone()].iter_mut().enumerate() {
                let (l1, a1, l2) = self.solver.row_impulse(k);
                let add = |v: Vector, d: Vector2<f64>| v + Vector::new(real(d.x), real(d.y));
                if stage == Stage::End {
                    imp.linear1 = add(imp.linear1, l1);
                    imp.angular1 += real(a1);
                    imp.linear2 = add(imp.linear2, l2);
                } else {
                    *imp = JointImpulse {
                        linear1: add(Vector::ZERO, l1),
                        angular1: real(a1),
                        linear2: add(Vector::ZERO, l2),
                    };
                }
            }
        }
        Ok(())
    }

    /// Rebuilds the groups if a joint or a body changed; the joints' impulses and the turn's
    /// multipliers start again from zero.
    fn regroup_if_needed(&mut self, bodies: &RigidBodySet) -> Result<(), NonholonomicError> {
        if self.groups.still_valid(bodies) {
            return Ok(());
        }
        self.groups.rebuild(&self.joints, bodies)?;
        for (_, j) in self.joints.iter_mut() {
            j.impulse = JointImpulse::default();
        }
        self.mus.clear();
        self.mus.resize(self.groups.joints.len(), 0.0);
        Ok(())
    }

    /// A group's failure as the set reports it, with the joints' and bodies' handles.
    fn failure(&self, group: usize, f: GroupFailure) -> NonholonomicError {
        let g = &self.groups.list[group];
        let handles = &self.groups.handles[g.joints.clone()];
        let body = |slot: usize| self.groups.bodies[g.bodies.start + slot];
        match f {
            GroupFailure::Dependent { rows, pivot } => NonholonomicError::LostRank {
                joints: rows.into_iter().map(|r| handles[r]).collect(),
                pivot,
            },
            GroupFailure::NotConverged { residual } => NonholonomicError::NotConverged {
                joints: handles.to_vec(),
                residual,
            },
            GroupFailure::NonFinite { slot } => NonholonomicError::NonFinite { body: body(slot) },
            GroupFailure::Unsupported { row } => NonholonomicError::Unsupported {
                joint: handles[row],
            },
        }
    }

    /// The computed velocities into the dynamic bodies of the active groups, and with
    /// `impulses`, the step's impulses into the joints.
    fn write_back(&mut self, bodies: &mut RigidBodySet, impulses: bool) {
        for (gi, group) in self.groups.list.iter().enumerate() {
            if !self.active[gi] {
                continue;
            }
            for k in group.bodies.clone() {
                if !self.groups.dynamic[k] {
                    continue;
                }
                let rb = &mut bodies[self.groups.bodies[k]];
                let v = self.out[k];
                let wake = rb.is_sleeping();
                rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), wake);
                rb.set_angvel(real(v.ang), wake);
            }
        }
        if impulses {
            for (h, imp) in self.groups.handles.iter().zip(&self.impulses) {
                if let Some(j) = self.joints.get_mut(h.0) {
                    j.impulse = *imp;
                }
            }
        }
    }

    /// The dynamic grouped bodies' gravity scale and user forces, set aside for rapier's step.
    fn set_forces_aside(&mut self, bodies: &mut RigidBodySet) {
        self.saved
            .resize(self.groups.bodies.len(), Saved::default());
        for (k, &h) in self.groups.bodies.iter().enumerate() {
            if !self.groups.dynamic[k] {
                continue;
            }
            let rb = &mut bodies[h];
            self.saved[k] = Saved {
                gravity_scale: rb.gravity_scale(),
                force: rb.user_force(),
                torque: rb.user_torque(),
            };
            rb.set_gravity_scale(0.0, false);
            rb.reset_forces(false);
            rb.reset_torques(false);
        }
    }

    /// Puts back what [`Self::set_forces_aside`] took.
    fn restore_forces(&mut self, bodies: &mut RigidBodySet) {
        for (k, &h) in self.groups.bodies.iter().enumerate() {
            if !self.groups.dynamic[k] {
                continue;
            }
            if let Some(rb) = bodies.get_mut(h) {
                let s = self.saved[k];
                rb.set_gravity_scale(s.gravity_scale, false);
                rb.add_force(s.force, false);
                rb.add_torque(s.torque, false);
            }
        }
    }

    /// A grouped body that rapier's step disabled was quarantined.
    fn check_quarantine(&self, bodies: &RigidBodySet) -> Result<(), NonholonomicError> {
        if !self.groups.valid {
            return Ok(());
        }
        match self
            .groups
            .bodies
            .iter()
            .find(|h| bodies.get(**h).is_some_and(|b| !b.is_enabled()))
        {
            Some(&body) => Err(NonholonomicError::Quarantined { body }),
            None => Ok(()),
        }
    }

    /// The projection integrator's kick of `field` forces before rapier's step.
    fn kick_field(
        &mut self,
        bodies: &mut RigidBodySet,
        h: f64,
        field: &dyn ForceField,
    ) -> Result<(), NonholonomicError> {
        self.regroup_if_needed(bodies)?;
        for group in &self.groups.list {
            self.solver.states.clear();
            for &hb in &self.groups.bodies[group.bodies.clone()] {
                self.solver
                    .states
                    .push(BodyState::of(hb, &bodies[hb], Vector2::zeros()));
            }
            self.solver.field_kick(h, field);
            for (st, v) in self.solver.states.iter().zip(&self.solver.vel) {
                if st.dynamic {
                    let rb = &mut bodies[st.handle];
                    rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), false);
                    rb.set_angvel(real(v.ang), false);
                }
            }
        }
        Ok(())
    }
}
