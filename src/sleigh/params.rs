//! The sleigh's body, its blade, and the applied force.

use std::fmt;

use nalgebra::Vector2;

/// `v` turned by +90°: perp(v) = (−v_y, v_x).
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// `v` turned by the angle `theta`: R(θ) v.
pub fn rotate(theta: f64, v: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Why a sleigh's parameters are refused.
#[derive(Clone, Debug, PartialEq)]
pub enum SleighError {
    /// The mass is not a positive finite number.
    Mass(f64),
    /// The inertia about the centre of mass is not a positive finite number.
    Inertia(f64),
    /// The blade point has a non-finite component.
    BladePoint(Vector2<f64>),
    /// The blade's direction is zero or has a non-finite component.
    Blade(Vector2<f64>),
}

impl fmt::Display for SleighError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Mass(m) => write!(f, "mass must be positive and finite, got {m}"),
            Self::Inertia(i) => write!(f, "inertia must be positive and finite, got {i}"),
            Self::BladePoint(p) => write!(f, "blade_point must be finite, got [{}, {}]", p.x, p.y),
            Self::Blade(b) => write!(
                f,
                "blade must be a finite non-zero direction, got [{}, {}]",
                b.x, b.y
            ),
        }
    }
}

impl std::error::Error for SleighError {}

/// One rigid body with a knife edge: mass m, inertia I about the centre of mass C, the blade
/// touching at body point p (from C, body frame) and pointing along the body unit vector b.
///
/// Build it with [`SleighParams::new`], which checks the values and normalises b; every
/// method of the module takes `blade` to be a unit vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleighParams {
    /// Mass m.
    pub mass: f64,
    /// Moment of inertia I about the centre of mass.
    pub inertia: f64,
    /// The point p where the blade touches, in the body frame, from the centre of mass.
    pub blade_point: Vector2<f64>,
    /// The blade's unit direction b in the body frame.
    pub blade: Vector2<f64>,
}

impl SleighParams {
    /// Checks the values and normalises `blade`.
    pub fn new(
        mass: f64,
        inertia: f64,
        blade_point: Vector2<f64>,
        blade: Vector2<f64>,
    ) -> Result<Self, SleighError> {
        if !(mass.is_finite() && mass > 0.0) {
            return Err(SleighError::Mass(mass));
        }
        if !(inertia.is_finite() && inertia > 0.0) {
            return Err(SleighError::Inertia(inertia));
        }
        if !(blade_point.x.is_finite() && blade_point.y.is_finite()) {
            return Err(SleighError::BladePoint(blade_point));
        }
        let norm = blade.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(SleighError::Blade(blade));
        }
        Ok(Self {
            mass,
            inertia,
            blade_point,
            blade: blade / norm,
        })
    }

    /// The standard sleigh: the blade along the body's x axis at p = (−a, 0), a distance `a`
    /// behind the centre of mass.
    pub fn standard(mass: f64, inertia: f64, a: f64) -> Result<Self, SleighError> {
        Self::new(mass, inertia, Vector2::new(-a, 0.0), Vector2::x())
    }

    /// The blade's normal in the body frame, n_l = perp(b).
    pub fn normal(&self) -> Vector2<f64> {
        perp(self.blade)
    }

    /// s = b · p, where the blade point lies along the blade from C. This is the constant c
    /// of the constraint row: c = n_l,y p_x − n_l,x p_y = b · p.
    pub fn along(&self) -> f64 {
        self.blade.dot(&self.blade_point)
    }

    /// d = n_l · p, how far the blade point lies off the blade's line through C. It does not
    /// enter the constraint (module docs).
    pub fn across(&self) -> f64 {
        self.normal().dot(&self.blade_point)
    }

    /// J = I + m s², the inertia about the body point s b: the foot of the blade point on the
    /// blade's line through C (the blade point itself when d = 0).
    pub fn pivot_inertia(&self) -> f64 {
        let s = self.along();
        self.inertia + self.mass * s * s
    }
}

/// The applied force: uniform gravity g (the sleigh on an inclined plane), F = m g at C.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SleighForces {
    /// The acceleration g in the plane.
    pub gravity: Vector2<f64>,
}

impl SleighForces {
    /// True when no force acts, so that the closed form applies.
    pub fn is_inertial(&self) -> bool {
        self.gravity == Vector2::zeros()
    }

    /// The force on the body at C, F = m g (no torque about C).
    pub fn force(&self, params: &SleighParams) -> Vector2<f64> {
        params.mass * self.gravity
    }
}
