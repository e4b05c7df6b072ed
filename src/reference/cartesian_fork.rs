//! The fork as a [`ConstrainedSystem`] in Cartesian coordinates q = (x1, y1, x2, y2).

use nalgebra::{Matrix2x4, Vector2, Vector4};

use super::constrained::ConstrainedSystem;
use crate::fork::{Forces, ForkState, Masses};

/// The fork: M = diag(m1, m1, m2, m2); rows [e_rᵀ, 0] (M1's blade lies across the rod,
/// v1·e_r = 0) and [0, e_φᵀ] (M2's blade lies along it, v2·e_φ = 0), with e_r = (r2 − r1)/ξ
/// and e_φ = e_r turned by +90°; the scene's gravity and spring as forces.
#[derive(Clone, Copy, Debug)]
pub struct CartesianFork {
    /// Masses.
    pub masses: Masses,
    /// Applied forces.
    pub forces: Forces,
}

/// e_r, e_φ and ξ of configuration `q`.
fn frame(q: &Vector4<f64>) -> (Vector2<f64>, Vector2<f64>, f64) {
    let d = Vector2::new(q[2] - q[0], q[3] - q[1]);
    let xi = d.norm();
    let er = d / xi;
    (er, Vector2::new(-er.y, er.x), xi)
}

impl CartesianFork {
    /// ξ = |r2 − r1| of configuration `q`.
    pub fn xi(q: &Vector4<f64>) -> f64 {
        Vector2::new(q[2] - q[0], q[3] - q[1]).norm()
    }

    /// The configuration and velocity of a state.
    pub fn coordinates(s: &ForkState) -> (Vector4<f64>, Vector4<f64>) {
        (
            Vector4::new(s.r1.x, s.r1.y, s.r2.x, s.r2.y),
            Vector4::new(s.v1.x, s.v1.y, s.v2.x, s.v2.y),
        )
    }

    /// The state of a configuration and velocity.
    pub fn state(q: &Vector4<f64>, v: &Vector4<f64>) -> ForkState {
        ForkState {
            r1: Vector2::new(q[0], q[1]),
            r2: Vector2::new(q[2], q[3]),
            v1: Vector2::new(v[0], v[1]),
            v2: Vector2::new(v[2], v[3]),
        }
    }

    /// The constraint forces Aᵀλ at configuration `q`, split per mass: (λ1 e_r, λ2 e_φ).
    pub fn reactions(q: &Vector4<f64>, lambda: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
        let (er, ep, _) = frame(q);
        (lambda[0] * er, lambda[1] * ep)
    }
}

impl ConstrainedSystem<4, 2> for CartesianFork {
    fn mass_diagonal(&self) -> Vector4<f64> {
        let Masses { m1, m2 } = self.masses;
        Vector4::new(m1, m1, m2, m2)
    }

    fn constraint_rows(&self, q: &Vector4<f64>) -> Matrix2x4<f64> {
        let (er, ep, _) = frame(q);
        Matrix2x4::new(er.x, er.y, 0.0, 0.0, 0.0, 0.0, ep.x, ep.y)
    }

    /// With d = r2 − r1: ∂e_r/∂d = e_φ e_φᵀ/ξ and ∂e_φ/∂d = −e_r e_φᵀ/ξ, so
    /// ∂(v1·e_r)/∂d = (v1·e_φ/ξ) e_φᵀ and ∂(v2·e_φ)/∂d = −(v2·e_r/ξ) e_φᵀ; ∂d/∂r1 = −I and
    /// ∂d/∂r2 = I.
    fn constraint_rows_derivative(&self, q: &Vector4<f64>, v: &Vector4<f64>) -> Matrix2x4<f64> {
        let (er, ep, xi) = frame(q);
        let (v1, v2) = (Vector2::new(v[0], v[1]), Vector2::new(v[2], v[3]));
        let a = v1.dot(&ep) / xi * ep;
        let b = -v2.dot(&er) / xi * ep;
        Matrix2x4::new(-a.x, -a.y, a.x, a.y, -b.x, -b.y, b.x, b.y)
    }

    fn forces(&self, q: &Vector4<f64>) -> Vector4<f64> {
        let (f1, f2) = self.forces.at(
            &self.masses,
            Vector2::new(q[0], q[1]),
            Vector2::new(q[2], q[3]),
        );
        Vector4::new(f1.x, f1.y, f2.x, f2.y)
    }
}
