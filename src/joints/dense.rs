//! Small dense solves on caller-owned buffers, in f64 whatever the engine's precision.
//!
//! nalgebra's decompositions take their matrix by value, so a solve per step would allocate a
//! matrix per step; these work in place on row-major slices that the joint set keeps between
//! steps. The groups they serve have a handful of rows, where these loops are the whole cost.

/// A row that is (nearly) a combination of earlier rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dependent {
    /// Index of the dependent row within the system.
    pub row: usize,
    /// Its pivot in the unit-diagonal factorisation: the squared sine of the angle between the
    /// row and the span of the rows before it (in the metric of the inverse masses).
    pub pivot: f64,
}

/// How [`factor_spd`] left the matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Factor {
    /// Diagonal (rows on different bodies): nothing was factored, and the matrix keeps its
    /// diagonal, which the solve divides by (the scales hold its roots).
    #[default]
    Diagonal,
    /// Two coupled rows, well apart (a pivot of at least [`PAIR_PIVOT`]): nothing was
    /// factored, the matrix is kept as it was, and the solve is its inverse's (one division by
    /// the determinant, where the factor's roots and divisions wait on each other). The rows
    /// were tested as the factor tests them ([`pair_factor`]).
    Pair,
    /// The lower Cholesky factor of the unit-diagonal matrix, with the scales.
    Cholesky,
}

/// Factors a symmetric positive definite `g` (n × n, row-major) in place for
/// [`solve_factored`], refusing (nearly) dependent rows. `g` is scaled to unit diagonal first,
/// so the test does not depend on the rows' units (a unit normal or a velocity); a pivot at
/// most `tolerance` names the row. The scales go to `scales` (length ≥ n). A diagonal `g`
/// (rows that share no body) needs no factor: its rows are independent.
pub fn factor_spd(
    g: &mut [f64],
    scales: &mut [f64],
    n: usize,
    tolerance: f64,
) -> Result<Factor, Dependent> {
    // The commonest sizes with their loops unrolled (the same arithmetic, the same bits): a
    // fork's two rows, a vehicle's knife edges with a hitch's two or three axes.
    match n {
        1 => factor_spd_of(g, scales, 1, tolerance),
        2 => factor_spd_of(g, scales, 2, tolerance),
        3 => factor_spd_of(g, scales, 3, tolerance),
        4 => factor_spd_of(g, scales, 4, tolerance),
        _ => factor_spd_of(g, scales, n, tolerance),
    }
}

#[inline(always)]
fn factor_spd_of(
    g: &mut [f64],
    scales: &mut [f64],
    n: usize,
    tolerance: f64,
) -> Result<Factor, Dependent> {
    let (g, scales) = (&mut g[..n * n], &mut scales[..n]);
    let mut diagonal = true;
    for i in 0..n {
        let d = g[i * n + i];
        if !(d > 0.0 && d.is_finite()) {
            return Err(Dependent { row: i, pivot: 0.0 });
        }
        scales[i] = d.sqrt();
        diagonal &= (0..n).all(|j| j == i || g[i * n + j] == 0.0);
    }
    if diagonal {
        return Ok(Factor::Diagonal);
    }
    if n == 2 {
        match pair_factor(g, scales, tolerance) {
            Ok(l) if l[2] * l[2] >= PAIR_PIVOT && pair_invertible(g) => {
                return Ok(Factor::Pair);
            }
            _ => {}
        }
    }
    // Nearly dependent or dependent rows, or a determinant out of the normal range: the
    // factor, which also leaves what `dependency` reads.
    for i in 0..n {
        for j in 0..n {
            g[i * n + j] /= scales[i] * scales[j];
        }
    }
    cholesky_in_place(g, n, tolerance)?;
    Ok(Factor::Cholesky)
}

/// The smallest unit-diagonal pivot at which two coupled rows are solved by the inverse
/// ([`Factor::Pair`]). The inverse's residual grows as ε / pivot, the factor's as ε / √pivot:
/// 4.6e-10 of the rows' terms against 6.8e-13 at a pivot of 1e-6, 2.6e-15 against 1.7e-15 at
/// 0.1 (tests/plugin/dense.rs), so below this the factor solves them.
pub const PAIR_PIVOT: f64 = 0.1;

/// The Cholesky factor of a 2 × 2 `g` scaled to unit diagonal by `scales`, as
/// [`factor_spd`] computes it, without writing it: its diagonal and its one entry below,
/// `[l00, l10, l11]`, or the dependent row.
pub fn pair_factor(g: &[f64], scales: &[f64], tolerance: f64) -> Result<[f64; 3], Dependent> {
    let (s0, s1) = (scales[0], scales[1]);
    let (e00, e10, e11) = (g[0] / (s0 * s0), g[2] / (s1 * s0), g[3] / (s1 * s1));
    if e00.is_nan() || e00 <= tolerance {
        return Err(Dependent { row: 0, pivot: e00 });
    }
    let l00 = e00.sqrt();
    let l10 = e10 / l00;
    let d = e11 - l10 * l10;
    if d.is_nan() || d <= tolerance {
        return Err(Dependent { row: 1, pivot: d });
    }
    Ok([l00, l10, d.sqrt()])
}

/// Whether a 2 × 2 `g`'s determinant is positive and in the normal range (where its
/// inverse's solve keeps its precision).
#[inline(always)]
fn pair_invertible(g: &[f64]) -> bool {
    let det = determinant(g);
    det.is_normal() && det > 0.0
}

#[inline(always)]
fn determinant(g: &[f64]) -> f64 {
    g[0] * g[3] - g[1] * g[2]
}

/// Solves `g x = b` in place (`b` becomes x) with what [`factor_spd`] left.
#[inline]
pub fn solve_factored(factor: &[f64], scales: &[f64], kind: Factor, b: &mut [f64], n: usize) {
    match n {
        1 => solve_factored_of(factor, scales, kind, b, 1),
        2 => solve_factored_of(factor, scales, kind, b, 2),
        3 => solve_factored_of(factor, scales, kind, b, 3),
        4 => solve_factored_of(factor, scales, kind, b, 4),
        _ => solve_factored_of(factor, scales, kind, b, n),
    }
}

#[inline(always)]
fn solve_factored_of(factor: &[f64], scales: &[f64], kind: Factor, b: &mut [f64], n: usize) {
    let (scales, b) = (&scales[..n], &mut b[..n]);
    if kind == Factor::Diagonal {
        // One division by the pivot itself, not two by its root: the square root and the
        // second division wait on each other in every row's solve.
        for i in 0..n {
            b[i] /= factor[i * n + i];
        }
        return;
    }
    if kind == Factor::Pair {
        let g = &factor[..4];
        let det = determinant(g);
        let (b0, b1) = (b[0], b[1]);
        b[0] = (g[3] * b0 - g[1] * b1) / det;
        b[1] = (g[0] * b1 - g[2] * b0) / det;
        return;
    }
    for i in 0..n {
        b[i] /= scales[i];
    }
    forward_back(factor, b, n);
    for i in 0..n {
        b[i] /= scales[i];
    }
}

/// The rows that a dependent row is a combination of: the coefficients of row `dep.row` in
/// the rows before it, from the partial factor [`factor_spd`] left, into `out[..dep.row]`.
pub fn dependency(factor: &[f64], dep: Dependent, n: usize, out: &mut [f64]) {
    let j = dep.row;
    // The factor's row j holds L⁻¹ g_{0..j, j} (unit-diagonal units); back-substitute Lᵀ.
    for i in (0..j).rev() {
        let mut s = factor[j * n + i];
        for k in (i + 1)..j {
            s -= factor[k * n + i] * out[k];
        }
        out[i] = s / factor[i * n + i];
    }
}

/// Lower Cholesky factor of an SPD matrix in place (row-major, lower triangle); a pivot at
/// most `tolerance` is a dependent row.
#[inline(always)]
fn cholesky_in_place(g: &mut [f64], n: usize, tolerance: f64) -> Result<(), Dependent> {
    for j in 0..n {
        let mut d = g[j * n + j];
        for k in 0..j {
            d -= g[j * n + k] * g[j * n + k];
        }
        if d.is_nan() || d <= tolerance {
            return Err(Dependent { row: j, pivot: d });
        }
        let l = d.sqrt();
        g[j * n + j] = l;
        for i in (j + 1)..n {
            let mut s = g[i * n + j];
            for k in 0..j {
                s -= g[i * n + k] * g[j * n + k];
            }
            g[i * n + j] = s / l;
        }
    }
    Ok(())
}

/// Solves L Lᵀ x = b in place with the lower factor L.
#[inline(always)]
fn forward_back(l: &[f64], b: &mut [f64], n: usize) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// Solves `a x = b` in place (`b` becomes x) for a general square `a` (n × n, row-major) by
/// Gaussian elimination with partial pivoting; `a` is overwritten. None if `a` is singular to
/// working precision.
pub fn solve_general(a: &mut [f64], b: &mut [f64], n: usize) -> Option<()> {
    if n == 1 {
        let x = b[0] / a[0];
        b[0] = x;
        return x.is_finite().then_some(());
    }
    if n == 2 {
        // Cramer's rule: the fork's two rows, without the elimination's loops.
        let size = a[..4].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let det = a[0] * a[3] - a[1] * a[2];
        if det.is_nan() || det.abs() <= 1e-14 * size * size {
            return None;
        }
        let (x0, x1) = (
            (b[0] * a[3] - a[1] * b[1]) / det,
            (a[0] * b[1] - a[2] * b[0]) / det,
        );
        b[0] = x0;
        b[1] = x1;
        return Some(());
    }
    let size = (0..n * n).map(|i| a[i].abs()).fold(0.0, f64::max);
    for col in 0..n {
        let pivot =
            (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        let p = a[pivot * n + col].abs();
        if p.is_nan() || p <= 1e-14 * size {
            return None;
        }
        if pivot != col {
            for k in 0..n {
                a.swap(pivot * n + k, col * n + k);
            }
            b.swap(pivot, col);
        }
        for i in (col + 1)..n {
            let f = a[i * n + col] / a[col * n + col];
            for k in col..n {
                a[i * n + k] -= f * a[col * n + k];
            }
            b[i] -= f * b[col];
        }
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    Some(())
}
