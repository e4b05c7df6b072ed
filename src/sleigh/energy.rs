//! The sleigh's kinetic, potential and total energy.

use super::params::{SleighForces, SleighParams};
use super::state::SleighState;

/// T = m |v_C|² / 2 + I ω² / 2.
pub fn kinetic_energy(params: &SleighParams, s: &SleighState) -> f64 {
    0.5 * (params.mass * s.velocity().norm_squared() + params.inertia * s.omega * s.omega)
}

/// V = −m g · r_C.
pub fn potential_energy(params: &SleighParams, forces: &SleighForces, s: &SleighState) -> f64 {
    -params.mass * forces.gravity.dot(&s.position())
}

/// E = T + V.
pub fn total_energy(params: &SleighParams, forces: &SleighForces, s: &SleighState) -> f64 {
    kinetic_energy(params, s) + potential_energy(params, forces, s)
}
