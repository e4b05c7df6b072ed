//! Walls: half-planes the disks bounce off.

use nalgebra::Vector2;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::contact::contact_halfspace_support_map;
use parry2d_f64::shape::{Ball, HalfSpace};

/// A half-plane wall: the line through `point`, solid on the side opposite `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    /// A point on the wall's line.
    pub point: Vector2<f64>,
    /// Unit normal into the free side.
    pub normal: Vector2<f64>,
}

impl Wall {
    /// A wall through `point` whose free side is along `normal` (normalised); None for a zero
    /// or non-finite normal or a non-finite point.
    pub fn new(point: Vector2<f64>, normal: Vector2<f64>) -> Option<Self> {
        let n = normal.norm();
        (n > 0.0 && n.is_finite() && point.iter().all(|x| x.is_finite())).then(|| Self {
            point,
            normal: normal / n,
        })
    }

    /// The signed gap between a disk of `radius` at `center` and the wall: positive while the
    /// disk is clear of it (parry's ball–half-space contact).
    pub fn gap(&self, center: Vector2<f64>, radius: f64) -> f64 {
        let d = center - self.point;
        let relative = Pose::from_translation(Vector::new(d.x, d.y));
        let wall = HalfSpace::new(Vector::new(self.normal.x, self.normal.y));
        contact_halfspace_support_map(&relative, &wall, &Ball::new(radius), f64::MAX)
            .map_or(f64::INFINITY, |c| c.dist)
    }
}
