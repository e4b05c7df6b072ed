//! Resting and sliding contact: a contact that an impact leaves closed is held as a holonomic
//! row of the group, Φ(q) = n · (X − P) = 0 (the body's inner point X at the obstacle's
//! surface point P pushed out by the body's rounding, along the obstacle's normal n, both
//! fixed in their bodies), solved at the step's order as rapier's locked axes are
//! (`holonomic.rs`); and released when its impulse would pull.
//!
//! A contact is held after an impact that leaves its normal speed at 0 (e = 0), or whose bounce
//! would land again within one step (2 e u / aₙ < h, aₙ the forces' push into the obstacle):
//! the bounces of a body coming to rest accumulate there. Held, it is left out of the impact
//! law and the time-of-impact search; in the step that holds it, it may go in by the rest of
//! that step's motion (O(h²)), which the next step's Φ(q₁) = 0 takes back.
//!
//! The step that first holds a contact takes back what the contact went in, and its velocity
//! before the projection carries that correction: the next step drifts from the projected
//! velocity instead (not the carried one, `carry.rs`), or the held row's impulse would swing
//! and seem to pull.
//!
//! Only a disk on a half-space (a floor or a wall) is held, where Φ is exact. Other contacts
//! stay with the impact law: held at one point, a polygon could turn about it and put another
//! corner through the obstacle, and a disk on a disk would be held on the tangent at the touch;
//! their resting contact is still [`NonholonomicError::ImpactsAccumulate`](super::NonholonomicError::ImpactsAccumulate).

use nalgebra::Vector2;

use super::contacts::ObstacleContact;
use super::group::GroupSolver;
use super::holonomic::{Axis, LockedAxis};
use super::rapier::prelude::{RigidBodyHandle, RigidBodySet};
use super::snapshot::{Pose, v64};
use super::wide;

/// A contact held at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct HeldContact {
    /// The field's pair (see [`ObstacleContact::pair`]).
    pub pair: usize,
    /// The body that touches, and the obstacle's body.
    pub body: RigidBodyHandle,
    pub other: RigidBodyHandle,
    /// The body's inner point, in its frame (from its origin).
    pub inner: Vector2<f64>,
    /// The obstacle's point (pushed out by the rounding) and normal: in the obstacle's frame,
    /// or in the world's when it was not one of the group's (a fixed body) when held.
    pub anchor: Vector2<f64>,
    pub normal: Vector2<f64>,
    pub in_world: bool,
}

/// A body's frame at a pose of its centre of mass: its origin and rotation.
fn frame_of(pose: &Pose, local_com: Vector2<f64>) -> (Vector2<f64>, Pose) {
    (pose.com - pose.rotate(local_com), *pose)
}

/// `world` in the frame of a body at `pose` (its rotation), from `origin`.
fn to_local(world: Vector2<f64>, origin: Vector2<f64>, pose: &Pose) -> Vector2<f64> {
    let d = world - origin;
    Vector2::new(pose.cos * d.x + pose.sin * d.y, -pose.sin * d.x + pose.cos * d.y)
}

impl GroupSolver<'_> {
    /// Whether a contact just resolved by an impact (its impulse `impulse`, closing speed
    /// `closing`, in a step of `h`) is now at rest, and if so its held form.
    pub(super) fn resting(
        &self,
        c: &ObstacleContact,
        impulse: f64,
        closing: f64,
        h: f64,
    ) -> Option<HeldContact> {
        let other = c.other?;
        let slot = self.states.iter().position(|s| s.handle == c.body)?;
        let (point, n, _, e) = c.in_f64();
        let st = &self.states[slot];
        let push = -(st.inv_mass.component_mul(&st.force)).dot(&n);
        let lands_within_step = push > 0.0 && 2.0 * e * closing < push * h;
        if !c.holdable || impulse <= 0.0 || !(e == 0.0 || lands_within_step) {
            return None;
        }
        let rounding = wide(c.rounding);
        let (origin, pose) = frame_of(&self.s.probe[slot], st.local_com);
        let inner = to_local(point + n * rounding, origin, &pose);
        let p = c.other_point;
        let surface = Vector2::new(wide(p.x), wide(p.y)) + n * rounding;
        let held = match self.states.iter().position(|s| s.handle == other) {
            Some(k) => {
                let (o, q) = frame_of(&self.s.probe[k], self.states[k].local_com);
                let normal = to_local(n + o, o, &q);
                (to_local(surface, o, &q), normal, false)
            }
            None => (surface, n, true),
        };
        Some(HeldContact {
            pair: c.pair,
            body: c.body,
            other,
            inner,
            anchor: held.0,
            normal: held.1,
            in_world: held.2,
        })
    }
}

impl HeldContact {
    /// Its row as a locked axis: the first frame on the obstacle (at the anchor, its x axis
    /// along the normal), the second's origin at the body's inner point. None if a body is
    /// gone.
    pub fn locked_axis(&self, bodies: &RigidBodySet) -> Option<LockedAxis> {
        bodies.get(self.body)?;
        let (mut anchor, mut normal) = (self.anchor, self.normal);
        if self.in_world {
            let rb = bodies.get(self.other)?;
            let (t, r) = (v64(rb.translation()), rb.rotation());
            let pose = Pose {
                com: t,
                cos: wide(r.cos()),
                sin: wide(r.sin()),
            };
            anchor = to_local(anchor, t, &pose);
            normal = to_local(normal + t, t, &pose);
        }
        let normal = normal.normalize();
        Some(LockedAxis {
            axis: Axis::LinX,
            anchors: [anchor, self.inner],
            frames: [(normal.x, normal.y), (1.0, 0.0)],
        })
    }

    /// The normal in the world, with the obstacle where it is now.
    pub fn world_normal(&self, bodies: &RigidBodySet) -> Option<Vector2<f64>> {
        if self.in_world {
            return Some(self.normal);
        }
        let r = bodies.get(self.other)?.rotation();
        let (c, s) = (wide(r.cos()), wide(r.sin()));
        let n = self.normal;
        Some(Vector2::new(c * n.x - s * n.y, s * n.x + c * n.y))
    }
}
