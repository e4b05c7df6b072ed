//! Rapier's own joints inside the plugin's solve: each locked axis of a rapier joint is a
//! holonomic row Φ(q) = 0, solved with the knife edges (its Φ and row at any poses are in
//! [`super::snapshot`]). The geometric step imposes Φ(q₁) = 0
//! at the step's end and then its velocity form G(q₁) v₁ = 0 (as nonholonomic RATTLE does);
//! the projection integrator projects the poses onto Φ = 0 and then the velocities.

use nalgebra::Vector2;

use super::rapier::prelude::{GenericJoint, JointAxesMask};
use super::wide;

/// How a rapier joint's frames lock its bodies: which axis of the first body's joint frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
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
}

/// One locked axis of a rapier joint, in f64: the joint's frames in their bodies, each from
/// its body's origin as rapier keeps them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct LockedAxis {
    pub axis: Axis,
    /// The frames' origins in their bodies' frames.
    pub anchors: [Vector2<f64>; 2],
    /// The frames' rotations in their bodies, as (cos, sin).
    pub frames: [(f64, f64); 2],
    /// The distance an [`Axis::Distance`] holds (0 for the other axes).
    pub length: f64,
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

/// The axes of `joint` the plugin can solve, in the order x, y, angle; or why it cannot.
pub(super) fn locked_axes(joint: &GenericJoint) -> Result<LockedAxes, NotTaken> {
    if !joint.motor_axes.is_empty() || !joint.limit_axes.is_empty() || !joint.coupled_axes.is_empty()
    {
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
    let mut out = LockedAxes::default();
    for (_, axis) in axes.into_iter().filter(|(mask, _)| joint.locked_axes.contains(*mask)) {
        out.axes[out.len] = LockedAxis {
            axis,
            anchors: [a1, a2],
            frames: [r1, r2],
            length: 0.0,
        };
        out.len += 1;
    }
    if out.len == 0 {
        return Err(NotTaken::Free);
    }
    Ok(out)
}

