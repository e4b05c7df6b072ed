//! The six reduced Chaplygin equations of the fork, with the scene's forces, as derived in
//! [equations of motion](crate::fork#equations-of-motion).

use nalgebra::Vector2;

use crate::fork::{Forces, Masses, e_phi, e_r};

/// Right-hand side of the [equations of motion](crate::fork#equations-of-motion) for the state
/// `[x1, y1, ξ, φ, ξ̇, u]` ([`crate::fork::PaperCoords::to_array`]).
#[derive(Clone, Copy, Debug)]
pub struct Chaplygin {
    /// Masses.
    pub masses: Masses,
    /// Applied forces.
    pub forces: Forces,
}

impl Chaplygin {
    /// dy/dt at state `y`.
    pub fn rhs(&self, y: &[f64; 6]) -> [f64; 6] {
        let [x1, y1, xi, phi, xi_dot, u] = *y;
        let (s, c) = phi.sin_cos();
        let er = Vector2::new(c, s);
        let r1 = Vector2::new(x1, y1);
        let (f1, f2) = self.forces.at(&self.masses, r1, r1 + xi * er);
        debug_assert_eq!(er, e_r(phi));
        [
            u * s,
            -u * c,
            xi_dot,
            u / xi,
            f2.dot(&er) / self.masses.m2,
            -f1.dot(&e_phi(phi)) / self.masses.m1,
        ]
    }
}
