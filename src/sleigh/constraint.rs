//! The knife edge: the constraint row A(q), its residual, and the blade's reaction.

use nalgebra::{Vector2, Vector3};

use super::params::{SleighForces, SleighParams, perp};
use super::state::SleighState;

/// The constraint row A(q) = (n_x, n_y, c) on q̇ = (ẋ, ẏ, θ̇), with n = R(θ) perp(b) and
/// c = b · p: A(q) q̇ = n · v_P.
pub fn constraint_row(params: &SleighParams, s: &SleighState) -> Vector3<f64> {
    let n = s.normal(params);
    Vector3::new(n.x, n.y, params.along())
}

/// The constraint's residual A(q) q̇: the blade point's velocity across the blade.
pub fn residual(params: &SleighParams, s: &SleighState) -> f64 {
    constraint_row(params, s).dot(&Vector3::new(s.vx, s.vy, s.omega))
}

/// The multiplier λ of the Lagrange–d'Alembert equations M q̈ = F + Aᵀ λ, chosen so that the
/// constraint's rate d(A q̇)/dt vanishes:
/// λ = −(A M⁻¹ F + Ȧ q̇) / (A M⁻¹ Aᵀ) = −(n · g + ω perp(n) · v_C) / (1/m + c²/I).
pub fn multiplier(params: &SleighParams, forces: &SleighForces, s: &SleighState) -> f64 {
    let n = s.normal(params);
    let c = params.along();
    let a_dot_q_dot = s.omega * perp(n).dot(&s.velocity());
    let a_minv_f = n.dot(&forces.gravity);
    -(a_minv_f + a_dot_q_dot) / (1.0 / params.mass + c * c / params.inertia)
}

/// The blade's force on the body at the blade point, R = λ n (its torque about C is c λ).
pub fn reaction(params: &SleighParams, forces: &SleighForces, s: &SleighState) -> Vector2<f64> {
    multiplier(params, forces, s) * s.normal(params)
}
