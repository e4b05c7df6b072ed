//! Blades that skid: a knife edge whose lateral force would pass its limit
//! ([`KnifeEdge::max_lateral_force`](super::KnifeEdge::max_lateral_force)) slides, the limit
//! force opposing the slip. In a group's solve its row is then no equation: its multiplier is
//! held at ±limit, and the step's end leaves its slip alone.

use super::group::{GroupFailure, GroupSolver, respond, target_minus};
use super::snapshot::JointSlots;
use super::RANK_TOLERANCE;
use crate::joints::dense;

/// Rounds of the active set (holding or skidding, per blade) allowed per solve, beyond the
/// blades' number: each round flips at least one blade.
const EXTRA_ROUNDS: usize = 4;

impl GroupSolver<'_> {
    /// The rows' limits into the scratch, none skidding; true if any row has a limit.
    pub(super) fn load_limits(&mut self, joints: &[JointSlots]) -> bool {
        let mut any = false;
        for (i, j) in joints.iter().enumerate() {
            let limit = j.lateral_limit();
            any |= limit.is_some();
            self.s.limits[i] = limit.unwrap_or(f64::INFINITY);
            self.s.slides[i] = 0.0;
        }
        any
    }

    /// The rows that skid by their multipliers `lambda`, at their limits (a blade skids while
    /// its force is the limit); true if any skids.
    pub(super) fn slides_of(&mut self, joints: &[JointSlots], lambda: &[f64]) -> bool {
        if !self.load_limits(joints) {
            return false;
        }
        let mut any = false;
        for (i, &l) in lambda.iter().enumerate() {
            if l.abs() >= self.s.limits[i] {
                self.s.slides[i] = l.signum();
                any = true;
            }
        }
        any
    }

    /// The start's skidding rows from the warm start `mu` (a blade that skidded in the last
    /// step starts skidding, its λ at the limit); true if any row has a limit.
    pub(super) fn load_slides(&mut self, joints: &[JointSlots]) -> bool {
        let mu = std::mem::take(&mut self.s.mu);
        let limited = self.slides_of(joints, &mu) || self.s.limits.iter().any(|l| l.is_finite());
        self.s.mu = mu;
        for ((l, &slide), &limit) in self.s.mu.iter_mut().zip(&self.s.slides).zip(&self.s.limits) {
            if slide != 0.0 {
                *l = slide * limit;
            }
        }
        limited
    }

    /// Newton's solve of the step's equations with blades that may skid: after each solve, a
    /// holding blade whose force passes its limit skids (λ = ±limit, the sign of the force
    /// it needed), and a skidding one whose limit force would reverse its slip holds again.
    pub(super) fn solve_with_slides(&mut self, joints: &[JointSlots], h: f64) -> Result<(), GroupFailure> {
        let m = joints.len();
        for _ in 0..m + EXTRA_ROUNDS {
            self.solve_mid_step(joints, h)?;
            if !self.flip_slides() {
                return Ok(());
            }
        }
        Err(GroupFailure::NotConverged {
            residual: self.s.slips.iter().fold(0.0f64, |a, s| a.max(s.abs())),
        })
    }

    /// One round of the active set on the solved λ; true if a blade changed.
    fn flip_slides(&mut self) -> bool {
        let mut changed = false;
        for i in 0..self.s.limits.len() {
            let (limit, slide, l) = (self.s.limits[i], self.s.slides[i], self.s.mu[i]);
            if slide == 0.0 && l.abs() > limit {
                self.s.slides[i] = l.signum();
                self.s.mu[i] = l.signum() * limit;
                changed = true;
            } else if slide != 0.0 && slide * self.s.slips[i] > 0.0 {
                // The limit force opposes the slip; pushing it the other way, it holds.
                self.s.slides[i] = 0.0;
                changed = true;
            }
        }
        changed
    }

    /// Newton's Jacobian with a skidding row's equation λᵢ = its limit (its row of the
    /// Jacobian the identity's, its residual zero).
    pub(super) fn hold_skidding_rows(&mut self, m: usize) {
        for i in (0..m).filter(|&i| self.s.slides[i] != 0.0) {
            self.s.jac[i * m..(i + 1) * m].fill(0.0);
            self.s.jac[i * m + i] = 1.0;
        }
    }

    /// The projection of the velocities with each blade's impulse at most its limit times
    /// `h`: a blade whose impulse would pass it skids at the limit, and the rest are solved
    /// again. Its λ (impulse / h) goes into `lambda`, for [`super::NonholonomicJoint::skids`].
    pub(super) fn project_within_limits(&mut self, h: f64, lambda: &mut [f64]) -> Result<(), GroupFailure> {
        let m = self.s.rows.len();
        self.s.u.copy_from_slice(self.vel);
        for _ in 0..=m {
            self.vel.copy_from_slice(&self.s.u);
            self.s.impulse.fill(0.0);
            self.project_with_fixed_rows(h)?;
            let mut changed = false;
            for i in 0..m {
                let (limit, imp) = (self.s.limits[i] * h, self.s.impulse[i]);
                if self.s.slides[i] == 0.0 && imp.abs() > limit {
                    self.s.slides[i] = imp.signum();
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for i in (0..m).filter(|&i| self.s.limits[i].is_finite()) {
            lambda[i] = if h > 0.0 { self.s.impulse[i] / h } else { 0.0 };
        }
        Ok(())
    }

    /// The velocities projected onto the rows with each skidding row's impulse given: its
    /// limit times `scale` (0 at the geometric end, whose kick holds the force), in the
    /// sign it skids. The others are solved with the given ones taken out.
    pub(super) fn project_with_fixed_rows(&mut self, scale: f64) -> Result<(), GroupFailure> {
        let m = self.s.rows.len();
        let s = &mut *self.s;
        for i in 0..m {
            s.rhs[i] = target_minus(s.rates[i], s.rows[i].apply(self.vel));
        }
        if self.diagonal {
            for i in 0..m {
                let d = s.scales[i] * s.scales[i];
                let skids = s.slides[i] != 0.0;
                s.rhs[i] = if skids { s.slides[i] * s.limits[i] * scale } else { s.rhs[i] / d };
            }
        } else {
            s.g.copy_from_slice(&s.g0[..m * m]);
            for i in 0..m {
                if s.slides[i] == 0.0 {
                    continue;
                }
                let given = s.slides[i] * s.limits[i] * scale;
                for j in 0..m {
                    if s.slides[j] == 0.0 {
                        s.rhs[j] -= s.g0[j * m + i] * given;
                    }
                }
            }
            for i in 0..m {
                if s.slides[i] == 0.0 {
                    continue;
                }
                for j in 0..m {
                    s.g[i * m + j] = 0.0;
                    s.g[j * m + i] = 0.0;
                }
                s.g[i * m + i] = 1.0;
                s.rhs[i] = s.slides[i] * s.limits[i] * scale;
            }
            let factor = dense::factor_spd(&mut s.g, &mut s.scales, m, RANK_TOLERANCE).map_err(
                |dep| GroupFailure::Dependent {
                    rows: vec![dep.row],
                    pivot: dep.pivot,
                },
            )?;
            dense::solve_factored(&s.g, &s.scales, factor, &mut s.rhs, m);
        }
        respond(self.states, &s.rows, &s.rhs, self.vel);
        for (imp, l) in s.impulse.iter_mut().zip(&s.rhs) {
            *imp += l;
        }
        Ok(())
    }
}
