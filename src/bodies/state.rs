//! The state of every body, and the flat vectors of the dynamic bodies' dofs.

use nalgebra::{DVector, Vector2};

use super::scene::BodiesScene;

/// `v` turned by +90°: perp(v) = (−v_y, v_x).
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// `v` turned by the angle `theta`: R(θ) v.
pub fn rotate(theta: f64, v: Vector2<f64>) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// One body's pose and velocity, at its centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// r, the centre of mass.
    pub position: Vector2<f64>,
    /// θ, the body frame's angle (not wrapped).
    pub angle: f64,
    /// v = ṙ.
    pub velocity: Vector2<f64>,
    /// ω = θ̇.
    pub omega: f64,
}

impl BodyState {
    /// The body point `p` (body frame, from the centre of mass) in the world: r + R p.
    pub fn point(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.position + rotate(self.angle, p)
    }

    /// The velocity of body point `p`: v + ω perp(R p).
    pub fn point_velocity(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.velocity + self.omega * perp(rotate(self.angle, p))
    }
}

/// Every body's state, by body index. A fixed body keeps its initial pose and zero velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesState {
    /// By body index.
    pub bodies: Vec<BodyState>,
    /// The time, which the drives and the steerings of a timed scene
    /// ([`BodiesScene::is_timed`]) read; 0 and unread in any other.
    pub time: f64,
}

impl BodiesState {
    /// The dynamic bodies' velocities (v_x, v_y, ω each), in dof order.
    pub fn velocities(&self, scene: &BodiesScene) -> DVector<f64> {
        let mut v = DVector::zeros(scene.dof_count());
        for (k, &i) in scene.dynamic_bodies().iter().enumerate() {
            let b = &self.bodies[i];
            v.fixed_rows_mut::<3>(3 * k)
                .copy_from_slice(&[b.velocity.x, b.velocity.y, b.omega]);
        }
        v
    }

    /// This state with the dynamic bodies' velocities `v` (in dof order).
    pub fn with_velocities(&self, scene: &BodiesScene, v: &DVector<f64>) -> Self {
        let mut out = self.clone();
        for (k, &i) in scene.dynamic_bodies().iter().enumerate() {
            out.bodies[i].velocity = Vector2::new(v[3 * k], v[3 * k + 1]);
            out.bodies[i].omega = v[3 * k + 2];
        }
        out
    }

    /// The state of the equations of motion: the dynamic bodies' (x, y, θ) in dof order, then
    /// their (v_x, v_y, ω): 6 numbers a dynamic body; and last the time in a timed scene
    /// ([`BodiesScene::is_timed`]), so that an autonomous integrator carries it.
    pub fn to_vector(&self, scene: &BodiesScene) -> DVector<f64> {
        let n = scene.dof_count();
        let mut y = DVector::zeros(2 * n + usize::from(scene.is_timed()));
        if scene.is_timed() {
            y[2 * n] = self.time;
        }
        for (k, &i) in scene.dynamic_bodies().iter().enumerate() {
            let b = &self.bodies[i];
            y.fixed_rows_mut::<3>(3 * k)
                .copy_from_slice(&[b.position.x, b.position.y, b.angle]);
        }
        y.rows_mut(n, n).copy_from(&self.velocities(scene));
        y
    }

    /// From the equations' state `y` ([`BodiesState::to_vector`]); fixed bodies from the scene.
    pub fn from_vector(scene: &BodiesScene, y: &DVector<f64>) -> Self {
        let n = scene.dof_count();
        let mut out = scene.initial_state();
        out.time = y.get(2 * n).copied().unwrap_or(0.0);
        for (k, &i) in scene.dynamic_bodies().iter().enumerate() {
            out.bodies[i] = BodyState {
                position: Vector2::new(y[3 * k], y[3 * k + 1]),
                angle: y[3 * k + 2],
                velocity: Vector2::new(y[n + 3 * k], y[n + 3 * k + 1]),
                omega: y[n + 3 * k + 2],
            };
        }
        out
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.bodies.iter().all(|b| {
            [
                b.position.x,
                b.position.y,
                b.angle,
                b.velocity.x,
                b.velocity.y,
                b.omega,
            ]
            .iter()
            .all(|x| x.is_finite())
        })
    }
}

impl BodiesScene {
    /// The state at t = 0 as the bodies give it (unprojected); fixed bodies at rest.
    pub fn initial_state(&self) -> BodiesState {
        let bodies = self.bodies().iter().map(|b| {
            let moving = if b.fixed { 0.0 } else { 1.0 };
            BodyState {
                position: b.position,
                angle: b.angle,
                velocity: moving * b.velocity,
                omega: moving * b.omega,
            }
        });
        BodiesState {
            bodies: bodies.collect(),
            time: 0.0,
        }
    }

    /// The diagonal of the mass matrix M on the dofs: (m, m, I) per dynamic body.
    pub fn mass_diagonal(&self) -> DVector<f64> {
        let mut m = DVector::zeros(self.dof_count());
        for (k, &i) in self.dynamic_bodies().iter().enumerate() {
            let b = &self.bodies()[i];
            m.fixed_rows_mut::<3>(3 * k)
                .copy_from_slice(&[b.mass, b.mass, b.inertia]);
        }
        m
    }
}

/// A body point the metrics compare: a centre of mass or a knife edge's blade point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackedPoint {
    /// The centre of mass of this body.
    Centre(usize),
    /// The blade point of this knife edge.
    KnifeEdge(usize),
}

/// The points the metrics compare, in order: each body's centre of mass (by body index), then
/// each knife edge's blade point, with their world positions.
pub fn tracked_points(scene: &BodiesScene, s: &BodiesState) -> Vec<(TrackedPoint, Vector2<f64>)> {
    let centres = (s.bodies.iter().enumerate()).map(|(i, b)| (TrackedPoint::Centre(i), b.position));
    let blades = scene
        .knife_edges()
        .iter()
        .enumerate()
        .map(|(k, e)| (TrackedPoint::KnifeEdge(k), s.bodies[e.body].point(e.point)));
    centres.chain(blades).collect()
}
