//! The fork's state in Cartesian form and in the paper's coordinates.

use nalgebra::Vector2;

/// Unit vector along the rod, from M1 towards M2, at angle `phi`.
pub fn e_r(phi: f64) -> Vector2<f64> {
    Vector2::new(phi.cos(), phi.sin())
}

/// Unit vector across the rod, `e_r` turned by +90°.
pub fn e_phi(phi: f64) -> Vector2<f64> {
    Vector2::new(-phi.sin(), phi.cos())
}

/// Masses of the two points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Masses {
    /// Mass of M1, the point whose knife edge lies across the rod.
    pub m1: f64,
    /// Mass of M2, the point whose knife edge lies along the rod.
    pub m2: f64,
}

impl Default for Masses {
    fn default() -> Self {
        Self { m1: 1.0, m2: 1.0 }
    }
}

/// Positions and velocities of the two masses: what every method reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForkState {
    /// Position of M1.
    pub r1: Vector2<f64>,
    /// Position of M2.
    pub r2: Vector2<f64>,
    /// Velocity of M1.
    pub v1: Vector2<f64>,
    /// Velocity of M2.
    pub v2: Vector2<f64>,
}

/// The paper's coordinates (x1, y1, ξ, φ) and independent velocities (ξ̇, u = ξφ̇).
///
/// This is also the state vector of the reduced Chaplygin equations
/// ([equations of motion](crate::fork#equations-of-motion)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperCoords {
    /// x of M1.
    pub x1: f64,
    /// y of M1.
    pub y1: f64,
    /// Distance |r2 − r1|.
    pub xi: f64,
    /// Angle of the rod to the x axis.
    pub phi: f64,
    /// ξ̇, the speed of M2 along the rod.
    pub xi_dot: f64,
    /// u = ξφ̇; M1 moves with velocity −u e_φ.
    pub u: f64,
}

impl PaperCoords {
    /// As the array `[x1, y1, ξ, φ, ξ̇, u]` that the integrators advance.
    pub fn to_array(self) -> [f64; 6] {
        [self.x1, self.y1, self.xi, self.phi, self.xi_dot, self.u]
    }

    /// From the array `[x1, y1, ξ, φ, ξ̇, u]`.
    pub fn from_array(y: [f64; 6]) -> Self {
        Self {
            x1: y[0],
            y1: y[1],
            xi: y[2],
            phi: y[3],
            xi_dot: y[4],
            u: y[5],
        }
    }

    /// φ̇ = u / ξ.
    pub fn phi_dot(&self) -> f64 {
        self.u / self.xi
    }

    /// The Cartesian state, with velocities on the constraints (v1 = −u e_φ, v2 = ξ̇ e_r).
    pub fn to_state(&self) -> ForkState {
        let r1 = Vector2::new(self.x1, self.y1);
        let er = e_r(self.phi);
        ForkState {
            r1,
            r2: r1 + self.xi * er,
            v1: -self.u * e_phi(self.phi),
            v2: self.xi_dot * er,
        }
    }
}

impl ForkState {
    /// r2 − r1.
    pub fn rod(&self) -> Vector2<f64> {
        self.r2 - self.r1
    }

    /// ξ = |r2 − r1|.
    pub fn xi(&self) -> f64 {
        self.rod().norm()
    }

    /// φ = atan2(y2 − y1, x2 − x1), in (−π, π].
    pub fn phi(&self) -> f64 {
        let d = self.rod();
        d.y.atan2(d.x)
    }

    /// ξ̇ = e_r · (v2 − v1), from the velocities as they are (on or off the constraints).
    pub fn xi_dot(&self) -> f64 {
        e_r(self.phi()).dot(&(self.v2 - self.v1))
    }

    /// u = ξφ̇ = e_φ · (v2 − v1).
    pub fn u(&self) -> f64 {
        e_phi(self.phi()).dot(&(self.v2 - self.v1))
    }

    /// φ̇ = u / ξ.
    pub fn phi_dot(&self) -> f64 {
        self.u() / self.xi()
    }

    /// The paper's coordinates. φ is taken in (−π, π]; use [`ForkState::to_paper_near`] to keep
    /// it continuous along a motion.
    pub fn to_paper(&self) -> PaperCoords {
        PaperCoords {
            x1: self.r1.x,
            y1: self.r1.y,
            xi: self.xi(),
            phi: self.phi(),
            xi_dot: self.xi_dot(),
            u: self.u(),
        }
    }

    /// The paper's coordinates with φ unwrapped to lie within π of `phi_near`.
    pub fn to_paper_near(&self, phi_near: f64) -> PaperCoords {
        let mut p = self.to_paper();
        p.phi = unwrap_angle(p.phi, phi_near);
        p
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        [self.r1, self.r2, self.v1, self.v2]
            .iter()
            .all(|v| v.x.is_finite() && v.y.is_finite())
    }
}

/// The representative of `angle` (mod 2π) nearest to `near`.
pub fn unwrap_angle(angle: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    angle + tau * ((near - angle) / tau).round()
}
