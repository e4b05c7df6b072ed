//! Walls: half-planes the masses bounce off, as disks of given radii.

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
    /// or non-finite normal.
    pub fn new(point: Vector2<f64>, normal: Vector2<f64>) -> Option<Self> {
        let n = normal.norm();
        (n > 0.0 && n.is_finite() && point.iter().all(|x| x.is_finite())).then(|| Self {
            point,
            normal: normal / n,
        })
    }

    /// The signed gap between a disk of `radius` at `center` and the wall: positive while the
    /// disk is clear of it, negative when it penetrates (parry's ball–half-space contact).
    pub fn gap(&self, center: Vector2<f64>, radius: f64) -> f64 {
        let relative = Pose::from_translation(Vector::new(
            center.x - self.point.x,
            center.y - self.point.y,
        ));
        let wall = HalfSpace::new(Vector::new(self.normal.x, self.normal.y));
        contact_halfspace_support_map(&relative, &wall, &Ball::new(radius), f64::MAX)
            .map_or(f64::INFINITY, |c| c.dist)
    }
}

/// The walls of a fork scene: the masses' radii, the walls, Newton's coefficient of
/// restitution and Coulomb's of friction.
#[derive(Clone, Debug, PartialEq)]
pub struct Walls {
    /// Radii of M1's and M2's disks.
    pub radii: [f64; 2],
    /// The half-planes.
    pub walls: Vec<Wall>,
    /// e in [0, 1].
    pub restitution: f64,
    /// μ ≥ 0, for the engine's colliders; the model's impact law (and `chaplygin`, its
    /// reference) is frictionless, and a scenario with μ > 0 refuses it.
    pub friction: f64,
}

impl Walls {
    /// The smallest gap of mass `k` (0: M1, 1: M2) at `center` to any wall, with the wall.
    pub fn nearest(&self, k: usize, center: Vector2<f64>) -> Option<(usize, f64)> {
        self.walls
            .iter()
            .enumerate()
            .map(|(i, w)| (i, w.gap(center, self.radii[k])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}
