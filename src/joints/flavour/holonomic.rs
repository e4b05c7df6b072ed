//! Rapier's own joints inside the plugin's solve: each locked axis of a rapier joint is a
//! holonomic row Φ(q) = 0, solved with the knife edges (its Φ and row at any poses are in
//! [`super::snapshot`]). The geometric step imposes Φ(q₁) = 0
//! at the step's end and then its velocity form G(q₁) v₁ = 0 (as nonholonomic RATTLE does);
//! the projection integrator projects the poses onto Φ = 0 and then the velocities.

use nalgebra::Vector2;

use super::rapier::prelude::{GenericJoint, JointAxesMask, JointAxis};
use super::wide;

/// How a rapier joint's frames lock its bodies: which axis of the first body's joint frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) enum Axis {
    /// The second frame's origin along the first frame's x axis.
    #[default]
    LinX,
    /// The second frame's origin along the first frame's y axis.
    LinY,
    /// The frames' relative angle.
    Ang,
    /// The distance between the frames' origins, at [`LockedAxis::length`]: a contact of two
    /// curved surfaces (a disk on a disk) held at rest, not one of rapier's axes.
    Distance,
    /// A held contact's friction: the slip of the two bodies' material points at the contact,
    /// across its normal (the first frame's x axis, or the line between the origins for a
    /// distance). A velocity row, bounded by [`LockedAxis::friction`] times the normal row's
    /// force (the row before it in its group); no position.
    Tangent,
}

/// One locked axis of a rapier joint, in f64: the joint's frames in their bodies, each from
/// its body's origin as rapier keeps them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct LockedAxis {
    pub axis: Axis,
    /// The frames' origins in their bodies' frames.
    pub anchors: [Vector2<f64>; 2],
    /// The frames' rotations in their bodies, as (cos, sin).
    pub frames: [(f64, f64); 2],
    /// The distance an [`Axis::Distance`] holds (0 for the other axes).
    pub length: f64,
    /// The rate at which the axis' target moves (rad/s): a steered angle's δ̇, whose row is
    /// then G v = δ̇; 0 for a still target.
    pub rate: f64,
    /// A steered angle (a position motor's target): its velocity is known, G v = `rate`, so
    /// the drift the next step takes from this one's end keeps it too.
    pub steered: bool,
    /// A [`Axis::Tangent`]'s coefficient of friction μ (0 for the other axes).
    pub friction: f64,
    /// A [`Axis::Tangent`]'s rounding of the second body: the contact point is that far inside
    /// the second origin, along the normal (0 for the other axes).
    pub rounding: f64,
    /// A [`Axis::Tangent`]'s number of normal rows before it whose forces bound it (two for a
    /// box lying on a face at both corners: their slips are one row).
    pub normals: usize,
    /// A held contact's normal row: its force only pushes, and a row that would pull is
    /// released inside the step's solve (`skid.rs`), its force 0 (false for the other axes).
    #[cfg_attr(feature = "serde", serde(default))]
    pub unilateral: bool,
}

/// Why the plugin leaves a rapier joint to rapier's own solve (at first order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum NotTaken {
    /// It has a motor, a limit or coupled axes: rapier drives it inside its step.
    Driven,
    /// It locks nothing.
    Free,
}

/// The locked axes of one joint, at most three, kept without allocating (they are read at
/// every step).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct LockedAxes {
    axes: [LockedAxis; 3],
    len: usize,
}

impl LockedAxes {
    pub fn iter(&self) -> impl Iterator<Item = &LockedAxis> {
        self.axes[..self.len].iter()
    }
}

/// The angle and rate a steered revolute holds: a joint that locks x and y and drives its
/// angle by a position motor alone (stiffness > 0, no limit, no coupled axes) holds the
/// angle at the motor's target, and its rate at the motor's target velocity.
fn steering(joint: &GenericJoint) -> Option<(f64, f64)> {
    let revolute = JointAxesMask::LIN_X | JointAxesMask::LIN_Y;
    let motor = &joint.motors[JointAxis::AngX as usize];
    (joint.locked_axes == revolute
        && joint.motor_axes == JointAxesMask::ANG_X
        && joint.limit_axes.is_empty()
        && joint.coupled_axes.is_empty()
        && motor.stiffness > 0.0)
        .then(|| (wide(motor.target_pos), wide(motor.target_vel)))
}

/// The axes of `joint` the plugin can solve, in the order x, y, angle; or why it cannot.
pub(super) fn locked_axes(joint: &GenericJoint) -> Result<LockedAxes, NotTaken> {
    let steered = steering(joint);
    let driven = !joint.motor_axes.is_empty() || !joint.limit_axes.is_empty();
    if (driven && steered.is_none()) || !joint.coupled_axes.is_empty() {
        return Err(NotTaken::Driven);
    }
    let frame = |f: &super::rapier::math::Pose| {
        (
            Vector2::new(wide(f.translation.x), wide(f.translation.y)),
            (wide(f.rotation.cos()), wide(f.rotation.sin())),
        )
    };
    let ((a1, r1), (a2, r2)) = (frame(&joint.local_frame1), frame(&joint.local_frame2));
    let axes = [
        (JointAxesMask::LIN_X, Axis::LinX),
        (JointAxesMask::LIN_Y, Axis::LinY),
        (JointAxesMask::ANG_X, Axis::Ang),
    ];
    let locked =
        joint.locked_axes | steered.map_or(JointAxesMask::empty(), |_| JointAxesMask::ANG_X);
    let mut out = LockedAxes::default();
    for (_, axis) in axes.into_iter().filter(|(mask, _)| locked.contains(*mask)) {
        let (mut frames, mut rate) = ([r1, r2], 0.0);
        let steers = axis == Axis::Ang && steered.is_some();
        if let (Axis::Ang, Some((angle, speed))) = (axis, steered) {
            // The second frame turned back by the target: the angle left is angle − δ.
            let (c, s) = (angle.cos(), angle.sin());
            frames[1] = (r2.0 * c + r2.1 * s, r2.1 * c - r2.0 * s);
            rate = speed;
        }
        out.axes[out.len] = LockedAxis {
            axis,
            anchors: [a1, a2],
            frames,
            length: 0.0,
            rate,
            steered: steers,
            ..Default::default()
        };
        out.len += 1;
    }
    if out.len == 0 {
        return Err(NotTaken::Free);
    }
    Ok(out)
}
