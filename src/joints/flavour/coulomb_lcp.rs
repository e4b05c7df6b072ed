//! The compression phase's last fallback: Coulomb's law at the contacts as a linear
//! complementarity problem (Stewart & Trinkle 1996; Anitescu & Potra 1997), solved by Lemke's
//! pivoting. It is taken where the modes' mending of `coulomb_modes.rs` finds none: packed
//! boxes whose tangential rows are nearly alike, where an exact stick of both takes large,
//! opposed impulses outside the cones and the mending sets the wrong contact slipping.
//!
//! Contact k's unknowns are its normal impulse p_n, the two halves β⁺, β⁻ ≥ 0 of its
//! tangential one (p_t = β⁺ − β⁻) and its slip speed λ; with v = v⁰ + D P,
//!
//! - v_n ≥ 0 ⊥ p_n ≥ 0 (it parts, or stops along the normal);
//! - λ + v_t ≥ 0 ⊥ β⁺ ≥ 0 and λ − v_t ≥ 0 ⊥ β⁻ ≥ 0 (a tangential impulse opposes the slip);
//! - μ p_n − β⁺ − β⁻ ≥ 0 ⊥ λ ≥ 0 (it slips only at the cone's edge).
//!
//! In 2D the cone |p_t| ≤ μ p_n is exactly these two faces. The problem's matrix is
//! copositive-plus (D is positive semidefinite), for which Lemke's method ends in a solution.
//!
//! Written here, not taken from a crate: the one Rust crate of Lemke's method (`lcp-solver`)
//! is AGPL-3.0, which this MIT or Apache-2.0 plugin's users could not take. It allocates, as
//! the impact law's other fallbacks do; it runs only where they find no answer.

use nalgebra::DMatrix;

use super::delassus::Delassus;

/// Lemke's pivots allowed per unknown: it makes about one (measured over the full yard's
/// projection, 234 solves: at most 35 pivots for 32 unknowns); the cap only ends a cycle
/// that round-off could start.
const PIVOTS_PER_UNKNOWN: usize = 50;

/// An entering column's entry below this fraction of the column's largest is taken as 0
/// (round-off of the eliminations), never pivoted on.
const PIVOT_TOLERANCE: f64 = 1e-12;

impl Delassus {
    /// Phase 1 after `total` as the complementarity problem of the module's doc, over the
    /// contacts the joints do not hold; None if Lemke's method finds no solution or its
    /// answer does not obey Coulomb's law to round-off ([`Delassus::obeys_coulomb`]).
    pub(super) fn complementary_compression(&self, total: &[f64]) -> Option<Vec<f64>> {
        let free: Vec<usize> = (0..self.n).filter(|&k| !self.held(2 * k)).collect();
        let (m, q) = self.complementarity(&free, &self.velocity(total));
        let z = lemke(&m, &q)?;
        let f = free.len();
        let mut p = vec![0.0; 2 * self.n];
        for (i, &k) in free.iter().enumerate() {
            (p[2 * k], p[2 * k + 1]) = (z[i], z[f + i] - z[2 * f + i]);
        }
        let p = self.onto_cones(p);
        self.obeys_coulomb(total, &p).then_some(p)
    }

    /// The problem w = M z + q ≥ 0 ⊥ z ≥ 0 of the contacts `free` at the velocities `v`, the
    /// unknowns z = (p_n, β⁺, β⁻, λ), each block one entry per contact.
    fn complementarity(&self, free: &[usize], v: &[f64]) -> (DMatrix<f64>, Vec<f64>) {
        let f = free.len();
        let mut m = DMatrix::<f64>::zeros(4 * f, 4 * f);
        let mut q = vec![0.0; 4 * f];
        for (i, &k) in free.iter().enumerate() {
            let (n, t) = (2 * k, 2 * k + 1);
            for (j, &l) in free.iter().enumerate() {
                let (dnn, dnt) = (self.at(n, 2 * l), self.at(n, 2 * l + 1));
                let (dtn, dtt) = (self.at(t, 2 * l), self.at(t, 2 * l + 1));
                (m[(i, j)], m[(i, f + j)], m[(i, 2 * f + j)]) = (dnn, dnt, -dnt);
                (m[(f + i, j)], m[(f + i, f + j)], m[(f + i, 2 * f + j)]) = (dtn, dtt, -dtt);
                (m[(2 * f + i, j)], m[(2 * f + i, f + j)]) = (-dtn, -dtt);
                m[(2 * f + i, 2 * f + j)] = dtt;
            }
            (m[(f + i, 3 * f + i)], m[(2 * f + i, 3 * f + i)]) = (1.0, 1.0);
            m[(3 * f + i, i)] = self.mu[k];
            (m[(3 * f + i, f + i)], m[(3 * f + i, 2 * f + i)]) = (-1.0, -1.0);
            (q[i], q[f + i], q[2 * f + i]) = (v[n], v[t], -v[t]);
        }
        (m, q)
    }
}

/// Lemke's complementary pivoting for w = M z + q ≥ 0 ⊥ z ≥ 0, with the covering vector of
/// ones: z, or None where it ends on a ray (no solution found) or runs out of pivots.
fn lemke(m: &DMatrix<f64>, q: &[f64]) -> Option<Vec<f64>> {
    let n = q.len();
    let Some(start) = (0..n).min_by(|&a, &b| q[a].total_cmp(&q[b])) else {
        return Some(Vec::new());
    };
    if q[start] >= 0.0 {
        return Some(vec![0.0; n]);
    }
    // The tableau I w − M z − z₀ 1 = q: columns w (0..n), z (n..2n), z₀ (2n), q (2n + 1).
    let artificial = 2 * n;
    let mut t = DMatrix::<f64>::zeros(n, 2 * n + 2);
    for r in 0..n {
        t[(r, r)] = 1.0;
        for c in 0..n {
            t[(r, n + c)] = -m[(r, c)];
        }
        (t[(r, artificial)], t[(r, 2 * n + 1)]) = (-1.0, q[r]);
    }
    let mut basis: Vec<usize> = (0..n).collect();
    let mut leaving = basis[start];
    pivot(&mut t, start, artificial);
    basis[start] = artificial;
    for _ in 0..PIVOTS_PER_UNKNOWN * n {
        let entering = if leaving < n {
            leaving + n
        } else {
            leaving - n
        };
        let r = ratio_test(&t, &basis, entering, artificial)?;
        leaving = basis[r];
        pivot(&mut t, r, entering);
        basis[r] = entering;
        if leaving == artificial {
            let mut z = vec![0.0; n];
            for (r, &b) in basis.iter().enumerate() {
                if (n..2 * n).contains(&b) {
                    z[b - n] = t[(r, 2 * n + 1)].max(0.0);
                }
            }
            return Some(z);
        }
    }
    None
}

/// The row that leaves as `entering` enters: the least ratio of the right-hand side to the
/// column's positive entries; the artificial variable among ties (it ends the method), else
/// the ties broken lexicographically by the rows of the basis' inverse (the w columns) over
/// the same entry, which keeps a degenerate problem (contacts at rest with no impulse, rows
/// dependent) from cycling or ending on a false ray. None on a ray.
fn ratio_test(
    t: &DMatrix<f64>,
    basis: &[usize],
    entering: usize,
    artificial: usize,
) -> Option<usize> {
    let (n, rhs) = (t.nrows(), t.ncols() - 1);
    let column = t.column(entering);
    let floor = PIVOT_TOLERANCE * column.amax();
    let mut ties: Vec<usize> = (0..n).filter(|&r| column[r] > floor).collect();
    for key in std::iter::once(rhs).chain(0..n) {
        let ratio = |r: usize| t[(r, key)] / column[r];
        let least = ties.iter().map(|&r| ratio(r)).fold(f64::INFINITY, f64::min);
        let size = ties.iter().map(|&r| ratio(r).abs()).fold(0.0, f64::max);
        ties.retain(|&r| ratio(r) <= least + PIVOT_TOLERANCE * size);
        if key == rhs
            && let Some(&r) = ties.iter().find(|&&r| basis[r] == artificial)
        {
            return Some(r);
        }
        if ties.len() <= 1 {
            break;
        }
    }
    ties.first().copied()
}

/// Gauss–Jordan pivot of the tableau `t` on row `r`, column `c`.
fn pivot(t: &mut DMatrix<f64>, r: usize, c: usize) {
    let scale = t[(r, c)];
    t.row_mut(r).iter_mut().for_each(|x| *x /= scale);
    for i in 0..t.nrows() {
        let factor = t[(i, c)];
        if i != r && factor != 0.0 {
            for j in 0..t.ncols() {
                t[(i, j)] -= factor * t[(r, j)];
            }
        }
    }
}
