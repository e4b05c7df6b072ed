//! The sleigh's state (of the centre of mass) and its initial data as scenario files give it.

use nalgebra::Vector2;

use super::params::{SleighParams, perp, rotate};

/// Position, heading and velocities of the centre of mass C: what every sleigh method reports.
/// The same numbers, as `[x, y, θ, v_x, v_y, ω]`, are the state of the equations of motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleighState {
    /// x of C.
    pub x: f64,
    /// y of C.
    pub y: f64,
    /// Heading θ: the angle of the body frame to the world frame (not wrapped).
    pub theta: f64,
    /// ẋ of C.
    pub vx: f64,
    /// ẏ of C.
    pub vy: f64,
    /// Angular velocity ω = θ̇.
    pub omega: f64,
}

impl SleighState {
    /// As `[x, y, θ, v_x, v_y, ω]`.
    pub fn to_array(self) -> [f64; 6] {
        [self.x, self.y, self.theta, self.vx, self.vy, self.omega]
    }

    /// From `[x, y, θ, v_x, v_y, ω]`.
    pub fn from_array([x, y, theta, vx, vy, omega]: [f64; 6]) -> Self {
        Self {
            x,
            y,
            theta,
            vx,
            vy,
            omega,
        }
    }

    /// r_C.
    pub fn position(&self) -> Vector2<f64> {
        Vector2::new(self.x, self.y)
    }

    /// v_C.
    pub fn velocity(&self) -> Vector2<f64> {
        Vector2::new(self.vx, self.vy)
    }

    /// The blade's world direction R(θ) b.
    pub fn blade(&self, params: &SleighParams) -> Vector2<f64> {
        rotate(self.theta, params.blade)
    }

    /// The blade's world normal n = R(θ) perp(b).
    pub fn normal(&self, params: &SleighParams) -> Vector2<f64> {
        rotate(self.theta, params.normal())
    }

    /// The blade point in the world, r_P = r_C + R(θ) p.
    pub fn blade_point(&self, params: &SleighParams) -> Vector2<f64> {
        self.position() + rotate(self.theta, params.blade_point)
    }

    /// The blade point's velocity, v_P = v_C + ω perp(R(θ) p).
    pub fn blade_point_velocity(&self, params: &SleighParams) -> Vector2<f64> {
        self.velocity() + self.omega * perp(rotate(self.theta, params.blade_point))
    }

    /// u = v_C · R b, the speed of C along the blade: the speed of the closed form.
    pub fn forward_speed(&self, params: &SleighParams) -> f64 {
        self.velocity().dot(&self.blade(params))
    }

    /// v_P · R b, the blade point's speed along the blade: the schema's `speed`.
    pub fn blade_speed(&self, params: &SleighParams) -> f64 {
        self.blade_point_velocity(params).dot(&self.blade(params))
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// Initial data as the scenario's `[initial]` table gives it: the pose of the centre of mass,
/// the blade point's speed along the blade, and the angular velocity. The constraint holds by
/// construction: the blade point's velocity is `speed` R b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleighInitial {
    /// x of C.
    pub x: f64,
    /// y of C.
    pub y: f64,
    /// Heading θ.
    pub theta: f64,
    /// The blade point's speed along the blade.
    pub speed: f64,
    /// Angular velocity ω.
    pub omega: f64,
}

impl SleighInitial {
    /// The state, with v_C = speed R b − ω perp(R p).
    pub fn to_state(&self, params: &SleighParams) -> SleighState {
        let v = self.speed * rotate(self.theta, params.blade)
            - self.omega * perp(rotate(self.theta, params.blade_point));
        SleighState {
            x: self.x,
            y: self.y,
            theta: self.theta,
            vx: v.x,
            vy: v.y,
            omega: self.omega,
        }
    }
}
