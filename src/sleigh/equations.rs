//! The Lagrange–d'Alembert equations of the sleigh as a first-order system of six.

use super::constraint::multiplier;
use super::params::{SleighForces, SleighParams};
use super::state::SleighState;

/// Right-hand side for the state `[x, y, θ, v_x, v_y, ω]` of the centre of mass:
///
/// ṙ = v, θ̇ = ω, m v̇ = m g + λ n, I ω̇ = c λ, with λ from [`multiplier`].
///
/// The multiplier makes d(A q̇)/dt = 0, so A q̇ is a first integral of these equations (zero on
/// the initial data of [`super::SleighInitial`]); the integrator keeps it only up to its error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleighEquations {
    /// The body and its blade.
    pub params: SleighParams,
    /// The applied force.
    pub forces: SleighForces,
}

impl SleighEquations {
    /// dy/dt at state `y`.
    pub fn rhs(&self, y: &[f64; 6]) -> [f64; 6] {
        let s = SleighState::from_array(*y);
        let lambda = multiplier(&self.params, &self.forces, &s);
        let a = self.forces.gravity + lambda / self.params.mass * s.normal(&self.params);
        let alpha = self.params.along() * lambda / self.params.inertia;
        [s.vx, s.vy, s.omega, a.x, a.y, alpha]
    }
}
