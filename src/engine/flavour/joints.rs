//! Nonholonomic velocity joints: a set a user keeps beside rapier's own sets and applies
//! around every [`PhysicsPipeline::step`](super::rapier::prelude::PhysicsPipeline::step).
//!
//! A knife edge at a point p of a body lets that point move only along its blade:
//! n · (v + ω × (p − x)) = 0, with n the blade's normal. The blade is fixed in the body, or lies
//! along or across the line from the body to another body (as on the fork of Zeković 2008).
//!
//! ```
//! use nhfork::engine::f64::joints::{Blade, KnifeEdge, NonholonomicJointSet};
//! use nhfork::engine::f64::rapier::prelude::*;
//!
//! // A Chaplygin-sleigh-like body: a knife edge 0.5 behind its centre of mass, blade along
//! // the body's x axis; it is pushed sideways and spun.
//! let mut bodies = RigidBodySet::new();
//! let sleigh = bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
//!         .linvel(Vector::new(1.0, 0.0))
//!         .angvel(0.5)
//!         .can_sleep(false),
//! );
//! let mut joints = NonholonomicJointSet::new();
//! joints.insert(KnifeEdge { body: sleigh, local_point: Vector::new(-0.5, 0.0), blade: Blade::Fixed(Vector::X) });
//! // Put the initial velocity on the constraint, then step.
//! let params = IntegrationParameters::default();
//! let (mut islands, mut broad, mut narrow) = (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! let (mut colliders, mut ij, mut mj) = (ColliderSet::new(), ImpulseJointSet::new(), MultibodyJointSet::new());
//! let (mut soft, mut ccd, mut pipeline) = (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
//! for _ in 0..120 {
//!     pipeline.step(Vector::ZERO, &params, &mut islands, &mut broad, &mut narrow, &mut bodies,
//!         &mut colliders, &mut ij, &mut mj, &mut soft, &mut ccd, &(), &());
//!     joints.project(&mut bodies).unwrap();
//! }
//! // The blade point never slips sideways: its velocity across the blade is zero after each
//! // projection, and the lever arm makes the body turn as it goes.
//! assert!(joints.max_residual(&bodies) < 1e-12);
//! assert!(bodies[sleigh].rotation().angle().abs() > 0.1);
//! ```

use super::Real;
use super::rapier::math::Vector;
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};

/// The direction of a knife edge's blade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Blade {
    /// A unit direction fixed in the body's frame.
    Fixed(Vector),
    /// Along the line from this body's centre to the other body's centre.
    AlongLineTo(RigidBodyHandle),
    /// Across (perpendicular to) the line from this body's centre to the other body's centre.
    AcrossLineTo(RigidBodyHandle),
}

/// A knife edge: the body's point `local_point` may move only along the blade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnifeEdge {
    /// The body that carries the blade.
    pub body: RigidBodyHandle,
    /// Where the blade touches, in the body's frame.
    pub local_point: Vector,
    /// The blade's direction.
    pub blade: Blade,
}

/// The paper's nonlinear constraint v1 · v2 = 0 between two bodies' centre velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orthogonality {
    /// The first body.
    pub body1: RigidBodyHandle,
    /// The second body.
    pub body2: RigidBodyHandle,
}

/// One nonholonomic joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NonholonomicJoint {
    /// A knife edge.
    KnifeEdge(KnifeEdge),
    /// v1 · v2 = 0, linearised by Chetayev's rule: its row is [v2ᵀ, v1ᵀ].
    Orthogonality(Orthogonality),
}

impl From<KnifeEdge> for NonholonomicJoint {
    fn from(k: KnifeEdge) -> Self {
        Self::KnifeEdge(k)
    }
}

impl From<Orthogonality> for NonholonomicJoint {
    fn from(o: Orthogonality) -> Self {
        Self::Orthogonality(o)
    }
}

/// Handle of a joint in a [`NonholonomicJointSet`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct NonholonomicJointHandle(pub usize);

/// Why a projection could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum ProjectionError {
    /// The constraint rows are (nearly) dependent: the reactions are undetermined.
    LostRank {
        /// The smallest eigenvalue of J M⁻¹ Jᵀ with its rows scaled to unit diagonal.
        min_eigenvalue: f64,
    },
    /// A body of a joint has no mass yet (rapier applies additional mass in its first step).
    NoMass,
    /// A velocity or a row was not finite.
    NonFinite,
    /// Rapier quarantined a body: its state went non-finite in the step, and rapier rolled it
    /// back, zeroed its velocity and disabled it.
    Quarantined,
}

/// The impulse one joint applied to each of its bodies in the last projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointImpulse {
    /// The joint.
    pub joint: NonholonomicJointHandle,
    /// The first (or only) body.
    pub body1: Option<RigidBodyHandle>,
    /// The second body, for a two-body joint.
    pub body2: Option<RigidBodyHandle>,
    /// Linear impulse on the first (or only) body.
    pub linear1: Vector,
    /// Angular impulse on the first body.
    pub angular1: Real,
    /// Linear impulse on the second body (zero for a knife edge).
    pub linear2: Vector,
}

/// A constraint row: J for at most two bodies (linear and angular parts).
#[derive(Clone, Copy, Debug)]
struct Row {
    body1: RigidBodyHandle,
    lin1: Vector,
    ang1: Real,
    body2: Option<(RigidBodyHandle, Vector)>,
}

/// Smallest eigenvalue of the unit-diagonal J M⁻¹ Jᵀ below which the rows count as dependent.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// The nonholonomic joints of a world.
#[derive(Clone, Debug, Default)]
pub struct NonholonomicJointSet {
    joints: Vec<NonholonomicJoint>,
    impulses: Vec<JointImpulse>,
    /// The joints grouped by shared bodies, kept until a joint is added.
    groups: Vec<Vec<usize>>,
    /// Scratch for each projection (rows and one group's multipliers), kept to spare
    /// allocations in every step.
    rows: Vec<Row>,
    lambda: Vec<f64>,
}

/// The blade's unit direction of a knife edge in the bodies' current configuration.
pub fn blade_direction(bodies: &RigidBodySet, k: &KnifeEdge) -> Vector {
    let b = &bodies[k.body];
    match k.blade {
        Blade::Fixed(d) => (*b.rotation() * d).normalize(),
        Blade::AlongLineTo(other) => (bodies[other].translation() - b.translation()).normalize(),
        Blade::AcrossLineTo(other) => (bodies[other].translation() - b.translation())
            .normalize()
            .perp(),
    }
}

/// The world position of a knife edge's point.
pub fn blade_point(bodies: &RigidBodySet, k: &KnifeEdge) -> Vector {
    let b = &bodies[k.body];
    b.translation() + *b.rotation() * k.local_point
}

impl NonholonomicJointSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a joint.
    pub fn insert(&mut self, joint: impl Into<NonholonomicJoint>) -> NonholonomicJointHandle {
        self.joints.push(joint.into());
        self.groups.clear();
        NonholonomicJointHandle(self.joints.len() - 1)
    }

    /// The joints, in insertion order.
    pub fn iter(&self) -> impl Iterator<Item = (NonholonomicJointHandle, &NonholonomicJoint)> {
        self.joints
            .iter()
            .enumerate()
            .map(|(i, j)| (NonholonomicJointHandle(i), j))
    }

    /// The impulses of the last [`NonholonomicJointSet::project`].
    pub fn impulses(&self) -> &[JointImpulse] {
        &self.impulses
    }

    fn row(bodies: &RigidBodySet, joint: &NonholonomicJoint) -> Row {
        match joint {
            NonholonomicJoint::KnifeEdge(k) => {
                let n = blade_direction(bodies, k).perp();
                let r = blade_point(bodies, k) - bodies[k.body].translation();
                Row {
                    body1: k.body,
                    lin1: n,
                    ang1: r.perp_dot(n),
                    body2: None,
                }
            }
            NonholonomicJoint::Orthogonality(o) => Row {
                body1: o.body1,
                lin1: bodies[o.body2].linvel(),
                ang1: 0.0,
                body2: Some((o.body2, bodies[o.body1].linvel())),
            },
        }
    }

    /// The residual of a joint: the blade point's velocity across the blade, or v1 · v2.
    pub fn residual(&self, bodies: &RigidBodySet, handle: NonholonomicJointHandle) -> Real {
        match &self.joints[handle.0] {
            NonholonomicJoint::KnifeEdge(k) => {
                let b = &bodies[k.body];
                let r = blade_point(bodies, k) - b.translation();
                let v = b.linvel() + r.perp() * b.angvel();
                v.dot(blade_direction(bodies, k).perp())
            }
            NonholonomicJoint::Orthogonality(o) => {
                bodies[o.body1].linvel().dot(bodies[o.body2].linvel())
            }
        }
    }

    /// The largest |residual| over the joints.
    pub fn max_residual(&self, bodies: &RigidBodySet) -> Real {
        (0..self.joints.len())
            .map(|i| self.residual(bodies, NonholonomicJointHandle(i)).abs())
            .fold(0.0, Real::max)
    }

    /// Projects the velocities onto the constraints in the metric of the masses: solves
    /// J M⁻¹ Jᵀ λ = −J v and applies Δv = M⁻¹ Jᵀ λ. This is the least kinetic-energy change
    /// that satisfies every joint (Gauss's principle). The impulses are kept for
    /// [`NonholonomicJointSet::impulses`]; the reaction forces over a step are the impulses
    /// divided by the step.
    pub fn project(&mut self, bodies: &mut RigidBodySet) -> Result<(), ProjectionError> {
        self.rows.clear();
        for j in &self.joints {
            self.rows.push(Self::row(bodies, j));
        }
        self.impulses.clear();
        // Joints that share no body are independent: solve each connected group on its own.
        if self.groups.is_empty() {
            self.groups = groups(&self.rows);
        }
        for group in &self.groups {
            group_multipliers(bodies, &self.rows, group, &mut self.lambda)?;
            for (&i, &l) in group.iter().zip(&self.lambda) {
                self.impulses
                    .push(apply(bodies, &self.rows[i], NonholonomicJointHandle(i), l)?);
            }
        }
        self.impulses.sort_by_key(|imp| imp.joint.0);
        Ok(())
    }
}

/// The rows grouped into sets that share bodies (union–find over the rows).
fn groups(rows: &[Row]) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..rows.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut owner: std::collections::HashMap<RigidBodyHandle, usize> =
        std::collections::HashMap::new();
    for (i, r) in rows.iter().enumerate() {
        for b in std::iter::once(r.body1).chain(r.body2.map(|(h, _)| h)) {
            if let Some(&j) = owner.get(&b) {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                parent[ri] = rj;
            } else {
                owner.insert(b, i);
            }
        }
    }
    let mut by_root: std::collections::BTreeMap<usize, Vec<usize>> =
        std::collections::BTreeMap::new();
    for i in 0..rows.len() {
        by_root.entry(root(&mut parent, i)).or_default().push(i);
    }
    by_root.into_values().collect()
}

fn dot(a: Vector, b: Vector) -> f64 {
    super::wide(a.x) * super::wide(b.x) + super::wide(a.y) * super::wide(b.y)
}

/// The entries of a row for each of its bodies: (body, linear part, angular part).
fn parts(r: &Row) -> impl Iterator<Item = (RigidBodyHandle, Vector, Real)> {
    std::iter::once((r.body1, r.lin1, r.ang1)).chain(r.body2.map(|(h, l)| (h, l, 0.0)))
}

/// The multipliers λ of one group into `out`: J M⁻¹ Jᵀ λ = −J v, in f64 whatever the engine's
/// precision. A group of one row (every knife edge on a body of its own) needs no matrix.
fn group_multipliers(
    bodies: &RigidBodySet,
    rows: &[Row],
    group: &[usize],
    out: &mut Vec<f64>,
) -> Result<(), ProjectionError> {
    let rhs = |i: usize| {
        -parts(&rows[i])
            .map(|(h, l, w)| {
                dot(l, bodies[h].linvel()) + super::wide(w) * super::wide(bodies[h].angvel())
            })
            .sum::<f64>()
    };
    let gram = |i: usize, j: usize| -> Result<f64, ProjectionError> {
        let mut g = 0.0;
        for (hi, li, ai) in parts(&rows[i]) {
            for (hj, lj, aj) in parts(&rows[j]) {
                if hi == hj {
                    let (im, ii) = inverse_mass(bodies, hi)?;
                    g += im * dot(li, lj) + ii * super::wide(ai) * super::wide(aj);
                }
            }
        }
        Ok(g)
    };
    out.clear();
    if let [i] = *group {
        let (g, b) = (gram(i, i)?, rhs(i));
        if !(g.is_finite() && b.is_finite()) {
            return Err(ProjectionError::NonFinite);
        }
        // One row alone loses rank only if it vanishes.
        if g <= 0.0 {
            return Err(ProjectionError::LostRank {
                min_eigenvalue: 0.0,
            });
        }
        out.push(b / g);
        return Ok(());
    }
    let n = group.len();
    let mut g = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut b = nalgebra::DVector::<f64>::zeros(n);
    for (a, &i) in group.iter().enumerate() {
        b[a] = rhs(i);
        for (c, &j) in group.iter().enumerate() {
            g[(a, c)] = gram(i, j)?;
        }
    }
    if !g.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return Err(ProjectionError::NonFinite);
    }
    out.extend(solve_spd(g, b)?.iter());
    Ok(())
}

/// Applies Δv = M⁻¹ Jᵀ λ for one row and returns its impulse.
fn apply(
    bodies: &mut RigidBodySet,
    r: &Row,
    joint: NonholonomicJointHandle,
    l: f64,
) -> Result<JointImpulse, ProjectionError> {
    let scale = |v: Vector| v * super::real(l);
    let (im1, ii1) = inverse_mass(bodies, r.body1)?;
    let (lin1, ang1) = (scale(r.lin1), super::real(l * super::wide(r.ang1)));
    let b1 = &mut bodies[r.body1];
    b1.set_linvel(b1.linvel() + lin1 * super::real(im1), false);
    b1.set_angvel(b1.angvel() + ang1 * super::real(ii1), false);
    let mut linear2 = Vector::ZERO;
    if let Some((h2, l2)) = r.body2 {
        let (im2, _) = inverse_mass(bodies, h2)?;
        linear2 = scale(l2);
        let b2 = &mut bodies[h2];
        b2.set_linvel(b2.linvel() + linear2 * super::real(im2), false);
    }
    Ok(JointImpulse {
        joint,
        body1: Some(r.body1),
        body2: r.body2.map(|b| b.0),
        linear1: lin1,
        angular1: ang1,
        linear2,
    })
}

/// The inverse mass and inverse angular inertia of a body.
fn inverse_mass(bodies: &RigidBodySet, h: RigidBodyHandle) -> Result<(f64, f64), ProjectionError> {
    let p = bodies[h].mass_properties();
    let inv_mass = super::wide(p.effective_inv_mass.x);
    if inv_mass.is_nan() || inv_mass <= 0.0 {
        return Err(ProjectionError::NoMass);
    }
    Ok((inv_mass, super::wide(p.effective_world_inv_inertia)))
}

/// Solves G λ = b for the symmetric positive semi-definite G = J M⁻¹ Jᵀ, refusing (nearly)
/// dependent rows. The test is on G with its rows scaled to unit diagonal, so that it does not
/// depend on the rows' units or the speeds in them (a knife edge's row is a unit vector, the
/// orthogonality row a velocity): its smallest eigenvalue must exceed [`RANK_TOLERANCE`].
fn solve_spd(
    g: nalgebra::DMatrix<f64>,
    b: nalgebra::DVector<f64>,
) -> Result<nalgebra::DVector<f64>, ProjectionError> {
    let n = g.nrows();
    let scale: Vec<f64> = (0..n).map(|i| g[(i, i)].sqrt()).collect();
    if scale.iter().any(|d| d.is_nan() || *d <= 0.0) {
        return Err(ProjectionError::LostRank {
            min_eigenvalue: 0.0,
        });
    }
    let unit = nalgebra::DMatrix::from_fn(n, n, |i, j| g[(i, j)] / (scale[i] * scale[j]));
    let min = unit
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if min.is_nan() || min <= RANK_TOLERANCE {
        return Err(ProjectionError::LostRank {
            min_eigenvalue: min,
        });
    }
    let chol = g.cholesky().ok_or(ProjectionError::LostRank {
        min_eigenvalue: min,
    })?;
    Ok(chol.solve(&b))
}
