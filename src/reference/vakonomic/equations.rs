//! The equations of motion in a chart, by either principle: a 6×6 solve for (q̈, λ̇).

use nalgebra::{SMatrix, SVector, Vector2};

use crate::fork::{Forces, ForkState, Masses, PaperCoords};

use super::chart::{Chart, Geometry, M4, M24, V4};
use crate::reference::dop853::System;

/// Which variational principle the equations come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Principle {
    /// Lagrange–d'Alembert: ideal reactions Aᵀμ (the actual, nonholonomic motion).
    Nonholonomic,
    /// Hamilton's principle for L + λ_ν f^ν, with λ as unknowns (the vakonomic motion).
    Vakonomic,
}

pub(super) fn split(y: &[f64; 10]) -> (V4, V4, Vector2<f64>) {
    (
        V4::from_column_slice(&y[0..4]),
        V4::from_column_slice(&y[4..8]),
        Vector2::new(y[8], y[9]),
    )
}

/// Everything the equations need at one state, evaluated once.
pub(super) struct Terms {
    pub(super) g: Geometry,
    /// Jᵀ W J.
    pub(super) m: M4,
    /// J̇ q̇.
    pub(super) jdot_qdot: V4,
    /// Jᵀ (F − W J̇ q̇).
    pub(super) b: V4,
    /// Ȧ q̇.
    pub(super) adot_qdot: Vector2<f64>,
    /// (Gᵀ − Ȧᵀ) λ-map: the vakonomic terms are `lam_map * λ`.
    pub(super) lam_map: SMatrix<f64, 4, 2>,
    /// F stacked.
    pub(super) f: V4,
    pub(super) w: V4,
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

    pub(super) fn terms(&self, q: &V4, qd: &V4) -> Terms {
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
    pub(super) fn solve(&self, y: &[f64; 10]) -> Option<(V4, Vector2<f64>, Terms)> {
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
    pub(super) fn xi_and_rate(&self, y: &[f64; 10]) -> (f64, f64) {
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
