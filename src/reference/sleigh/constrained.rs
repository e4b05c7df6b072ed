//! The sleigh as a [`ConstrainedSystem`] in q = (x, y, θ).

use nalgebra::{RowVector3, Vector2, Vector3};

use crate::reference::ConstrainedSystem;
use crate::sleigh::{SleighForces, SleighParams, SleighState, perp, rotate};

/// The sleigh: M = diag(m, m, I); the one row A(q) = (n_x, n_y, s) with n = R(θ) perp(b) and
/// s = b · p ([`crate::sleigh::constraint_row`]); the force m g at the centre of mass, no
/// torque.
#[derive(Clone, Copy, Debug)]
pub struct ConstrainedSleigh {
    /// The body and its blade.
    pub params: SleighParams,
    /// The applied force.
    pub forces: SleighForces,
}

impl ConstrainedSleigh {
    /// The configuration and velocity of a state.
    pub fn coordinates(s: &SleighState) -> (Vector3<f64>, Vector3<f64>) {
        (
            Vector3::new(s.x, s.y, s.theta),
            Vector3::new(s.vx, s.vy, s.omega),
        )
    }

    /// The state of a configuration and velocity.
    pub fn state(q: &Vector3<f64>, v: &Vector3<f64>) -> SleighState {
        SleighState::from_array([q[0], q[1], q[2], v[0], v[1], v[2]])
    }

    /// The blade's world normal n = R(θ) perp(b) at configuration `q`.
    pub fn normal(&self, q: &Vector3<f64>) -> Vector2<f64> {
        rotate(q[2], self.params.normal())
    }

    /// The constraint force Aᵀλ at configuration `q` as the force on the body at the blade
    /// point: λ n.
    pub fn reaction(&self, q: &Vector3<f64>, lambda: f64) -> Vector2<f64> {
        lambda * self.normal(q)
    }
}

impl ConstrainedSystem<3, 1> for ConstrainedSleigh {
    fn mass_diagonal(&self) -> Vector3<f64> {
        let m = self.params.mass;
        Vector3::new(m, m, self.params.inertia)
    }

    fn constraint_rows(&self, q: &Vector3<f64>) -> RowVector3<f64> {
        let n = self.normal(q);
        RowVector3::new(n.x, n.y, self.params.along())
    }

    /// Only n depends on q, through θ: ∂n/∂θ = perp(n), so ∂(A(q) v)/∂q = (0, 0, perp(n) ·
    /// (v_x, v_y)).
    fn constraint_rows_derivative(&self, q: &Vector3<f64>, v: &Vector3<f64>) -> RowVector3<f64> {
        let turn = perp(self.normal(q)).dot(&Vector2::new(v[0], v[1]));
        RowVector3::new(0.0, 0.0, turn)
    }

    fn forces(&self, _q: &Vector3<f64>) -> Vector3<f64> {
        let f = self.forces.force(&self.params);
        Vector3::new(f.x, f.y, 0.0)
    }
}
