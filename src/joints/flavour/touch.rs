//! Where two shapes touch: the points of a pair of shapes, found by parry (its contact query
//! for a disk on a disk or on a half-space, one point; its contact manifold otherwise, up to
//! two points in 2D, a box lying on a floor touching at both corners), each with the features
//! that touch there.

use super::Real;
use super::rapier::math::{Pose, Vector};
use super::rapier::parry::query::{
    self, ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher,
};
use super::rapier::parry::shape::{FeatureId, PackedFeatureId, Shape, ShapeType};

/// Which side of a contact touches with a face (a straight side: a half-space, a polygon's
/// edge, a capsule's flank) while the other touches with a point fixed in its body (a vertex,
/// or the centre of a disk or of a capsule's end, inside the surface by the rounding), or
/// whether both touch with points. Held at rest, a face-on-point contact's row
/// n · (X − P) = 0 is exact: n and P are fixed in the face's body, X in the point's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactFace {
    /// The obstacle's face and the body's point (a disk or a box's corner on a floor).
    Other,
    /// The body's face and the obstacle's point (a box's side on a post's corner).
    Body,
    /// No face: both touch with points fixed in their bodies, one of them rounded (a disk on
    /// a disk, or on a corner). Held at rest, such a contact's row is the distance between the
    /// two points, at the sum of the roundings: exact too.
    Neither,
}

/// One point where a body's shape touches an obstacle's, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Touch {
    /// On the body's surface, and on the obstacle's.
    pub point: Vector,
    pub other_point: Vector,
    /// The direction in which the obstacle pushes the body.
    pub normal: Vector,
    /// The touching face's own normal, as the direction in which the obstacle pushes the body
    /// (the contact normal may lean off it while the shapes overlap).
    pub face_normal: Vector,
    /// Positive while apart.
    pub dist: Real,
    /// The touching features (0 where the pair touches at one point only): the same point of
    /// the same pair keeps the same number from call to call.
    pub feature: u64,
    pub face: Option<ContactFace>,
    /// The body's and the obstacle's rounding (a disk's radius, a capsule's), 0 for a sharp
    /// shape.
    pub rounding: Real,
    pub other_rounding: Real,
}

/// How far a shape's surface lies outside its core (a point, a segment, a polygon).
fn rounding_of(shape: &dyn Shape) -> Real {
    match shape.as_ball() {
        Some(ball) => ball.radius,
        None => shape.as_polygonal_feature_map().map_or(0.0, |(_, r)| r),
    }
}

/// The points where `shape` at `pose` touches `other` at `other_pose` within `prediction`,
/// into `out`. A pair parry has no manifold for (a composite shape) gives its deepest point,
/// not held at rest.
pub(super) fn touches(
    other_pose: &Pose,
    other: &dyn Shape,
    pose: &Pose,
    shape: &dyn Shape,
    prediction: Real,
    out: &mut impl FnMut(Touch),
) {
    let (rounding, other_rounding) = (rounding_of(shape), rounding_of(other));
    let ball = shape.as_ball().is_some();
    let single = ball && (other.as_ball().is_some() || other.shape_type() == ShapeType::HalfSpace);
    let mut manifold = ContactManifold::<(), ()>::new();
    let pos12 = other_pose.inverse() * *pose;
    let many = !single
        && DefaultQueryDispatcher
            .contact_manifold_convex_convex(
                &pos12,
                other,
                shape,
                None,
                None,
                prediction,
                &mut manifold,
            )
            .is_ok();
    if !many {
        // The obstacle first: parry 0.31 answers a half-space second with the wrong side (a
        // ball 0.6 clear of a floor came out 0.8 into it).
        let Ok(Some(c)) = query::contact(other_pose, other, pose, shape, prediction) else {
            return;
        };
        let face = if other.shape_type() == ShapeType::HalfSpace {
            Some(ContactFace::Other)
        } else {
            // A disk on a disk (or, without a manifold, on a composite shape: not held).
            other.as_ball().map(|_| ContactFace::Neither)
        };
        return out(Touch {
            point: c.point2,
            other_point: c.point1,
            normal: c.normal1,
            face_normal: c.normal1,
            dist: c.dist,
            feature: 0,
            face: ball.then_some(face).flatten(),
            rounding,
            other_rounding,
        });
    }
    let normal = other_pose.rotation * manifold.local_n1;
    for p in manifold.points.iter().filter(|p| p.dist <= prediction) {
        let face = face_of(p.fid1, other.as_ball().is_some(), p.fid2, ball);
        // The points fixed in the shapes: the surface points less the rounding.
        let core = p.local_p2 - manifold.local_n2 * rounding;
        let other_core = p.local_p1 - manifold.local_n1 * other_rounding;
        let (feature, face_normal) = match face {
            Some(ContactFace::Other) => {
                let n = face_normal(other, manifold.local_n1);
                (feature_key(0, core, n), other_pose.rotation * n)
            }
            Some(ContactFace::Body) => {
                let n = face_normal(shape, manifold.local_n2);
                (feature_key(1, other_core, n), -(pose.rotation * n))
            }
            _ => (feature_key(2, core, other_core), normal),
        };
        out(Touch {
            point: *pose * p.local_p2,
            other_point: *other_pose * p.local_p1,
            normal,
            face_normal,
            dist: p.dist,
            feature,
            face,
            rounding,
            other_rounding,
        });
    }
}

/// The normal of `shape`'s face nearest `approx` (both in its frame): parry's manifold normal
/// is its separating axis, which leans off the face's while the shapes overlap.
fn face_normal(shape: &dyn Shape, approx: Vector) -> Vector {
    let nearest = |normals: &mut dyn Iterator<Item = Vector>| {
        normals
            .max_by(|a, b| a.dot(approx).total_cmp(&b.dot(approx)))
            .unwrap_or(approx)
    };
    if let Some(h) = shape.as_halfspace() {
        return h.normal;
    }
    let cuboid =
        (shape.as_cuboid().copied()).or_else(|| shape.as_round_cuboid().map(|r| r.inner_shape));
    if cuboid.is_some() {
        let axes = [Vector::X, -Vector::X, Vector::Y, -Vector::Y];
        return nearest(&mut axes.into_iter());
    }
    if let Some(p) = (shape.as_convex_polygon())
        .or_else(|| shape.as_round_convex_polygon().map(|r| &r.inner_shape))
    {
        return nearest(&mut p.normals().iter().copied());
    }
    if let Some(c) = shape.as_capsule() {
        let d = (c.segment.b - c.segment.a).normalize();
        let side = Vector::new(-d.y, d.x);
        return nearest(&mut [side, -side].into_iter());
    }
    approx
}

/// A manifold point's number from what touches there, each in its own shape's frame (a
/// vertex and a face's normal), rounded to 1e-7 as parry finds them to round-off: fixed in
/// the shapes, so the same contact keeps its number as the bodies move. Parry's feature ids
/// cannot serve: parry2d-f64 0.31 numbers every corner of a cuboid alike (its
/// `vertex_feature_id` reads f32 sign bits out of f64 coordinates).
fn feature_key(kind: u64, a: Vector, b: Vector) -> u64 {
    let round = |x: Real| (super::wide(x) * 1e7).round() as i64 as u64;
    // FNV-1a over the rounded coordinates.
    [kind, round(a.x), round(a.y), round(b.x), round(b.y)]
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, x| {
            (h ^ x).wrapping_mul(0x0000_0100_0000_01b3)
        })
}

/// Which side touches with a face, the other with a point, or both with points (a disk
/// touches with its centre's point, whatever parry names its feature); None if both touch
/// with faces, or parry does not say.
fn face_of(
    other: PackedFeatureId,
    other_ball: bool,
    body: PackedFeatureId,
    body_ball: bool,
) -> Option<ContactFace> {
    let point = |f: PackedFeatureId, ball: bool| ball || matches!(f.unpack(), FeatureId::Vertex(_));
    let face = |f: PackedFeatureId, ball: bool| !ball && matches!(f.unpack(), FeatureId::Face(_));
    if face(other, other_ball) && point(body, body_ball) {
        Some(ContactFace::Other)
    } else if face(body, body_ball) && point(other, other_ball) {
        Some(ContactFace::Body)
    } else if point(body, body_ball) && point(other, other_ball) {
        Some(ContactFace::Neither)
    } else {
        None
    }
}
