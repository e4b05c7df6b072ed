//! The exact force-free motion of the sleigh: (u, ω) in closed form, the position by quadrature.

use std::fmt;

use nalgebra::Vector2;

use super::params::{SleighForces, SleighParams, rotate};
use super::quadrature::Composite;
use super::state::{SleighInitial, SleighState};

/// Why the closed form does not apply.
#[derive(Clone, Debug, PartialEq)]
pub enum ClosedFormRefusal {
    /// A force acts: only the force-free motion has a closed form.
    Forces {
        /// The scene's gravity.
        gravity: Vector2<f64>,
    },
}

impl fmt::Display for ClosedFormRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Forces { gravity } => write!(
                f,
                "the sleigh's closed form is force-free only, but gravity is [{}, {}]",
                gravity.x, gravity.y
            ),
        }
    }
}

impl std::error::Error for ClosedFormRefusal {}

/// The forward speed u of C along the blade, the angular velocity ω and the heading θ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spin {
    /// u = v_C · R b.
    pub forward_speed: f64,
    /// ω.
    pub omega: f64,
    /// θ.
    pub theta: f64,
}

/// How (u, ω) evolve.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Law {
    /// ω0 = 0 or b · p = 0: u and ω stay at their initial values.
    Uniform,
    /// u = V tanh(k t + φ0), ω = Ω sech(k t + φ0).
    Decaying {
        /// V = √(2E/m).
        v: f64,
        /// Ω = ±√(2E/J), with the sign of ω0.
        spin: f64,
        /// k = m a V / J, a = −b · p.
        k: f64,
        /// φ0 = −k t0 = asinh(u0 √(m/J) / |ω0|).
        phase: f64,
    },
}

/// gd(x) − gd(y), gd the Gudermannian, accurate when x − y is small (gd = 2 atan tanh(·/2)).
fn gd_diff(x: f64, y: f64) -> f64 {
    let (a, b) = ((0.5 * x).tanh(), (0.5 * y).tanh());
    let a_minus_b = if (x - y).abs() <= 1.0 {
        (0.5 * (x - y)).sinh() / ((0.5 * x).cosh() * (0.5 * y).cosh())
    } else {
        a - b
    };
    2.0 * (a_minus_b / (1.0 + a * b)).atan()
}

/// The force-free motion of any sleigh (module docs, "closed form"): exact speeds and heading,
/// and the position of C by composite Gauss–Legendre quadrature of its exact velocity.
pub struct SleighClosedForm {
    params: SleighParams,
    start: SleighState,
    u0: f64,
    law: Law,
    quad: Composite,
    last: (f64, Vector2<f64>),
}

impl SleighClosedForm {
    /// From the initial data; refused when a force acts.
    pub fn new(
        params: SleighParams,
        forces: SleighForces,
        initial: &SleighInitial,
    ) -> Result<Self, ClosedFormRefusal> {
        if !forces.is_inertial() {
            return Err(ClosedFormRefusal::Forces {
                gravity: forces.gravity,
            });
        }
        let start = initial.to_state(&params);
        let (u0, w0) = (start.forward_speed(&params), initial.omega);
        let (m, j, s) = (params.mass, params.pivot_inertia(), params.along());
        let law = if w0 == 0.0 || s == 0.0 {
            Law::Uniform
        } else {
            let energy = 0.5 * (m * u0 * u0 + j * w0 * w0);
            let v = (2.0 * energy / m).sqrt();
            Law::Decaying {
                v,
                spin: (2.0 * energy / j).sqrt().copysign(w0),
                k: -m * s * v / j,
                phase: (u0 * (m / j).sqrt() / w0.abs()).asinh(),
            }
        };
        let rate = match law {
            Law::Uniform => w0,
            Law::Decaying { spin, .. } => spin,
        };
        Ok(Self {
            params,
            start,
            u0,
            law,
            quad: Composite::for_rate(rate),
            last: (0.0, start.position()),
        })
    }

    /// The kinetic energy E = m u² / 2 + J ω² / 2, which the motion keeps.
    pub fn energy(&self) -> f64 {
        let w0 = self.start.omega;
        0.5 * (self.params.mass * self.u0 * self.u0 + self.params.pivot_inertia() * w0 * w0)
    }

    /// lim u as t → ∞: V sign(a) when the sleigh turns (a = −b · p), else u0.
    pub fn terminal_speed(&self) -> f64 {
        match self.law {
            Law::Uniform => self.u0,
            Law::Decaying { v, k, .. } => v.copysign(k),
        }
    }

    /// The time t0 = −φ0 / k at which u = 0 and |ω| is greatest (`None` when u and ω are
    /// constant).
    pub fn turning_time(&self) -> Option<f64> {
        match self.law {
            Law::Uniform => None,
            Law::Decaying { k, phase, .. } => Some(-phase / k),
        }
    }

    /// u, ω and θ at time `t`.
    pub fn spin_at(&self, t: f64) -> Spin {
        let (theta0, w0) = (self.start.theta, self.start.omega);
        match self.law {
            Law::Uniform => Spin {
                forward_speed: self.u0,
                omega: w0,
                theta: theta0 + w0 * t,
            },
            Law::Decaying { v, spin, k, phase } => {
                let psi = k * t + phase;
                Spin {
                    forward_speed: v * psi.tanh(),
                    omega: spin / psi.cosh(),
                    theta: theta0 + spin / k * gd_diff(psi, phase),
                }
            }
        }
    }

    /// v_C = R(θ) (u b + a ω perp(b)) at time `t`, a = −b · p.
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        let Spin {
            forward_speed: u,
            omega,
            theta,
        } = self.spin_at(t);
        let a = -self.params.along();
        rotate(
            theta,
            u * self.params.blade + a * omega * self.params.normal(),
        )
    }

    fn state_from(&self, t: f64, position: Vector2<f64>) -> SleighState {
        let spin = self.spin_at(t);
        let v = self.velocity_at(t);
        SleighState {
            x: position.x,
            y: position.y,
            theta: spin.theta,
            vx: v.x,
            vy: v.y,
            omega: spin.omega,
        }
    }

    /// The state at time `t`, the position integrated from t = 0.
    pub fn state_at(&self, t: f64) -> SleighState {
        let r = self.start.position() + self.quad.integrate(0.0, t, |s| self.velocity_at(s));
        self.state_from(t, r)
    }

    /// The state at time `t`, the position integrated from the last time asked for when `t`
    /// is later (from t = 0 otherwise): what a run through the sample times uses.
    pub fn advance_to(&mut self, t: f64) -> SleighState {
        let (t_last, r_last) = if t >= self.last.0 {
            self.last
        } else {
            (0.0, self.start.position())
        };
        let r = r_last + self.quad.integrate(t_last, t, |s| self.velocity_at(s));
        self.last = (t, r);
        self.state_from(t, r)
    }
}
