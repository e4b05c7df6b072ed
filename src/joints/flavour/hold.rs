//! The solver's contacts held at rest, from step to step: released when a step's impulse
//! pulled, or its solve released the row (`release.rs`), or when their point no longer
//! touches, and joined by those the step's impacts left at rest (`resting.rs`).

use super::contacts::ContactField;
use super::forces::BodyPoses;
use super::groups::RowOwner;
use super::rapier::prelude::RigidBodySet;
use super::release::is_released;
use super::snapshot::v64;
use super::solver::NonholonomicSolver;
use super::{Real, real};

/// How far (m) a held contact's point may be from its face and still touch it: a held row
/// keeps it at the round-off of the positions; a point past the face's end is not found at
/// all.
const STILL_TOUCHING: f64 = 1e-6;

impl NonholonomicSolver {
    /// After a step: the held contacts whose point left its face, whose impulse over it
    /// pulled, or whose row the step's solve released are released, and those its impacts left at rest are held from the next step on
    /// (which regroups).
    pub(super) fn update_resting(
        &mut self,
        bodies: &RigidBodySet,
        field: Option<&dyn ContactField>,
    ) {
        if let Some(field) = field {
            self.release_vanished(field);
        }
        let mut released = Vec::new();
        let rows = self.groups.handles.iter().zip(&self.impulses);
        for ((owner, imp), &mu) in rows.zip(&self.mus) {
            let RowOwner::Contact(pair) = *owner else {
                continue;
            };
            let held = self.resting.iter().find(|c| c.id == pair);
            if let Some(n) = held.and_then(|c| c.world_normal(bodies))
                && (v64(imp.linear2).dot(&n) < 0.0 || is_released(mu))
            {
                released.push(pair);
            }
        }
        self.resting.retain(|c| !released.contains(&c.id));
        let before = self.resting.len();
        for c in std::mem::take(&mut self.new_resting) {
            if !self.resting.iter().any(|r| r.id == c.id) {
                self.resting.push(c);
            }
        }
        self.newly_held = self.resting.len() > before;
        self.resting_pairs.clear();
        self.resting_pairs.extend(self.resting.iter().map(|c| c.id));
    }
}

/// The forces of the contacts held at rest in the last geometric step's solve (its last
/// piece's), against Coulomb's law: each 0 where it holds; a released point's force is 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeldForces {
    /// The largest pull of a held point (its normal force below 0), N; 0 for none.
    pub pull: Real,
    /// The largest friction force beyond its cone, |f| − μ Σ max(N, 0) over the pair's held
    /// points, N; 0 for none.
    pub beyond_cone: Real,
    /// The largest size of a held contact's normal or friction force, N.
    pub largest: Real,
}

impl NonholonomicSolver {
    /// The forces of the contacts held at rest in the last step's solve (see [`HeldForces`]).
    ///
    /// ```
    /// use nhfork::joints::f64::NonholonomicSolver;
    /// // Nothing held before a step.
    /// let held = NonholonomicSolver::new().held_forces();
    /// assert_eq!((held.pull, held.beyond_cone, held.largest), (0.0, 0.0, 0.0));
    /// ```
    pub fn held_forces(&self) -> HeldForces {
        let (mut pull, mut beyond, mut largest) = (0.0f64, 0.0f64, 0.0f64);
        let rows = (self.groups.handles.iter()).zip(&self.groups.joints);
        for (i, ((owner, joint), &l)) in rows.zip(&self.mus).enumerate() {
            if matches!(owner, RowOwner::Contact(_) | RowOwner::Friction(_)) {
                largest = largest.max(l.abs());
            }
            if matches!(owner, RowOwner::Contact(_)) {
                pull = pull.max(-l);
            }
            if let (RowOwner::Friction(_), Some((mu, normals))) = (owner, joint.friction()) {
                let pressed: f64 = (self.mus[i - normals..i].iter()).map(|n| n.max(0.0)).sum();
                beyond = beyond.max(l.abs() - mu * pressed);
            }
        }
        HeldForces {
            pull: real(pull),
            beyond_cone: real(beyond),
            largest: real(largest),
        }
    }
}

impl NonholonomicSolver {
    /// The held contacts that no longer touch where the step ended are released: a corner that
    /// slid off the end of the face it was held on (the pair now touches by other features),
    /// or bodies the user moved apart.
    fn release_vanished(&mut self, field: &dyn ContactField) {
        if self.resting.is_empty() {
            return;
        }
        // In the groups' scratch buffers, free between steps.
        let (mut poses, mut found) = (
            std::mem::take(&mut self.scratch.probe),
            std::mem::take(&mut self.scratch.contacts),
        );
        poses.clear();
        poses.extend(self.states.iter().map(|s| s.pose));
        found.clear();
        field.contacts(
            &BodyPoses::new(&self.states, &poses),
            real(STILL_TOUCHING),
            &mut found,
        );
        self.resting
            .retain(|c| found.iter().any(|f| f.id() == c.id));
        (self.scratch.probe, self.scratch.contacts) = (poses, found);
    }
}
