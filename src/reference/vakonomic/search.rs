//! The least-squares search over λ(0).

use nalgebra::{DMatrix, DVector, Vector2};

use crate::fork::{Forces, Masses, PaperCoords};

use super::{Chart, Positions, vakonomic_positions};

/// The result of the search over λ(0).
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// The box searched: each component of λ(0) in [lo, hi].
    pub interval: (f64, f64),
    /// The best λ(0) found.
    pub lambda0: Vector2<f64>,
    /// sqrt(mean over the sample times of |Δr1|² + |Δr2|²) at the best λ(0): the
    /// least-squares residual (m).
    pub residual: f64,
    /// Max over the sample times of max(|Δr1|, |Δr2|) at the best λ(0).
    pub max_distance: f64,
    /// Vakonomic integrations made.
    pub evaluations: usize,
}

/// A small least-squares search over λ(0) ∈ [lo, hi]²: does some λ(0) make the vakonomic motion
/// (first chart) coincide with the given motion `reference` (positions r1, r2 at `times`)?
/// A `grid` × `grid` grid, then Levenberg–Marquardt from the three best points (forward
/// differences of the integrated motion, step 1e-6), each iterate kept in the box. A λ(0)
/// whose motion stops early (the masses meet) counts as no fit.
#[allow(clippy::too_many_arguments)]
pub fn search_lambda0(
    masses: Masses,
    forces: Forces,
    initial: &PaperCoords,
    times: &[f64],
    reference: &[Positions],
    (lo, hi): (f64, f64),
    grid: usize,
    tolerance: f64,
) -> Search {
    let mut fit = Fit {
        masses,
        forces,
        initial,
        times,
        reference,
        tolerance,
        box_: (lo, hi),
        evaluations: 0,
    };
    let starts = fit.grid_starts(grid);
    let mut best: Option<(f64, Vector2<f64>, DVector<f64>)> = None;
    for &(_, start) in starts.iter().take(3) {
        let Some((l, r)) = fit.levenberg_marquardt(start) else {
            continue;
        };
        if best.as_ref().is_none_or(|b| r.norm_squared() < b.0) {
            best = Some((r.norm_squared(), l, r));
        }
    }
    fit.result(best)
}

/// The search's problem: the motion to match, and the integrations made so far.
struct Fit<'a> {
    masses: Masses,
    forces: Forces,
    initial: &'a PaperCoords,
    times: &'a [f64],
    reference: &'a [Positions],
    tolerance: f64,
    /// Each component of λ(0) in [lo, hi].
    box_: (f64, f64),
    evaluations: usize,
}

impl Fit<'_> {
    /// The differences (Δr1, Δr2) at every sample time between the vakonomic motion from `l`
    /// and the reference; None if the motion stops early or is not finite.
    fn residuals(&mut self, l: Vector2<f64>) -> Option<DVector<f64>> {
        self.evaluations += 1;
        let (masses, forces, times) = (self.masses, self.forces, self.times);
        let p = vakonomic_positions(
            Chart::XiPhiR2,
            masses,
            forces,
            self.initial,
            l,
            times,
            self.tolerance,
        )
        .ok()?;
        let mut r = DVector::zeros(4 * times.len());
        for (k, ((a1, a2), (b1, b2))) in p.iter().zip(self.reference).enumerate() {
            let d1 = a1 - b1;
            let d2 = a2 - b2;
            r.rows_mut(4 * k, 4)
                .copy_from_slice(&[d1.x, d1.y, d2.x, d2.y]);
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    /// The points of a `grid` × `grid` grid on the box whose motion runs, best first, with
    /// their sums of squares.
    fn grid_starts(&mut self, grid: usize) -> Vec<(f64, Vector2<f64>)> {
        let (lo, hi) = self.box_;
        let n = grid.max(2);
        let mut starts: Vec<(f64, Vector2<f64>)> = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let at = |k: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
                let l = Vector2::new(at(i), at(j));
                if let Some(r) = self.residuals(l) {
                    starts.push((r.norm_squared(), l));
                }
            }
        }
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        starts
    }

    /// Levenberg–Marquardt from `start`, at most 40 iterations, until a step no longer moves
    /// λ(0); the last λ(0) and its residuals. None if the start's motion does not run.
    fn levenberg_marquardt(&mut self, start: Vector2<f64>) -> Option<(Vector2<f64>, DVector<f64>)> {
        let mut r = self.residuals(start)?;
        let mut l = start;
        let mut mu = 1e-3;
        for _ in 0..40 {
            let Some(jac) = self.jacobian(l, &r) else {
                break;
            };
            if !self.damped_step(&jac, &mut l, &mut r, &mut mu) {
                break;
            }
        }
        Some((l, r))
    }

    /// Forward differences of the residuals at `l` (step 1e-6, inward at the box's upper
    /// edge); None if a displaced motion does not run.
    fn jacobian(&mut self, l: Vector2<f64>, r: &DVector<f64>) -> Option<DMatrix<f64>> {
        let h = 1e-6;
        let mut jac = DMatrix::<f64>::zeros(r.len(), 2);
        let mut ok = true;
        for c in 0..2 {
            let mut lp = l;
            // Step inward at the upper edge of the box.
            let step = if lp[c] + h > self.box_.1 { -h } else { h };
            lp[c] += step;
            match self.residuals(lp) {
                Some(rp) => jac.set_column(c, &((rp - r) / step)),
                None => ok = false,
            }
        }
        ok.then_some(jac)
    }

    /// One damped Gauss–Newton step, raising the damping `mu` up to 12 times until the sum of
    /// squares falls; true if λ(0) moved.
    fn damped_step(
        &mut self,
        jac: &DMatrix<f64>,
        l: &mut Vector2<f64>,
        r: &mut DVector<f64>,
        mu: &mut f64,
    ) -> bool {
        let (lo, hi) = self.box_;
        let jt = jac.transpose();
        let g = &jt * &*r;
        let jtj = &jt * jac;
        for _ in 0..12 {
            let mut damped = jtj.clone();
            for d in 0..2 {
                damped[(d, d)] += *mu * jtj[(d, d)].max(1e-300);
            }
            let Some(dx) = damped.lu().solve(&(-&g)) else {
                *mu *= 10.0;
                continue;
            };
            let cand = (*l + Vector2::new(dx[0], dx[1])).map(|v| v.clamp(lo, hi));
            match self.residuals(cand) {
                Some(rc) if rc.norm_squared() < r.norm_squared() => {
                    let moved = (cand - *l).norm();
                    *l = cand;
                    *r = rc;
                    *mu = (*mu / 10.0).max(1e-12);
                    return moved > 1e-13 * (1.0 + l.norm());
                }
                _ => *mu *= 10.0,
            }
        }
        false
    }

    /// The search's result from the best (sum of squares, λ(0), residuals), if any.
    fn result(&self, best: Option<(f64, Vector2<f64>, DVector<f64>)>) -> Search {
        let (lo, hi) = self.box_;
        let (times, evaluations) = (self.times, self.evaluations);
        let k = times.len().max(1) as f64;
        match best {
            Some((ss, l, r)) => Search {
                interval: (lo, hi),
                lambda0: l,
                residual: (ss / k).sqrt(),
                max_distance: (0..times.len())
                    .map(|i| {
                        let d1 = (r[4 * i].powi(2) + r[4 * i + 1].powi(2)).sqrt();
                        let d2 = (r[4 * i + 2].powi(2) + r[4 * i + 3].powi(2)).sqrt();
                        d1.max(d2)
                    })
                    .fold(0.0, f64::max),
                evaluations,
            },
            None => Search {
                interval: (lo, hi),
                lambda0: Vector2::new(f64::NAN, f64::NAN),
                residual: f64::INFINITY,
                max_distance: f64::INFINITY,
                evaluations,
            },
        }
    }
}
