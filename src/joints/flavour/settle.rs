//! The poses projected onto rapier's joints, Φ(q) = 0, in the metric of the masses: the
//! projection integrator's stage for the joints it takes from rapier (the geometric step holds
//! Φ(q₁) = 0 in its own equations).

use super::RANK_TOLERANCE;
use super::group::{GroupFailure, GroupSolver, SubsetScratch, gram, respond};
use super::snapshot::{JointSlots, Row, Vel};
use crate::joints::dense;

/// The largest |Φ| (m for a linear axis, rad for an angle) the projection leaves, near the
/// origin; far from it, Φ is only known to the round-off of the positions, and the tolerance
/// grows to 8 ε times the group's largest coordinate (4.4e-12 m at 2.5 km in f64), ε the
/// round-off of the poses the bodies hold.
pub const POSITION_TOLERANCE: f64 = 1e-12;

/// Units of round-off of the group's largest coordinate that Φ cannot get below.
const ROUND_OFF_ULPS: f64 = 8.0;

/// Newton iterations allowed for the projection (1–3 are used).
const MAX_ITERATIONS: usize = 12;

impl GroupSolver<'_> {
    /// Moves the scratch poses onto Φ = 0 by Newton's method on Δq = M⁻¹Gᵀν,
    /// G M⁻¹ Gᵀ ν = −Φ (the least move in the kinetic metric, to first order); records in
    /// the scratch whether anything moved. The poses must be prepared; `ulp` is the unit
    /// round-off of the poses the bodies hold, which sets the tolerance far from the origin.
    pub(super) fn settle_positions(
        &mut self,
        joints: &[JointSlots],
        ulp: f64,
    ) -> Result<(), GroupFailure> {
        self.s.settled = false;
        if self.diagonal {
            // Knife edges on bodies of their own: no rapier joint among them.
            return Ok(());
        }
        let mut b = std::mem::take(&mut self.s.subset);
        b.picked.clear();
        // A held contact's friction row has no position to settle.
        let positional = |i: usize| joints[i].locked().is_some() && joints[i].friction().is_none();
        b.picked
            .extend((0..joints.len()).filter(|&i| positional(i)));
        let result = if b.picked.is_empty() {
            Ok(())
        } else {
            self.settle_with(joints, &mut b, ulp)
        };
        self.s.subset = b;
        result
    }

    /// [`Self::settle_positions`]' Newton iterations, with its buffers `b`.
    fn settle_with(
        &mut self,
        joints: &[JointSlots],
        b: &mut SubsetScratch,
        ulp: f64,
    ) -> Result<(), GroupFailure> {
        let m = b.picked.len();
        b.rows.resize(m, Row::default());
        b.g.resize(m * m, 0.0);
        b.scales.resize(m, 0.0);
        b.phi.resize(m, 0.0);
        b.moves.resize(self.states.len(), Vel::default());
        let reach = (self.s.poses.iter()).fold(0.0f64, |a, p| a.max(p.com.amax()));
        let tolerance = POSITION_TOLERANCE.max(ROUND_OFF_ULPS * ulp * reach);
        let mut largest = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            for (k, &i) in b.picked.iter().enumerate() {
                b.phi[k] = -joints[i]
                    .position_error(self.states, &self.s.poses)
                    .unwrap_or(0.0);
            }
            largest = b.phi.iter().fold(0.0f64, |a, p| a.max(p.abs()));
            if !largest.is_finite() {
                return Err(GroupFailure::NonFinite { slot: 0 });
            }
            if largest <= tolerance {
                return Ok(());
            }
            for (k, &i) in b.picked.iter().enumerate() {
                b.rows[k] = joints[i].row(self.states, &self.s.poses, self.vel);
            }
            gram(self.states, &b.rows, &b.rows, &mut b.g);
            let factor =
                dense::factor_spd(&mut b.g, &mut b.scales, m, RANK_TOLERANCE).map_err(|d| {
                    GroupFailure::Dependent {
                        rows: vec![b.picked[d.row]],
                        pivot: d.pivot,
                    }
                })?;
            dense::solve_factored(&b.g, &b.scales, factor, &mut b.phi, m);
            b.moves.fill(Vel::default());
            respond(self.states, &b.rows, &b.phi, &mut b.moves);
            for (p, d) in self.s.poses.iter_mut().zip(&b.moves) {
                *p = p.drifted(*d, 1.0);
            }
            self.s.settled = true;
        }
        Err(GroupFailure::NotConverged { residual: largest })
    }
}
