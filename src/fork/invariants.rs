//! Constraint residuals, first integrals and constraint reactions of the fork, as derived in
//! [`crate::fork`].

use nalgebra::Vector2;

use super::forces::Forces;
use super::state::{ForkState, Masses, e_phi, e_r};

/// The three constraint residuals of a state (see
/// [configuration and constraints](crate::fork#configuration-and-constraints)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residuals {
    /// Knife edge at M1, across the rod: v1 · e_r.
    pub knife1: f64,
    /// Knife edge at M2, along the rod: v2 · e_φ.
    pub knife2: f64,
    /// The paper's (1.1): v1 · v2.
    pub orthogonality: f64,
}

impl Residuals {
    /// Of a state.
    pub fn of(s: &ForkState) -> Self {
        let phi = s.phi();
        Self {
            knife1: s.v1.dot(&e_r(phi)),
            knife2: s.v2.dot(&e_phi(phi)),
            orthogonality: s.v1.dot(&s.v2),
        }
    }

    /// max(|v1·e_r|, |v2·e_φ|): the constraint violation the metrics report.
    pub fn max_knife(&self) -> f64 {
        self.knife1.abs().max(self.knife2.abs())
    }
}

/// The paper's first integrals (2.5) (see
/// [inertial motion](crate::fork#inertial-motion-the-closed-form)), and the quantity of its
/// section 3 claim (see [misprints](crate::fork#the-papers-claims-and-misprints)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrals {
    /// ξ̇ (conserved without forces).
    pub xi_dot: f64,
    /// u = ξφ̇ (conserved without forces and with the spring).
    pub xi_phi_dot: f64,
    /// ξ²φ̇ = ξ u, which the paper's section 3 claims is conserved.
    pub xi2_phi_dot: f64,
}

impl Integrals {
    /// Of a state.
    pub fn of(s: &ForkState) -> Self {
        let u = s.u();
        Self {
            xi_dot: s.xi_dot(),
            xi_phi_dot: u,
            xi2_phi_dot: s.xi() * u,
        }
    }
}

/// The ideal constraint reactions (R1 on M1, R2 on M2) that keep the motion on the constraints,
/// from the state's ξ̇ and u: the formula of [reactions](crate::fork#reactions).
pub fn reactions(masses: &Masses, forces: &Forces, s: &ForkState) -> (Vector2<f64>, Vector2<f64>) {
    let phi = s.phi();
    let (er, ep) = (e_r(phi), e_phi(phi));
    let (f1, f2) = forces.at(masses, s.r1, s.r2);
    let u = s.u();
    let phi_dot = u / s.xi();
    let r1 = (masses.m1 * u * phi_dot - f1.dot(&er)) * er;
    let r2 = (masses.m2 * s.xi_dot() * phi_dot - f2.dot(&ep)) * ep;
    (r1, r2)
}
