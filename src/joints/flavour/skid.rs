//! Rows whose force is bounded: a blade that skids (a knife edge whose lateral force would pass
//! its [`KnifeEdge::max_lateral_force`](super::KnifeEdge::max_lateral_force)) and a held
//! contact's friction (its slip's force at most μ times the contact's normal force, Coulomb's
//! law). Beyond its bound such a row slides, the bound's force opposing the slip: in a group's
//! solve it is then no equation, its multiplier held at ±bound, and the step's end leaves its
//! slip alone. A held contact's normal row only pushes: one whose force would pull is released
//! there, its force 0 (`release.rs`).

use super::RANK_TOLERANCE;
use super::group::{GroupFailure, GroupSolver, respond, target_minus};
use super::release::is_released;
use super::snapshot::JointSlots;
use crate::joints::dense;

/// Rounds of the active set (holding or sliding, per row) allowed per solve, beyond the
/// rows' number: each round flips at least one row.
const EXTRA_ROUNDS: usize = 4;

impl GroupSolver<'_> {
    /// The rows' bounds into the scratch, none sliding; true if any row has one.
    pub(super) fn load_limits(&mut self, joints: &[JointSlots]) -> bool {
        let mut any = false;
        for (i, j) in joints.iter().enumerate() {
            let (limit, friction) = (j.lateral_limit(), j.friction().unwrap_or((0.0, 0)));
            any |= limit.is_some() || friction.0 > 0.0;
            self.s.limits[i] = limit.unwrap_or(f64::INFINITY);
            self.s.frictions[i] = friction;
            self.s.unilateral[i] = j.unilateral();
            self.s.slides[i] = 0.0;
        }
        any
    }

    /// Row `i`'s bound on |λ| with the multipliers `lambda`: its limit, or μ times the
    /// normal forces of the rows before it (0 for one that pulls).
    fn bound(&self, i: usize, lambda: &[f64]) -> f64 {
        let (mu, normals) = self.s.frictions[i];
        if mu > 0.0 {
            mu * lambda[i - normals..i]
                .iter()
                .map(|l| l.max(0.0))
                .sum::<f64>()
        } else {
            self.s.limits[i]
        }
    }

    /// How far a sliding row's λ is off its bound, in the sign it slides (0 for a blade's,
    /// held at it; a friction row's bound moves with its normals' λ).
    pub(super) fn off_bound(&self, i: usize) -> f64 {
        self.s.slides[i] * self.sliding_bound(i, &self.s.mu) - self.s.mu[i]
    }

    /// A sliding row's bound: a released normal's is 0.
    fn sliding_bound(&self, i: usize, lambda: &[f64]) -> f64 {
        if self.s.unilateral[i] {
            0.0
        } else {
            self.bound(i, lambda)
        }
    }

    /// Whether the solved λ obey the contacts' laws: no holding normal pulls, and no holding
    /// friction row's force passes its cone (a sliding one's is at its bound).
    fn forces_admissible(&self) -> bool {
        (0..self.s.mu.len()).all(|i| {
            let (l, holding) = (self.s.mu[i], self.s.slides[i] == 0.0);
            let pulls = self.s.unilateral[i] && holding && l < 0.0;
            let outside =
                self.s.frictions[i].0 > 0.0 && holding && l.abs() > self.bound(i, &self.s.mu);
            !pulls && !outside
        })
    }

    /// Whether a friction row's `bound` is none at all: its normals released (`release.rs`),
    /// it has no force, and holds again only with them.
    fn unbound(&self, bound: f64) -> bool {
        self.s.exact_friction && bound == 0.0
    }

    /// Whether row `i` has a bound.
    fn bounded(&self, i: usize) -> bool {
        self.s.limits[i].is_finite() || self.s.frictions[i].0 > 0.0
    }

    /// The rows that slide by their multipliers `lambda`, at their bounds (a row slides while
    /// its force is the bound), and the released normals; true if any slides.
    pub(super) fn slides_of(&mut self, joints: &[JointSlots], lambda: &[f64]) -> bool {
        let bounded = self.load_limits(joints);
        let mut any = false;
        for (i, &l) in lambda.iter().enumerate() {
            if self.s.unilateral[i] {
                if is_released(l) {
                    self.s.slides[i] = -1.0;
                    any = true;
                }
            } else if bounded && l.abs() >= self.bound(i, lambda) {
                self.s.slides[i] = l.signum();
                any = true;
            }
        }
        any
    }

    /// The start's sliding rows from the warm start `mu` (a row that slid in the last step
    /// starts sliding, its λ at the bound); true if any row has a bound.
    pub(super) fn load_slides(&mut self, joints: &[JointSlots]) -> bool {
        let mu = std::mem::take(&mut self.s.mu);
        self.slides_of(joints, &mu);
        self.s.mu = mu;
        let bounded = (0..joints.len()).any(|i| self.bounded(i) || self.s.unilateral[i]);
        self.snap_sliding();
        bounded
    }

    /// Each sliding row's λ exactly at its bound, in the sign it slides.
    fn snap_sliding(&mut self) {
        for i in 0..self.s.slides.len() {
            if self.s.slides[i] != 0.0 {
                self.s.mu[i] = self.s.slides[i] * self.sliding_bound(i, &self.s.mu);
            }
        }
    }

    /// Newton's solve of the step's equations with rows that may slide: after each solve, a
    /// holding row whose force passes its bound slides (λ = ±bound, the sign of the force it
    /// needed), and a sliding one whose bound's force would reverse its slip holds again.
    pub(super) fn solve_with_slides(
        &mut self,
        joints: &[JointSlots],
        h: f64,
    ) -> Result<(), GroupFailure> {
        // A piece after one that released a normal (its warm start) goes on as it did.
        self.s.exact_friction = self.holds_released();
        self.s.releases.fill(0);
        let solved = self.slide_rounds(joints, h);
        self.s.exact_friction = false;
        solved
    }

    /// [`Self::solve_with_slides`]'s rounds of the active set.
    fn slide_rounds(&mut self, joints: &[JointSlots], h: f64) -> Result<(), GroupFailure> {
        let m = joints.len();
        let mut solved = false;
        for _ in 0..m + EXTRA_ROUNDS {
            match self.solve_mid_step(joints, h) {
                Ok(()) => {}
                // No λ for this slide set (a light box jammed between two vehicles on their
                // knife edges, its held contacts pulling: Coulomb's law has no solution near):
                // the last set solved stands for this step, its rows that would slide held.
                // If none was (the warm start's set, or its λ, a bad start after an impact),
                // Newton starts again from rest, every row holding.
                Err(GroupFailure::NotConverged { .. }) if solved => {
                    self.restore_solved();
                    return Ok(());
                }
                Err(GroupFailure::NotConverged { .. })
                    if !self.s.exact_friction && self.s.slides.iter().any(|&s| s != 0.0) =>
                {
                    self.s.slides.fill(0.0);
                    self.s.mu.fill(0.0);
                    continue;
                }
                // Every row holding and still no λ (the 2 × 3 yard's step 512: nearly
                // dependent rows, λ near 2e5, whose friction rows' turn with q₁ is then no
                // small term; Newton without it converged by a factor of 0.12 an iteration):
                // once more from rest with that turn, Newton's exact Jacobian. Only here, so
                // every step it solved before is solved as it was. Its active set releases the
                // normals that pull (`release.rs`), and keeps only a set whose forces obey the
                // contacts' laws: if none is solved, the step fails.
                Err(GroupFailure::NotConverged { .. }) if !self.s.exact_friction => {
                    self.s.exact_friction = true;
                    self.s.slides.fill(0.0);
                    self.s.mu.fill(0.0);
                    continue;
                }
                Err(e) => return Err(e),
            }
            self.snap_sliding();
            if !self.s.exact_friction || self.forces_admissible() {
                self.keep_solved();
                solved = true;
            }
            if !self.flip_slides() {
                return Ok(());
            }
        }
        // The active set cycles (a box jammed between two vehicles: holding, a friction row's
        // force passes its cone; sliding, its slip turns against its force): as where Newton
        // finds no λ, the last set solved stands, its rows that would slide held.
        if !solved {
            return Err(GroupFailure::NotConverged {
                residual: f64::INFINITY,
            });
        }
        self.restore_solved();
        Ok(())
    }

    /// The slide set just solved, its λ and slips, kept for [`Self::restore_solved`].
    fn keep_solved(&mut self) {
        let s = &mut *self.s;
        s.solved.slides.clone_from(&s.slides);
        s.solved.mu.clone_from(&s.mu);
        s.solved.slips.clone_from(&s.slips);
    }

    /// The slide set last solved, its λ and slips, back in the scratch.
    fn restore_solved(&mut self) {
        let s = &mut *self.s;
        s.slides.copy_from_slice(&s.solved.slides);
        s.mu.copy_from_slice(&s.solved.mu);
        s.slips.copy_from_slice(&s.solved.slips);
    }

    /// One round of the active set on the solved λ; true if a row changed.
    fn flip_slides(&mut self) -> bool {
        if self.release_most_pulling() {
            return true;
        }
        let mut changed = false;
        for i in 0..self.s.limits.len() {
            if self.s.unilateral[i] {
                changed |= self.flip_normal(i);
                continue;
            }
            let (slide, l) = (self.s.slides[i], self.s.mu[i]);
            let bound = self.bound(i, &self.s.mu);
            if slide == 0.0 && l.abs() > bound {
                self.s.slides[i] = l.signum();
                self.s.mu[i] = l.signum() * bound;
                changed = true;
            } else if slide != 0.0 && slide * self.s.slips[i] > 0.0 && !self.unbound(bound) {
                // The bound's force opposes the slip; pushing it the other way, it holds.
                self.s.slides[i] = 0.0;
                changed = true;
            }
        }
        changed
    }

    /// Newton's Jacobian and residual with a sliding row's equation λᵢ = ±bound: its row of
    /// the Jacobian the identity's (less ±μ on the normal's column for a friction row).
    pub(super) fn hold_skidding_rows(&mut self, m: usize) {
        for i in (0..m).filter(|&i| self.s.slides[i] != 0.0) {
            let slide = self.s.slides[i];
            self.s.jac[i * m..(i + 1) * m].fill(0.0);
            self.s.jac[i * m + i] = 1.0;
            let (mu, normals) = self.s.frictions[i];
            for k in i - normals..i {
                if mu > 0.0 && self.s.mu[k] > 0.0 {
                    self.s.jac[i * m + k] = -slide * mu;
                }
            }
            self.s.rhs[i] = self.off_bound(i);
        }
    }

    /// The projection of the velocities with each row's impulse at most its bound (a limit
    /// times `h`, or μ times the normal's impulse): a row whose impulse would pass it slides
    /// at the bound, and the rest are solved again. Its λ (impulse / h) goes into `lambda`,
    /// for [`super::NonholonomicJoint::skids`].
    pub(super) fn project_within_limits(
        &mut self,
        h: f64,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        let m = self.s.rows.len();
        self.s.u.copy_from_slice(self.vel);
        for _ in 0..m + EXTRA_ROUNDS {
            // The bounds on the impulses, by the last round's normal impulses.
            for i in 0..m {
                let bound = self.bound(i, &self.s.impulse);
                self.s.slips[i] = self.s.slides[i] * self.impulse_bound(i, bound, h);
            }
            self.s.col.copy_from_slice(&self.s.slips);
            self.vel.copy_from_slice(&self.s.u);
            self.s.impulse.fill(0.0);
            self.project_with_fixed_rows()?;
            let mut changed = false;
            for i in 0..m {
                let imp = self.s.impulse[i];
                let bound = self.bound(i, &self.s.impulse);
                let bound = self.impulse_bound(i, bound, h);
                if self.s.slides[i] == 0.0 && imp.abs() > bound {
                    self.s.slides[i] = imp.signum();
                    changed = true;
                } else if self.s.slides[i] != 0.0
                    && (self.s.slides[i] * bound - self.s.col[i]).abs() > 1e-12 * bound
                {
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for i in (0..m).filter(|&i| self.bounded(i)) {
            lambda[i] = if h > 0.0 && h.is_finite() {
                self.s.impulse[i] / h
            } else {
                0.0
            };
        }
        Ok(())
    }

    /// Row `i`'s bound on its impulse in a projection over `h`: a friction row's `bound` is one
    /// already (μ times the normals' impulses), a blade's limit is a force, times `h` (none
    /// over an unknown, infinite `h`, but a zero limit stays zero).
    fn impulse_bound(&self, i: usize, bound: f64, h: f64) -> f64 {
        if self.s.frictions[i].0 > 0.0 || bound == 0.0 {
            bound
        } else {
            bound * h
        }
    }

    /// The velocities projected onto the rows with each sliding row's impulse given, in
    /// `slips` (0 at the geometric end, whose kick holds the force); the others are solved
    /// with the given ones taken out.
    pub(super) fn project_with_fixed_rows(&mut self) -> Result<(), GroupFailure> {
        let m = self.s.rows.len();
        let s = &mut *self.s;
        for i in 0..m {
            s.rhs[i] = target_minus(s.rates[i], s.rows[i].apply(self.vel));
        }
        if self.diagonal {
            for i in 0..m {
                let d = s.scales[i] * s.scales[i];
                s.rhs[i] = if s.slides[i] != 0.0 {
                    s.slips[i]
                } else {
                    s.rhs[i] / d
                };
            }
        } else {
            s.g.copy_from_slice(&s.g0[..m * m]);
            for i in (0..m).filter(|&i| s.slides[i] != 0.0) {
                for j in 0..m {
                    if s.slides[j] == 0.0 {
                        s.rhs[j] -= s.g0[j * m + i] * s.slips[i];
                    }
                }
            }
            for i in (0..m).filter(|&i| s.slides[i] != 0.0) {
                for j in 0..m {
                    s.g[i * m + j] = 0.0;
                    s.g[j * m + i] = 0.0;
                }
                s.g[i * m + i] = 1.0;
                s.rhs[i] = s.slips[i];
            }
            let factor =
                dense::factor_spd(&mut s.g, &mut s.scales, m, RANK_TOLERANCE).map_err(|dep| {
                    GroupFailure::Dependent {
                        rows: vec![dep.row],
                        pivot: dep.pivot,
                    }
                })?;
            dense::solve_factored(&s.g, &s.scales, factor, &mut s.rhs, m);
        }
        respond(self.states, &s.rows, &s.rhs, self.vel);
        for (imp, l) in s.impulse.iter_mut().zip(&s.rhs) {
            *imp += l;
        }
        Ok(())
    }
}
