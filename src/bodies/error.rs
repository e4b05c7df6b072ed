//! Why a scene is refused, and the rank loss of its constraint rows.

use std::fmt;

use nalgebra::Vector2;

/// The scenario table an entry of a [`BodiesError`] comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Table {
    /// `[[body]]`.
    Body,
    /// `[[knife_edge]]`.
    KnifeEdge,
    /// `[[revolute]]`.
    Revolute,
    /// `[[spring]]`.
    Spring,
    /// `[[walls]]`.
    Walls,
    /// `[[drive]]`.
    Drive,
}

impl Table {
    /// The table's name in the scenario schema.
    pub fn name(self) -> &'static str {
        match self {
            Self::Body => "body",
            Self::KnifeEdge => "knife_edge",
            Self::Revolute => "revolute",
            Self::Spring => "spring",
            Self::Walls => "walls",
            Self::Drive => "drive",
        }
    }
}

/// One velocity constraint row of J(q): a knife edge, one axis (0: x, 1: y) of a revolute, or
/// an active contact's normal row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintRow {
    /// The knife edge of this index.
    KnifeEdge(usize),
    /// The revolute of this index, its world axis 0 (x) or 1 (y).
    Revolute {
        /// Index of the revolute.
        revolute: usize,
        /// 0 for x, 1 for y.
        axis: usize,
    },
    /// An active contact, by its index in [`crate::bodies::contacts`] of the scene.
    Contact(usize),
    /// The steering of this index: its revolute's relative rate ω₁ − ω₀ = δ̇(t).
    Steering(usize),
}

impl fmt::Display for ConstraintRow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::KnifeEdge(k) => write!(f, "knife_edge {k}"),
            Self::Revolute { revolute, axis } => {
                write!(f, "revolute {revolute} ({})", ["x", "y"][*axis])
            }
            Self::Contact(k) => write!(f, "active contact {k}"),
            Self::Steering(k) => write!(f, "steering {k}"),
        }
    }
}

/// The constraint rows are dependent: J M⁻¹ Jᵀ is singular, so the multipliers (and the
/// projection) are undetermined. `rows` are those that depend on the rows before them.
#[derive(Clone, Debug, PartialEq)]
pub struct RankLoss {
    /// The dependent rows, in row order.
    pub rows: Vec<ConstraintRow>,
}

impl fmt::Display for RankLoss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let rows: Vec<String> = self.rows.iter().map(|r| r.to_string()).collect();
        write!(
            f,
            "the constraint rows lost rank: {} depend(s) on the rows before",
            rows.join(", ")
        )
    }
}

impl std::error::Error for RankLoss {}

/// Why a scene of planar bodies is refused. Each variant carries the index of the offending
/// entry of its table ([`BodiesError::entry`]) so that the scenario layer can point at it.
#[derive(Clone, Debug, PartialEq)]
pub enum BodiesError {
    /// A mass that is not positive and finite.
    Mass {
        /// Index of the body.
        body: usize,
        /// The value given.
        value: f64,
    },
    /// An inertia that is not positive and finite.
    Inertia {
        /// Index of the body.
        body: usize,
        /// The value given.
        value: f64,
    },
    /// A pose or velocity with a non-finite component.
    NonFinite {
        /// Index of the body.
        body: usize,
        /// Which field.
        field: &'static str,
    },
    /// A disk radius that is not positive and finite.
    Radius {
        /// Index of the body.
        body: usize,
        /// The value given.
        value: f64,
    },
    /// Two bodies with one name.
    DuplicateName {
        /// Index of the second body so named.
        body: usize,
        /// Index of the first.
        first: usize,
        /// The name.
        name: String,
    },
    /// A body index out of range in a knife edge, revolute or spring.
    BodyIndex {
        /// The table of the entry.
        table: Table,
        /// Index of the entry in its table.
        entry: usize,
        /// The index given.
        index: usize,
        /// How many bodies there are.
        bodies: usize,
    },
    /// A knife edge on a fixed body (which has no velocity to constrain).
    KnifeEdgeOnFixedBody {
        /// Index of the knife edge.
        knife_edge: usize,
        /// Index of the body.
        body: usize,
    },
    /// A blade that is zero or not finite, or a non-finite blade point.
    Blade {
        /// Index of the knife edge.
        knife_edge: usize,
        /// The blade given.
        blade: Vector2<f64>,
    },
    /// A knife edge's lateral force limit that is not positive and finite.
    LateralForce {
        /// Index of the knife edge.
        knife_edge: usize,
        /// The value given.
        value: f64,
    },
    /// A revolute's anchors apart at t = 0 by more than `allowed`
    /// ([`super::REVOLUTE_START_GAP`]).
    RevoluteGap {
        /// Index of the revolute.
        revolute: usize,
        /// The anchors' distance.
        distance: f64,
        /// The largest distance allowed.
        allowed: f64,
    },
    /// A revolute or spring anchor with a non-finite component.
    Anchor {
        /// The table of the entry.
        table: Table,
        /// Index of the entry.
        entry: usize,
    },
    /// A spring stiffness that is not positive and finite.
    Stiffness {
        /// Index of the spring.
        spring: usize,
        /// The value given.
        value: f64,
    },
    /// A rest length that is negative or not finite.
    RestLength {
        /// Index of the spring.
        spring: usize,
        /// The value given.
        value: f64,
    },
    /// A wall with a zero or non-finite normal, or a non-finite point.
    Wall {
        /// Index of the wall.
        wall: usize,
    },
    /// A body's collider (disk or box) that starts inside (or touching) a wall.
    ColliderInWall {
        /// Index of the body.
        body: usize,
        /// Index of the wall.
        wall: usize,
        /// The signed gap (≤ 0).
        gap: f64,
    },
    /// Two bodies' colliders that start overlapping (or touching).
    CollidersOverlap {
        /// The two bodies.
        bodies: [usize; 2],
        /// The signed gap (≤ 0).
        gap: f64,
    },
    /// A restitution outside [0, 1].
    Restitution(f64),
    /// A coefficient of friction negative or not finite.
    Friction(f64),
    /// Gravity with a non-finite component.
    Gravity(Vector2<f64>),
    /// The constraint rows are dependent at t = 0.
    DependentRows(RankLoss),
    /// A drive's or a steering's schedule (a steering's is its revolute's entry) that is
    /// empty, not finite, or whose times do not start at 0 and increase; or a drive's point
    /// not finite.
    Schedule {
        /// [`Table::Drive`] or [`Table::Revolute`].
        table: Table,
        /// Index of the entry.
        entry: usize,
        /// What is wrong.
        reason: String,
    },
    /// Two steerings on one revolute, or one on a revolute that does not exist.
    SteeringRevolute {
        /// Index of the steering.
        steering: usize,
        /// The revolute it names.
        revolute: usize,
    },
    /// A steered revolute whose bodies' relative angle at t = 0 is not its schedule's δ(0).
    SteerStart {
        /// Index of the revolute.
        revolute: usize,
        /// θ₁ − θ₀ at t = 0.
        angle: f64,
        /// δ(0).
        wanted: f64,
        /// The largest difference allowed ([`super::STEER_START_GAP`]).
        allowed: f64,
    },
}

impl BodiesError {
    /// The table and index of the entry at fault (None for the scene-wide values).
    pub fn entry(&self) -> Option<(Table, usize)> {
        match *self {
            Self::Mass { body, .. }
            | Self::Inertia { body, .. }
            | Self::NonFinite { body, .. }
            | Self::Radius { body, .. }
            | Self::DuplicateName { body, .. }
            | Self::ColliderInWall { body, .. } => Some((Table::Body, body)),
            Self::CollidersOverlap { bodies, .. } => Some((Table::Body, bodies[1])),
            Self::BodyIndex { table, entry, .. } | Self::Anchor { table, entry } => {
                Some((table, entry))
            }
            Self::KnifeEdgeOnFixedBody { knife_edge, .. }
            | Self::Blade { knife_edge, .. }
            | Self::LateralForce { knife_edge, .. } => Some((Table::KnifeEdge, knife_edge)),
            Self::RevoluteGap { revolute, .. } => Some((Table::Revolute, revolute)),
            Self::Stiffness { spring, .. } | Self::RestLength { spring, .. } => {
                Some((Table::Spring, spring))
            }
            Self::Wall { wall } => Some((Table::Walls, wall)),
            Self::Schedule { table, entry, .. } => Some((table, entry)),
            Self::SteerStart { revolute, .. } => Some((Table::Revolute, revolute)),
            Self::SteeringRevolute { revolute, .. } => Some((Table::Revolute, revolute)),
            Self::Restitution(_)
            | Self::Friction(_)
            | Self::Gravity(_)
            | Self::DependentRows(_) => None,
        }
    }
}

impl fmt::Display for BodiesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Mass { body, value } => {
                write!(
                    f,
                    "body {body}: mass must be positive and finite, got {value}"
                )
            }
            Self::Inertia { body, value } => write!(
                f,
                "body {body}: inertia must be positive and finite, got {value}"
            ),
            Self::NonFinite { body, field } => write!(f, "body {body}: {field} must be finite"),
            Self::Radius { body, value } => {
                write!(
                    f,
                    "body {body}: radius must be positive and finite, got {value}"
                )
            }
            Self::DuplicateName { body, first, name } => {
                write!(
                    f,
                    "body {body}: the name {name:?} is already body {first}'s"
                )
            }
            Self::BodyIndex {
                table,
                entry,
                index,
                bodies,
            } => write!(
                f,
                "{} {entry}: body index {index} is out of range ({bodies} bodies)",
                table.name()
            ),
            Self::KnifeEdgeOnFixedBody { knife_edge, body } => write!(
                f,
                "knife_edge {knife_edge}: body {body} is fixed; a knife edge needs a dynamic body"
            ),
            Self::Blade { knife_edge, blade } => write!(
                f,
                "knife_edge {knife_edge}: blade must be a finite non-zero direction (and point \
                 finite), got [{}, {}]",
                blade.x, blade.y
            ),
            Self::LateralForce { knife_edge, value } => write!(
                f,
                "knife_edge {knife_edge}: max_lateral_force must be positive and finite (leave \
                 it out for no limit), got {value}"
            ),
            Self::RevoluteGap {
                revolute,
                distance,
                allowed,
            } => write!(
                f,
                "revolute {revolute}: its anchors are {distance:e} apart at t = 0 (at most \
                 {allowed:e} allowed)"
            ),
            Self::Anchor { table, entry } => {
                write!(f, "{} {entry}: anchors must be finite", table.name())
            }
            Self::Stiffness { spring, value } => write!(
                f,
                "spring {spring}: stiffness must be positive and finite, got {value}"
            ),
            Self::RestLength { spring, value } => write!(
                f,
                "spring {spring}: rest_length must be non-negative and finite, got {value}"
            ),
            _ => self.fmt_world(f),
        }
    }
}

impl BodiesError {
    /// The walls', the disks' and the scene-wide refusals.
    fn fmt_world(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Wall { wall } => write!(
                f,
                "walls {wall}: the point must be finite and the normal finite and non-zero"
            ),
            Self::ColliderInWall { body, wall, gap } => write!(
                f,
                "body {body}: its collider starts inside wall {wall} (gap {gap:e})"
            ),
            Self::CollidersOverlap { bodies, gap } => write!(
                f,
                "bodies {} and {}: their colliders start overlapping (gap {gap:e})",
                bodies[0], bodies[1]
            ),
            Self::Restitution(e) => write!(f, "restitution must lie in [0, 1], got {e}"),
            Self::Friction(mu) => {
                write!(
                    f,
                    "the coefficient of friction must be finite and at least 0, got {mu}"
                )
            }
            Self::Gravity(g) => write!(f, "gravity must be finite, got [{}, {}]", g.x, g.y),
            Self::DependentRows(loss) => write!(f, "at t = 0, {loss}"),
            Self::Schedule {
                table,
                entry,
                reason,
            } => write!(f, "{} {entry}: {reason}", table.name()),
            Self::SteeringRevolute { steering, revolute } => write!(
                f,
                "steering {steering}: revolute {revolute} does not exist or is steered already"
            ),
            Self::SteerStart {
                revolute,
                angle,
                wanted,
                allowed,
            } => write!(
                f,
                "revolute {revolute}: its bodies' relative angle at t = 0 is {angle}, but its \
                 steering schedule starts at {wanted} (at most {allowed:e} apart)"
            ),
            _ => unreachable!("the table entries' refusals are written by Display"),
        }
    }
}

impl std::error::Error for BodiesError {}
