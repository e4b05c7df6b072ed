//! Applying the joints: the projection after a step the user makes, and the whole step in the
//! order each integrator needs.

use nalgebra::Vector2;

use super::contacts::ContactField;
use super::error::NonholonomicError;
use super::forces::{ForceField, ForceFieldInF64, Widened};
use super::group::{GroupFailure, GroupSolver, Scratch};
use super::groups::{Groups, Member, RowOwner};
use super::holonomic::locked_axes;
use super::impact::{ContactStage, MAX_IMPACTS_PER_STEP};
use super::joint::{JointImpulse, lateral_limit};
use super::plain;
use super::rapier::math::Vector;
use super::rapier::prelude::{
    ImpulseJointSet, IntegrationParameters, RigidBody, RigidBodyHandle, RigidBodySet,
};
use super::resting::held_members;
use super::set::NonholonomicJointSet;
use super::snapshot::{BodyState, JointSlots, Pose, RowKind, Vel, v64};
use super::solver::{Integrator, NonholonomicSolver, Saved, StepStage};
use super::{Real, real, wide};

/// Which stage of a step a group solve makes, with what its write-back needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Stage {
    /// The projection: velocities and impulses.
    Project,
    /// The geometric step's start: the drift velocities, with the forces set aside.
    Start(Drift),
    /// The geometric step's end: the velocities and impulses.
    End,
}

/// What the start's write-back needs of the step: h, rapier's substeps, and whether gravity
/// acts (and so must be set aside).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Drift {
    pub(super) h: f64,
    pub(super) substeps: usize,
    gravity: bool,
    /// Rapier's cap on a body's speed (`max_linear_velocity`).
    max_speed: f64,
}

/// Rapier's impulse joints as a stage is given them.
pub(super) enum Rapier<'a> {
    /// The solver steps them: those it solves it takes out of rapier's solve.
    Owned(&'a mut ImpulseJointSet),
    /// The user's pipeline steps them: their rows join the projection, and rapier keeps
    /// solving them.
    Shared(&'a mut ImpulseJointSet),
}

impl Rapier<'_> {
    fn set(&mut self) -> &mut ImpulseJointSet {
        match self {
            Rapier::Owned(s) | Rapier::Shared(s) => s,
        }
    }

    fn owns(&self) -> bool {
        matches!(self, Rapier::Owned(_))
    }
}

/// How the bodies were loaded for a stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Loaded {
    /// Into the groups the solver had.
    AsGrouped,
    /// Into new groups: the set changed (or is another), or a body changed type or was
    /// disabled.
    Regrouped,
}

/// What a stage solves with: the step, gravity, the forces and the contacts.
#[derive(Clone, Copy)]
pub(super) struct Solve<'f> {
    pub h: f64,
    pub gravity: Vector2<f64>,
    pub field: &'f dyn ForceFieldInF64,
    pub contacts: Option<&'f dyn ContactField>,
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

impl NonholonomicSolver {
    /// Projects the velocities onto the joints in the metric of the masses: solves
    /// J M⁻¹ Jᵀ λ = −J v per group and applies Δv = M⁻¹ Jᵀ λ, the least kinetic-energy change
    /// that satisfies every joint (Gauss's principle). Call it after each
    /// [`PhysicsPipeline::step`](super::rapier::prelude::PhysicsPipeline::step) if you
    /// drive the pipeline yourself; [`Self::step`] does both in the right order.
    ///
    /// Rapier's joints that the solver takes (see [`RapierJoints`](super::RapierJoints)) are solved with the
    /// knife edges: the bodies' poses are first projected onto them (rapier's own solve of
    /// them is soft), then the velocities onto all the rows. Rapier keeps solving them in its
    /// step: `project` gives back any that [`Self::step`] took.
    /// On an error no velocity is changed.
    ///
    /// A blade with a [`KnifeEdge::max_lateral_force`](super::KnifeEdge::max_lateral_force)
    /// holds here as a plain knife edge: a force limit bounds an impulse only over a step's
    /// length, which [`Self::project_over`] is given.
    pub fn project(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Result<(), NonholonomicError> {
        self.project_over(joints, bodies, impulse_joints, Real::INFINITY)
    }

    /// [`Self::project`] after a step of `dt`: a blade's impulse is at most its
    /// `max_lateral_force` times `dt`, beyond which it skids.
    pub fn project_over(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        dt: Real,
    ) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        self.find_reach(None);
        let rapier = Rapier::Shared(impulse_joints);
        let solve = Solve {
            h: wide(dt),
            ..Solve::default()
        };
        self.projection(joints, bodies, rapier, solve)
    }

    /// [`Self::project`] with contacts: where a contact of `contacts` touches (its distance at
    /// most round-off, or negative) and closes, the joints and the contact are solved together
    /// by the impact law of ideal constraints, or Poisson's with Coulomb friction where a
    /// contact has friction (see the module's guide), and the impact is kept in
    /// [`Self::impacts`].
    pub fn project_with_contacts(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        contacts: &dyn ContactField,
    ) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        self.find_reach(Some(contacts));
        let solve = Solve {
            contacts: Some(contacts),
            ..Solve::default()
        };
        self.projection(joints, bodies, Rapier::Shared(impulse_joints), solve)
    }

    /// Advances the bodies by one step of `params.dt`, the joints and rapier together:
    /// `rapier_step` must make one `PhysicsPipeline::step` with the rigid-body set, the
    /// impulse-joint set and the gravity it is given (the `gravity` passed here). `field` adds
    /// forces that depend on the bodies' positions (`&()` for none).
    ///
    /// Rapier's joints that the solver takes (see [`RapierJoints`](super::RapierJoints)) are solved with the
    /// knife edges, at the integrator's order, and disabled in `impulse_joints` while the
    /// solver holds them (rapier must not solve them too); remove one from the set to let it
    /// go.
    ///
    /// With [`Integrator::Geometric`], the bodies of the joints are drifted by rapier with
    /// their gravity scale and user forces set aside for the step (and restored after it):
    /// the step applies those forces itself, in its two half kicks. With
    /// [`Integrator::Projection`], rapier applies them, `field` is a kick before the step, and
    /// the velocities are projected after it.
    ///
    /// A step either succeeds or fails with the world as it found it: every body of `bodies`
    /// is saved before the step (its pose, kinematic target, velocity, user force and torque,
    /// gravity scale, and whether it is enabled and sleeps) and the joints' warm starts, and
    /// all of it is put back on an error, before or after rapier's step (rapier's other state,
    /// its contacts and islands, is its own: it moves the colliders back to their bodies in
    /// the next step). A body whose pose, velocity, user force, gravity scale or mass is NaN
    /// or infinite is refused before anything moves ([`NonholonomicError::NonFinite`], the
    /// same body under either integrator), and a body that rapier quarantined in its step
    /// (its state went non-finite there) fails the step ([`NonholonomicError::Quarantined`]).
    // Rapier's own `PhysicsPipeline::step` takes its sets one by one too.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        params: &IntegrationParameters,
        gravity: Vector,
        field: &dyn ForceField,
        rapier_step: impl FnOnce(&mut RigidBodySet, &mut ImpulseJointSet, Vector),
    ) -> Result<(), NonholonomicError> {
        let field = Widened::new(field);
        let step = StepInputs::new(params, gravity, &field, None);
        self.step_in_f64(joints, bodies, impulse_joints, step, rapier_step)
    }

    /// [`Self::step`] with contacts, solved with the joints by the impact law of ideal
    /// constraints (see the module's guide); the step's impacts are kept in
    /// [`Self::impacts`]. The geometric integrator splits its step at each time of impact
    /// (at most [`MAX_IMPACTS_PER_STEP`] of them, or the step fails with
    /// [`NonholonomicError::ImpactsAccumulate`]); the projection integrator meets an impact
    /// at the end of the step, where the body has penetrated.
    // Rapier's own `PhysicsPipeline::step` takes its sets one by one too.
    #[allow(clippy::too_many_arguments)]
    pub fn step_with_contacts(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        params: &IntegrationParameters,
        gravity: Vector,
        field: &dyn ForceField,
        contacts: &dyn ContactField,
        rapier_step: impl FnOnce(&mut RigidBodySet, &mut ImpulseJointSet, Vector),
    ) -> Result<(), NonholonomicError> {
        let field = Widened::new(field);
        let step = StepInputs::new(params, gravity, &field, Some(contacts));
        self.step_in_f64(joints, bodies, impulse_joints, step, rapier_step)
    }

    /// [`Self::step`] or [`Self::step_with_contacts`] with a field in f64 (the crate's own
    /// models, whose forces the science computes in f64 whatever the flavour).
    pub(crate) fn step_in_f64(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        step: StepInputs,
        rapier_step: impl FnOnce(&mut RigidBodySet, &mut ImpulseJointSet, Vector),
    ) -> Result<(), NonholonomicError> {
        self.transaction.begin(bodies, joints)?;
        self.step_begun(joints, bodies, impulse_joints, step, rapier_step)
    }

    /// [`Self::step_in_f64`] once the transaction has begun (the world saved and its inputs
    /// checked): the stages, and the world put back if one fails.
    pub(super) fn step_begun(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        step: StepInputs,
        rapier_step: impl FnOnce(&mut RigidBodySet, &mut ImpulseJointSet, Vector),
    ) -> Result<(), NonholonomicError> {
        self.impacts.clear();
        let field = step.solve.field;
        let mut stepped = self.step_stages(joints, bodies, impulse_joints, step, rapier_step);
        // A field's NaN is named on the body it was given to, whatever it reached first.
        if let Some(body) = field.non_finite() {
            stepped = Err(NonholonomicError::NonFinite { body });
        }
        if stepped.is_err() {
            self.give_back_forces(bodies);
            self.transaction.roll_back(bodies, joints);
        }
        stepped
    }

    /// The stages of [`Self::step_in_f64`], in the integrator's order; rapier's quarantine of
    /// a body in its step fails the step.
    fn step_stages(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        step: StepInputs,
        rapier_step: impl FnOnce(&mut RigidBodySet, &mut ImpulseJointSet, Vector),
    ) -> Result<(), NonholonomicError> {
        let StepInputs {
            solve,
            drift,
            gravity,
        } = step;
        self.find_reach(solve.contacts);
        self.keep_driven_groups_awake(bodies);
        match self.integrator() {
            Integrator::Projection => {
                self.carried.clear();
                let owned = Rapier::Owned(&mut *impulse_joints);
                self.kick_field(joints, bodies, owned, solve.h, solve.field)?;
                rapier_step(bodies, impulse_joints, gravity);
                self.transaction.quarantined(bodies)?;
                self.projection(joints, bodies, Rapier::Owned(impulse_joints), solve)
            }
            Integrator::Geometric => {
                let start = Stage::Start(drift);
                self.load_multipliers(joints);
                let mut owned = Rapier::Owned(&mut *impulse_joints);
                match self.solve_fused(joints, bodies, &mut owned, start, solve) {
                    Some(solved) => solved?,
                    None => {
                        match self.gather(joints, bodies, owned, solve.gravity)? {
                            Loaded::AsGrouped => self.use_drift_velocities(),
                            Loaded::Regrouped => self.carried.clear(),
                        }
                        self.predict_kinematic_drift(bodies, &drift);
                        // Again: a fused pass that met stale groups may have moved some.
                        self.load_multipliers(joints);
                        self.solve_all(start, solve)?;
                    }
                }
                self.check_drift(bodies, drift)?;
                self.write_back(joints, bodies, Stage::Start(drift));
                self.note_sleep_before_drift(bodies);
                rapier_step(bodies, impulse_joints, gravity);
                self.transaction.quarantined(bodies)?;
                let end = self.end_step(joints, bodies, Rapier::Owned(impulse_joints), solve);
                // Whatever the end met, the forces go back to the bodies they were taken from.
                self.give_back_forces(bodies);
                end
            }
        }
    }

    /// The pairs of bodies `contacts` may bring together in this step, into `reach`.
    fn find_reach(&mut self, contacts: Option<&dyn ContactField>) {
        self.reach.clear();
        if let Some(field) = contacts {
            field.pairs_in_reach(&mut self.reach);
            for pair in &mut self.reach {
                pair.sort_by_key(|h| h.into_raw_parts());
            }
            self.reach.sort_by_key(|p| p.map(|h| h.into_raw_parts()));
            self.reach.dedup();
        }
    }

    /// The projection of the bodies as they are: a stage of its own.
    fn projection(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        rapier: Rapier,
        solve: Solve,
    ) -> Result<(), NonholonomicError> {
        let mut rapier = rapier;
        match self.solve_fused(joints, bodies, &mut rapier, Stage::Project, solve) {
            Some(solved) => solved?,
            None => {
                self.gather(joints, bodies, rapier, solve.gravity)?;
                self.solve_all(Stage::Project, solve)?;
            }
        }
        self.write_back(joints, bodies, Stage::Project);
        Ok(())
    }

    /// The geometric step's end, where rapier's drift left the bodies. If the groups changed
    /// during rapier's step (a body changed type or was disabled, not by rapier's quarantine),
    /// the start's kicks belong to the old groups: the step then ends with the projection onto
    /// the new ones, a stage of its own ([`Loaded::Regrouped`]).
    fn end_step(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        rapier: Rapier,
        solve: Solve,
    ) -> Result<(), NonholonomicError> {
        let mut rapier = rapier;
        let stage = match self.solve_fused(joints, bodies, &mut rapier, Stage::End, solve) {
            Some(solved) => solved.map(|()| Stage::End)?,
            None => {
                let stage = match self.gather(joints, bodies, rapier, solve.gravity)? {
                    Loaded::AsGrouped => Stage::End,
                    Loaded::Regrouped => Stage::Project,
                };
                self.solve_all(stage, solve)?;
                stage
            }
        };
        self.write_back(joints, bodies, stage);
        let carry = !self.newly_held && (solve.contacts.is_none() || self.impacts.is_empty());
        if stage == Stage::End && carry {
            self.keep_drift_velocities(bodies);
        } else {
            self.carried.clear();
        }
        self.update_resting(bodies, solve.contacts);
        Ok(())
    }
}

/// What a step is given besides the sets and rapier's step: the stages' inputs, and what the
/// start's write-back needs.
#[derive(Clone, Copy)]
pub(crate) struct StepInputs<'f> {
    solve: Solve<'f>,
    drift: Drift,
    gravity: Vector,
}

impl<'f> StepInputs<'f> {
    /// A step of `params.dt` under `gravity`, with `field`'s forces and `contacts`.
    pub fn new(
        params: &IntegrationParameters,
        gravity: Vector,
        field: &'f dyn ForceFieldInF64,
        contacts: Option<&'f dyn ContactField>,
    ) -> Self {
        let (h, g) = (wide(params.dt), v64(gravity));
        let drift = Drift {
            h,
            substeps: params.num_solver_iterations,
            gravity: g != Vector2::zeros(),
            max_speed: wide(params.max_linear_velocity()),
        };
        let solve = Solve {
            h,
            gravity: g,
            field,
            contacts,
        };
        Self {
            solve,
            drift,
            gravity,
        }
    }
}

impl NonholonomicSolver {
    /// One stage for every group, into the solver's buffers; nothing is written to the
    /// bodies. The bodies must be gathered.
    fn solve_all(&mut self, stage: Stage, solve: Solve) -> Result<(), NonholonomicError> {
        if stage == Stage::End {
            if let StepStage::Drifting(saved) = &self.stage {
                for (v, saved) in self.out.iter_mut().zip(saved) {
                    v.ang -= saved.spin;
                }
            }
            self.find_sleep_changes();
        } else {
            self.begin_stage(stage);
            for (gi, group) in self.groups.list.iter().enumerate() {
                let sleeping = |k: usize| !self.groups.dynamic[k] || self.sleeping[k];
                self.active[gi] = !group.bodies.clone().all(sleeping);
            }
        }
        #[cfg(feature = "parallel")]
        {
            let parallel_from = self
                .parallel_from
                .unwrap_or(NonholonomicSolver::DEFAULT_PARALLEL_FROM);
            // The pool solves every group at one stage: not when one ends as the projection does.
            let one_stage = !self.sleep.any_changed();
            if solve.contacts.is_none() && one_stage && self.groups.list.len() >= parallel_from {
                return self.solve_groups_in_parallel(stage, solve.h, solve.field);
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
                poses: &mut self.poses[group.bodies.clone()],
                diagonal: group.diagonal,
                plain: group.plain,
            };
            // A group whose sleep the drift changed ends as the projection ends (`sleep.rs`).
            let stage = match stage {
                Stage::End if self.sleep.changed(gi) => Stage::Project,
                _ => stage,
            };
            let holds = matches!(stage, Stage::Start(_) | Stage::End);
            // A plain group none of whose bodies may touch anything steps as without contacts.
            let bodies = &self.groups.bodies[group.bodies.clone()];
            let touching = |field: &&dyn ContactField| {
                !group.plain || bodies.iter().any(|&b| field.may_touch(b))
            };
            let contacts = solve.contacts.filter(touching).map(|field| ContactStage {
                field,
                forces: solve.field,
                impacts: &mut self.impacts,
                held: &self.resting_pairs,
                held_faces: &self.resting,
                resting: holds.then_some((&mut self.new_resting, solve.h)),
                owners: &self.groups.handles[group.joints.clone()],
            });
            part.solve(&mut self.scratch, stage, solve.h, solve.field, contacts)
                .map_err(|f| failure(&self.groups, gi, f))?;
        }
        Ok(())
    }

    /// Loads every grouped body into `states` and `out` (its velocity), regrouping first if
    /// the set changed or is another, rapier's joints came or went or changed, or a body
    /// changed type or was disabled. Before a regroup, the forces a geometric start set aside
    /// go back to its groups' bodies.
    fn gather(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        mut rapier: Rapier,
        gravity: Vector2<f64>,
    ) -> Result<Loaded, NonholonomicError> {
        let loaded =
            if self.groups_current(joints, bodies, &mut rapier) && self.load(bodies, gravity) {
                Loaded::AsGrouped
            } else {
                // A body that rapier's step disabled was its quarantine, already reported.
                self.give_back_forces(bodies);
                self.regroup(joints, bodies, rapier)?;
                self.load(bodies, gravity);
                Loaded::Regrouped
            };
        if let Some(k) = self.states.iter().position(BodyState::massless) {
            return Err(NonholonomicError::NoMass {
                body: self.groups.bodies[k],
            });
        }
        Ok(loaded)
    }

    /// Whether the groups are those of `joints` as they are, with the contacts in reach and
    /// held, and rapier's joints as the groups took them (their frames read again).
    pub(super) fn groups_current(
        &mut self,
        joints: &NonholonomicJointSet,
        bodies: &RigidBodySet,
        rapier: &mut Rapier,
    ) -> bool {
        self.groups.built_for == Some(joints.revision())
            && self.groups.reach == self.reach
            && self.groups.held == self.resting_pairs
            && self.taken.owning() == rapier.owns()
            && self.taken.unchanged(rapier.set(), bodies)
            && self.refresh_rapier_rows(rapier.set())
    }

    /// Reads the frames of the rapier joints in the groups again (a user may move a joint's
    /// anchors between steps); false if one no longer locks the same axes.
    fn refresh_rapier_rows(&mut self, impulse_joints: &ImpulseJointSet) -> bool {
        if !self.groups.any_locked {
            return true;
        }
        let mut i = 0;
        while i < self.groups.joints.len() {
            let RowOwner::Rapier(h) = self.groups.handles[i] else {
                i += 1;
                continue;
            };
            let Some(axes) = impulse_joints
                .get(h)
                .and_then(|j| locked_axes(&j.data).ok())
            else {
                return false;
            };
            for &axis in axes.iter() {
                match self.groups.joints.get_mut(i) {
                    Some(JointSlots {
                        kind: RowKind::Locked(old),
                        ..
                    }) if old.axis == axis.axis
                        && self.groups.handles[i] == RowOwner::Rapier(h) =>
                    {
                        *old = axis;
                    }
                    _ => return false,
                }
                i += 1;
            }
        }
        true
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
        // Only a projection onto rapier's joints moves poses: without any, they are not read.
        if self.groups.any_locked {
            self.poses.clear();
            self.poses.extend(self.states.iter().map(|s| s.pose));
        } else {
            self.poses.resize(self.states.len(), Pose::default());
        }
        true
    }

    /// Rebuilds the groups, with the rapier joints the solver takes. When a set this solver
    /// has grouped changed, its joints' impulses and multipliers start again from zero; a
    /// set it meets first keeps its own (a set read back steps as the one saved).
    fn regroup(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &RigidBodySet,
        mut rapier: Rapier,
    ) -> Result<(), NonholonomicError> {
        let revision = joints.revision();
        let changed = self.groups.set == Some(revision.0);
        self.groups.set = Some(revision.0);
        self.groups.built_for = None;
        let owning = rapier.owns();
        if !owning {
            self.taken.release(rapier.set());
        }
        let mut members = match Groups::members(&joints.joints, bodies) {
            // A body left rapier's set: its joints go with it, and the rest steps on.
            Err(NonholonomicError::MissingBody { .. }) => {
                joints.drop_joints_of_missing_bodies(bodies);
                Groups::members(&joints.joints, bodies)?
            }
            other => other?,
        };
        members.extend(
            self.reach
                .iter()
                .filter(|pair| {
                    pair.iter()
                        .all(|b| bodies.get(*b).is_some_and(|b| b.is_enabled()))
                })
                .map(|&pair| Member::Contact(pair)),
        );
        self.resting.retain(|c| c.locked_axis(bodies).is_some());
        members.extend(held_members(&self.resting, bodies));
        let seeds: Vec<RigidBodyHandle> = members
            .iter()
            .flat_map(|m| m.bodies().into_iter().flatten())
            .filter(|b| bodies[*b].is_dynamic())
            .collect();
        let policy = self.rapier_joints();
        let taken = self
            .taken
            .members(policy, rapier.set(), bodies, seeds.into_iter());
        let held = taken.iter().filter_map(Member::rapier_handle).collect();
        members.extend(taken);
        self.groups.rebuild(&members, bodies);
        self.taken.hold(held, owning, rapier.set());
        self.groups.built_for = Some(joints.revision());
        self.groups.reach.clone_from(&self.reach);
        self.resting_pairs = self.resting.iter().map(|c| c.id).collect();
        self.groups.held.clone_from(&self.resting_pairs);
        if changed {
            for (_, j) in joints.joints.iter_mut() {
                j.impulse = JointImpulse::default();
                j.multiplier = 0.0;
            }
        }
        self.mus.clear();
        self.mus.resize(self.groups.joints.len(), 0.0);
        self.load_multipliers(joints);
        self.active.clear();
        self.active.resize(self.groups.list.len(), false);
        Ok(())
    }

    /// The joints' multipliers λ of their last geometric step, where the start's Newton
    /// iterations begin. Rapier's joints keep theirs in the solver, from step to step.
    fn load_multipliers(&mut self, joints: &NonholonomicJointSet) {
        self.mus.resize(self.groups.joints.len(), 0.0);
        for (mu, owner) in self.mus.iter_mut().zip(&self.groups.handles) {
            if let RowOwner::Joint(h) = owner {
                *mu = joints.joints.get(h.0).map_or(0.0, |j| j.multiplier);
            }
        }
    }

    /// The dynamic bodies of the active groups: their index among the grouped bodies, and
    /// their handle.
    fn active_dynamic_bodies(&self) -> impl Iterator<Item = (usize, RigidBodyHandle)> + '_ {
        let groups = &self.groups;
        groups
            .list
            .iter()
            .zip(&self.active)
            .filter(|(_, active)| **active)
            .flat_map(|(g, _)| g.bodies.clone())
            .filter(|&k| groups.dynamic[k])
            .map(|k| (k, groups.bodies[k]))
    }

    /// What a stage leaves in the bodies of the active groups, each body touched once: the
    /// velocities (waking a sleeping body), and at the geometric start the forces rapier's
    /// drift must not apply (set aside; [`Self::give_back_forces`] restores them); and into
    /// the joints, their impulses (after a projection or an end) or their multipliers (after
    /// a start).
    fn write_back(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        stage: Stage,
    ) {
        if let Stage::Start(drift) = stage {
            let (StepStage::Idle(mut saved) | StepStage::Drifting(mut saved)) =
                std::mem::take(&mut self.stage);
            saved.clear();
            saved.resize(self.groups.bodies.len(), Saved::default());
            for (k, h) in self.active_dynamic_bodies() {
                let Some(rb) = bodies.get_mut(h) else {
                    continue;
                };
                saved[k] = Saved::set_aside(rb, drift.gravity);
                let (v, extra) = (self.out[k], rb.additional_solver_iterations());
                let spin = rapier_spin(v.ang, drift.h, drift.substeps + extra);
                saved[k].spin = spin - v.ang;
                set_velocity(rb, v, spin);
            }
            self.stage = StepStage::Drifting(saved);
            for (owner, &mu) in self.groups.handles.iter().zip(&self.mus) {
                if let RowOwner::Joint(h) = owner
                    && let Some(j) = joints.joints.get_mut(h.0)
                {
                    j.multiplier = mu;
                }
            }
            return;
        }
        for (k, h) in self.active_dynamic_bodies() {
            if let Some(rb) = bodies.get_mut(h) {
                if self.groups.any_locked && self.poses[k] != self.states[k].pose {
                    set_pose(rb, &self.poses[k], &self.states[k]);
                }
                set_velocity(rb, self.out[k], self.out[k].ang);
            }
        }
        for ((owner, imp), &mu) in self
            .groups
            .handles
            .iter()
            .zip(&self.impulses)
            .zip(&self.mus)
        {
            if let RowOwner::Joint(h) = owner
                && let Some(j) = joints.joints.get_mut(h.0)
            {
                j.impulse = *imp;
                // A projection's skidding blades (their λ at the limit) show in `skids`.
                if stage == Stage::Project && lateral_limit(&j.kind).is_some() {
                    j.multiplier = mu;
                }
            }
        }
    }

    /// Refuses a drift that rapier would not make as told: a body of the active groups faster
    /// than rapier's cap on speed, or turning by more than its cap on a step's turn (π/4,
    /// unless the body allows fast rotation) or than [`rapier_spin`] corrects (1 rad a
    /// substep). Rapier would leave it short of the start's prediction, its joints open.
    fn check_drift(&self, bodies: &RigidBodySet, drift: Drift) -> Result<(), NonholonomicError> {
        // Knife edges alone are velocities, which the end restores: only positions open.
        if !self.groups.any_locked {
            return Ok(());
        }
        for (k, h) in self.active_dynamic_bodies() {
            let Some(rb) = bodies.get(h) else { continue };
            let v = self.out[k];
            let substeps = drift.substeps + rb.additional_solver_iterations();
            let turn = v.ang * drift.h;
            // Rapier caps the spin it is given: the corrected one.
            let told = rapier_spin(v.ang, drift.h, substeps) * drift.h;
            let capped = !rb.is_fast_rotation_allowed() && told.abs() > std::f64::consts::FRAC_PI_4;
            let speed = v.lin.norm();
            if speed > drift.max_speed || capped || turn.abs() >= substeps.max(1) as f64 {
                return Err(NonholonomicError::TooFast {
                    body: h,
                    speed,
                    turn,
                });
            }
        }
        Ok(())
    }

    /// Gives the forces that a geometric start set aside back to its groups' bodies; true if
    /// there were any (the solver was inside a step's drift).
    fn give_back_forces(&mut self, bodies: &mut RigidBodySet) -> bool {
        let StepStage::Drifting(mut saved) = std::mem::take(&mut self.stage) else {
            return false;
        };
        for (k, h) in self.active_dynamic_bodies() {
            if saved[k].holds_any()
                && let Some(rb) = bodies.get_mut(h)
            {
                saved[k].restore(rb);
            }
        }
        saved.clear();
        self.stage = StepStage::Idle(saved);
        true
    }

    /// The projection integrator's kick of `field` forces before rapier's step.
    fn kick_field(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        rapier: Rapier,
        h: f64,
        field: &dyn ForceFieldInF64,
    ) -> Result<(), NonholonomicError> {
        self.gather(joints, bodies, rapier, Vector2::zeros())?;
        for group in &self.groups.list {
            let flat = group.bodies.clone();
            // A group whose bodies all sleep is left alone, as its projection is (and as rapier
            // applies no force to a sleeping body): a kick would leave it off its joints.
            if flat
                .clone()
                .all(|k| !self.groups.dynamic[k] || self.sleeping[k])
            {
                continue;
            }
            GroupSolver::new(
                &mut self.scratch,
                &self.states[flat.clone()],
                &mut self.out[flat.clone()],
                &mut [],
                group.diagonal,
            )
            .field_kick(h, field);
            for k in flat {
                if self.groups.dynamic[k] {
                    super::sleep::set_kicked(&mut bodies[self.groups.bodies[k]], self.out[k]);
                }
            }
        }
        Ok(())
    }
}

/// Moves a body's centre of mass and rotation to `pose` (its origin follows).
fn set_pose(rb: &mut RigidBody, pose: &Pose, state: &BodyState) {
    let origin = pose.com - pose.rotate(state.local_com);
    let rotation =
        super::rapier::math::Rotation::from_cos_sin_unchecked(real(pose.cos), real(pose.sin));
    let position = super::rapier::math::Pose::from_parts(
        Vector::new(real(origin.x), real(origin.y)),
        rotation,
    );
    rb.set_position(position, rb.is_sleeping());
}

/// Sets a body's velocity to `v` with the angular velocity `spin`, waking it if it sleeps.
fn set_velocity(rb: &mut RigidBody, v: Vel, spin: f64) {
    let wake = rb.is_sleeping();
    rb.set_linvel(Vector::new(real(v.lin.x), real(v.lin.y)), wake);
    rb.set_angvel(real(spin), wake);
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
pub(super) fn failure(groups: &Groups, group: usize, f: GroupFailure) -> NonholonomicError {
    let g = &groups.list[group];
    let owners = &groups.handles[g.joints.clone()];
    let body = |slot: usize| groups.bodies[g.bodies.start + slot];
    let split = |rows: &mut dyn Iterator<Item = usize>| {
        let (mut ours, mut rapier) = (Vec::new(), Vec::new());
        for r in rows {
            match owners[r] {
                RowOwner::Joint(h) if !ours.contains(&h) => ours.push(h),
                RowOwner::Rapier(h) if !rapier.contains(&h) => rapier.push(h),
                _ => {}
            }
        }
        (ours, rapier)
    };
    match f {
        GroupFailure::Dependent { rows, pivot } => {
            // The dependent row's bodies first (it is the last of `rows`), dynamic ones only.
            let mut bodies = Vec::new();
            let slots = rows
                .iter()
                .rev()
                .flat_map(|&r| groups.joints[g.joints.start + r].slots);
            for slot in slots.flatten() {
                let b = body(slot);
                if groups.dynamic[g.bodies.start + slot] && !bodies.contains(&b) {
                    bodies.push(b);
                }
            }
            let (mut joints, mut rapier_joints) = split(&mut rows.into_iter());
            // Rows of held contacts alone: the group's joints, whose rows they meet, are named.
            if joints.is_empty() && rapier_joints.is_empty() {
                (joints, rapier_joints) = split(&mut (0..owners.len()));
            }
            NonholonomicError::LostRank {
                joints,
                rapier_joints,
                bodies,
                pivot,
            }
        }
        GroupFailure::NotConverged { residual } => {
            let (joints, rapier_joints) = split(&mut (0..owners.len()));
            let slots = g.bodies.clone().filter(|&k| groups.dynamic[k]);
            NonholonomicError::NotConverged {
                joints,
                rapier_joints,
                bodies: slots.map(|k| groups.bodies[k]).collect(),
                residual,
            }
        }
        GroupFailure::NonFinite { slot } => NonholonomicError::NonFinite { body: body(slot) },
        GroupFailure::Unsupported { row } => match owners[row] {
            RowOwner::Joint(joint) => NonholonomicError::Unsupported { joint },
            RowOwner::Rapier(_) | RowOwner::Contact(_) | RowOwner::Friction(_) => {
                unreachable!("a rapier joint's and a held contact's rows are all geometric")
            }
        },
        GroupFailure::ImpactsAccumulate { body: hit } => NonholonomicError::ImpactsAccumulate {
            body: hit.unwrap_or_else(|| body(0)),
            impacts: MAX_IMPACTS_PER_STEP,
        },
        GroupFailure::Stalled { body: hit } => NonholonomicError::Stalled {
            body: hit.unwrap_or_else(|| body(0)),
        },
        GroupFailure::FrictionUnsolved { slot, residual } => NonholonomicError::FrictionUnsolved {
            body: body(slot),
            residual,
        },
    }
}

/// One group's joints and bodies, and its parts of the set's buffers.
pub(super) struct GroupPart<'a> {
    pub joints: &'a [JointSlots],
    pub states: &'a [BodyState],
    pub out: &'a mut [Vel],
    pub kicks: &'a mut [Vel],
    pub mus: &'a mut [f64],
    pub impulses: &'a mut [JointImpulse],
    /// The poses after the stage (moved onto rapier's joints by a projection).
    pub poses: &'a mut [Pose],
    pub diagonal: bool,
    /// The group takes the fast path where it has one (see [`super::plain`]).
    pub plain: bool,
}

impl GroupPart<'_> {
    /// The fast path's solve of `stage`, where it has one for the group's rows.
    #[inline]
    pub(super) fn solve_plain(
        &mut self,
        stage: Stage,
        h: f64,
        field: &dyn ForceFieldInF64,
    ) -> Option<Result<(), GroupFailure>> {
        let (joints, states, diagonal) = (self.joints, self.states, self.diagonal);
        match stage {
            Stage::Project => Some(plain::project(
                joints,
                states,
                self.out,
                self.impulses,
                diagonal,
            )),
            Stage::End => plain::end(
                joints,
                states,
                self.out,
                self.kicks,
                self.impulses,
                diagonal,
            ),
            Stage::Start(_) => {
                let group = plain::Plain {
                    joints,
                    states,
                    vel: self.out,
                    kick: self.kicks,
                    impulses: self.impulses,
                    diagonal,
                };
                plain::start(group, h, field, self.mus)
            }
        }
    }

    /// The group's solve of `stage`, into its parts of the buffers.
    pub fn solve(
        &mut self,
        scratch: &mut Scratch,
        stage: Stage,
        h: f64,
        field: &dyn ForceFieldInF64,
        contacts: Option<ContactStage>,
    ) -> Result<(), GroupFailure> {
        scratch.settled = false;
        if self.plain
            && contacts.is_none()
            && let Some(done) = self.solve_plain(stage, h, field)
        {
            return done;
        }
        let mut solver =
            GroupSolver::new(scratch, self.states, self.out, self.kicks, self.diagonal);
        let (joints, mus) = (self.joints, &mut *self.mus);
        let with_contacts = contacts.is_some();
        match (stage, contacts) {
            (Stage::Start(_), None) => solver.start(joints, h, field, mus),
            (Stage::Start(_), Some(c)) => {
                solver.start_with_contacts(joints, h, field, c, mus, self.impulses)
            }
            (Stage::End, None) => solver.end(joints, mus),
            (Stage::Project, None) => solver.project(joints, h, mus),
            (_, Some(c)) => solver.project_with_contacts(joints, c, h, stage == Stage::End, mus),
        }?;
        // The start with contacts adds its pieces' impulses itself.
        if !(matches!(stage, Stage::Start(_)) && with_contacts) {
            solver.add_impulses(self.impulses);
        }
        if scratch.settled {
            self.poses
                .copy_from_slice(&scratch.poses[..self.poses.len()]);
        }
        Ok(())
    }
}
