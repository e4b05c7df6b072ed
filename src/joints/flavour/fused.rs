//! A stage of a world whose groups are all plain ([`super::plain`]) and out of every
//! contact's reach, in one pass: each group's bodies are read from rapier's set onto the
//! stack and solved at once, into the solver's velocities and impulses. The general path's
//! gather (the bodies' states, sleep and poses, kept for every grouped body) and its
//! per-group dispatch are left out. The solves are the fast path's own, so the results are
//! the general path's bit for bit; the write-back is shared.

use nalgebra::Vector2;

use super::apply::{GroupPart, Rapier, Solve, Stage, failure};
use super::contacts::ContactField;
use super::error::NonholonomicError;
use super::groups::{Group, Groups};
use super::joint::JointImpulse;
use super::plain::{self, MAX_PLAIN, knife_edges_only};
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};
use super::set::NonholonomicJointSet;
use super::snapshot::{BodyState, Vel};
use super::solver::{NonholonomicSolver, StepStage};

/// Why a group's bodies were not read.
enum Unread {
    /// A body is missing, changed type or was disabled: the groups must be rebuilt.
    Stale,
    /// A dynamic body without mass.
    NoMass(RigidBodyHandle),
}

impl NonholonomicSolver {
    /// `stage` for every group by the fused pass, into `out`, `kicks`, `mus` and `impulses`
    /// as [`Self::solve_all`] leaves them after a gather; nothing is written to the bodies.
    /// None where the pass does not apply (a group is not plain, a body may touch a contact,
    /// the groups are stale): the general path then takes the stage from its gather.
    pub(super) fn solve_fused(
        &mut self,
        joints: &NonholonomicJointSet,
        bodies: &RigidBodySet,
        rapier: &mut Rapier,
        stage: Stage,
        solve: Solve,
    ) -> Option<Result<(), NonholonomicError>> {
        if !self.fused_applies(joints, bodies, rapier, stage, solve) {
            return None;
        }
        self.begin_stage(stage);
        let spins = match (&self.stage, stage) {
            (StepStage::Drifting(saved), Stage::End) => Some(saved.as_slice()),
            _ => None,
        };
        let mut states = [BodyState::default(); MAX_PLAIN];
        for (gi, group) in self.groups.list.iter().enumerate() {
            // Only the start kicks: the projection and the end read no force.
            let gravity = matches!(stage, Stage::Start(_)).then_some(solve.gravity);
            let awake = match read_group(&self.groups, group, bodies, gravity, &mut states) {
                Ok(awake) => awake,
                Err(Unread::Stale) => return None,
                Err(Unread::NoMass(body)) => return Some(Err(NonholonomicError::NoMass { body })),
            };
            // The end solves the groups the start did, and those rapier's drift woke (their
            // kick zero), as `find_sleep_changes` has the general path do.
            if stage == Stage::End {
                self.active[gi] |= awake;
            } else {
                self.active[gi] = awake;
            }
            if !self.active[gi] {
                continue;
            }
            let states = &states[..group.bodies.len()];
            let out = &mut self.out[group.bodies.clone()];
            for (slot, (v, st)) in out.iter_mut().zip(states).enumerate() {
                *v = st.vel;
                if let Some(saved) = spins {
                    v.ang -= saved[group.bodies.start + slot].spin;
                }
            }
            let (joints, kicks) = (
                &self.groups.joints[group.joints.clone()],
                group.bodies.clone(),
            );
            let impulses = &mut self.impulses[group.joints.clone()];
            let solved = if group.diagonal && !matches!(stage, Stage::Start(_)) {
                // Knife edges each on a body of their own: straight to their projection.
                if stage == Stage::End {
                    plain::kick_again(out, &mut self.kicks[kicks]);
                }
                plain::project_diagonal(joints, states, out, impulses)
            } else {
                let mut part = GroupPart {
                    joints,
                    states,
                    out,
                    kicks: &mut self.kicks[kicks],
                    mus: &mut self.mus[group.joints.clone()],
                    impulses,
                    poses: &mut [],
                    diagonal: group.diagonal,
                    plain: true,
                };
                part.solve_plain(stage, solve.h, solve.field)?
            };
            if let Err(f) = solved {
                return Some(Err(failure(&self.groups, gi, f)));
            }
        }
        self.carried.clear();
        Some(Ok(()))
    }

    /// Whether the fused pass takes `stage`: the groups current, every group plain (of knife
    /// edges alone for the geometric step's stages, which the fast path solves), none of the
    /// bodies in a contact's reach, and the stage not one for rayon's pool.
    fn fused_applies(
        &mut self,
        joints: &NonholonomicJointSet,
        bodies: &RigidBodySet,
        rapier: &mut Rapier,
        stage: Stage,
        solve: Solve,
    ) -> bool {
        #[cfg(feature = "parallel")]
        {
            let from = self.parallel_from.unwrap_or(Self::DEFAULT_PARALLEL_FROM);
            if self.groups.list.len() >= from {
                return false;
            }
        }
        let groups = &self.groups;
        let solvable = |g: &Group| {
            g.plain
                && (stage == Stage::Project || knife_edges_only(&groups.joints[g.joints.clone()]))
        };
        let untouched =
            |field: &dyn ContactField| !groups.bodies.iter().any(|&b| field.may_touch(b));
        groups.list.iter().all(solvable)
            && solve.contacts.is_none_or(untouched)
            && self.groups_current(joints, bodies, rapier)
    }

    /// What a stage starts from, as [`Self::solve_all`] does: the velocities sized, and but
    /// at the end, the kicks and impulses from zero.
    pub(super) fn begin_stage(&mut self, stage: Stage) {
        let (nb, nj) = (self.groups.bodies.len(), self.groups.joints.len());
        self.out.resize(nb, Vel::default());
        if stage != Stage::End {
            self.kicks.clear();
            self.kicks.resize(nb, Vel::default());
            self.impulses.clear();
            self.impulses.resize(nj, JointImpulse::default());
        }
    }
}

/// A plain group's bodies read from rapier's set under `gravity` into `states` (without their
/// forces where None), checked as [`NonholonomicSolver::load`] checks them; whether one is
/// dynamic and awake.
#[inline(always)]
fn read_group(
    groups: &Groups,
    group: &Group,
    bodies: &RigidBodySet,
    gravity: Option<Vector2<f64>>,
    states: &mut [BodyState; MAX_PLAIN],
) -> Result<bool, Unread> {
    let mut awake = false;
    for (st, k) in states.iter_mut().zip(group.bodies.clone()) {
        let (h, dynamic) = (groups.bodies[k], groups.dynamic[k]);
        let rb = bodies.get(h).ok_or(Unread::Stale)?;
        if rb.is_dynamic() != dynamic || !rb.is_enabled() {
            return Err(Unread::Stale);
        }
        *st = match gravity {
            Some(g) => BodyState::of(h, rb, g),
            None => BodyState::without_forces(h, rb),
        };
        if st.massless() {
            return Err(Unread::NoMass(h));
        }
        awake |= dynamic && !rb.is_sleeping();
    }
    Ok(awake)
}
