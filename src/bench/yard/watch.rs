//! What the yard's untimed pass watches after every step: how far the knife edges slip, how
//! far the hitches open, and how deep any two colliders overlap.

use crate::joints::f64::prelude::*;
use rapier2d_f64::parry::query;

use super::layout::vehicle;
use super::world::YardWorld;
use crate::joints::f64::HeldForces;

/// The worst of each figure over the steps watched.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Watch {
    /// The largest |n · v| of a knife edge's point across its blade (m/s), over every knife
    /// edge and step: the plugin's residual, computed here from the bodies for every variant
    /// (with the knife edges removed, how fast the bodies slide sideways).
    pub max_residual: f64,
    /// The largest distance between a hitch's two anchors (m).
    pub max_joint_gap: f64,
    /// The deepest overlap of two colliders (m), by parry's contact query at the step's end
    /// poses, over the pairs rapier's narrow phase holds in contact.
    pub max_penetration: f64,
    /// The steps watched.
    pub steps: usize,
    /// The plugin's contacts held at rest in the last step watched: how far their forces are
    /// from Coulomb's law (never printed in the record).
    pub held: HeldForces,
}

impl Watch {
    /// Takes in the world after a step; an error if a figure is not finite.
    pub(super) fn after_step(&mut self, world: &YardWorld) -> Result<(), String> {
        let now = [residual(world), joint_gap(world), penetration(world)];
        if let Some(bad) = now.iter().position(|x| !x.is_finite()) {
            let what = ["a knife edge's residual", "a hitch's gap", "a penetration"][bad];
            return Err(format!("{what} is not finite after step {}", world.steps()));
        }
        self.max_residual = self.max_residual.max(now[0]);
        self.max_joint_gap = self.max_joint_gap.max(now[1]);
        self.max_penetration = self.max_penetration.max(now[2]);
        self.steps += 1;
        self.held = world.solver().held_forces();
        Ok(())
    }
}

/// The largest |n · v| over the knife edges (each at its body's centre, blade along x).
fn residual(world: &YardWorld) -> f64 {
    (world.knives().iter())
        .map(|&h| {
            let b = &world.bodies()[h];
            let normal = *b.rotation() * Vector::Y;
            b.linvel().dot(normal).abs()
        })
        .fold(0.0, f64::max)
}

/// The largest distance between a hitch's anchors, in the world.
fn joint_gap(world: &YardWorld) -> f64 {
    let ([ax, ay], [bx, by]) = vehicle::HITCH;
    (world.vehicles().iter())
        .map(|v| {
            let (a, b) = (&world.bodies()[v.tractor], &world.bodies()[v.trailer]);
            let on_a = *a.position() * Vector::new(ax, ay);
            let on_b = *b.position() * Vector::new(bx, by);
            (on_a - on_b).length()
        })
        .fold(0.0, f64::max)
}

/// The deepest overlap of two colliders that rapier's narrow phase holds in contact.
fn penetration(world: &YardWorld) -> f64 {
    let colliders = world.colliders();
    let pose = |h: ColliderHandle| {
        let c = &colliders[h];
        let parent = c.parent().map(|p| *world.bodies()[p].position());
        let local = c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
        (parent.map_or(*c.position(), |p| p * local), c.shape())
    };
    let mut deepest: f64 = 0.0;
    for pair in world.narrow_phase().contact_pairs() {
        if !pair.manifolds().iter().any(|m| !m.points.is_empty()) {
            continue;
        }
        let ((p1, s1), (p2, s2)) = (pose(pair.collider1), pose(pair.collider2));
        if let Ok(Some(c)) = query::contact(&p1, s1, &p2, s2, 0.0) {
            deepest = deepest.max(-c.dist);
        }
    }
    deepest
}
