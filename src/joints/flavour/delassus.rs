//! The touching contacts' Delassus system through the joints, and its two Coulomb problems:
//! compression and restitution, each by projected Gauss–Seidel over the contacts with an exact
//! solve per contact (the frictional impact law of `friction.rs`; the compression's fallbacks
//! in `coulomb_modes.rs` and `coulomb_lcp.rs`).

use super::RANK_TOLERANCE;
use super::group::GroupFailure;

/// Rounds of the law (compression, then restitution) before a last, plastic one: a round is
/// needed again only where restitution pushed a contact in, and each round dissipates.
const MAX_ROUNDS: usize = 8;

/// Gauss–Seidel sweeps allowed per phase.
const MAX_SWEEPS: usize = 1_000;

/// The largest change of a contact velocity over a sweep, relative to the size of its terms,
/// at which a phase has converged: round-off.
const SWEEP_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// A last sweep's relative change of the contact velocities at which sweeps that ran out are
/// taken as settled: Gauss–Seidel converges linearly, and on a nearly singular set of contacts
/// (a box squeezed between two others) it can stall a little above the round-off.
const STALLED_SETTLES: f64 = 1e-10;

/// The touching contacts' Delassus system through the joints. Contact k has the normal row
/// 2k and the tangential row 2k + 1 (t = perp(n)); with W = M⁻¹ − M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹AM⁻¹,
/// D = G W Gᵀ, and the contacts' velocities are v = v⁰ + D P for impulses P, v⁰ = G u⁰ with
/// u⁰ the velocities projected onto the joints.
pub(super) struct Delassus {
    pub n: usize,
    pub d: Vec<f64>,
    /// G M⁻¹ Gᵀ's diagonal: what a row's D would be without the joints.
    pub free_diagonal: Vec<f64>,
    pub v0: Vec<f64>,
    pub mu: Vec<f64>,
    pub e: Vec<f64>,
    /// The first contact's body, which a failure names.
    pub slot: usize,
    /// The largest 1/sin² of the angle between a contact's two rows (in W's metric): how much
    /// its stick solve amplifies round-off.
    pub amplification: f64,
}

/// A contact's impulse over a phase could not be found: the block has no consistent stick or
/// slip (`None`), or the sweeps' last relative change.
pub(super) type Unsolved = Option<f64>;

impl Delassus {
    pub(super) fn failure(&self, unsolved: Unsolved) -> GroupFailure {
        GroupFailure::FrictionUnsolved {
            slot: self.slot,
            residual: unsolved.unwrap_or(f64::INFINITY),
        }
    }

    pub(super) fn at(&self, r: usize, c: usize) -> f64 {
        self.d[r * 2 * self.n + c]
    }

    /// v = v⁰ + D P.
    pub(super) fn velocity(&self, p: &[f64]) -> Vec<f64> {
        let m = 2 * self.n;
        (0..m)
            .map(|r| self.v0[r] + (0..m).map(|c| self.at(r, c) * p[c]).sum::<f64>())
            .collect()
    }

    /// Adds D's columns 2k, 2k + 1 times `delta` to `v`.
    fn shift(&self, v: &mut [f64], k: usize, delta: (f64, f64)) {
        if delta == (0.0, 0.0) {
            return;
        }
        for (r, v) in v.iter_mut().enumerate() {
            *v += self.at(r, 2 * k) * delta.0 + self.at(r, 2 * k + 1) * delta.1;
        }
    }

    /// 1/sin² of the angle between contact k's rows, a c / (a c − b²), where its stick solve
    /// divides by it (1 where it does not).
    pub(super) fn conditioning(&self, k: usize) -> f64 {
        let (i, j) = (2 * k, 2 * k + 1);
        let (a, b, c) = (self.at(i, i), self.at(i, j), self.at(j, j));
        let det = a * c - b * b;
        if self.held(i) || self.held(j) || det <= RANK_TOLERANCE * a * c {
            return 1.0;
        }
        a * c / det
    }

    /// Whether the joints hold row `r` already (its D is round-off of its free value).
    pub(super) fn held(&self, r: usize) -> bool {
        self.at(r, r) <= RANK_TOLERANCE * self.free_diagonal[r]
    }

    /// Contact k's compression impulse for its free velocity `w` (the others' impulses in it):
    /// none if it opens; else sticking, D p = −w, if that lies in the cone |p_t| ≤ μ p_n; else
    /// slipping in the direction s of its tangential velocity, p = p_n (1, −μ s) with v_n = 0.
    fn compress(&self, k: usize, w: (f64, f64)) -> Option<(f64, f64)> {
        let (i, j) = (2 * k, 2 * k + 1);
        let (wn, wt) = w;
        if wn >= 0.0 || self.held(i) {
            return Some((0.0, 0.0));
        }
        let (a, b, c, mu) = (self.at(i, i), self.at(i, j), self.at(j, j), self.mu[k]);
        let det = a * c - b * b;
        if self.held(j) || det <= RANK_TOLERANCE * a * c {
            // The point can move along one line only (or not along the tangent): w lies on
            // it, so the normal impulse that stops it along the normal stops it (stick).
            return Some((-wn / a, 0.0));
        }
        let stick = ((b * wt - c * wn) / det, (b * wn - a * wt) / det);
        if stick.0 >= 0.0 && stick.1.abs() <= mu * stick.0 {
            return Some(stick);
        }
        let first = if stick.1 > 0.0 { -1.0 } else { 1.0 };
        [first, -first].into_iter().find_map(|s| {
            let denominator = a - mu * s * b;
            if denominator <= 0.0 {
                return None;
            }
            let pn = -wn / denominator;
            let pt = -mu * s * pn;
            let vt = wt + b * pn + c * pt;
            // Consistent up to round-off of its terms: a slip that ends at rest is both ways.
            let size = wt.abs() + (b * pn).abs() + (c * pt).abs();
            (s * vt >= -1e-12 * size).then_some((pn, pt))
        })
    }

    /// Contact k's tangential impulse in restitution, its normal one fixed: the minimiser of
    /// the kinetic energy over |p_t| ≤ `bound` (stick, or slip against its tangential velocity),
    /// for the free tangential velocity `wt`.
    fn restore(&self, k: usize, wt: f64, bound: f64) -> f64 {
        let j = 2 * k + 1;
        if self.held(j) {
            return 0.0;
        }
        let bound = bound.max(0.0);
        (-wt / self.at(j, j)).clamp(-bound, bound)
    }

    /// Phase 1 from the impulses `total` so far: the compression impulses P, with v_n ≥ 0 ⊥
    /// P_n ≥ 0 and Coulomb's law at every contact, by projected Gauss–Seidel; where the sweeps
    /// do not settle, by trying every contact's mode or mending the modes the sweeps ended in
    /// (see `coulomb_modes.rs`), and where neither obeys the law, by Lemke's pivoting on the
    /// complementarity problem (`coulomb_lcp.rs`).
    fn compression(&self, total: &[f64]) -> Result<Vec<f64>, Unsolved> {
        let mut v = self.velocity(total);
        let mut p = vec![0.0; 2 * self.n];
        let swept = self.sweep(total, &mut p, &mut v, |k, p, v| {
            let (i, j) = (2 * k, 2 * k + 1);
            let w = (
                v[i] - self.at(i, i) * p[i] - self.at(i, j) * p[j],
                v[j] - self.at(j, i) * p[i] - self.at(j, j) * p[j],
            );
            self.compress(k, w)
        });
        match swept {
            Ok(()) => Ok(p),
            Err(unsolved) => (self.enumerated_compression(total))
                .or_else(|| self.polished_compression(total, &p))
                .or_else(|| self.complementary_compression(total))
                .ok_or(unsolved),
        }
    }

    /// Whether compression impulses `p` after `total` keep every contact out (v_n ≥ 0, and
    /// P_n = 0 where it parts) within Coulomb's cone, sticking or slipping against its slip,
    /// to 1e-9 of the velocities' terms (the round-off of a least-squares solution of nearly
    /// dependent rows).
    pub(super) fn obeys_coulomb(&self, total: &[f64], p: &[f64]) -> bool {
        let all: Vec<f64> = total.iter().zip(p).map(|(a, b)| a + b).collect();
        let v = self.velocity(&all);
        let tol = 1e-9 * self.terms(total, p);
        let impulse = tol
            / (0..2 * self.n)
                .map(|r| self.at(r, r))
                .fold(f64::MIN_POSITIVE, f64::max);
        (0..self.n).all(|k| {
            let (vn, vt, pn, pt) = (v[2 * k], v[2 * k + 1], p[2 * k], p[2 * k + 1]);
            let cone = self.mu[k] * pn;
            let slipping = pt.abs() >= cone - impulse;
            vn >= -tol
                && pn >= -impulse
                && (pn <= impulse || vn <= tol)
                && pt.abs() <= cone + impulse
                && (vt.abs() <= tol || (slipping && pt * vt <= impulse * vt.abs()))
        })
    }

    /// Phase 2 after `total` (compression included): the normal impulses `normal` fixed, the
    /// tangential ones by Coulomb's law from the velocities they leave.
    fn restitution(&self, total: &[f64], normal: &[f64]) -> Result<Vec<f64>, Unsolved> {
        let mut p = vec![0.0; 2 * self.n];
        for (k, &pn) in normal.iter().enumerate() {
            p[2 * k] = pn;
        }
        let with_normal: Vec<f64> = total.iter().zip(&p).map(|(a, b)| a + b).collect();
        let mut v = self.velocity(&with_normal);
        p.iter_mut().for_each(|x| *x = 0.0);
        self.sweep(&with_normal, &mut p, &mut v, |k, p, v| {
            let j = 2 * k + 1;
            let wt = v[j] - self.at(j, j) * p[j];
            Some((0.0, self.restore(k, wt, self.mu[k] * normal[k])))
        })?;
        for (k, &pn) in normal.iter().enumerate() {
            p[2 * k] = pn;
        }
        Ok(p)
    }

    /// Gauss–Seidel from the impulses `base` before the phase: `block` gives contact k's
    /// impulse `p` from the current ones and velocities `v`, sweep after sweep, until a sweep
    /// moves no contact velocity beyond the round-off of its terms, v⁰ + D (base + p), or
    /// beyond that round-off amplified by the worst contact's conditioning once the moves no
    /// longer shrink (a nearly singular contact's solve jitters there). The velocities, not
    /// the impulses: where rows are (nearly) dependent (a box flat on a floor) the impulses
    /// may shift between them at no change of the motion.
    fn sweep(
        &self,
        base: &[f64],
        p: &mut [f64],
        v: &mut [f64],
        block: impl Fn(usize, &[f64], &[f64]) -> Option<(f64, f64)>,
    ) -> Result<(), Unsolved> {
        let (mut change, mut last) = (0.0f64, f64::INFINITY);
        let mut start = v.to_vec();
        for _ in 0..MAX_SWEEPS {
            for k in 0..self.n {
                let new = block(k, p, v).ok_or(None)?;
                let delta = (new.0 - p[2 * k], new.1 - p[2 * k + 1]);
                self.shift(v, k, delta);
                (p[2 * k], p[2 * k + 1]) = new;
            }
            let moved = (v.iter().zip(&start)).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            let floor = SWEEP_TOLERANCE * self.terms(base, p);
            if moved <= floor || (moved >= last && moved <= floor * self.amplification) {
                return Ok(());
            }
            (change, last) = (moved / floor * SWEEP_TOLERANCE, moved);
            start.copy_from_slice(v);
        }
        if change <= STALLED_SETTLES {
            // Linear convergence stalled this close: the velocities are the law's to far
            // below anything a step's motion shows.
            return Ok(());
        }
        Err(Some(change))
    }

    /// The size of the velocities' terms, max over rows of |v⁰| + Σ |D| |base + p|: what their
    /// round-off is relative to.
    pub(super) fn terms(&self, base: &[f64], p: &[f64]) -> f64 {
        let m = 2 * self.n;
        let row = |r: usize| {
            let sum: f64 = (0..m)
                .map(|c| (self.at(r, c) * (base[c] + p[c])).abs())
                .sum();
            self.v0[r].abs() + sum
        };
        (0..m).map(row).fold(0.0, f64::max)
    }

    /// The law's impulses: rounds of compression and restitution (normal impulses e P_c,n,
    /// contact by contact) until no contact closes faster than `closing`, the last of
    /// [`MAX_ROUNDS`] + 1 plastic.
    pub(super) fn rounds(&self, closing: f64) -> Result<Vec<f64>, Unsolved> {
        let mut total = vec![0.0; 2 * self.n];
        for round in 0..=MAX_ROUNDS {
            let compressed = self.compression(&total)?;
            add(&mut total, &compressed);
            if round < MAX_ROUNDS {
                let normal: Vec<f64> = (0..self.n).map(|k| self.e[k] * compressed[2 * k]).collect();
                let restored = self.restitution(&total, &normal)?;
                add(&mut total, &restored);
            }
            if !self.closing(&self.velocity(&total), closing) {
                break;
            }
        }
        Ok(total)
    }

    /// Whether a contact still closes at `v` (one the joints hold never does).
    fn closing(&self, v: &[f64], closing: f64) -> bool {
        (0..self.n).any(|k| !self.held(2 * k) && v[2 * k] < -closing)
    }

    /// The kinetic energy that impulses `p` add to the velocities `v` = G u (u on the joints):
    /// v · p + ½ pᵀ D p.
    pub(super) fn energy_of(&self, v: &[f64], p: &[f64]) -> f64 {
        let dp = self.velocity(p);
        (0..2 * self.n)
            .map(|r| p[r] * (v[r] + 0.5 * (dp[r] - self.v0[r])))
            .sum()
    }
}

/// `total` += `p`.
pub(super) fn add(total: &mut [f64], p: &[f64]) {
    for (t, x) in total.iter_mut().zip(p) {
        *t += x;
    }
}
