//! The joints themselves: what each constrains, built the way rapier builds its joints.

use super::Real;
use super::rapier::math::Vector;
use super::rapier::prelude::RigidBodyHandle;

/// The direction of a knife edge's blade.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Blade {
    /// A direction fixed in the body's frame (normalised when the joint is built).
    Fixed(Vector),
    /// Along the line from this body's centre of mass to the other body's centre of mass.
    AlongLineTo(RigidBodyHandle),
    /// Across (perpendicular to) the line from this body's centre of mass to the other's.
    AcrossLineTo(RigidBodyHandle),
}

impl Blade {
    /// The other body whose position sets the blade, if any.
    pub fn other_body(&self) -> Option<RigidBodyHandle> {
        match *self {
            Blade::Fixed(_) => None,
            Blade::AlongLineTo(h) | Blade::AcrossLineTo(h) => Some(h),
        }
    }
}

/// A knife edge: the body's point `local_point` may move only along the blade,
/// n · (v + ω × (p − c)) = 0 with n the blade's normal and c the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnifeEdge {
    /// The body that carries the blade.
    pub body: RigidBodyHandle,
    /// Where the blade touches, in the body's frame (from the body's origin, as rapier's
    /// joint anchors are).
    pub local_point: Vector,
    /// The blade's direction.
    pub blade: Blade,
    /// The largest lateral force the blade can hold, in newtons (a skate's or a tyre's grip,
    /// μ times its load); None holds it whatever the force. Beyond the limit the blade skids:
    /// its point slides across the blade, the limit force opposing the slip.
    #[cfg_attr(feature = "serde", serde(default))]
    pub max_lateral_force: Option<Real>,
}

impl KnifeEdge {
    /// A knife edge on `body` at its origin; move it with [`KnifeEdge::local_point`].
    /// A fixed blade direction is normalised here (a zero one makes the joint's row vanish,
    /// which the solve reports as lost rank).
    #[must_use]
    pub fn new(body: RigidBodyHandle, blade: Blade) -> Self {
        let blade = match blade {
            Blade::Fixed(d) => Blade::Fixed(d.normalize_or_zero()),
            other => other,
        };
        Self {
            body,
            local_point: Vector::ZERO,
            blade,
            max_lateral_force: None,
        }
    }

    /// The largest lateral force the blade holds before it skids (see
    /// [`KnifeEdge::max_lateral_force`](field@KnifeEdge::max_lateral_force)); infinity for no
    /// limit. A negative or NaN limit is refused by the solve
    /// ([`NonholonomicError::BadLimit`](super::NonholonomicError::BadLimit)).
    #[must_use]
    pub fn max_lateral_force(mut self, force: Real) -> Self {
        self.max_lateral_force = (force != Real::INFINITY).then_some(force);
        self
    }

    /// Where the blade touches, in the body's frame.
    #[must_use]
    pub fn local_point(mut self, point: Vector) -> Self {
        self.local_point = point;
        self
    }
}

/// The paper's nonlinear constraint v1 · v2 = 0 between two bodies' centre velocities,
/// linearised by Chetayev's rule: its row is [v2ᵀ, v1ᵀ] at the velocities of the moment.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Orthogonality {
    /// The first body.
    pub body1: RigidBodyHandle,
    /// The second body.
    pub body2: RigidBodyHandle,
}

impl Orthogonality {
    /// v1 · v2 = 0 between the centres of mass of `body1` and `body2`.
    #[must_use]
    pub fn new(body1: RigidBodyHandle, body2: RigidBodyHandle) -> Self {
        Self { body1, body2 }
    }
}

/// What a joint constrains.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointKind {
    /// A knife edge.
    KnifeEdge(KnifeEdge),
    /// v1 · v2 = 0 (Chetayev's rule).
    Orthogonality(Orthogonality),
}

impl JointKind {
    /// Every body the joint's row depends on: through its velocity or its geometry.
    pub fn bodies(&self) -> [Option<RigidBodyHandle>; 2] {
        match self {
            JointKind::KnifeEdge(k) => [Some(k.body), k.blade.other_body()],
            JointKind::Orthogonality(o) => [Some(o.body1), Some(o.body2)],
        }
    }
}

/// The impulse a joint applied to each of its bodies in the last solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointImpulse {
    /// Linear impulse on the first (or only) body.
    pub linear1: Vector,
    /// Angular impulse on the first body.
    pub angular1: Real,
    /// Linear impulse on the second body of a two-body row (zero for a knife edge).
    pub linear2: Vector,
}

/// A nonholonomic joint as the set keeps it: its kind, whether it acts, the user's data, the
/// impulse of the last solve, and the geometric step's warm start.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NonholonomicJoint {
    /// What it constrains.
    pub kind: JointKind,
    /// A disabled joint is left out of every solve.
    pub enabled: bool,
    /// Free for the user, as rapier's `user_data`.
    pub user_data: u128,
    pub(super) impulse: JointImpulse,
    /// The geometric step's multiplier λ of the last step, where the next step's Newton
    /// iteration starts: kept in the joint, as rapier keeps its joints' warm-start impulses,
    /// so that it is saved with the set and follows the joint whatever its group.
    pub(super) multiplier: f64,
}

impl NonholonomicJoint {
    /// An enabled joint of `kind`, with no user data.
    #[must_use]
    pub fn new(kind: impl Into<JointKind>) -> Self {
        Self {
            kind: kind.into(),
            enabled: true,
            user_data: 0,
            impulse: JointImpulse::default(),
            multiplier: 0.0,
        }
    }

    /// Sets whether the joint acts.
    #[must_use]
    pub fn enabled(mut self, enabled: bool) -> Self {
        self.enabled = enabled;
        self
    }

    /// Sets the user data.
    #[must_use]
    pub fn user_data(mut self, data: u128) -> Self {
        self.user_data = data;
        self
    }

    /// The impulse of the last solve (zero before the first, and for a disabled joint).
    pub fn impulse(&self) -> JointImpulse {
        self.impulse
    }

    /// Whether the joint skidded in the last step: a knife edge whose lateral force reached
    /// its [`KnifeEdge::max_lateral_force`](field@KnifeEdge::max_lateral_force), so that its
    /// point slid across the blade.
    pub fn skids(&self) -> bool {
        lateral_limit(&self.kind).is_some_and(|limit| self.multiplier.abs() >= limit)
    }
}

/// A knife edge's lateral force limit in f64, if it has one.
pub(super) fn lateral_limit(kind: &JointKind) -> Option<f64> {
    match kind {
        JointKind::KnifeEdge(k) => k.max_lateral_force.map(super::wide),
        JointKind::Orthogonality(_) => None,
    }
}

impl From<KnifeEdge> for JointKind {
    fn from(k: KnifeEdge) -> Self {
        Self::KnifeEdge(k)
    }
}

impl From<Orthogonality> for JointKind {
    fn from(o: Orthogonality) -> Self {
        Self::Orthogonality(o)
    }
}

impl From<KnifeEdge> for NonholonomicJoint {
    fn from(k: KnifeEdge) -> Self {
        Self::new(k)
    }
}

impl From<Orthogonality> for NonholonomicJoint {
    fn from(o: Orthogonality) -> Self {
        Self::new(o)
    }
}
