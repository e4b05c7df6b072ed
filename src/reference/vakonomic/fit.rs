//! The vakonomic equations along a nonholonomic motion: how far the actual motion is from
//! solving them, and the vakonomic positions at sample times.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

use crate::fork::{Forces, Masses, PaperCoords, e_phi, e_r};

use super::chart::{M4, M24, V4};

use super::{Chart, Equations, track};
use crate::method::Stop;
use crate::reference::dop853::System;
use crate::reference::equations::Chaplygin;
use crate::reference::track::Track;

/// A nonholonomic motion with the multiplier equations of the vakonomic principle carried along:
/// state `[x1, y1, ξ, φ, ξ̇, u, λ (2, chart convention)]`. λ̇ is the part of the vakonomic
/// equations that λ̇ can satisfy; what is left is [`AlongNonholonomic::residual`].
#[derive(Clone, Copy, Debug)]
pub struct AlongNonholonomic {
    eq: Equations,
    chaplygin: Chaplygin,
}

struct Plugged {
    /// b + (Gᵀ − Ȧᵀ)λ − M q̈.
    e: V4,
    m: M4,
    a: M24,
}

impl AlongNonholonomic {
    /// In `chart`, with the scene's masses and forces.
    pub fn new(chart: Chart, masses: Masses, forces: Forces) -> Self {
        Self {
            eq: Equations::vakonomic(chart, masses, forces),
            chaplygin: Chaplygin { masses, forces },
        }
    }

    /// The start: the nonholonomic initial state and λ(0) (first chart's convention).
    pub fn initial_state(&self, initial: &PaperCoords, lambda0: Vector2<f64>) -> [f64; 8] {
        let l = self.eq.chart.multipliers_from_paper(lambda0, initial.phi);
        let p = initial.to_array();
        [p[0], p[1], p[2], p[3], p[4], p[5], l.x, l.y]
    }

    /// (q, q̇, q̈) of the nonholonomic motion at a state, in the chart.
    fn kinematics(&self, y: &[f64; 8]) -> (V4, V4, V4) {
        let p = PaperCoords::from_array(std::array::from_fn(|i| y[i]));
        let d = self.chaplygin.rhs(&std::array::from_fn(|i| y[i]));
        let (xi_ddot, u_dot) = (d[4], d[5]);
        let s = p.to_state();
        let (er, ep) = (e_r(p.phi), e_phi(p.phi));
        let phi_dot = p.phi_dot();
        let a1 = -u_dot * ep + p.u * phi_dot * er;
        let a2 = xi_ddot * er + p.xi_dot * phi_dot * ep;
        let (q, qd) = self.eq.chart.coordinates(&s, p.phi);
        let t = self.eq.chart.geometry(&q);
        let jdot = (0..4).fold(M4::zeros(), |acc, k| acc + t.h[k] * qd[k]);
        let a = V4::new(a1.x, a1.y, a2.x, a2.y);
        let qdd =
            t.j.lu()
                .solve(&(a - jdot * qd))
                .unwrap_or_else(|| V4::repeat(f64::NAN));
        (q, qd, qdd)
    }

    fn plug(&self, y: &[f64; 8]) -> Plugged {
        let (q, qd, qdd) = self.kinematics(y);
        let t = self.eq.terms(&q, &qd);
        let lam = Vector2::new(y[6], y[7]);
        Plugged {
            e: t.b + t.lam_map * lam - t.m * qdd,
            m: t.m,
            a: t.g.a,
        }
    }

    /// λ̇ = (A M⁻¹ Aᵀ)⁻¹ A M⁻¹ e, the multipliers' rate that satisfies the part of the vakonomic
    /// equations it can.
    fn lambda_rate(p: &Plugged) -> Vector2<f64> {
        let Some(minv) = p.m.try_inverse() else {
            return Vector2::repeat(f64::NAN);
        };
        let s: Matrix2<f64> = p.a * minv * p.a.transpose();
        s.lu()
            .solve(&(p.a * minv * p.e))
            .unwrap_or_else(|| Vector2::repeat(f64::NAN))
    }

    /// What is left of the vakonomic equations M q̈ + Aᵀλ̇ = b + (Gᵀ − Ȧᵀ)λ along the
    /// nonholonomic motion at this state, in the kinetic metric: L⁻¹ (e − Aᵀλ̇) with M = L Lᵀ,
    /// whose length is chart-independent (zero iff the motion solves them here).
    pub fn residual(&self, y: &[f64; 8]) -> V4 {
        let p = self.plug(y);
        let r = p.e - p.a.transpose() * Self::lambda_rate(&p);
        match p.m.cholesky() {
            Some(c) => c.l().solve_lower_triangular(&r).unwrap_or(r),
            None => V4::repeat(f64::NAN),
        }
    }
}

impl System<8> for AlongNonholonomic {
    fn rhs(&self, y: &[f64; 8]) -> [f64; 8] {
        let d = self.chaplygin.rhs(&std::array::from_fn(|i| y[i]));
        let l = Self::lambda_rate(&self.plug(y));
        [d[0], d[1], d[2], d[3], d[4], d[5], l.x, l.y]
    }
}

fn along_xi(_: &AlongNonholonomic, y: &[f64; 8]) -> (f64, f64) {
    (y[2], y[4])
}

/// The result of fitting λ(0) so that the nonholonomic motion solves the vakonomic equations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EquationFit {
    /// The least-squares λ(0) (first chart's convention); with several, the shortest.
    pub lambda0: Vector2<f64>,
    /// RMS over the sample times of the residual's length at that λ(0).
    pub rms: f64,
    /// Max over the sample times of the residual's length at that λ(0).
    pub max: f64,
}

/// Does the nonholonomic motion from `initial` solve the vakonomic equations for some λ(t)?
/// λ is carried along the motion by the part of the equations λ̇ can satisfy, and the rest, the
/// [`AlongNonholonomic::residual`], is affine in λ(0); λ(0) is fitted by linear least squares
/// over `times` (three integrations at rtol = atol = `tolerance`).
pub fn fit_along_nonholonomic(
    chart: Chart,
    masses: Masses,
    forces: Forces,
    initial: &PaperCoords,
    times: &[f64],
    tolerance: f64,
) -> Result<EquationFit, Stop> {
    let sys = AlongNonholonomic::new(chart, masses, forces);
    let basis = [
        Vector2::zeros(),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
    ];
    let mut runs: Vec<Vec<V4>> = Vec::with_capacity(3);
    for l0 in basis {
        let mut tr = Track::new(sys, sys.initial_state(initial, l0), tolerance, along_xi);
        let mut res = Vec::with_capacity(times.len());
        for &t in times {
            let y = tr.advance_to(t)?;
            res.push(sys.residual(&y));
        }
        runs.push(res);
    }
    let n = times.len();
    let mut a = DMatrix::<f64>::zeros(4 * n, 2);
    let mut b = DVector::<f64>::zeros(4 * n);
    for k in 0..n {
        for i in 0..4 {
            let r0 = runs[0][k][i];
            a[(4 * k + i, 0)] = runs[1][k][i] - r0;
            a[(4 * k + i, 1)] = runs[2][k][i] - r0;
            b[4 * k + i] = -r0;
        }
    }
    let svd = a.clone().svd(true, true);
    let eps = 1e-12 * svd.singular_values.max().max(f64::MIN_POSITIVE);
    let x = svd.solve(&b, eps).unwrap_or_else(|_| DVector::zeros(2));
    let lambda0 = Vector2::new(x[0], x[1]);
    let r = &a * &x - &b;
    let lengths: Vec<f64> = (0..n).map(|k| r.rows(4 * k, 4).norm()).collect();
    let rms = (lengths.iter().map(|l| l * l).sum::<f64>() / n.max(1) as f64).sqrt();
    let max = lengths.iter().copied().fold(0.0, f64::max);
    let phi0 = initial.phi;
    Ok(EquationFit {
        lambda0: chart.multipliers_to_paper(lambda0, phi0),
        rms,
        max,
    })
}

/// The positions (r1, r2) of the two masses at one time.
pub type Positions = (Vector2<f64>, Vector2<f64>);

/// The positions of a vakonomic motion at `times`, or the stop that came first.
pub fn vakonomic_positions(
    chart: Chart,
    masses: Masses,
    forces: Forces,
    initial: &PaperCoords,
    lambda0: Vector2<f64>,
    times: &[f64],
    tolerance: f64,
) -> Result<Vec<Positions>, Stop> {
    let eq = Equations::vakonomic(chart, masses, forces);
    let mut tr = track(eq, initial, lambda0, tolerance);
    times
        .iter()
        .map(|&t| {
            let s = eq.fork_state(&tr.advance_to(t)?);
            Ok((s.r1, s.r2))
        })
        .collect()
}
