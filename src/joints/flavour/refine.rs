//! The second solve after a projection with contacts: what its first solves left on the
//! holding rows beyond [`REFINE_SHARE`] of their terms is taken off, as the plain projection
//! does (`GroupSolver::project_onto_rows`). With a sliding friction row the end takes a path
//! that has no second solve of its own, and a light body beside a heavy one in a group keeps
//! the round-off of the heavy one's impulses: a 0.0088 kg skate at rest beside a 906 kg box
//! held on the floor kept 7.8e-12 m/s on its blade at a speed scale of 8e-12 m/s.

use super::RANK_TOLERANCE;
use super::group::{GroupSolver, REFINE_SHARE, gram, respond, target_minus, velocity_free};
use super::snapshot::JointSlots;
use crate::joints::dense;

impl GroupSolver<'_> {
    /// The holding rows (all but the sliding ones, whose impulse is their bound) solved again
    /// where one keeps more than [`REFINE_SHARE`] of its terms; the multipliers are added to
    /// the impulses. Not for Chetayev's rows, which depend on the velocities they project.
    pub(super) fn solve_holding_rows_again(&mut self, joints: &[JointSlots]) {
        if !velocity_free(joints) {
            return;
        }
        let holding: Vec<usize> = (0..joints.len())
            .filter(|&i| self.s.slides.get(i).is_none_or(|s| *s == 0.0))
            .collect();
        let rows: Vec<_> = (holding.iter())
            .map(|&i| joints[i].row(self.states, &self.s.poses, self.vel))
            .collect();
        let mut left: Vec<f64> = (holding.iter().zip(&rows))
            .map(|(&i, r)| target_minus(joints[i].rate(), r.apply(self.vel)))
            .collect();
        let off = (holding.iter().zip(&rows).zip(&left)).any(|((&i, r), a)| {
            a.abs() > REFINE_SHARE * (r.magnitude(self.vel) + joints[i].rate().abs())
        });
        if !off {
            return;
        }
        let n = rows.len();
        let (mut g, mut scales) = (vec![0.0; n * n], vec![0.0; n]);
        gram(self.states, &rows, &rows, &mut g);
        // The first solves factored these rows (or more): a failure here is round-off's.
        let Ok(factor) = dense::factor_spd(&mut g, &mut scales, n, RANK_TOLERANCE) else {
            return;
        };
        dense::solve_factored(&g, &scales, factor, &mut left, n);
        respond(self.states, &rows, &left, self.vel);
        for (&i, l) in holding.iter().zip(&left) {
            if let Some(imp) = self.s.impulse.get_mut(i) {
                *imp += l;
            }
        }
    }
}
