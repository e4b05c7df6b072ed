//! The second solve after a projection with contacts: what its first solves left on the
//! holding rows beyond [`REFINE_SHARE`] of their terms is taken off, as the plain projection
//! does (`GroupSolver::project_onto_rows`). With a sliding friction row the end takes a path
//! that has no second solve of its own, and a light body beside a heavy one in a group keeps
//! the round-off of the heavy one's impulses: a 0.0088 kg skate at rest beside a 906 kg box
//! held on the floor kept 7.8e-12 m/s on its blade at a speed scale of 8e-12 m/s.
//!
//! A second solve that does not hold the rows fails the group: its rows are dependent to
//! working precision ([`GroupSolver::check_second_solve`]).

use super::RANK_TOLERANCE;
use super::group::{
    GroupFailure, GroupSolver, REFINE_SHARE, SubsetScratch, gram, respond, target_minus,
    velocity_free,
};
use super::snapshot::{JointSlots, Row};
use crate::joints::dense;

/// A speed whose square underflows (√ of the smallest normal f64): no speed at all.
const NO_SPEED: f64 = 1.4916681462400413e-154;

impl GroupSolver<'_> {
    /// The holding rows (all but the sliding ones, whose impulse is their bound) solved again
    /// where one keeps more than [`REFINE_SHARE`] of its terms; the multipliers are added to
    /// the impulses. Not for Chetayev's rows, which depend on the velocities they project.
    pub(super) fn solve_holding_rows_again(&mut self, joints: &[JointSlots]) {
        if !velocity_free(joints) {
            return;
        }
        let mut b = std::mem::take(&mut self.s.subset);
        self.solve_again_with(joints, &mut b);
        self.s.subset = b;
    }

    /// [`Self::solve_holding_rows_again`] with its buffers `b` (what the rows left in `phi`).
    fn solve_again_with(&mut self, joints: &[JointSlots], b: &mut SubsetScratch) {
        let slides = &self.s.slides;
        b.picked.clear();
        (b.picked).extend((0..joints.len()).filter(|&i| slides.get(i).is_none_or(|s| *s == 0.0)));
        b.rows.clear();
        let row = |i: usize| joints[i].row(self.states, &self.s.poses, self.vel);
        b.rows.extend(b.picked.iter().map(|&i| row(i)));
        b.phi.clear();
        let left = |(&i, r): (&usize, &Row)| target_minus(joints[i].rate(), r.apply(self.vel));
        b.phi.extend(b.picked.iter().zip(&b.rows).map(left));
        let off = (b.picked.iter().zip(&b.rows).zip(&b.phi)).any(|((&i, r), a)| {
            a.abs() > REFINE_SHARE * (r.magnitude(self.vel) + joints[i].rate().abs())
        });
        if !off {
            return;
        }
        let n = b.rows.len();
        b.g.clear();
        b.g.resize(n * n, 0.0);
        b.scales.clear();
        b.scales.resize(n, 0.0);
        gram(self.states, &b.rows, &b.rows, &mut b.g);
        // The first solves factored these rows (or more): a failure here is round-off's.
        let Ok(factor) = dense::factor_spd(&mut b.g, &mut b.scales, n, RANK_TOLERANCE) else {
            return;
        };
        dense::solve_factored(&b.g, &b.scales, factor, &mut b.phi, n);
        respond(self.states, &b.rows, &b.phi, self.vel);
        for (&i, l) in b.picked.iter().zip(&b.phi) {
            if let Some(imp) = self.s.impulse.get_mut(i) {
                *imp += l;
            }
        }
    }

    /// After the plain projection's second solve (`GroupSolver::project_onto_rows`): rows
    /// that it left off by more than [`REFINE_SHARE`] of the group's largest terms, at the
    /// velocities it gave or those it was given, are dependent to working precision, and the
    /// step fails with them; what is left below [`NO_SPEED`] is none. Rows of very unequal
    /// masses hide a dependency from the rank test: two bodies welded to a kinematic one
    /// (fully driven by it), a knife edge on one of them, and light bodies hinged on, gave a
    /// smallest pivot of 9.3e-7 where it is 0, and the solves left the knife edge 3.3e-2 m/s
    /// off at 51 m/s (issue 22, seed 1798135421579858127; refinement made it grow). A body
    /// welded to one welded to a kinematic body, a knife edge on it, was left 1.2 m/s off at
    /// 7.5 m/s by a second solve that halved what the first left, which this check passed
    /// until it asked for the share alone (seed 1798179323249009158, world 8,598). Measured
    /// over the plugin's tests (79,548 second solves that halved what the first left, and
    /// passed), what a second solve leaves is at most 4.9e-16 of the terms it was given, or
    /// below 1e-200 where those terms underflow to 0.
    pub(super) fn check_second_solve(&self) -> Result<(), GroupFailure> {
        let v: &[_] = self.vel;
        let left = |i: usize, r: &Row| target_minus(self.s.rates[i], r.apply(v)).abs();
        let (mut worst, mut terms) = (0.0f64, 0.0f64);
        for (i, r) in self.s.rows.iter().enumerate() {
            let rate = self.s.rates[i].abs();
            worst = worst.max(left(i, r));
            terms = (terms.max(r.magnitude(v) + rate)).max(r.magnitude(&self.s.given) + rate);
        }
        if worst <= REFINE_SHARE * terms || worst <= NO_SPEED {
            return Ok(());
        }
        let rows = (self.s.rows.iter().enumerate())
            .filter(|&(i, r)| left(i, r) > REFINE_SHARE * terms)
            .map(|(i, _)| i)
            .collect();
        // The factor's smallest pivot (its diagonal holds their roots).
        let m = self.s.rows.len();
        let pivot = match self.s.factor {
            dense::Factor::Diagonal => 1.0,
            dense::Factor::Pair => {
                let l = dense::pair_factor(&self.s.g, &self.s.scales, f64::NEG_INFINITY);
                l.map_or(0.0, |l| 1.0f64.min(l[0].powi(2)).min(l[2].powi(2)))
            }
            dense::Factor::Cholesky => {
                (0..m).fold(1.0f64, |a, i| a.min(self.s.g[i * m + i].powi(2)))
            }
        };
        Err(GroupFailure::Dependent { rows, pivot })
    }
}
