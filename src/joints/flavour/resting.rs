//! Resting and sliding contact: a contact that an impact leaves closed is held as a holonomic
//! row of the group, Φ(q) = n · (X − P) = 0 (the point X fixed in one body on the face of the
//! other, through its point P along its normal n, both fixed in the face's body; X and P
//! pushed out by the roundings), solved at the step's order as rapier's locked axes are
//! (`holonomic.rs`); and released when its impulse would pull, or its point leaves the face
//! (`hold.rs`).
//!
//! A contact is held after an impact that leaves its normal speed at 0 (e = 0), or whose bounce
//! would land again within one step (2 e u / aₙ < h, aₙ the forces' push into the obstacle):
//! the bounces of a body coming to rest accumulate there. A touching contact that nothing
//! closes is held too if the forces press it (a body placed on a floor). Held, it is left out of the impact
//! law and the time-of-impact search; in the step that holds it, it may go in by the rest of
//! that step's motion (O(h²)), which the next step's Φ(q₁) = 0 takes back.
//!
//! The step that first holds a contact takes back what the contact went in, and its velocity
//! before the projection carries that correction: the next step drifts from the projected
//! velocity instead (not the carried one, `carry.rs`), or the held row's impulse would swing
//! and seem to pull.
//!
//! A contact is held where one side touches with a face and the other with a point fixed in its
//! body ([`ContactFace`]: a disk or a box's corner on a floor, a box's side on a post's corner),
//! where Φ is exact: n and P are fixed in the face's body, X in the point's. A box lying on a
//! floor is held at both corners (the contact manifold's two points), so it cannot turn about
//! one and put the other through. Two points, one of them rounded (a disk on a disk, or on a
//! corner: [`ContactFace::Neither`]), are held by their distance, |X − Y| = the sum of the
//! roundings, exact as well. Only two sharp corners stay with the impact law; their resting
//! contact is [`NonholonomicError::ImpactsAccumulate`](super::NonholonomicError::ImpactsAccumulate).

use nalgebra::Vector2;

use super::contacts::{ContactId, ObstacleContact};
use super::forces::{BodyPoses, ForceFieldInF64};
use super::group::{GroupSolver, gram, respond};
use super::groups::Member;
use super::holonomic::{Axis, LockedAxis};
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};
use super::snapshot::{Pose, Row, Vel, v64};
use super::touch::ContactFace;
use super::wide;
use crate::joints::dense;

/// A contact held at rest: the point body's point X on the face body's line n · (X − P) = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct HeldContact {
    pub id: ContactId,
    /// The body whose face holds the contact, and the body whose point it holds: the held
    /// row's first and second bodies.
    pub bodies: [RigidBodyHandle; 2],
    /// The face's point P (pushed out by the point's rounding) and its normal n, towards the
    /// point body, in the face body's frame (from its origin).
    pub anchor: Vector2<f64>,
    pub normal: Vector2<f64>,
    /// The point X, in the point body's frame.
    pub inner: Vector2<f64>,
    /// Which of the two are in the world's frame instead: their body was not one of the group's
    /// (a fixed body) when held.
    pub in_world: [bool; 2],
    /// For two points ([`ContactFace::Neither`]): the distance held between `anchor` (then the
    /// first body's point) and `inner`, the sum of the roundings; 0 for a face.
    pub distance: f64,
    /// The point body's rounding: the contact point is that far inside `inner`, along the
    /// normal.
    pub rounding: f64,
    /// Coulomb's coefficient of friction μ of the pair (0: it slides freely).
    pub friction: f64,
}

/// A body's frame at a pose of its centre of mass: its origin and rotation.
fn frame_of(pose: &Pose, local_com: Vector2<f64>) -> (Vector2<f64>, Pose) {
    (pose.com - pose.rotate(local_com), *pose)
}

/// A direction of the world in the frame of a body at `pose` (its rotation).
fn rotate_back(v: Vector2<f64>, pose: &Pose) -> Vector2<f64> {
    Vector2::new(
        pose.cos * v.x + pose.sin * v.y,
        -pose.sin * v.x + pose.cos * v.y,
    )
}

/// `world` in the frame of a body at `pose` (its rotation), from `origin`.
fn to_local(world: Vector2<f64>, origin: Vector2<f64>, pose: &Pose) -> Vector2<f64> {
    rotate_back(world - origin, pose)
}

/// A body's frame as rapier holds it now: its origin (in `com`) and rotation.
fn frame_in(bodies: &RigidBodySet, body: RigidBodyHandle) -> Option<Pose> {
    let rb = bodies.get(body)?;
    let r = rb.rotation();
    Some(Pose {
        com: v64(rb.translation()),
        cos: wide(r.cos()),
        sin: wide(r.sin()),
    })
}

impl GroupSolver<'_> {
    /// Whether a contact that an impact just resolved (closing at `closing`, in a step of `h`)
    /// comes to rest: it stays closed (e = 0), or its bounce would land within the step,
    /// pressed as it is by the forces through the group's `rows`.
    pub(super) fn comes_to_rest(
        &self,
        c: &ObstacleContact,
        closing: f64,
        h: f64,
        (rows, forces): (&[Row], &dyn ForceFieldInF64),
    ) -> bool {
        let (_, _, _, e) = c.in_f64();
        let push = self.pressing(c, rows, forces).unwrap_or(0.0);
        e == 0.0 || (push > 0.0 && 2.0 * e * closing < push * h)
    }

    /// How fast the forces press the contact closed, along its normal (negative: they open
    /// it), through the group's `rows` held as they are: the pair's relative normal
    /// acceleration a = M⁻¹(F + Aᵀλ) with A a = 0, at the bodies' poses `probe` (the rows'
    /// terms in the velocities left out: the test is of a contact at rest). A box pushed by a
    /// robot through another box is pressed by the robot's drive this way.
    pub(super) fn pressing(
        &self,
        c: &ObstacleContact,
        rows: &[Row],
        forces: &dyn ForceFieldInF64,
    ) -> Option<f64> {
        let row = self.contact_row(c)?;
        let at = BodyPoses::new(self.states, &self.s.probe);
        let mut accel: Vec<Vel> = (self.states.iter())
            .map(|st| {
                let (f, t) = forces.force_in_f64(st.handle, &at);
                st.respond(st.force + f, st.torque + t)
            })
            .collect();
        let m = rows.len();
        if m > 0 {
            let mut g = vec![0.0; m * m];
            gram(self.states, rows, rows, &mut g);
            let mut lambda: Vec<f64> = rows.iter().map(|r| -r.apply(&accel)).collect();
            if dense::solve_general(&mut g, &mut lambda, m).is_some() {
                respond(self.states, rows, &lambda, &mut accel);
            }
        }
        Some(-row.apply(&accel))
    }

    /// The contact's held form where the bodies are now (`probe`), if it can be held: a face
    /// on a point, the obstacle a collider of a body.
    pub(super) fn held_form(&self, c: &ObstacleContact) -> Option<HeldContact> {
        let (other, face) = (c.other?, c.face?);
        let (point, _, _, _) = c.in_f64();
        let other_point = Vector2::new(wide(c.other_point.x), wide(c.other_point.y));
        let (r, r_other) = (wide(c.rounding), wide(c.other_rounding));
        let f = Vector2::new(wide(c.face_normal.x), wide(c.face_normal.y));
        let (bodies, anchor, normal, inner) = match face {
            ContactFace::Other => ([other, c.body], other_point + f * r, f, point + f * r),
            ContactFace::Body => (
                [c.body, other],
                point - f * r_other,
                -f,
                other_point - f * r_other,
            ),
            ContactFace::Neither => ([other, c.body], other_point - f * r_other, f, point + f * r),
        };
        let distance = if face == ContactFace::Neither {
            r + r_other
        } else {
            0.0
        };
        let rounding = if face == ContactFace::Body {
            r_other
        } else {
            r
        };
        if face == ContactFace::Neither && distance <= 0.0 {
            // Two sharp corners: no direction to hold them along.
            return None;
        }
        // A body not of the group (a fixed one) keeps its side in the world's frame.
        let frame = |body: RigidBodyHandle| {
            let k = self.states.iter().position(|s| s.handle == body)?;
            Some(frame_of(&self.s.probe[k], self.states[k].local_com))
        };
        let (anchor, normal, face_world) = match frame(bodies[0]) {
            Some((o, q)) => (to_local(anchor, o, &q), rotate_back(normal, &q), false),
            None => (anchor, normal, true),
        };
        let (inner, point_world) = match frame(bodies[1]) {
            Some((o, q)) => (to_local(inner, o, &q), false),
            None => (inner, true),
        };
        Some(HeldContact {
            id: c.id(),
            bodies,
            anchor,
            normal,
            inner,
            in_world: [face_world, point_world],
            distance,
            rounding,
            friction: contact_friction(c),
        })
    }
}

/// The groups' members of the contacts held at rest: one per contact, or one for the points
/// of a pair held on faces (a box lying on a floor, or tilted on a box with a corner on each
/// face), whose friction is one row bounded by μ times their normal forces together (their
/// slips are the same row, which two rows would make dependent).
pub(super) fn held_members(resting: &[HeldContact], bodies: &RigidBodySet) -> Vec<Member<'static>> {
    let mut out: Vec<(&HeldContact, Member<'static>)> = Vec::new();
    for c in resting {
        let Some(axis) = c.locked_axis(bodies) else {
            continue;
        };
        let same_pair = |o: &HeldContact| {
            let swapped = o.bodies == [c.bodies[1], c.bodies[0]];
            (o.id.0 == c.id.0 && o.distance == 0.0 && c.distance == 0.0)
                .then_some(swapped)
                .filter(|&s| s || o.bodies == c.bodies)
        };
        if let Some((swap, Member::Held { held, friction, .. })) =
            (out.iter_mut()).find_map(|(o, m)| same_pair(o).map(|swap| (swap, m)))
        {
            held.push((c.id, axis, swap));
            if let Some(t) = friction {
                t.normals += 1;
            }
            continue;
        }
        let friction = c.tangent_axis(bodies);
        let member = Member::Held {
            held: vec![(c.id, axis, false)],
            bodies: c.bodies,
            friction,
        };
        out.push((c, member));
    }
    out.into_iter().map(|(_, m)| m).collect()
}

/// The contact's coefficient of friction, as the solver takes it.
fn contact_friction(c: &ObstacleContact) -> f64 {
    wide(c.friction)
}

impl HeldContact {
    /// Its row as a locked axis: the first frame on the face body (at the anchor, its x axis
    /// along the normal), the second's origin at the point body's point. None if a body is
    /// gone.
    pub fn locked_axis(&self, bodies: &RigidBodySet) -> Option<LockedAxis> {
        let [face, point] = self.bodies;
        let (mut anchor, mut normal, mut inner) = (self.anchor, self.normal, self.inner);
        let (face_frame, point_frame) = (frame_in(bodies, face)?, frame_in(bodies, point)?);
        if self.in_world[0] {
            anchor = to_local(anchor, face_frame.com, &face_frame);
            normal = rotate_back(normal, &face_frame);
        }
        if self.in_world[1] {
            inner = to_local(inner, point_frame.com, &point_frame);
        }
        let normal = normal.normalize();
        let axis = if self.distance > 0.0 {
            Axis::Distance
        } else {
            Axis::LinX
        };
        Some(LockedAxis {
            axis,
            anchors: [anchor, inner],
            frames: [(normal.x, normal.y), (1.0, 0.0)],
            length: self.distance,
            unilateral: true,
            ..Default::default()
        })
    }

    /// Its friction row ([`Axis::Tangent`]) on the same frames as [`Self::locked_axis`]'s,
    /// if it has friction.
    pub fn tangent_axis(&self, bodies: &RigidBodySet) -> Option<LockedAxis> {
        if self.friction <= 0.0 {
            return None;
        }
        Some(LockedAxis {
            axis: Axis::Tangent,
            friction: self.friction,
            rounding: self.rounding,
            normals: 1,
            unilateral: false,
            ..self.locked_axis(bodies)?
        })
    }

    /// The normal in the world, with the face body where it is now: the direction of the held
    /// row's push on the point body.
    pub fn world_normal(&self, bodies: &RigidBodySet) -> Option<Vector2<f64>> {
        if self.distance > 0.0 {
            let d = self.world_point(1, bodies)? - self.world_point(0, bodies)?;
            return Some(d / d.norm());
        }
        if self.in_world[0] {
            return Some(self.normal);
        }
        Some(frame_in(bodies, self.bodies[0])?.rotate(self.normal))
    }

    /// The first body's point (the anchor) or the second's (the inner point), in the world.
    fn world_point(&self, k: usize, bodies: &RigidBodySet) -> Option<Vector2<f64>> {
        let p = if k == 0 { self.anchor } else { self.inner };
        if self.in_world[k] {
            return Some(p);
        }
        let frame = frame_in(bodies, self.bodies[k])?;
        Some(frame.com + frame.rotate(p))
    }
}
