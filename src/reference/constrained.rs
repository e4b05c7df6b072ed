//! A mechanical system with linear velocity constraints, in the form the discrete
//! Lagrange–d'Alembert integrator of [`super::mclachlan`] needs: N coordinates q with a
//! diagonal mass matrix M, K constraint rows A(q) with A(q) v = 0, and applied forces F(q).
//!
//! The equations of motion are M v̇ = F(q) + A(q)ᵀ λ, q̇ = v, A(q) v = 0: the Lagrange–d'Alembert
//! equations of L = ½ vᵀ M v − V(q) with F = −∇V, λ the constraint forces (one per row).

use nalgebra::{SMatrix, SVector};

/// A system of `N` coordinates with `K` linear velocity constraints.
///
/// The fork in Cartesian coordinates ([`super::CartesianFork`]) is the first implementation;
/// a Chaplygin sleigh (q = (x, y, θ), M = diag(m, m, I), one knife-edge row) fits the same
/// trait.
pub trait ConstrainedSystem<const N: usize, const K: usize> {
    /// The diagonal of the mass matrix M (every entry positive).
    fn mass_diagonal(&self) -> SVector<f64, N>;

    /// The constraint rows A(q): the motion keeps A(q) v = 0.
    fn constraint_rows(&self, q: &SVector<f64, N>) -> SMatrix<f64, K, N>;

    /// ∂(A(q) v)/∂q at fixed `v`: how the constraint residual of velocity `v` changes as the
    /// configuration moves, the derivative of the rows along q applied to `v`.
    fn constraint_rows_derivative(
        &self,
        q: &SVector<f64, N>,
        v: &SVector<f64, N>,
    ) -> SMatrix<f64, K, N>;

    /// The applied forces F(q).
    fn forces(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
}
