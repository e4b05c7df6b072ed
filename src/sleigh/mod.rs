//! The Chaplygin sleigh, the crate's second system: one rigid body on a knife edge.
//!
//! A body of mass m and inertia I about its centre of mass C slides on the plane. A knife edge
//! touches at the body point p (from C, body frame) with its blade along the body unit vector
//! b; the blade may slide along b but not across it. The configuration is q = (x, y, θ), the
//! position of C and the heading. Here perp(v) = (−v_y, v_x) turns a vector by +90°, R(θ) is
//! the rotation by θ, and n = R(θ) perp(b) is the blade's normal in the world.
//!
//! # The constraint
//!
//! The blade point r_P = r_C + R p moves with v_P = v_C + ω perp(R p), ω = θ̇. The knife edge
//! is n · v_P = 0. Rotations keep dot products and commute with perp, so
//! n · perp(R p) = perp(b) · perp(p) = b · p, and the constraint is linear in q̇:
//!
//! ```text
//! A(q) q̇ = n_x ẋ + n_y ẏ + s θ̇ = 0,     s = b · p   ([`constraint_row`], [`residual`]).
//! ```
//!
//! The constant s is the usual c = n_l,y p_x − n_l,x p_y with n_l = perp(b), written plainly:
//! it is how far the blade point lies along the blade from C. The other component of p,
//! d = perp(b) · p, does not enter: two body points a distance δ apart across the blade move
//! with velocities that differ by ω perp(δ perp(b)) = −ωδ b, along the blade, so a knife edge
//! at either is the same constraint. Sleighs that differ only in d are one mechanical system.
//!
//! # The equations of motion
//!
//! Lagrange–d'Alembert: M q̈ = F + Aᵀ λ with M = diag(m, m, I) and F = (m g, 0), g the
//! optional uniform gravity (the sleigh on an inclined plane). Differentiating A q̇ = 0 gives
//! A q̈ + Ȧ q̇ = 0 with Ȧ q̇ = ω perp(n) · v_C (since ṅ = ω perp(n)), hence
//!
//! ```text
//! λ = −(A M⁻¹ F + Ȧ q̇) / (A M⁻¹ Aᵀ) = −(n · g + ω perp(n) · v_C) / (1/m + s²/I)   ([`multiplier`]),
//! m v̇_C = m g + λ n,     I ω̇ = s λ                                                ([`SleighEquations`]).
//! ```
//!
//! [`SleighReference`](crate::reference::sleigh::SleighReference) integrates these six
//! first-order equations for (x, y, θ, v_x, v_y, ω) by DOP853. The multiplier makes
//! d(A q̇)/dt = 0 everywhere, so the equations impose the constraint's rate, not the
//! constraint: A q̇ stays at its initial value (zero) only up to the integrator's error, and so
//! does the energy. The six are kept rather
//! than the reduced five (x, y, θ, u, ω), which would hold the constraint by construction,
//! because they are the equations of a free body with a constraint force, the form the engine
//! side solves, and their residual is then a check of the integration rather than a given.
//!
//! # The reaction
//!
//! The generalised force Aᵀλ = (λ n, s λ) is the force R = λ n applied at the blade point: its
//! moment about C is (R p) × λ n = λ (p × perp(b)) = s λ. So the blade pushes on the body with
//! R = λ n ([`reaction`]). Its power is R · v_P = λ A q̇, zero on the constraint, so the total
//! energy E = m |v_C|²/2 + I ω²/2 − m g · r_C ([`total_energy`]) is conserved; off the
//! constraint dE/dt = λ A q̇.
//!
//! # In the body frame
//!
//! Write v_C = u R b + v n. The constraint is v = −s ω; set a = −s (a > 0 when the blade point
//! is behind C) and J = I + m s². The kinetic energy is T = m u²/2 + J ω²/2, and the body-frame
//! components of M q̈ = F + Aᵀλ, with λ eliminated, are
//!
//! ```text
//! u̇ = a ω² + g · R b,     J ω̇ = −m a u ω + m a g · n,     λ = m ω u − m s ω̇ − m g · n.
//! ```
//!
//! Without forces these are the literature's u̇ = a ω², ω̇ = −(m a / J) u ω, and λ = m I u ω / J.
//! The u that obeys them is C's speed along the blade ([`SleighState::forward_speed`]). The
//! blade point's speed along the blade, the scenario's `speed`, is u − d ω
//! ([`SleighState::blade_speed`]); the two agree only when d = 0, as for the standard sleigh
//! p = (−a, 0), b = (1, 0).
//!
//! # The closed form
//!
//! Without forces E = m u²/2 + J ω²/2 is constant and ω keeps its sign (ω̇ is proportional to
//! ω). With V = √(2E/m), Ω = √(2E/J) taking the sign of ω0, put u = V tanh ψ; then
//! ω = Ω sech ψ, and u̇ = a ω² becomes ψ̇ = a Ω²/V = m a V / J = k. So
//!
//! ```text
//! u = V tanh(k (t − t0)),   ω = Ω sech(k (t − t0)),   θ = θ0 + (Ω/k) (gd(k (t − t0)) − gd(−k t0)),
//! ```
//!
//! gd the Gudermannian, with −k t0 = asinh(u0 √(m/J) / |ω0|) (sinh ψ = tanh ψ / sech ψ). The
//! position is r_C(t) = r_C(0) + ∫ R(θ) (u b + a ω perp(b)) dt, by composite Gauss–Legendre
//! quadrature (`gauss-quad`, 10 nodes on panels over which θ turns at most 0.25 rad). The
//! velocity is analytic in a strip of half-width π/(2|k|) ≥ π/(2|Ω|) about the real axis,
//! where sech has its poles, so the rule converges geometrically, far below round-off.
//! [`SleighClosedForm`] covers every force-free sleigh: when ω0 = 0 the sleigh slides straight
//! at u0, and when s = 0 (a = 0) u and ω are constant and C runs round a circle of radius
//! |u0/ω0|. It refuses a scene with forces ([`ClosedFormRefusal`]).
//!
//! As t → ∞, ω → 0 like e^(−|k| t) and u → V sign(a): the sleigh ends moving straight, and
//! since (R p) · v_C → s u → −|s| V < 0 the blade point trails C. Over the whole motion it
//! turns by (Ω/k) π = π √(J/m) / a, more than π in magnitude, since J > m a².
//!
//! # Example
//!
//! ```
//! # #[cfg(feature = "reference")]
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use nalgebra::Vector2;
//! use nhfork::reference::REFERENCE_TOLERANCE;
//! use nhfork::reference::sleigh::SleighReference;
//! use nhfork::sleigh::{SleighClosedForm, SleighForces, SleighInitial, SleighParams, residual};
//!
//! let params = SleighParams::new(1.0, 0.2, Vector2::new(-0.5, 0.0), Vector2::new(1.0, 0.0))?;
//! let initial = SleighInitial { x: 0.0, y: 0.0, theta: 0.0, speed: 1.0, omega: 0.5 };
//! let none = SleighForces::default();
//! let mut reference = SleighReference::new(params, none, initial.to_state(&params), REFERENCE_TOLERANCE);
//! let mut exact = SleighClosedForm::new(params, none, &initial)?;
//! let r = reference.advance_to(2.0).map_err(|stop| stop.to_string())?;
//! let e = exact.advance_to(2.0);
//! assert!((r.position() - e.position()).norm() < 1e-10);
//! assert!(residual(&params, &r).abs() < 1e-10);
//! # Ok(())
//! # }
//! # #[cfg(not(feature = "reference"))]
//! # fn main() {}
//! ```

mod constraint;
mod energy;
mod params;
mod state;

pub use constraint::{constraint_row, multiplier, reaction, residual};
pub use energy::{kinetic_energy, potential_energy, total_energy};
pub use params::{SleighError, SleighForces, SleighParams, perp, rotate};
pub use state::{SleighInitial, SleighState};

// The equations and the closed form need gauss-quad.
#[cfg(feature = "reference")]
mod closed_form;
#[cfg(feature = "reference")]
mod equations;
#[cfg(feature = "reference")]
mod quadrature;

#[cfg(feature = "reference")]
pub use closed_form::{ClosedFormRefusal, SleighClosedForm, Spin};
#[cfg(feature = "reference")]
pub use equations::SleighEquations;
