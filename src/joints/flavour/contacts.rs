//! Contacts that the joints' solve takes together with the joints: unilateral rows with
//! restitution and friction, found where the step needs them (see [`ContactField`]).

use nalgebra::Vector2;

use super::forces::BodyPoses;
use super::rapier::math::{Pose, Vector};
use super::rapier::parry::shape::Shape;
use super::rapier::prelude::{
    CoefficientCombineRule, Collider, ColliderHandle, ColliderSet, RigidBodyHandle, SharedShape,
};
use super::touch::{ContactFace, Touch, touches};
use super::{Real, real, wide};

/// A contact of one of a group's bodies with an obstacle: a still collider, or another body
/// of the same group (a knife-edge body, or a plain dynamic or kinematic body that joined the
/// group for the step because it may touch one).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleContact {
    /// The body that touches.
    pub body: RigidBodyHandle,
    /// The body of the collider it touches, if it has one (fixed, kinematic or dynamic);
    /// when that body is one of the group's it takes the opposite impulse.
    pub other: Option<RigidBodyHandle>,
    /// Where it touches (on its own surface), in world coordinates.
    pub point: Vector,
    /// Where the obstacle is touched (on its surface), in world coordinates.
    pub other_point: Vector,
    /// The unit direction in which the obstacle pushes the body.
    pub normal: Vector,
    /// The touching face's own normal (see [`face`](Self::face)), as the direction in which
    /// the obstacle pushes the body: the contact normal may lean off it while the shapes
    /// overlap. The normal itself where no face touches.
    pub face_normal: Vector,
    /// The signed distance to the obstacle: positive while apart, negative when penetrating
    /// (rapier's and parry's `dist`).
    pub dist: Real,
    /// The coefficient of restitution e in [0, 1]: the normal speed after a frictionless
    /// impact is e times the speed before (with friction, Poisson's: the impulse of
    /// restitution is e times that of compression; see the solver's guide).
    pub restitution: Real,
    /// Coulomb's coefficient of friction μ ≥ 0: an impact's tangential impulse is at most μ
    /// times its normal impulse (a negative or NaN coefficient counts as 0); a contact held
    /// at rest sticks while its friction force is at most μ times its normal force.
    pub friction: Real,
    /// Which of the field's pairs this is: the same pair keeps the same number from call to
    /// call.
    pub pair: usize,
    /// Which point of the pair this is (a box lying on a floor touches it at two): the same
    /// point keeps the same number from call to call; 0 where the pair touches at one point.
    pub feature: u64,
    /// The body's rounding: its point fixed in it (a disk's centre, a capsule's end's) is
    /// `rounding` inside `point` along the normal; 0 for a sharp shape.
    pub rounding: Real,
    /// The obstacle's rounding, the same way.
    pub other_rounding: Real,
    /// Which side touches with a face while the other touches with a point: the contacts the
    /// joints hold at rest when an impact leaves them closed (their held row is then exact;
    /// see the solver's guide). None for a disk on a disk, or two corners.
    pub face: Option<ContactFace>,
}

/// One collider of a pair, where a contact field has it: its shape and pose, and its
/// restitution and friction with rapier's rules for combining them.
#[derive(Clone, Copy)]
pub(super) struct Surface<'a> {
    pub shape: &'a dyn Shape,
    pub pose: Pose,
    pub coefficients: Coefficients,
}

/// A collider's restitution and friction, each with rapier's rule for combining it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Coefficients {
    pub restitution: Real,
    pub restitution_rule: CoefficientCombineRule,
    pub friction: Real,
    pub friction_rule: CoefficientCombineRule,
}

impl Coefficients {
    /// The collider's own, as rapier holds them.
    pub fn of(collider: &Collider) -> Self {
        Self {
            restitution: collider.restitution(),
            restitution_rule: collider.restitution_combine_rule(),
            friction: collider.friction(),
            friction_rule: collider.friction_combine_rule(),
        }
    }

    /// The pair's restitution, clamped to [0, 1], and friction, at least 0, combined as
    /// rapier combines them.
    fn combined(&self, other: &Self) -> (Real, Real) {
        let combine = CoefficientCombineRule::combine;
        let (a, b) = (self, other);
        let e = combine(
            a.restitution,
            b.restitution,
            a.restitution_rule,
            b.restitution_rule,
        );
        let mu = combine(a.friction, b.friction, a.friction_rule, b.friction_rule);
        // `max` takes 0 over NaN.
        (e.clamp(0.0, 1.0), mu.max(0.0))
    }
}

/// A contact's identity: its pair and its point of the pair.
pub(super) type ContactId = (usize, u64);

impl ObstacleContact {
    /// Its identity (see [`ContactId`]).
    pub(super) fn id(&self) -> ContactId {
        (self.pair, self.feature)
    }

    /// The contacts of `body`'s surface `mine` with `theirs` (a collider of `other`'s, if it
    /// has a body) within `prediction`, one per point where they touch, into `out`; their
    /// restitution and friction combined as rapier combines them.
    pub(super) fn between(
        (body, other): (RigidBodyHandle, Option<RigidBodyHandle>),
        pair: usize,
        mine: Surface,
        theirs: Surface,
        prediction: Real,
        out: &mut Vec<Self>,
    ) {
        let (e, mu) = mine.coefficients.combined(&theirs.coefficients);
        let mut found = |t: Touch| {
            out.push(Self {
                body,
                other,
                point: t.point,
                other_point: t.other_point,
                normal: t.normal,
                face_normal: t.face_normal,
                dist: t.dist,
                restitution: e,
                friction: mu,
                pair,
                feature: t.feature,
                rounding: t.rounding,
                other_rounding: t.other_rounding,
                face: t.face,
            })
        };
        touches(
            &theirs.pose,
            theirs.shape,
            &mine.pose,
            mine.shape,
            prediction,
            &mut found,
        );
    }

    /// The point, normal, distance and restitution as the solver takes them, in f64.
    pub(super) fn in_f64(&self) -> (Vector2<f64>, Vector2<f64>, f64, f64) {
        let (p, n) = (self.point, self.normal);
        (
            Vector2::new(wide(p.x), wide(p.y)),
            Vector2::new(wide(n.x), wide(n.y)),
            wide(self.dist),
            wide(self.restitution),
        )
    }
}

/// An impact that the joints' solve resolved: the impact law turned the body's velocity
/// (and those of the bodies it shares joints with).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// The body that touched.
    pub body: RigidBodyHandle,
    /// The body it touched, if one of the group's (see [`ObstacleContact::other`]).
    pub other: Option<RigidBodyHandle>,
    /// When, in seconds after the start of the step (at its end, `dt`, for the projection
    /// integrator, which finds impacts after rapier's step; 0 from
    /// [`NonholonomicSolver::project_with_contacts`](super::NonholonomicSolver::project_with_contacts)).
    pub time: Real,
    /// Where, on the body's surface.
    pub point: Vector,
    /// The direction of the obstacle's push.
    pub normal: Vector,
    /// The obstacle's impulse along `normal` (≥ 0).
    pub impulse: Real,
    /// The obstacle's impulse along the tangent perp(`normal`) = (−n_y, n_x): friction's,
    /// at most μ times `impulse` in size (0 without friction).
    pub tangent_impulse: Real,
    /// The kinetic energy the impact law changed, ½u⁺ᵀMu⁺ − ½u⁻ᵀMu⁻ over the bodies of the
    /// group (the same figure on every contact solved together): never positive beyond
    /// round-off.
    pub energy_change: Real,
    /// The speed at which the contact point closed on the obstacle just before.
    pub closing_speed: Real,
    /// The field's pair (see [`ObstacleContact::pair`]).
    pub pair: usize,
}

/// An [`Impact`] as the solver found it, in f64 whatever the flavour (for the crate's own
/// comparisons with the science's solvers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ImpactInF64 {
    pub body: RigidBodyHandle,
    pub other: Option<RigidBodyHandle>,
    pub time: f64,
    pub point: Vector2<f64>,
    pub normal: Vector2<f64>,
    pub impulse: f64,
    pub tangent_impulse: f64,
    pub energy_change: f64,
    pub closing_speed: f64,
    pub pair: usize,
}

impl ImpactInF64 {
    /// In the flavour's scalar.
    pub fn narrowed(&self) -> Impact {
        let vector = |v: Vector2<f64>| Vector::new(real(v.x), real(v.y));
        Impact {
            body: self.body,
            other: self.other,
            time: real(self.time),
            point: vector(self.point),
            normal: vector(self.normal),
            impulse: real(self.impulse),
            tangent_impulse: real(self.tangent_impulse),
            energy_change: real(self.energy_change),
            closing_speed: real(self.closing_speed),
            pair: self.pair,
        }
    }
}

/// The contacts of a group's bodies at the poses a step asks about (the predicted end of a
/// step, and the points of a time-of-impact search). Like a
/// [`ForceField`](super::ForceField), a field sees one group at a time.
pub trait ContactField {
    /// Appends to `out` the contacts of the bodies of `at` whose distance is below
    /// `prediction`.
    fn contacts(&self, at: &BodyPoses, prediction: Real, out: &mut Vec<ObstacleContact>);

    /// Appends to `out` the pairs of bodies that may touch each other in the coming step
    /// (none by default): each pair is solved in one group, so that a plain dynamic body a
    /// knife-edge body may push joins that body's group for the step.
    fn pairs_in_reach(&self, out: &mut Vec<[RigidBodyHandle; 2]>) {
        let _ = out;
    }

    /// Whether `body` may touch anything in the coming step (true by default, false for
    /// `()`): a group none of whose bodies may is solved as without contacts.
    fn may_touch(&self, body: RigidBodyHandle) -> bool {
        let _ = body;
        true
    }

    /// The earliest time in (0, `duration`) at which two shapes of the bodies of `at` touch,
    /// each body moving rigidly from there with the velocity `motion` gives it (its centre of
    /// mass at the linear velocity, turning about it at the angular one); None if none does.
    /// A step checks for penetration at its end: this finds a thin body crossed within one
    /// step, which that check misses. None by default (the end's check alone).
    fn first_touch(
        &self,
        at: &BodyPoses,
        motion: &dyn Fn(RigidBodyHandle) -> Option<(Vector, Real)>,
        duration: Real,
    ) -> Option<Real> {
        let _ = (at, motion, duration);
        None
    }
}

/// No contacts.
impl ContactField for () {
    fn contacts(&self, _: &BodyPoses, _: Real, _: &mut Vec<ObstacleContact>) {}

    fn may_touch(&self, _: RigidBodyHandle) -> bool {
        false
    }
}

#[derive(Clone)]
struct Mover {
    body: RigidBodyHandle,
    shape: SharedShape,
    local: Pose,
    coefficients: Coefficients,
}

#[derive(Clone)]
struct Obstacle {
    body: Option<RigidBodyHandle>,
    shape: SharedShape,
    position: Pose,
    coefficients: Coefficients,
}

/// Contacts between rapier colliders, found with parry's contact query: the colliders of the
/// joints' bodies (the movers) against still obstacles (colliders of fixed bodies, taken
/// where they are when the field is built). Restitution and friction are combined as rapier
/// combines them.
///
/// Give the movers' colliders `solver_groups(InteractionGroups::none())`, so that rapier
/// finds their contacts but leaves them to the joints' solve; otherwise rapier responds too,
/// and the joints re-project its response.
#[derive(Clone, Default)]
pub struct ColliderContacts {
    /// Sorted by body, so that a group finds its bodies' colliders by binary search.
    movers: Vec<Mover>,
    obstacles: Vec<Obstacle>,
}

impl ColliderContacts {
    /// The contacts between the colliders `movers` (attached to bodies; others are skipped)
    /// and the colliders `obstacles`, as the set holds them now.
    pub fn new(
        colliders: &ColliderSet,
        movers: impl IntoIterator<Item = ColliderHandle>,
        obstacles: impl IntoIterator<Item = ColliderHandle>,
    ) -> Self {
        let mut movers: Vec<Mover> = movers
            .into_iter()
            .filter_map(|h| {
                let c = colliders.get(h)?;
                Some(Mover {
                    body: c.parent()?,
                    shape: c.shared_shape().clone(),
                    local: c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY),
                    coefficients: Coefficients::of(c),
                })
            })
            .collect();
        movers.sort_by_key(|m| m.body.into_raw_parts());
        let obstacles: Vec<Obstacle> = obstacles
            .into_iter()
            .filter_map(|h| colliders.get(h))
            .map(|c| Obstacle {
                body: c.parent(),
                shape: c.shared_shape().clone(),
                position: *c.position(),
                coefficients: Coefficients::of(c),
            })
            .collect();
        Self { movers, obstacles }
    }

    /// Which of the obstacles given to [`Self::new`] (its index in that list) a contact's or an
    /// impact's `pair` names.
    pub fn obstacle_of(&self, pair: usize) -> Option<usize> {
        let n = self.obstacles.len();
        (n > 0 && pair < n * self.movers.len()).then(|| pair % n)
    }
}

impl ContactField for ColliderContacts {
    fn contacts(&self, at: &BodyPoses, prediction: Real, out: &mut Vec<ObstacleContact>) {
        let n = self.obstacles.len();
        for (body, _) in at.bodies_in_f64() {
            let Some(frame) = at.frame(body) else {
                continue;
            };
            let key = body.into_raw_parts();
            let first = self
                .movers
                .partition_point(|m| m.body.into_raw_parts() < key);
            let mine = self.movers[first..].iter().take_while(|m| m.body == body);
            for (k, mover) in mine.enumerate() {
                let pose = frame * mover.local;
                for (i, obstacle) in self.obstacles.iter().enumerate() {
                    let pair = (first + k) * n + i;
                    let mine = Surface {
                        shape: mover.shape.as_ref(),
                        pose,
                        coefficients: mover.coefficients,
                    };
                    let theirs = Surface {
                        shape: obstacle.shape.as_ref(),
                        pose: obstacle.position,
                        coefficients: obstacle.coefficients,
                    };
                    let bodies = (body, obstacle.body);
                    ObstacleContact::between(bodies, pair, mine, theirs, prediction, out);
                }
            }
        }
    }
}
