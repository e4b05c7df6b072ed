//! The vakonomic motion of section 4: the Euler–Lagrange equations of Λ = L + λ_ν f^ν with the
//! multipliers λ as unknowns, integrated by DOP853 from the nonholonomic motion's initial
//! positions and velocities; and, on the same machinery, the Lagrange–d'Alembert (nonholonomic)
//! equations with multipliers, so that the two principles differ only in the terms that λ brings.
//!
//! # Derivation
//!
//! A chart q ∈ R⁴ gives the positions r1(q), r2(q), their Jacobian J = ∂(r1, r2)/∂q (4×4) and
//! the constraints f = A(q) q̇ ∈ R². With W = diag(m1, m1, m2, m2), F = (F1, F2) and
//! L = ½ q̇ᵀ M q̇ − V, M = Jᵀ W J, Lagrange's identity gives
//! d/dt ∂T/∂q̇ − ∂T/∂q = Jᵀ W (J q̈ + J̇ q̇), so that, with Λ = L + λᵀ A q̇,
//!
//! ```text
//! M q̈ + Aᵀ λ̇ = Jᵀ (F − W J̇ q̇) + (Gᵀ − Ȧᵀ) λ,     G = ∂(A q̇)/∂q,  Ȧ = Σ_k q̇_k ∂A/∂q_k
//! A q̈        = −Ȧ q̇                               (f = 0 kept by its derivative)
//! ```
//!
//! a 6×6 linear system for (q̈, λ̇), solved at every evaluation; every derivative is analytic.
//! The nonholonomic equations are the same system with (Gᵀ − Ȧᵀ)λ dropped and −λ̇ read as the
//! multiplier μ of the ideal reactions Aᵀμ.
//!
//! Charts ([`Chart`]):
//!
//! - `XiPhiR2`, the paper's first choice q = (ξ, φ, x2, y2): r1 = r2 − ξ e_r and
//!   f = (ẋ2 − ξ̇ cos φ, ẏ2 − ξ̇ sin φ) = v2 − ξ̇ e_r;
//! - `XiPhiR1`, the paper's alternative (4.7), q = (ξ, φ, x1, y1): r2 = r1 + ξ e_r and
//!   f = (ẋ1 − ξφ̇ sin φ, ẏ1 + ξφ̇ cos φ) = v1 + ξφ̇ e_φ. Since v1 = v2 − ξ̇ e_r − ξφ̇ e_φ this is
//!   the same function on the velocity space as the first choice's f, so the two charts have the
//!   same multipliers λ and must give the same motion;
//! - `Cartesian`, q = (x1, y1, x2, y2) with the knife edges f = (v1·e_r, v2·e_φ) (the same
//!   constraints, f_first = f_r e_r + f_φ e_φ, so its multipliers are (λ·e_r, λ·e_φ)).
//!
//! Written out in the fork's variables (λ_r = λ·e_r, λ_φ = λ·e_φ, u = ξφ̇), on the constraints
//! v1 = −u e_φ, v2 = ξ̇ e_r, the vakonomic equations are
//!
//! ```text
//! m2 ξ̈ = F2·e_r + φ̇ λ_φ                       (nonholonomic: m2 ξ̈ = F2·e_r)
//! m1 u̇ = −F1·e_φ − (ξ̇/ξ) λ_φ                  (nonholonomic: m1 u̇ = −F1·e_φ)
//! d/dt (λ + m1 v1 + m2 v2) = F1 + F2              (the x2, y2 equations: the paper's (4.3))
//!   i.e. λ̇_r = F1·e_r − m1 u φ̇,   λ̇_φ = F2·e_φ − m2 ξ̇ φ̇ − φ̇ λ_r − (ξ̇/ξ) λ_φ
//! ```
//!
//! The λ terms are the paper's λ_ν γ^ν_α of (4.5): λ3 sin φ − λ4 cos φ = −λ_φ. Without forces
//! (4.3) integrates to λ = C − p, p = ∂L/∂(ẋ2, ẏ2) = m1 v1 + m2 v2, the total momentum (the
//! paper prints λ = C − v2, dropping m1 v1; in the alternative chart it prints C − v1, dropping
//! m2 v2, which happens to give the right λ_φ since v2·e_φ = 0). Along a nonholonomic motion
//! λ_φ = C·e_φ + m1 u, and the motions coincide iff λ_φ φ̇ = λ_φ ξ̇ = 0: with φ̇ ≠ 0 that needs
//! C·e_φ(t) = −m1 u for all t, impossible while φ turns. So φ = const (M1 at rest) is a
//! vakonomic motion, and the circle ξ̇ = 0, φ̇ ≠ 0 is not, for any multipliers.
//!
//! Energy: λ·f is linear in the velocities, so the energy function q̇·∂Λ/∂q̇ − Λ is T + V, and
//! it is conserved (Λ does not depend on t).
//!
//! Initial multipliers ([`Multipliers`]): λ(0) = 0 (the `vakonomic` method), or λ(0) = C − p(0)
//! with a stated C; [`Multipliers::paper_form`] takes C = m1 v1(0), so λ(0) = −m2 v2(0): the
//! paper's printed λ3 = C1 − ẋ2, λ4 = C2 − ẏ2 with C1 = C2 = 0, the choice that makes the
//! paper's condition (4.6), λ_φ = 0, hold at t = 0 on any data.

use nalgebra::{DMatrix, DVector, Matrix2, SMatrix, SVector, Vector2};

use super::dop853::System;
use super::equations::Chaplygin;
use super::track::Track;
use crate::fork::{Forces, ForkState, Masses, PaperCoords, e_phi, e_r};
use crate::method::{Method, Sample, Stop};
use crate::scenario::Scenario;

/// rtol = atol of the `vakonomic` method.
pub const VAKONOMIC_TOLERANCE: f64 = 1e-12;

type M4 = SMatrix<f64, 4, 4>;
type M24 = SMatrix<f64, 2, 4>;
type V4 = SVector<f64, 4>;

/// Generalized coordinates for the equations (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chart {
    /// q = (ξ, φ, x2, y2), f = v2 − ξ̇ e_r: the paper's first choice in section 4.
    XiPhiR2,
    /// q = (ξ, φ, x1, y1), f = v1 + ξφ̇ e_φ: the paper's alternative (4.7).
    XiPhiR1,
    /// q = (x1, y1, x2, y2), f = (v1·e_r, v2·e_φ): the knife edges in Cartesian coordinates.
    Cartesian,
}

/// Which variational principle the equations come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Principle {
    /// Lagrange–d'Alembert: ideal reactions Aᵀμ (the actual, nonholonomic motion).
    Nonholonomic,
    /// Hamilton's principle for L + λ_ν f^ν, with λ as unknowns (the vakonomic motion).
    Vakonomic,
}

/// The choice of the initial multipliers λ(0), in the convention of the paper's first chart
/// (f = v2 − ξ̇ e_r; the alternative chart has the same λ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Multipliers {
    /// λ(0) = 0.
    Zero,
    /// λ(0) = C − p(0), p = m1 v1 + m2 v2 = ∂L/∂(ẋ2, ẏ2): the form (4.3) integrates to.
    Integral {
        /// The constant C.
        c: Vector2<f64>,
    },
    /// λ(0) given.
    Given(Vector2<f64>),
}

impl Multipliers {
    /// λ(0) = C − p(0) with C = m1 v1(0), i.e. λ(0) = −m2 v2(0): the paper's printed
    /// λ = C − v2 with C = 0, which satisfies (4.6) at t = 0.
    pub fn paper_form(masses: &Masses, initial: &PaperCoords) -> Self {
        Self::Integral {
            c: masses.m1 * initial.to_state().v1,
        }
    }

    /// λ(0) for a start at `initial`.
    pub fn initial(&self, masses: &Masses, initial: &PaperCoords) -> Vector2<f64> {
        match *self {
            Self::Zero => Vector2::zeros(),
            Self::Integral { c } => {
                let s = initial.to_state();
                c - (masses.m1 * s.v1 + masses.m2 * s.v2)
            }
            Self::Given(l) => l,
        }
    }
}

/// The chart's geometry at q: positions, Jacobian, its derivatives, constraints.
struct Geometry {
    r1: Vector2<f64>,
    r2: Vector2<f64>,
    /// ∂(r1, r2)/∂q.
    j: M4,
    /// ∂J/∂q_k.
    h: [M4; 4],
    /// f = A q̇.
    a: M24,
    /// ∂A/∂q_k.
    da: [M24; 4],
}

fn rows24(r0: [f64; 4], r1: [f64; 4]) -> M24 {
    M24::from_row_slice(&[r0, r1].concat())
}

fn rows44(r: [[f64; 4]; 4]) -> M4 {
    M4::from_row_slice(&r.concat())
}

impl Chart {
    fn geometry(self, q: &V4) -> Geometry {
        let z = [0.0; 4];
        match self {
            Self::XiPhiR2 => {
                let (xi, (s, c)) = (q[0], q[1].sin_cos());
                let r2 = Vector2::new(q[2], q[3]);
                Geometry {
                    r1: r2 - xi * e_r(q[1]),
                    r2,
                    j: rows44([
                        [-c, xi * s, 1.0, 0.0],
                        [-s, -xi * c, 0.0, 1.0],
                        [0.0, 0.0, 1.0, 0.0],
                        [0.0, 0.0, 0.0, 1.0],
                    ]),
                    h: [
                        rows44([[0.0, s, 0.0, 0.0], [0.0, -c, 0.0, 0.0], z, z]),
                        rows44([[s, xi * c, 0.0, 0.0], [-c, xi * s, 0.0, 0.0], z, z]),
                        M4::zeros(),
                        M4::zeros(),
                    ],
                    a: rows24([-c, 0.0, 1.0, 0.0], [-s, 0.0, 0.0, 1.0]),
                    da: [
                        M24::zeros(),
                        rows24([s, 0.0, 0.0, 0.0], [-c, 0.0, 0.0, 0.0]),
                        M24::zeros(),
                        M24::zeros(),
                    ],
                }
            }
            Self::XiPhiR1 => {
                let (xi, (s, c)) = (q[0], q[1].sin_cos());
                let r1 = Vector2::new(q[2], q[3]);
                Geometry {
                    r1,
                    r2: r1 + xi * e_r(q[1]),
                    j: rows44([
                        [0.0, 0.0, 1.0, 0.0],
                        [0.0, 0.0, 0.0, 1.0],
                        [c, -xi * s, 1.0, 0.0],
                        [s, xi * c, 0.0, 1.0],
                    ]),
                    h: [
                        rows44([z, z, [0.0, -s, 0.0, 0.0], [0.0, c, 0.0, 0.0]]),
                        rows44([z, z, [-s, -xi * c, 0.0, 0.0], [c, -xi * s, 0.0, 0.0]]),
                        M4::zeros(),
                        M4::zeros(),
                    ],
                    a: rows24([0.0, -xi * s, 1.0, 0.0], [0.0, xi * c, 0.0, 1.0]),
                    da: [
                        rows24([0.0, -s, 0.0, 0.0], [0.0, c, 0.0, 0.0]),
                        rows24([0.0, -xi * c, 0.0, 0.0], [0.0, -xi * s, 0.0, 0.0]),
                        M24::zeros(),
                        M24::zeros(),
                    ],
                }
            }
            Self::Cartesian => {
                let (r1, r2) = (Vector2::new(q[0], q[1]), Vector2::new(q[2], q[3]));
                let d = r2 - r1;
                let xi = d.norm();
                let (er, ep) = (d / xi, Vector2::new(-d.y, d.x) / xi);
                // ∂e_r/∂r2 = e_φ e_φᵀ/ξ = −∂e_r/∂r1; ∂e_φ/∂r2 = −e_r e_φᵀ/ξ = −∂e_φ/∂r1.
                let p = ep * ep.transpose() / xi;
                let m = er * ep.transpose() / xi;
                let da = std::array::from_fn(|k| {
                    let (der, dep): (Vector2<f64>, Vector2<f64>) = if k < 2 {
                        (-p.column(k), m.column(k).into_owned())
                    } else {
                        (p.column(k - 2).into_owned(), -m.column(k - 2))
                    };
                    rows24([der[0], der[1], 0.0, 0.0], [0.0, 0.0, dep[0], dep[1]])
                });
                Geometry {
                    r1,
                    r2,
                    j: M4::identity(),
                    h: [M4::zeros(); 4],
                    a: rows24([er.x, er.y, 0.0, 0.0], [0.0, 0.0, ep.x, ep.y]),
                    da,
                }
            }
        }
    }

    /// (q, q̇) of a Cartesian state, with φ taken within π of `phi_near`.
    fn coordinates(self, s: &ForkState, phi_near: f64) -> (V4, V4) {
        let d = s.rod();
        let xi = d.norm();
        let phi = crate::fork::unwrap_angle(d.y.atan2(d.x), phi_near);
        let dv = s.v2 - s.v1;
        let (xi_dot, phi_dot) = (e_r(phi).dot(&dv), e_phi(phi).dot(&dv) / xi);
        match self {
            Self::XiPhiR2 => (
                V4::new(xi, phi, s.r2.x, s.r2.y),
                V4::new(xi_dot, phi_dot, s.v2.x, s.v2.y),
            ),
            Self::XiPhiR1 => (
                V4::new(xi, phi, s.r1.x, s.r1.y),
                V4::new(xi_dot, phi_dot, s.v1.x, s.v1.y),
            ),
            Self::Cartesian => (
                V4::new(s.r1.x, s.r1.y, s.r2.x, s.r2.y),
                V4::new(s.v1.x, s.v1.y, s.v2.x, s.v2.y),
            ),
        }
    }

    /// The chart's multipliers from those of the first chart, at rod angle `phi`.
    fn multipliers_from_paper(self, lambda: Vector2<f64>, phi: f64) -> Vector2<f64> {
        match self {
            Self::XiPhiR2 | Self::XiPhiR1 => lambda,
            Self::Cartesian => Vector2::new(lambda.dot(&e_r(phi)), lambda.dot(&e_phi(phi))),
        }
    }

    /// The first chart's multipliers from this chart's, at rod angle `phi`.
    fn multipliers_to_paper(self, lambda: Vector2<f64>, phi: f64) -> Vector2<f64> {
        match self {
            Self::XiPhiR2 | Self::XiPhiR1 => lambda,
            Self::Cartesian => lambda.x * e_r(phi) + lambda.y * e_phi(phi),
        }
    }
}

fn split(y: &[f64; 10]) -> (V4, V4, Vector2<f64>) {
    (
        V4::from_column_slice(&y[0..4]),
        V4::from_column_slice(&y[4..8]),
        Vector2::new(y[8], y[9]),
    )
}

/// Everything the equations need at one state, evaluated once.
struct Terms {
    g: Geometry,
    /// Jᵀ W J.
    m: M4,
    /// J̇ q̇.
    jdot_qdot: V4,
    /// Jᵀ (F − W J̇ q̇).
    b: V4,
    /// Ȧ q̇.
    adot_qdot: Vector2<f64>,
    /// (Gᵀ − Ȧᵀ) λ-map: the vakonomic terms are `lam_map * λ`.
    lam_map: SMatrix<f64, 4, 2>,
    /// F stacked.
    f: V4,
    w: V4,
}

/// The equations of motion in a chart, by either principle, with the scene's forces.
///
/// State: `[q (4), q̇ (4), λ (2)]`, λ in the chart's own convention (constant and unused for
/// the nonholonomic principle).
#[derive(Clone, Copy, Debug)]
pub struct Equations {
    /// The coordinates.
    pub chart: Chart,
    /// Vakonomic or nonholonomic.
    pub principle: Principle,
    /// Masses.
    pub masses: Masses,
    /// Applied forces.
    pub forces: Forces,
}

impl Equations {
    /// The vakonomic equations in `chart`.
    pub fn vakonomic(chart: Chart, masses: Masses, forces: Forces) -> Self {
        Self {
            chart,
            principle: Principle::Vakonomic,
            masses,
            forces,
        }
    }

    /// The nonholonomic (Lagrange–d'Alembert) equations in `chart`.
    pub fn nonholonomic(chart: Chart, masses: Masses, forces: Forces) -> Self {
        Self {
            chart,
            principle: Principle::Nonholonomic,
            masses,
            forces,
        }
    }

    /// The state vector at a Cartesian state, φ near `phi_near`, with multipliers `lambda` in
    /// the first chart's convention.
    pub fn state_of(&self, s: &ForkState, phi_near: f64, lambda: Vector2<f64>) -> [f64; 10] {
        let (q, qd) = self.chart.coordinates(s, phi_near);
        let l = self
            .chart
            .multipliers_from_paper(lambda, s.to_paper_near(phi_near).phi);
        let mut y = [0.0; 10];
        y[0..4].copy_from_slice(q.as_slice());
        y[4..8].copy_from_slice(qd.as_slice());
        y[8] = l.x;
        y[9] = l.y;
        y
    }

    /// The state vector at the start of a scenario-like initial state.
    pub fn initial_state(&self, initial: &PaperCoords, lambda: Vector2<f64>) -> [f64; 10] {
        self.state_of(&initial.to_state(), initial.phi, lambda)
    }

    /// Positions and velocities of a state.
    pub fn fork_state(&self, y: &[f64; 10]) -> ForkState {
        let (q, qd, _) = split(y);
        let g = self.chart.geometry(&q);
        let v = g.j * qd;
        ForkState {
            r1: g.r1,
            r2: g.r2,
            v1: Vector2::new(v[0], v[1]),
            v2: Vector2::new(v[2], v[3]),
        }
    }

    /// The multipliers of a state in the first chart's convention (f = v2 − ξ̇ e_r).
    pub fn multipliers(&self, y: &[f64; 10]) -> Vector2<f64> {
        let s = self.fork_state(y);
        self.chart
            .multipliers_to_paper(Vector2::new(y[8], y[9]), s.phi())
    }

    /// The constraint values f = A q̇ (zero on the constraints).
    pub fn constraints(&self, y: &[f64; 10]) -> Vector2<f64> {
        let (q, qd, _) = split(y);
        self.chart.geometry(&q).a * qd
    }

    /// Total energy T + V, the energy function of Λ (and of L).
    pub fn energy(&self, y: &[f64; 10]) -> f64 {
        self.forces.energy(&self.masses, &self.fork_state(y))
    }

    fn terms(&self, q: &V4, qd: &V4) -> Terms {
        let g = self.chart.geometry(q);
        let Masses { m1, m2 } = self.masses;
        let w = V4::new(m1, m1, m2, m2);
        let wm = M4::from_diagonal(&w);
        let m = g.j.transpose() * wm * g.j;
        let jdot = (0..4).fold(M4::zeros(), |acc, k| acc + g.h[k] * qd[k]);
        let jdot_qdot = jdot * qd;
        let (f1, f2) = self.forces.at(&self.masses, g.r1, g.r2);
        let f = V4::new(f1.x, f1.y, f2.x, f2.y);
        let b = g.j.transpose() * (f - w.component_mul(&jdot_qdot));
        let adot = (0..4).fold(M24::zeros(), |acc, k| acc + g.da[k] * qd[k]);
        let adot_qdot = adot * qd;
        // G = ∂(A q̇)/∂q: column k is (∂A/∂q_k) q̇.
        let mut gm = M24::zeros();
        for k in 0..4 {
            gm.set_column(k, &(g.da[k] * qd));
        }
        let lam_map = gm.transpose() - adot.transpose();
        Terms {
            g,
            m,
            jdot_qdot,
            b,
            adot_qdot,
            lam_map,
            f,
            w,
        }
    }

    /// (q̈, z) at a state: z = λ̇ (vakonomic) or −μ (nonholonomic, reactions Aᵀμ). None if the
    /// system is singular (the masses have met).
    fn solve(&self, y: &[f64; 10]) -> Option<(V4, Vector2<f64>, Terms)> {
        let (q, qd, lam) = split(y);
        let t = self.terms(&q, &qd);
        let mut rhs_top = t.b;
        if self.principle == Principle::Vakonomic {
            rhs_top += t.lam_map * lam;
        }
        let mut k = SMatrix::<f64, 6, 6>::zeros();
        k.fixed_view_mut::<4, 4>(0, 0).copy_from(&t.m);
        k.fixed_view_mut::<4, 2>(0, 4).copy_from(&t.g.a.transpose());
        k.fixed_view_mut::<2, 4>(4, 0).copy_from(&t.g.a);
        let mut rhs = SVector::<f64, 6>::zeros();
        rhs.fixed_rows_mut::<4>(0).copy_from(&rhs_top);
        rhs.fixed_rows_mut::<2>(4).copy_from(&(-t.adot_qdot));
        let x = k.lu().solve(&rhs)?;
        Some((
            V4::from_column_slice(&x.as_slice()[0..4]),
            Vector2::new(x[4], x[5]),
            t,
        ))
    }

    /// The forces the motion needs besides the applied ones, m_i a_i − F_i, at a state: the
    /// ideal reactions for the nonholonomic principle; for the vakonomic one, forces that in
    /// general are not perpendicular to the knife edges.
    pub fn constraint_forces(&self, y: &[f64; 10]) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let (qdd, _, t) = self.solve(y)?;
        let a = t.g.j * qdd + t.jdot_qdot;
        let r = t.w.component_mul(&a) - t.f;
        Some((Vector2::new(r[0], r[1]), Vector2::new(r[2], r[3])))
    }

    /// ξ and ξ̇ of a state.
    fn xi_and_rate(&self, y: &[f64; 10]) -> (f64, f64) {
        match self.chart {
            Chart::XiPhiR2 | Chart::XiPhiR1 => (y[0], y[4]),
            Chart::Cartesian => {
                let s = self.fork_state(y);
                (s.xi(), s.xi_dot())
            }
        }
    }
}

impl System<10> for Equations {
    fn rhs(&self, y: &[f64; 10]) -> [f64; 10] {
        let Some((qdd, z, _)) = self.solve(y) else {
            return [f64::NAN; 10];
        };
        let mut out = [0.0; 10];
        out[0..4].copy_from_slice(&y[4..8]);
        out[4..8].copy_from_slice(qdd.as_slice());
        if self.principle == Principle::Vakonomic {
            out[8] = z.x;
            out[9] = z.y;
        }
        out
    }
}

fn equations_xi(eq: &Equations, y: &[f64; 10]) -> (f64, f64) {
    eq.xi_and_rate(y)
}

/// A motion by either principle in any chart, from `initial` with multipliers `lambda0` (first
/// chart's convention), at rtol = atol = `tolerance`.
pub fn track(
    eq: Equations,
    initial: &PaperCoords,
    lambda0: Vector2<f64>,
    tolerance: f64,
) -> Track<10, Equations> {
    Track::new(
        eq,
        eq.initial_state(initial, lambda0),
        tolerance,
        equations_xi,
    )
}

/// The `vakonomic` method: the vakonomic equations by DOP853 with dense output.
pub struct Vakonomic {
    track: Track<10, Equations>,
}

impl Vakonomic {
    /// At the scenario's initial state, in the paper's first chart, λ(0) = 0, at
    /// [`VAKONOMIC_TOLERANCE`].
    pub fn new(scenario: &Scenario) -> Self {
        Self::with(
            scenario,
            Chart::XiPhiR2,
            Multipliers::Zero,
            VAKONOMIC_TOLERANCE,
        )
    }

    /// With another chart, initial multipliers or tolerance.
    pub fn with(
        scenario: &Scenario,
        chart: Chart,
        multipliers: Multipliers,
        tolerance: f64,
    ) -> Self {
        let eq = Equations::vakonomic(chart, scenario.masses, scenario.forces);
        let lambda0 = multipliers.initial(&scenario.masses, &scenario.initial);
        Self {
            track: track(eq, &scenario.initial, lambda0, tolerance),
        }
    }
}

impl Method for Vakonomic {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let y = self.track.advance_to(t)?;
        let eq = self.track.system();
        Ok(Sample {
            t,
            state: eq.fork_state(&y),
            reactions: eq.constraint_forces(&y),
        })
    }

    fn steps(&self) -> u64 {
        self.track.steps()
    }
}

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
    let mut evaluations = 0;
    let mut residuals = |l: Vector2<f64>| -> Option<DVector<f64>> {
        evaluations += 1;
        let p = vakonomic_positions(Chart::XiPhiR2, masses, forces, initial, l, times, tolerance)
            .ok()?;
        let mut r = DVector::zeros(4 * times.len());
        for (k, ((a1, a2), (b1, b2))) in p.iter().zip(reference).enumerate() {
            let d1 = a1 - b1;
            let d2 = a2 - b2;
            r.rows_mut(4 * k, 4)
                .copy_from_slice(&[d1.x, d1.y, d2.x, d2.y]);
        }
        r.iter().all(|v| v.is_finite()).then_some(r)
    };
    let clamp = |l: Vector2<f64>| l.map(|v| v.clamp(lo, hi));
    let n = grid.max(2);
    let mut starts: Vec<(f64, Vector2<f64>)> = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let at = |k: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
            let l = Vector2::new(at(i), at(j));
            if let Some(r) = residuals(l) {
                starts.push((r.norm_squared(), l));
            }
        }
    }
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(f64, Vector2<f64>, DVector<f64>)> = None;
    for &(_, start) in starts.iter().take(3) {
        let Some(mut r) = residuals(start) else {
            continue;
        };
        let mut l = start;
        let mut mu = 1e-3;
        for _ in 0..40 {
            let h = 1e-6;
            let mut jac = DMatrix::<f64>::zeros(r.len(), 2);
            let mut ok = true;
            for c in 0..2 {
                let mut lp = l;
                // Step inward at the upper edge of the box.
                let step = if lp[c] + h > hi { -h } else { h };
                lp[c] += step;
                match residuals(lp) {
                    Some(rp) => jac.set_column(c, &((rp - &r) / step)),
                    None => ok = false,
                }
            }
            if !ok {
                break;
            }
            let jt = jac.transpose();
            let g = &jt * &r;
            let jtj = &jt * &jac;
            let mut improved = false;
            for _ in 0..12 {
                let mut damped = jtj.clone();
                for d in 0..2 {
                    damped[(d, d)] += mu * jtj[(d, d)].max(1e-300);
                }
                let Some(dx) = damped.lu().solve(&(-&g)) else {
                    mu *= 10.0;
                    continue;
                };
                let cand = clamp(l + Vector2::new(dx[0], dx[1]));
                match residuals(cand) {
                    Some(rc) if rc.norm_squared() < r.norm_squared() => {
                        let moved = (cand - l).norm();
                        l = cand;
                        r = rc;
                        mu = (mu / 10.0).max(1e-12);
                        improved = moved > 1e-13 * (1.0 + l.norm());
                        break;
                    }
                    _ => mu *= 10.0,
                }
            }
            if !improved {
                break;
            }
        }
        if best.as_ref().is_none_or(|b| r.norm_squared() < b.0) {
            best = Some((r.norm_squared(), l, r));
        }
    }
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
