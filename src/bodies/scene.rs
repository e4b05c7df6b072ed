//! The scene's types: bodies by index (with names), knife edges, revolutes, springs, gravity,
//! walls; checked once by [`BodiesScene::new`].

use nalgebra::Vector2;

use super::schedule::{Drive, Steering};
use super::wall::Wall;

/// One rigid body as the scenario's `[[body]]` gives it: its parameters and its state at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Mass m (> 0; a fixed body's is not used).
    pub mass: f64,
    /// Inertia I about the centre of mass (> 0; a fixed body's is not used).
    pub inertia: f64,
    /// The centre of mass at t = 0.
    pub position: Vector2<f64>,
    /// The angle of the body frame at t = 0.
    pub angle: f64,
    /// The centre of mass's velocity at t = 0 (ignored for a fixed body).
    pub velocity: Vector2<f64>,
    /// ω at t = 0 (ignored for a fixed body).
    pub omega: f64,
    /// A disk collider centred on the centre of mass, of this radius.
    pub radius: Option<f64>,
    /// A box collider centred on the centre of mass, its sides along the body's axes, of these
    /// half-extents (a body has a disk or a box, or neither).
    pub half_extents: Option<Vector2<f64>>,
    /// A fixed body: an infinite mass that keeps its pose.
    pub fixed: bool,
}

/// A knife edge on `body` at body point `point` (from the centre of mass, body frame), the
/// blade along `blade` (body frame; unit once in a [`BodiesScene`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnifeEdge {
    /// Index of the body.
    pub body: usize,
    /// The blade point, body frame.
    pub point: Vector2<f64>,
    /// The blade's direction, body frame.
    pub blade: Vector2<f64>,
    /// The largest lateral force F the blade holds (> 0 and finite), or None for no limit:
    /// beyond it the blade skids, the force F opposing the slip (see
    /// [the module's docs](super#blades-that-skid)).
    pub max_lateral_force: Option<f64>,
}

/// A revolute joint: the body point `anchors[0]` of `bodies[0]` and `anchors[1]` of
/// `bodies[1]` (each in its body's frame) stay at one place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Revolute {
    /// Indices of the two bodies.
    pub bodies: [usize; 2],
    /// Each anchor in its body's frame, from its centre of mass.
    pub anchors: [Vector2<f64>; 2],
}

/// A linear spring between two body points: tension k (|d| − L₀) along d = P₁ − P₀.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Indices of the two bodies.
    pub bodies: [usize; 2],
    /// Each anchor in its body's frame, from its centre of mass.
    pub anchors: [Vector2<f64>; 2],
    /// k > 0.
    pub stiffness: f64,
    /// L₀ ≥ 0.
    pub rest_length: f64,
}

/// Everything a scene is made of, unchecked: the input of [`BodiesScene::new`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BodiesSpec {
    /// The bodies, by index.
    pub bodies: Vec<Body>,
    /// The knife edges.
    pub knife_edges: Vec<KnifeEdge>,
    /// The revolute joints.
    pub revolutes: Vec<Revolute>,
    /// The springs.
    pub springs: Vec<Spring>,
    /// Uniform gravity g: the force m g at each centre of mass.
    pub gravity: Vector2<f64>,
    /// Half-plane walls.
    pub walls: Vec<Wall>,
    /// Newton's coefficient of restitution of every impact, in [0, 1].
    pub restitution: f64,
    /// Coulomb's coefficient of friction of every contact, μ ≥ 0, for the engine's colliders:
    /// the model's impact law (and its reference solvers) is frictionless, and a scenario
    /// with μ > 0 refuses them.
    pub friction: f64,
    /// Forces and torques on bodies, from schedules.
    pub drives: Vec<Drive>,
    /// Revolutes whose relative angle follows a schedule.
    pub steerings: Vec<Steering>,
}

/// A checked scene of planar bodies. Its dynamic bodies' degrees of freedom (x, y, θ each) are
/// numbered in body order, fixed bodies skipped ([`BodiesScene::dof`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesScene {
    pub(super) spec: BodiesSpec,
    pub(super) dofs: Vec<Option<usize>>,
    pub(super) dynamic: Vec<usize>,
}

impl BodiesScene {
    /// The bodies, by index.
    pub fn bodies(&self) -> &[Body] {
        &self.spec.bodies
    }

    /// The knife edges (unit blades).
    pub fn knife_edges(&self) -> &[KnifeEdge] {
        &self.spec.knife_edges
    }

    /// True when some knife edge has a lateral force limit (it may skid).
    pub fn has_lateral_limits(&self) -> bool {
        self.knife_edges()
            .iter()
            .any(|e| e.max_lateral_force.is_some())
    }

    /// The revolute joints.
    pub fn revolutes(&self) -> &[Revolute] {
        &self.spec.revolutes
    }

    /// The springs.
    pub fn springs(&self) -> &[Spring] {
        &self.spec.springs
    }

    /// Gravity g.
    pub fn gravity(&self) -> Vector2<f64> {
        self.spec.gravity
    }

    /// The walls (unit normals).
    pub fn walls(&self) -> &[Wall] {
        &self.spec.walls
    }

    /// Newton's coefficient of restitution.
    pub fn restitution(&self) -> f64 {
        self.spec.restitution
    }

    /// Coulomb's coefficient of friction (see [`BodiesSpec::friction`]).
    pub fn friction(&self) -> f64 {
        self.spec.friction
    }

    /// The drives.
    pub fn drives(&self) -> &[Drive] {
        &self.spec.drives
    }

    /// The steered revolutes.
    pub fn steerings(&self) -> &[Steering] {
        &self.spec.steerings
    }

    /// True when the time drives something (a drive or a steering): the equations are then
    /// not autonomous and the state carries the time.
    pub fn is_timed(&self) -> bool {
        !self.spec.drives.is_empty() || !self.spec.steerings.is_empty()
    }

    /// Every schedule row's time after 0, sorted, once each: where a drive's force has a kink
    /// or a steering's δ̈ a jump, at which an integration of high order restarts.
    pub fn schedule_kinks(&self) -> Vec<f64> {
        let drives = self
            .drives()
            .iter()
            .flat_map(|d| d.schedule.iter().map(|r| r[0]));
        let steers = (self.steerings().iter()).flat_map(|s| s.schedule.iter().map(|r| r[0]));
        let mut times: Vec<f64> = drives.chain(steers).filter(|&t| t > 0.0).collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// The index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies().iter().position(|b| b.name == name)
    }

    /// The first of body `i`'s three degrees of freedom (x, y, θ), None for a fixed body.
    pub fn dof(&self, i: usize) -> Option<usize> {
        self.dofs[i]
    }

    /// The dynamic bodies' indices, in dof order.
    pub fn dynamic_bodies(&self) -> &[usize] {
        &self.dynamic
    }

    /// The number of degrees of freedom: 3 per dynamic body.
    pub fn dof_count(&self) -> usize {
        3 * self.dynamic.len()
    }
}
