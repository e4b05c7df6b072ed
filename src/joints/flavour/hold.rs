//! The solver's contacts held at rest, from step to step: released when a step's impulse
//! pulled or when their point no longer touches, and joined by those the step's impacts left
//! at rest (`resting.rs`).

use super::contacts::ContactField;
use super::forces::BodyPoses;
use super::groups::RowOwner;
use super::rapier::prelude::RigidBodySet;
use super::real;
use super::snapshot::v64;
use super::solver::NonholonomicSolver;

/// How far (m) a held contact's point may be from its face and still touch it: a held row
/// keeps it at the round-off of the positions; a point past the face's end is not found at
/// all.
const STILL_TOUCHING: f64 = 1e-6;

impl NonholonomicSolver {
    /// After a step: the held contacts whose point left its face or whose impulse over it
    /// pulled are released, and those its impacts left at rest are held from the next step on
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
        for (owner, imp) in self.groups.handles.iter().zip(&self.impulses) {
            let RowOwner::Contact(pair) = *owner else {
                continue;
            };
            let held = self.resting.iter().find(|c| c.id == pair);
            if let Some(n) = held.and_then(|c| c.world_normal(bodies))
                && v64(imp.linear2).dot(&n) < 0.0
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
