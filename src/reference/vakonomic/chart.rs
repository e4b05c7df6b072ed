//! The charts: positions, Jacobians and constraints of each choice of coordinates.

use nalgebra::{SMatrix, SVector, Vector2};

use crate::fork::{ForkState, e_phi, e_r};

pub(super) type M4 = SMatrix<f64, 4, 4>;
pub(super) type M24 = SMatrix<f64, 2, 4>;
pub(super) type V4 = SVector<f64, 4>;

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

/// The chart's geometry at q: positions, Jacobian, its derivatives, constraints.
pub(super) struct Geometry {
    pub(super) r1: Vector2<f64>,
    pub(super) r2: Vector2<f64>,
    /// ∂(r1, r2)/∂q.
    pub(super) j: M4,
    /// ∂J/∂q_k.
    pub(super) h: [M4; 4],
    /// f = A q̇.
    pub(super) a: M24,
    /// ∂A/∂q_k.
    pub(super) da: [M24; 4],
}

fn rows24(r0: [f64; 4], r1: [f64; 4]) -> M24 {
    M24::from_row_slice(&[r0, r1].concat())
}

fn rows44(r: [[f64; 4]; 4]) -> M4 {
    M4::from_row_slice(&r.concat())
}

impl Chart {
    pub(super) fn geometry(self, q: &V4) -> Geometry {
        match self {
            Self::XiPhiR2 => xi_phi_r2(q),
            Self::XiPhiR1 => xi_phi_r1(q),
            Self::Cartesian => cartesian(q),
        }
    }

    /// (q, q̇) of a Cartesian state, with φ taken within π of `phi_near`.
    pub(super) fn coordinates(self, s: &ForkState, phi_near: f64) -> (V4, V4) {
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
    pub(super) fn multipliers_from_paper(self, lambda: Vector2<f64>, phi: f64) -> Vector2<f64> {
        match self {
            Self::XiPhiR2 | Self::XiPhiR1 => lambda,
            Self::Cartesian => Vector2::new(lambda.dot(&e_r(phi)), lambda.dot(&e_phi(phi))),
        }
    }

    /// The first chart's multipliers from this chart's, at rod angle `phi`.
    pub(super) fn multipliers_to_paper(self, lambda: Vector2<f64>, phi: f64) -> Vector2<f64> {
        match self {
            Self::XiPhiR2 | Self::XiPhiR1 => lambda,
            Self::Cartesian => lambda.x * e_r(phi) + lambda.y * e_phi(phi),
        }
    }
}

/// The geometry of q = (ξ, φ, x2, y2).
fn xi_phi_r2(q: &V4) -> Geometry {
    let z = [0.0; 4];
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

/// The geometry of q = (ξ, φ, x1, y1).
fn xi_phi_r1(q: &V4) -> Geometry {
    let z = [0.0; 4];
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

/// The geometry of q = (x1, y1, x2, y2).
fn cartesian(q: &V4) -> Geometry {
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
