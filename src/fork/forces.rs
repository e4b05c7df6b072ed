//! The scene's applied forces: uniform gravity and a spring between the masses (see
//! [forced scenes](crate::fork#forced-scenes)).

use nalgebra::Vector2;

use super::state::{ForkState, Masses};

/// A linear spring between M1 and M2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Stiffness k.
    pub stiffness: f64,
    /// Rest length L.
    pub rest_length: f64,
}

/// All applied forces of a scene. The default is no force at all (inertial motion).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// Uniform acceleration g acting on both masses (F_i = m_i g).
    pub gravity: Vector2<f64>,
    /// Optional spring between the masses.
    pub spring: Option<Spring>,
}

impl Forces {
    /// True when no force acts, so that the closed form applies.
    pub fn is_inertial(&self) -> bool {
        self.gravity == Vector2::zeros() && self.spring.is_none_or(|s| s.stiffness == 0.0)
    }

    /// The applied forces (F1, F2) at positions `r1`, `r2`.
    pub fn at(
        &self,
        masses: &Masses,
        r1: Vector2<f64>,
        r2: Vector2<f64>,
    ) -> (Vector2<f64>, Vector2<f64>) {
        let mut f1 = masses.m1 * self.gravity;
        let mut f2 = masses.m2 * self.gravity;
        if let Some(s) = self.spring {
            let d = r2 - r1;
            let xi = d.norm();
            if xi > 0.0 {
                let f = -s.stiffness * (xi - s.rest_length) / xi * d;
                f2 += f;
                f1 -= f;
            }
        }
        (f1, f2)
    }

    /// Potential energy: −(m1 g·r1 + m2 g·r2) + k (ξ − L)² / 2.
    pub fn potential(&self, masses: &Masses, r1: Vector2<f64>, r2: Vector2<f64>) -> f64 {
        let mut v = -(masses.m1 * self.gravity.dot(&r1) + masses.m2 * self.gravity.dot(&r2));
        if let Some(s) = self.spring {
            let stretch = (r2 - r1).norm() - s.rest_length;
            v += 0.5 * s.stiffness * stretch * stretch;
        }
        v
    }

    /// Total energy of a state: kinetic plus potential.
    pub fn energy(&self, masses: &Masses, s: &ForkState) -> f64 {
        kinetic_energy(masses, s) + self.potential(masses, s.r1, s.r2)
    }
}

/// Kinetic energy m1 |v1|² / 2 + m2 |v2|² / 2 (equal to T* on the constraints).
pub fn kinetic_energy(masses: &Masses, s: &ForkState) -> f64 {
    0.5 * (masses.m1 * s.v1.norm_squared() + masses.m2 * s.v2.norm_squared())
}
