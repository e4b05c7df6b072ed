//! Rapier's own joints inside the plugin's solve: each locked axis of a rapier joint is a
//! holonomic row Φ(q) = 0, solved with the knife edges. The geometric step imposes Φ(q₁) = 0
//! at the step's end and then its velocity form G(q₁) v₁ = 0 (as nonholonomic RATTLE does);
//! the projection integrator projects the poses onto Φ = 0 and then the velocities.

use nalgebra::Vector2;

use super::rapier::prelude::{GenericJoint, JointAxesMask};
use super::snapshot::{BodyState, Entry, Pose, Row, v64};
use super::wide;

/// How a rapier joint's frames lock its bodies: which axis of the first body's joint frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Axis {
    /// The second frame's origin along the first frame's x axis.
    LinX,
    /// The second frame's origin along the first frame's y axis.
    LinY,
    /// The frames' relative angle.
    Ang,
}

/// One locked axis of a rapier joint, in f64: the joint's frames in their bodies, each from
/// its body's origin as rapier keeps them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct LockedAxis {
    pub axis: Axis,
    /// The frames' origins in their bodies' frames.
    pub anchors: [Vector2<f64>; 2],
    /// The frames' rotations in their bodies, as (cos, sin).
    pub frames: [(f64, f64); 2],
}

/// Why the plugin leaves a rapier joint to rapier's own solve (at first order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum NotTaken {
    /// It has a motor, a limit or coupled axes: rapier drives it inside its step.
    Driven,
    /// It locks nothing.
    Free,
}

/// The axes of `joint` the plugin can solve, in the order x, y, angle; or why it cannot.
pub(super) fn locked_axes(joint: &GenericJoint) -> Result<Vec<LockedAxis>, NotTaken> {
    if !joint.motor_axes.is_empty() || !joint.limit_axes.is_empty() || !joint.coupled_axes.is_empty()
    {
        return Err(NotTaken::Driven);
    }
    let frame = |f: &super::rapier::math::Pose| {
        (
            v64(f.translation),
            (wide(f.rotation.cos()), wide(f.rotation.sin())),
        )
    };
    let ((a1, r1), (a2, r2)) = (frame(&joint.local_frame1), frame(&joint.local_frame2));
    let axes = [
        (JointAxesMask::LIN_X, Axis::LinX),
        (JointAxesMask::LIN_Y, Axis::LinY),
        (JointAxesMask::ANG_X, Axis::Ang),
    ];
    let out: Vec<LockedAxis> = axes
        .into_iter()
        .filter(|(mask, _)| joint.locked_axes.contains(*mask))
        .map(|(_, axis)| LockedAxis {
            axis,
            anchors: [a1, a2],
            frames: [r1, r2],
        })
        .collect();
    if out.is_empty() {
        return Err(NotTaken::Free);
    }
    Ok(out)
}

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A frame's world rotation, as (cos, sin): its body's pose, then its rotation in the body.
fn world_frame(pose: &Pose, (c, s): (f64, f64)) -> (f64, f64) {
    (pose.cos * c - pose.sin * s, pose.sin * c + pose.cos * s)
}

/// What a locked axis needs at some poses: each body's lever from its centre of mass to its
/// anchor, the anchors' separation d = P₂ − P₁, and the first frame's world rotation.
struct Geometry {
    levers: [Vector2<f64>; 2],
    d: Vector2<f64>,
    frame1: (f64, f64),
}

impl LockedAxis {
    fn geometry(&self, states: [&BodyState; 2], poses: [&Pose; 2]) -> Geometry {
        let lever = |k: usize| poses[k].rotate(self.anchors[k] - states[k].local_com);
        let levers = [lever(0), lever(1)];
        let d = poses[1].com + levers[1] - poses[0].com - levers[0];
        Geometry {
            levers,
            d,
            frame1: world_frame(poses[0], self.frames[0]),
        }
    }

    /// The first frame's axis that a linear row locks, in the world.
    fn direction(&self, frame1: (f64, f64)) -> Vector2<f64> {
        let x = Vector2::new(frame1.0, frame1.1);
        if self.axis == Axis::LinY { perp(x) } else { x }
    }

    /// Φ at the poses: the anchors' separation along the axis (m), or the frames' relative
    /// angle (rad, in (−π, π]).
    pub fn position_error(&self, states: [&BodyState; 2], poses: [&Pose; 2]) -> f64 {
        if self.axis == Axis::Ang {
            let (c1, s1) = world_frame(poses[0], self.frames[0]);
            let (c2, s2) = world_frame(poses[1], self.frames[1]);
            // The second frame in the first: conj(R₁) R₂.
            return (c1 * s2 - s1 * c2).atan2(c1 * c2 + s1 * s2);
        }
        let g = self.geometry(states, poses);
        self.direction(g.frame1).dot(&g.d)
    }

    /// G = ∂Φ/∂q at the poses, on the slots `slots`: for a linear axis along e,
    /// [−eᵀ, perp(e)·d − r₁ × e] on the first body and [eᵀ, r₂ × e] on the second.
    pub fn row(&self, states: [&BodyState; 2], poses: [&Pose; 2], slots: [usize; 2]) -> Row {
        let entry = |slot, lin, ang| Some(Entry { slot, lin, ang });
        if self.axis == Axis::Ang {
            return Row {
                entries: [
                    entry(slots[0], Vector2::zeros(), -1.0),
                    entry(slots[1], Vector2::zeros(), 1.0),
                ],
            };
        }
        let g = self.geometry(states, poses);
        let e = self.direction(g.frame1);
        Row {
            entries: [
                entry(slots[0], -e, perp(e).dot(&g.d) - cross(g.levers[0], e)),
                entry(slots[1], e, cross(g.levers[1], e)),
            ],
        }
    }
}
