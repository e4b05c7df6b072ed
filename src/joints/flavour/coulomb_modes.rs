//! The compression phase's fallback where its Gauss–Seidel sweeps do not settle (a disk
//! wedged in a corner by friction above 1 at both walls, where the problem has several
//! solutions and the sweeps wander between them; a box's nearly dependent corners on two
//! posts): every contact's mode tried, each a linear system, the least normal impulse kept;
//! beyond a few contacts, the modes the sweeps ended in, solved exactly and mended.

use nalgebra::{DMatrix, DVector};

use super::delassus::Delassus;

/// The most contacts whose modes are tried (4ⁿ systems of 2n unknowns).
const MAX_ENUMERATED: usize = 6;

/// What a contact does in compression.
#[derive(Clone, Copy)]
enum Mode {
    /// No impulse (it parts, or stays apart).
    Apart,
    /// Its point stops: v_n = v_t = 0.
    Stick,
    /// It slips in direction s = ±1: v_n = 0 and P_t = −μ s P_n.
    Slip(f64),
}

impl Mode {
    fn of(code: usize, contact: usize) -> Self {
        match (code >> (2 * contact)) & 3 {
            0 => Self::Apart,
            1 => Self::Stick,
            2 => Self::Slip(1.0),
            _ => Self::Slip(-1.0),
        }
    }
}

impl Delassus {
    /// Phase 1 after `total` by every assignment of modes to the contacts that the joints do
    /// not hold: each gives a linear system in the impulses (least squares, for dependent
    /// rows), kept if it is consistent and obeys Coulomb's law; of those kept, the one with
    /// the least normal impulse. None beyond [`MAX_ENUMERATED`] contacts, or if none obeys.
    pub(super) fn enumerated_compression(&self, total: &[f64]) -> Option<Vec<f64>> {
        let free: Vec<usize> = (0..self.n).filter(|&k| !self.held(2 * k)).collect();
        if free.len() > MAX_ENUMERATED {
            return None;
        }
        let v = self.velocity(total);
        let mut best: Option<(f64, Vec<f64>)> = None;
        let mut modes = vec![Mode::Apart; free.len()];
        for code in 0..1usize << (2 * free.len()) {
            for (i, mode) in modes.iter_mut().enumerate() {
                *mode = Mode::of(code, i);
            }
            let Some(mut p) = self.solve_modes(&free, &modes, &v) else {
                continue;
            };
            self.share_alike(&free, &modes, &mut p);
            let normal: f64 = free.iter().map(|&k| p[2 * k]).sum();
            if best.as_ref().is_none_or(|(b, _)| normal < *b) && self.obeys_coulomb(total, &p) {
                best = Some((normal, p));
            }
        }
        Some(self.onto_cones(best?.1))
    }

    /// Phase 1 after `total` where the sweeps ran out at the impulses `swept` (Gauss–Seidel
    /// converges linearly, slowly on many contacts between packed boxes): the modes they
    /// ended in (apart without a normal impulse, else sticking, or slipping at the cone's
    /// edge) solved exactly, and where that breaks Coulomb's law, the contact furthest
    /// outside its cone set slipping the way its impulse pushes, one that pulls apart, until
    /// the law holds. None if it never does.
    pub(super) fn polished_compression(&self, total: &[f64], swept: &[f64]) -> Option<Vec<f64>> {
        let free: Vec<usize> = (0..self.n).filter(|&k| !self.held(2 * k)).collect();
        let mut modes: Vec<Mode> = (free.iter())
            .map(|&k| {
                let (pn, pt) = (swept[2 * k], swept[2 * k + 1]);
                if pn <= 0.0 {
                    Mode::Apart
                } else if pt != 0.0 && pt.abs() >= self.mu[k] * pn * (1.0 - 1e-9) {
                    Mode::Slip(-pt.signum())
                } else {
                    Mode::Stick
                }
            })
            .collect();
        let v = self.velocity(total);
        for _ in 0..=2 * free.len() {
            let mut p = self.solve_modes(&free, &modes, &v)?;
            self.share_alike(&free, &modes, &mut p);
            if self.obeys_coulomb(total, &p) {
                return Some(self.onto_cones(p));
            }
            let outside = |(i, &k): (usize, &usize)| {
                let excess = p[2 * k + 1].abs() - self.mu[k] * p[2 * k];
                (i, excess)
            };
            let (i, excess) = (free.iter().enumerate())
                .filter(|(i, _)| !matches!(modes[*i], Mode::Apart))
                .map(outside)
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            let (pn, pt) = (p[2 * free[i]], p[2 * free[i] + 1]);
            // A sticking contact outside its cone slips even where its normal impulse came
            // out negative: beside a nearly alike tangential row (two corners on one face,
            // alike to 8e-4 in the full yard's projection, step 345) the stick's tangential
            // impulses are large, opposed and ill-determined (15.1 against normals of 0.02),
            // and so is the normal that pulls; set apart, it closed at 3.1e-2 m/s.
            modes[i] = match modes[i] {
                Mode::Stick if excess > 0.0 => Mode::Slip(-pt.signum()),
                _ if pn < 0.0 => Mode::Apart,
                _ => return None,
            };
        }
        None
    }

    /// Onto the cones exactly, off which the least squares leave round-off.
    pub(super) fn onto_cones(&self, mut p: Vec<f64>) -> Vec<f64> {
        for k in 0..self.n {
            p[2 * k] = p[2 * k].max(0.0);
            let cone = self.mu[k] * p[2 * k];
            p[2 * k + 1] = p[2 * k + 1].clamp(-cone, cone);
        }
        p
    }

    /// The tangential impulses of sticking contacts whose tangential rows are alike (a face's
    /// two corners on a floor) shared in proportion to their normal impulses: their sum, all
    /// the motion sees, is what the least squares fixed; its split is free, and this one lies
    /// in every cone if their sum lies in their sum's.
    fn share_alike(&self, free: &[usize], modes: &[Mode], p: &mut [f64]) {
        let sticks: Vec<usize> = (free.iter().enumerate())
            .filter(|(i, _)| matches!(modes[*i], Mode::Stick))
            .map(|(_, &k)| k)
            .collect();
        let mut done = vec![false; sticks.len()];
        for a in 0..sticks.len() {
            if done[a] {
                continue;
            }
            let alike: Vec<usize> = (a..sticks.len())
                .filter(|&b| self.alike(2 * sticks[a] + 1, 2 * sticks[b] + 1))
                .collect();
            let (tangent, normal) = alike.iter().fold((0.0, 0.0), |(t, n), &b| {
                (t + p[2 * sticks[b] + 1], n + p[2 * sticks[b]])
            });
            for &b in &alike {
                done[b] = true;
                let k = sticks[b];
                p[2 * k + 1] = if normal > 0.0 {
                    tangent * p[2 * k] / normal
                } else {
                    tangent / alike.len() as f64
                };
            }
        }
    }

    /// Whether rows `r` and `s` push the bodies alike through the joints (W Gᵣᵀ = W Gₛᵀ:
    /// D's entries of the two equal, to round-off).
    fn alike(&self, r: usize, s: usize) -> bool {
        let (a, b, c) = (self.at(r, r), self.at(r, s), self.at(s, s));
        (a - b).abs() <= 1e-9 * a && (c - b).abs() <= 1e-9 * c
    }

    /// The impulses of the contacts `free` in `modes` at the velocities `v`: the
    /// least-squares solution of their equations, None if it leaves them unmet beyond
    /// round-off (the modes are inconsistent).
    fn solve_modes(&self, free: &[usize], modes: &[Mode], v: &[f64]) -> Option<Vec<f64>> {
        let m = 2 * free.len();
        let (mut a, mut b) = (DMatrix::<f64>::zeros(m, m), DVector::<f64>::zeros(m));
        for (i, &k) in free.iter().enumerate() {
            let (rn, rt) = (2 * i, 2 * i + 1);
            let velocity_row = |a: &mut DMatrix<f64>, r: usize, row: usize| {
                for (j, &l) in free.iter().enumerate() {
                    a[(r, 2 * j)] = self.at(row, 2 * l);
                    a[(r, 2 * j + 1)] = self.at(row, 2 * l + 1);
                }
            };
            match modes[i] {
                Mode::Apart => (a[(rn, rn)], a[(rt, rt)]) = (1.0, 1.0),
                Mode::Stick => {
                    velocity_row(&mut a, rn, 2 * k);
                    velocity_row(&mut a, rt, 2 * k + 1);
                    (b[rn], b[rt]) = (-v[2 * k], -v[2 * k + 1]);
                }
                Mode::Slip(s) => {
                    velocity_row(&mut a, rn, 2 * k);
                    b[rn] = -v[2 * k];
                    (a[(rt, rn)], a[(rt, rt)]) = (self.mu[k] * s, 1.0);
                }
            }
        }
        let big = a.amax().max(f64::MIN_POSITIVE);
        let x = a.clone().svd(true, true).solve(&b, 1e-12 * big).ok()?;
        let unmet = (&a * &x - &b).amax();
        if unmet > 1e-9 * (b.amax() + big * x.amax()) {
            return None;
        }
        let mut p = vec![0.0; 2 * self.n];
        for (i, &k) in free.iter().enumerate() {
            (p[2 * k], p[2 * k + 1]) = (x[2 * i], x[2 * i + 1]);
        }
        Some(p)
    }
}
