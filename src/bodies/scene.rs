//! The scene: bodies by index (with names), knife edges, revolutes, springs, gravity, walls,
//! checked once by [`BodiesScene::new`].

use nalgebra::Vector2;

use super::contacts::{Wall, disk_gap};
use super::error::{BodiesError, Table};

/// The largest distance between a revolute's anchors at t = 0 that the scene accepts.
pub const REVOLUTE_START_GAP: f64 = 1e-9;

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
}

/// A checked scene of planar bodies. Its dynamic bodies' degrees of freedom (x, y, θ each) are
/// numbered in body order, fixed bodies skipped ([`BodiesScene::dof`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesScene {
    spec: BodiesSpec,
    dofs: Vec<Option<usize>>,
    dynamic: Vec<usize>,
}

impl BodiesScene {
    /// Checks `spec` (see [`BodiesError`] for every refusal) and normalises the blades. The
    /// initial velocities are not projected: [`super::project_velocities`] does that.
    pub fn new(mut spec: BodiesSpec) -> Result<Self, BodiesError> {
        check_bodies(&spec.bodies)?;
        for (k, edge) in spec.knife_edges.iter_mut().enumerate() {
            check_knife_edge(&spec.bodies, k, edge)?;
        }
        for (j, r) in spec.revolutes.iter().enumerate() {
            check_indices(&spec.bodies, Table::Revolute, j, r.bodies, r.anchors)?;
        }
        for (s, spring) in spec.springs.iter().enumerate() {
            check_spring(&spec.bodies, s, spring)?;
        }
        check_world(&mut spec)?;
        let mut dofs = Vec::with_capacity(spec.bodies.len());
        let mut dynamic = Vec::new();
        for (i, body) in spec.bodies.iter().enumerate() {
            dofs.push((!body.fixed).then(|| 3 * dynamic.len()));
            if !body.fixed {
                dynamic.push(i);
            }
        }
        let scene = Self {
            spec,
            dofs,
            dynamic,
        };
        scene.check_start()?;
        Ok(scene)
    }

    /// The anchors' and disks' positions at t = 0.
    fn check_start(&self) -> Result<(), BodiesError> {
        let start = self.initial_state();
        let j = super::jacobian(self, &start);
        if j.nrows() > 0 {
            super::factor(self, &j, &self.mass_diagonal()).map_err(BodiesError::DependentRows)?;
        }
        for (j, gap) in super::revolute_gaps(self, &start).into_iter().enumerate() {
            if gap.is_nan() || gap > REVOLUTE_START_GAP {
                return Err(BodiesError::RevoluteGap {
                    revolute: j,
                    distance: gap,
                });
            }
        }
        for (i, b) in self.bodies().iter().enumerate() {
            let Some(r) = b.radius else { continue };
            for (w, wall) in self.walls().iter().enumerate() {
                let gap = wall.gap(b.position, r);
                if gap <= 0.0 {
                    return Err(BodiesError::DiskInWall {
                        body: i,
                        wall: w,
                        gap,
                    });
                }
            }
            for (j, other) in self.bodies().iter().enumerate().skip(i + 1) {
                let Some(r2) = other.radius else { continue };
                let gap = disk_gap(b.position, r, other.position, r2);
                if gap <= 0.0 {
                    return Err(BodiesError::DisksOverlap {
                        bodies: [i, j],
                        gap,
                    });
                }
            }
        }
        Ok(())
    }

    /// The bodies, by index.
    pub fn bodies(&self) -> &[Body] {
        &self.spec.bodies
    }

    /// The knife edges (unit blades).
    pub fn knife_edges(&self) -> &[KnifeEdge] {
        &self.spec.knife_edges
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

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn finite(v: Vector2<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_bodies(bodies: &[Body]) -> Result<(), BodiesError> {
    for (i, b) in bodies.iter().enumerate() {
        if !positive(b.mass) {
            return Err(BodiesError::Mass {
                body: i,
                value: b.mass,
            });
        }
        if !positive(b.inertia) {
            return Err(BodiesError::Inertia {
                body: i,
                value: b.inertia,
            });
        }
        let fields = [
            ("position", finite(b.position)),
            ("angle", b.angle.is_finite()),
            ("velocity", finite(b.velocity)),
            ("omega", b.omega.is_finite()),
        ];
        if let Some((field, _)) = fields.into_iter().find(|(_, ok)| !ok) {
            return Err(BodiesError::NonFinite { body: i, field });
        }
        if let Some(r) = b.radius.filter(|r| !positive(*r)) {
            return Err(BodiesError::Radius { body: i, value: r });
        }
        if let Some(first) = bodies[..i].iter().position(|o| o.name == b.name) {
            return Err(BodiesError::DuplicateName {
                body: i,
                first,
                name: b.name.clone(),
            });
        }
    }
    Ok(())
}

fn check_indices(
    bodies: &[Body],
    table: Table,
    entry: usize,
    indices: [usize; 2],
    anchors: [Vector2<f64>; 2],
) -> Result<(), BodiesError> {
    if let Some(&index) = indices.iter().find(|&&i| i >= bodies.len()) {
        return Err(BodiesError::BodyIndex {
            table,
            entry,
            index,
            bodies: bodies.len(),
        });
    }
    if !anchors.iter().all(|a| finite(*a)) {
        return Err(BodiesError::Anchor { table, entry });
    }
    Ok(())
}

fn check_knife_edge(bodies: &[Body], k: usize, edge: &mut KnifeEdge) -> Result<(), BodiesError> {
    let Some(body) = bodies.get(edge.body) else {
        return Err(BodiesError::BodyIndex {
            table: Table::KnifeEdge,
            entry: k,
            index: edge.body,
            bodies: bodies.len(),
        });
    };
    if body.fixed {
        return Err(BodiesError::KnifeEdgeOnFixedBody {
            knife_edge: k,
            body: edge.body,
        });
    }
    let norm = edge.blade.norm();
    if !(positive(norm) && finite(edge.point)) {
        return Err(BodiesError::Blade {
            knife_edge: k,
            blade: edge.blade,
        });
    }
    edge.blade /= norm;
    Ok(())
}

fn check_spring(bodies: &[Body], s: usize, spring: &Spring) -> Result<(), BodiesError> {
    check_indices(bodies, Table::Spring, s, spring.bodies, spring.anchors)?;
    if !positive(spring.stiffness) {
        return Err(BodiesError::Stiffness {
            spring: s,
            value: spring.stiffness,
        });
    }
    if !(spring.rest_length.is_finite() && spring.rest_length >= 0.0) {
        return Err(BodiesError::RestLength {
            spring: s,
            value: spring.rest_length,
        });
    }
    Ok(())
}

/// Gravity, restitution and the walls' own values.
fn check_world(spec: &mut BodiesSpec) -> Result<(), BodiesError> {
    if !finite(spec.gravity) {
        return Err(BodiesError::Gravity(spec.gravity));
    }
    if !(0.0..=1.0).contains(&spec.restitution) {
        return Err(BodiesError::Restitution(spec.restitution));
    }
    for (w, wall) in spec.walls.iter_mut().enumerate() {
        *wall = Wall::new(wall.point, wall.normal).ok_or(BodiesError::Wall { wall: w })?;
    }
    Ok(())
}
