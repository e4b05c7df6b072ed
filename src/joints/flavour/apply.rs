//! Applying the joints: the projection after a step the user makes, and the whole step in the
//! order each integrator needs.

use nalgebra::Vector2;

use super::rapier::math::Vector;
use super::rapier::prelude::{IntegrationParameters, RigidBodySet};
use super::{real, wide};
use super::contacts::ContactField;
use super::error::NonholonomicError;
use super::forces::ForceField;
use super::group::{GroupFailure, GroupSolver, Scratch};
use super::groups::Groups;
use super::impact::{ContactStage, MAX_IMPACTS_PER_STEP};
use super::joint::JointImpulse;
use super::set::{Integrator, NonholonomicJointSet, Saved};
use super::snapshot::{BodyState, JointSlots, Vel};

/// Which stage of a step a group solve makes, and what is written back after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// The projection: velocities and impulses.
    Project,
    /// The geometric step's start: the drift velocities, with the forces set aside.
    Start,
    /// The geometric step's end: the forces restored, the velocities and impulses.
    End,
    /// After a failed end: the forces restored, nothing else.
    Restore,
}

/// What the start's write-back needs of the step: h, rapier's substeps, and whether gravity
/// acts (and so must be set aside).
#[derive(Clone, Copy, Debug)]
struct Drift {
    h: f64,
    substeps: usize,
    gravity: bool,
}

impl NonholonomicJointSet {
    /// Projects the velocities onto the joints in the metric of the masses: solves
    /// J M⁻¹ Jᵀ λ = −J v per group and applies Δv = M⁻¹ Jᵀ λ, the least kinetic-energy change
    /// that satisfies every joint (Gauss's principle). Call it after each
    /// [`PhysicsPipeline::step`](super::rapier::prelude::PhysicsPipeline::step) if you
    /// drive the pipeline yourself; [`Self::step`] does both in the right order.
    /// On an error no velocity is changed.
    pub fn project(&mut self, bodies: &mut RigidBodySet) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        self.solve_all(bodies, Stage::Project, Solve::default())?;
        self.write_back(bodies, Stage::Project, None);
        Ok(())
    }

    /// [`Self::project`] with contacts: where a contact of `contacts` touches (its gap at most
    /// round-off, or negative) and closes, the joints and the contact are solved together by
    /// the impact law of ideal constraints (see the module's guide), and the impact is kept
    /// in [`Self::impacts`].
    pub fn project_with_contacts(
        &mut self,
        bodies: &mut RigidBodySet,
        contacts: &dyn ContactField,
    ) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        let solve = Solve {
            contacts: Some(contacts),
            ..Solve::default()
        };
        self.solve_all(bodies, Stage::Project, solve)?;
        self.write_back(bodies, Stage::Project, None);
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
        self.step_solving(bodies, params, gravity, field, None, rapier_step)
    }

    /// [`Self::step`] with contacts, solved with the joints by the impact law of ideal
    /// constraints (see the module's guide); the step's impacts are kept in
    /// [`Self::impacts`]. The geometric integrator splits its step at each time of impact
    /// (at most [`MAX_IMPACTS_PER_STEP`] of them, or the step fails with
    /// [`NonholonomicError::ImpactsAccumulate`]); the projection integrator meets an impact
    /// at the end of the step, where the body has penetrated.
    pub fn step_with_contacts(
        &mut self,
        bodies: &mut RigidBodySet,
        params: &IntegrationParameters,
        gravity: Vector,
        field: &dyn ForceField,
        contacts: &dyn ContactField,
        rapier_step: impl FnOnce(&mut RigidBodySet, Vector),
    ) -> Result<(), NonholonomicError> {
        self.step_solving(bodies, params, gravity, field, Some(contacts), rapier_step)
    }

    fn step_solving(
        &mut self,
        bodies: &mut RigidBodySet,
        params: &IntegrationParameters,
        gravity: Vector,
        field: &dyn ForceField,
        contacts: Option<&dyn ContactField>,
        rapier_step: impl FnOnce(&mut RigidBodySet, Vector),
    ) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        let h = wide(params.dt);
        let g = Vector2::new(wide(gravity.x), wide(gravity.y));
        let solve = Solve {
            h,
            gravity: g,
            field,
            contacts,
        };
        match self.integrator() {
            Integrator::Projection => {
                self.kick_field(bodies, h, field)?;
                rapier_step(bodies, gravity);
                self.solve_all(bodies, Stage::Project, solve)?;
                self.write_back(bodies, Stage::Project, None);
                Ok(())
            }
            Integrator::Geometric => {
                self.solve_all(bodies, Stage::Start, solve)?;
                let drift = Drift {
                    h,
                    substeps: params.num_solver_iterations,
                    gravity: g != Vector2::zeros(),
                };
                self.write_back(bodies, Stage::Start, Some(drift));
                rapier_step(bodies, gravity);
                let end = self.solve_all(bodies, Stage::End, solve);
                let after = if end.is_ok() {
                    Stage::End
                } else {
                    Stage::Restore
                };
                self.write_back(bodies, after, None);
                end
            }
        }
    }

    /// The impacts of the last step or projection with contacts, in the order they were met.
    pub fn impacts(&self) -> &[super::Impact] {
        &self.impacts
    }
}

/// What a stage solves with: the step, gravity, the forces and the contacts.
#[derive(Clone, Copy)]
struct Solve<'f> {
    h: f64,
    gravity: Vector2<f64>,
    field: &'f dyn ForceField,
    contacts: Option<&'f dyn ContactField>,
}

impl Default for Solve<'_> {
    fn default() -> Self {
        Self {
            h: 0.0,
            gravity: Vector2::zeros(),
            field: &(),
            contacts: None,
        }
    }
}

impl NonholonomicJointSet {
    /// One stage for every group, into the set's buffers; nothing is written to the bodies.
    fn solve_all(
        &mut self,
        bodies: &mut RigidBodySet,
        stage: Stage,
        solve: Solve,
    ) -> Result<(), NonholonomicError> {
        let Solve { h, field, .. } = solve;
        let stage = self.gather(bodies, stage, solve.gravity)?;
        if stage == Stage::End {
            for (v, saved) in self.out.iter_mut().zip(&self.saved) {
                v.ang -= saved.spin;
            }
        }
        let nb = self.groups.bodies.len();
        if stage == Stage::Start {
            self.saved.clear();
            self.saved.resize(nb, Saved::default());
        }
        if stage != Stage::End {
            self.kicks.clear();
            self.kicks.resize(nb, Vel::default());
            self.impulses.clear();
            self.impulses
                .resize(self.groups.joints.len(), JointImpulse::default());
        }
        if stage != Stage::End {
            for (gi, group) in self.groups.list.iter().enumerate() {
                let sleeping = |k: usize| !self.groups.dynamic[k] || self.sleeping[k];
                self.active[gi] = !group.bodies.clone().all(sleeping);
            }
        }
        #[cfg(feature = "parallel")]
        {
            let parallel_from = self
                .parallel_from
                .unwrap_or(NonholonomicJointSet::DEFAULT_PARALLEL_FROM);
            if solve.contacts.is_none() && self.groups.list.len() >= parallel_from {
                return self.solve_groups_in_parallel(stage, h, field);
            }
        }
        for (gi, group) in self.groups.list.iter().enumerate() {
            if !self.active[gi] {
                continue;
            }
            let mut part = GroupPart {
                joints: &self.groups.joints[group.joints.clone()],
                states: &self.states[group.bodies.clone()],
                out: &mut self.out[group.bodies.clone()],
                kicks: &mut self.kicks[group.bodies.clone()],
                mus: &mut self.mus[group.joints.clone()],
                impulses: &mut self.impulses[group.joints.clone()],
                diagonal: group.diagonal,
            };
            let contacts = solve.contacts.map(|field_c| ContactStage {
                field: field_c,
                impacts: &mut self.impacts,
            });
            part.solve(&mut self.solver, stage, h, field, contacts)
                .map_err(|f| failure(&self.groups, gi, f))?;
        }
        Ok(())
    }

    /// [`Self::solve_all`]'s groups on rayon's pool, in chunks of [`PARALLEL_CHUNK`], each
    /// with scratch buffers of its own that the set keeps; the same arithmetic group by group,
    /// so the same result bit for bit. The first failure in the groups' order is the one
    /// reported.
    #[cfg(feature = "parallel")]
    fn solve_groups_in_parallel(
        &mut self,
        stage: Stage,
        h: f64,
        field: &dyn ForceField,
    ) -> Result<(), NonholonomicError> {
        use rayon::prelude::*;
        let groups = &self.groups;
        let bodies = || groups.list.iter().map(|g| g.bodies.clone());
        let joints = || groups.list.iter().map(|g| g.joints.clone());
        let mut parts: Vec<(usize, GroupPart)> = split_by(&mut self.out, bodies())
            .into_iter()
            .zip(split_by(&mut self.kicks, bodies()))
            .zip(split_by(&mut self.mus, joints()))
            .zip(split_by(&mut self.impulses, joints()))
            .enumerate()
            .filter(|(gi, _)| self.active[*gi])
            .map(|(gi, (((out, kicks), mus), impulses))| {
                let g = &groups.list[gi];
                let part = GroupPart {
                    joints: &groups.joints[g.joints.clone()],
                    states: &self.states[g.bodies.clone()],
                    out,
                    kicks,
                    mus,
                    impulses,
                    diagonal: g.diagonal,
                };
                (gi, part)
            })
            .collect();
        // A scratch per chunk of groups, kept between stages: a stage allocates no scratch.
        let chunks = parts.len().div_ceil(PARALLEL_CHUNK);
        if self.scratches.len() < chunks {
            self.scratches.resize_with(chunks, Scratch::default);
        }
        let failures: Vec<(usize, GroupFailure)> = parts
            .par_chunks_mut(PARALLEL_CHUNK)
            .zip(self.scratches.par_iter_mut())
            .filter_map(|(chunk, scratch)| {
                chunk.iter_mut().find_map(|(gi, part)| {
                    let solved = part.solve(scratch, stage, h, field, None);
                    solved.err().map(|f| (*gi, f))
                })
            })
            .collect();
        match failures.into_iter().min_by_key(|(gi, _)| *gi) {
            Some((gi, f)) => Err(failure(groups, gi, f)),
            None => Ok(()),
        }
    }

    /// Loads every grouped body into `states` and `out` (its velocity), regrouping first if a
    /// joint changed or a body changed type or was disabled; the stage to solve. A body that
    /// rapier's step disabled is a quarantine; a change during rapier's step ends the step with
    /// a projection (the start's kicks belong to the old groups).
    fn gather(
        &mut self,
        bodies: &mut RigidBodySet,
        stage: Stage,
        gravity: Vector2<f64>,
    ) -> Result<Stage, NonholonomicError> {
        let mut stage = stage;
        if !self.groups.valid || !self.load(bodies, gravity) {
            if stage == Stage::End {
                // The forces go back to the bodies the start took them from.
                self.write_back(bodies, Stage::Restore, None);
                let disabled = self
                    .groups
                    .bodies
                    .iter()
                    .find(|h| bodies.get(**h).is_some_and(|b| !b.is_enabled()));
                if let Some(&body) = disabled {
                    return Err(NonholonomicError::Quarantined { body });
                }
                stage = Stage::Project;
            }
            self.regroup(bodies)?;
            self.load(bodies, gravity);
        }
        if let Some(k) = self.states.iter().position(BodyState::massless) {
            return Err(NonholonomicError::NoMass {
                body: self.groups.bodies[k],
            });
        }
        Ok(stage)
    }

    /// Loads the grouped bodies; false if one is missing, changed type or is disabled.
    fn load(&mut self, bodies: &RigidBodySet, gravity: Vector2<f64>) -> bool {
        self.states.clear();
        self.out.clear();
        self.sleeping.clear();
        for (&h, &dynamic) in self.groups.bodies.iter().zip(&self.groups.dynamic) {
            let Some(rb) = bodies.get(h) else {
                return false;
            };
            if rb.is_dynamic() != dynamic || !rb.is_enabled() {
                return false;
            }
            self.states.push(BodyState::of(h, rb, gravity));
            self.sleeping.push(rb.is_sleeping());
        }
        self.out.extend(self.states.iter().map(|s| s.vel));
        true
    }

    /// Rebuilds the groups; the joints' impulses and the step's multipliers start again from
    /// zero.
    fn regroup(&mut self, bodies: &RigidBodySet) -> Result<(), NonholonomicError> {
        self.groups.rebuild(&self.joints, bodies)?;
        for (_, j) in self.joints.iter_mut() {
            j.impulse = JointImpulse::default();
        }
        self.mus.clear();
        self.mus.resize(self.groups.joints.len(), 0.0);
        self.active.clear();
        self.active.resize(self.groups.list.len(), false);
        Ok(())
    }

    /// What a stage leaves in the bodies of the active groups, each body touched once: the
    /// velocities (waking a sleeping body), and around rapier's drift, the forces it must not
    /// apply (set aside at the start, restored at the end); and the impulses into the joints.
    /// `drift` is the start's (None at the other stages).
    fn write_back(&mut self, bodies: &mut RigidBodySet, stage: Stage, drift: Option<Drift>) {
        for (gi, group) in self.groups.list.iter().enumerate() {
            if !self.active[gi] {
                continue;
            }
            for k in group.bodies.clone() {
                if !self.groups.dynamic[k] {
                    continue;
                }
                let Some(rb) = bodies.get_mut(self.groups.bodies[k]) else {
                    continue;
                };
                match (stage, drift) {
                    (Stage::Start, Some(d)) => self.saved[k] = Saved::set_aside(rb, d.gravity),
                    (Stage::End | Stage::Restore, _) if self.forces_aside => {
                        self.saved[k].restore(rb);
                    }
                    _ => {}
                }
                if stage != Stage::Restore {
                    let v = self.out[k];
                    let mut spin = v.ang;
                    if let (Stage::Start, Some(d)) = (stage, drift) {
                        let extra = rb.additional_solver_iterations();
                        spin = rapier_spin(v.ang, d.h, d.substeps + extra);
                        self.saved[k].spin = spin - v.ang;
                    }
                    let wake = rb.is_sleeping();
                    rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), wake);
                    rb.set_angvel(real(spin), wake);
                }
            }
        }
        self.forces_aside = stage == Stage::Start;
        if matches!(stage, Stage::Project | Stage::End) {
            for (h, imp) in self.groups.handles.iter().zip(&self.impulses) {
                if let Some(j) = self.joints.get_mut(h.0) {
                    j.impulse = *imp;
                }
            }
        }
    }

    /// The projection integrator's kick of `field` forces before rapier's step.
    fn kick_field(
        &mut self,
        bodies: &mut RigidBodySet,
        h: f64,
        field: &dyn ForceField,
    ) -> Result<(), NonholonomicError> {
        self.gather(bodies, Stage::Project, Vector2::zeros())?;
        for group in &self.groups.list {
            let flat = group.bodies.clone();
            GroupSolver::new(
                &mut self.solver,
                &self.states[flat.clone()],
                &mut self.out[flat.clone()],
                &mut [],
                group.diagonal,
            )
            .field_kick(h, field);
            for k in flat {
                if self.groups.dynamic[k] {
                    let (rb, v) = (&mut bodies[self.groups.bodies[k]], self.out[k]);
                    rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), false);
                    rb.set_angvel(real(v.ang), false);
                }
            }
        }
        Ok(())
    }
}

/// The angular velocity that makes rapier's drift turn a body by exactly `omega · h`.
/// Rapier 0.36 turns a body by atan(ω h/k) in each of its k substeps (a linearised rotation,
/// normalised), which falls short of ω h by (ω h)³/(3k²): enough to make the sleigh's step
/// 1 % less accurate than the scheme it implements. Spins too fast for that inverse
/// (|ω h/k| ≥ 1) are left as they are.
fn rapier_spin(omega: f64, h: f64, substeps: usize) -> f64 {
    let k = substeps.max(1) as f64;
    let per_substep = omega * h / k;
    if per_substep != 0.0 && per_substep.abs() < 1.0 {
        per_substep.tan() * k / h
    } else {
        omega
    }
}

/// A group's failure as the set reports it, with the joints' and bodies' handles.
fn failure(groups: &Groups, group: usize, f: GroupFailure) -> NonholonomicError {
    let g = &groups.list[group];
    let handles = &groups.handles[g.joints.clone()];
    let body = |slot: usize| groups.bodies[g.bodies.start + slot];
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
        GroupFailure::ImpactsAccumulate { body: hit } => NonholonomicError::ImpactsAccumulate {
            body: hit.unwrap_or_else(|| body(0)),
            impacts: MAX_IMPACTS_PER_STEP,
        },
    }
}

/// Groups per rayon task with the `parallel` feature, each task with its own scratch.
#[cfg(feature = "parallel")]
const PARALLEL_CHUNK: usize = 64;

/// One group's joints and bodies, and its parts of the set's buffers.
struct GroupPart<'a> {
    joints: &'a [JointSlots],
    states: &'a [BodyState],
    out: &'a mut [Vel],
    kicks: &'a mut [Vel],
    mus: &'a mut [f64],
    impulses: &'a mut [JointImpulse],
    diagonal: bool,
}

impl GroupPart<'_> {
    /// The group's solve of `stage`, into its parts of the buffers.
    fn solve(
        &mut self,
        scratch: &mut Scratch,
        stage: Stage,
        h: f64,
        field: &dyn ForceField,
        contacts: Option<ContactStage>,
    ) -> Result<(), GroupFailure> {
        let mut solver =
            GroupSolver::new(scratch, self.states, self.out, self.kicks, self.diagonal);
        let (joints, mus) = (self.joints, &mut *self.mus);
        let with_contacts = contacts.is_some();
        match (stage, contacts) {
            (Stage::Start, None) => solver.start(joints, h, field, mus),
            (Stage::Start, Some(c)) => {
                solver.start_with_contacts(joints, h, field, c, mus, self.impulses)
            }
            (Stage::End, None) => solver.end(joints),
            (_, None) => solver.project(joints),
            (_, Some(c)) => solver.project_with_contacts(joints, c, h, stage == Stage::End),
        }?;
        // The start with contacts adds its pieces' impulses itself.
        if !(stage == Stage::Start && with_contacts) {
            solver.add_impulses(self.impulses);
        }
        Ok(())
    }
}

/// `items` cut into the consecutive, ascending `ranges` (what lies between them is left out).
#[cfg(feature = "parallel")]
fn split_by<T>(
    items: &mut [T],
    ranges: impl Iterator<Item = std::ops::Range<usize>>,
) -> Vec<&mut [T]> {
    let mut parts = Vec::new();
    let (mut rest, mut at) = (items, 0);
    for r in ranges {
        let (_, tail) = std::mem::take(&mut rest).split_at_mut(r.start - at);
        let (part, tail) = tail.split_at_mut(r.len());
        parts.push(part);
        (rest, at) = (tail, r.end);
    }
    parts
}
