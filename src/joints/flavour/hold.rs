//! The solver's contacts held at rest, from step to step: released when a step's impulse
//! pulled, and joined by those the step's impacts left at rest (`resting.rs`).

use super::groups::RowOwner;
use super::rapier::prelude::RigidBodySet;
use super::snapshot::v64;
use super::solver::NonholonomicSolver;

impl NonholonomicSolver {
    /// After a step: the held contacts whose impulse over it pulled are released, and those
    /// its impacts left at rest are held from the next step on (which regroups).
    pub(super) fn update_resting(&mut self, bodies: &RigidBodySet) {
        let mut released = Vec::new();
        for (owner, imp) in self.groups.handles.iter().zip(&self.impulses) {
            let RowOwner::Contact(pair) = *owner else {
                continue;
            };
            let held = self.resting.iter().find(|c| c.pair == pair);
            if let Some(n) = held.and_then(|c| c.world_normal(bodies))
                && v64(imp.linear2).dot(&n) < 0.0
            {
                released.push(pair);
            }
        }
        self.resting.retain(|c| !released.contains(&c.pair));
        let before = self.resting.len();
        for c in std::mem::take(&mut self.new_resting) {
            if !self.resting.iter().any(|r| r.pair == c.pair) {
                self.resting.push(c);
            }
        }
        self.newly_held = self.resting.len() > before;
        self.resting_pairs.clear();
        self.resting_pairs.extend(self.resting.iter().map(|c| c.pair));
    }
}
