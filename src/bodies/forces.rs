//! The applied forces (gravity, springs) and the energy.

use nalgebra::{DVector, Vector2};

use super::scene::{BodiesScene, Spring};
use super::schedule::Drive;
use super::state::{BodiesState, BodyState, rotate};

/// One body's applied load: the force at its centre of mass and the torque about it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Load {
    /// Force at the centre of mass.
    pub force: Vector2<f64>,
    /// Torque about the centre of mass.
    pub torque: f64,
}

/// The spring's force on its first body, k (|d| − L₀) d/|d| (its second body gets the
/// opposite). Zero when the anchors coincide, where d/|d| has no direction.
pub fn spring_force(s: &BodiesState, spring: &Spring) -> Vector2<f64> {
    spring_force_between(spring, spring.bodies.map(|i| &s.bodies[i]))
}

/// [`spring_force`] with the spring's two bodies given as they are: `ends[0]` is
/// `spring.bodies[0]`'s state, `ends[1]` the other's.
pub fn spring_force_between(spring: &Spring, ends: [&BodyState; 2]) -> Vector2<f64> {
    let d = ends[1].point(spring.anchors[1]) - ends[0].point(spring.anchors[0]);
    let length = d.norm();
    if length == 0.0 {
        return Vector2::zeros();
    }
    spring.stiffness * (length - spring.rest_length) / length * d
}

/// The spring's load on its body `side` (0 or 1), the two bodies at `ends`: ±f at the anchor,
/// with its torque (R a) × (±f).
pub fn spring_load(spring: &Spring, ends: [&BodyState; 2], side: usize) -> Load {
    let sign = if side == 0 { 1.0 } else { -1.0 };
    let force = sign * spring_force_between(spring, ends);
    let arm = rotate(ends[side].angle, spring.anchors[side]);
    Load {
        force,
        torque: arm.perp(&force),
    }
}

/// The drive's load at `s.time` on its body as `s` places it: the force R f at the point,
/// and the torque τ + (R p) × (R f) about the centre of mass.
pub fn drive_load(drive: &Drive, s: &BodiesState) -> Load {
    let (f, torque) = drive.at(s.time);
    let angle = s.bodies[drive.body].angle;
    let (force, arm) = (rotate(angle, f), rotate(angle, drive.point));
    Load {
        force,
        torque: torque + arm.perp(&force),
    }
}

/// Every body's load, by body index: m g at the centre of mass, each drive's R f at its point
/// with its torque τ + (R p) × (R f) at `s.time`, and each spring's force at its anchor with
/// its torque (R a) × f. Fixed bodies get loads too (they do not move).
pub fn loads(scene: &BodiesScene, s: &BodiesState) -> Vec<Load> {
    let mut out: Vec<Load> = (scene.bodies().iter())
        .map(|b| Load {
            force: b.mass * scene.gravity(),
            torque: 0.0,
        })
        .collect();
    for drive in scene.drives() {
        let load = drive_load(drive, s);
        out[drive.body].force += load.force;
        out[drive.body].torque += load.torque;
    }
    for spring in scene.springs() {
        let ends = spring.bodies.map(|i| &s.bodies[i]);
        for side in 0..2 {
            let load = spring_load(spring, ends, side);
            out[spring.bodies[side]].force += load.force;
            out[spring.bodies[side]].torque += load.torque;
        }
    }
    out
}

/// The generalised applied force F on the dynamic bodies' dofs: (f_x, f_y, τ) each.
pub fn applied_forces(scene: &BodiesScene, s: &BodiesState) -> DVector<f64> {
    let all = loads(scene, s);
    let mut f = DVector::zeros(scene.dof_count());
    for (k, &i) in scene.dynamic_bodies().iter().enumerate() {
        let l = all[i];
        f.fixed_rows_mut::<3>(3 * k)
            .copy_from_slice(&[l.force.x, l.force.y, l.torque]);
    }
    f
}

/// T = Σ ½ m |v|² + ½ I ω² over the dynamic bodies.
pub fn kinetic_energy(scene: &BodiesScene, s: &BodiesState) -> f64 {
    (scene.dynamic_bodies().iter())
        .map(|&i| {
            let (b, st) = (&scene.bodies()[i], &s.bodies[i]);
            0.5 * (b.mass * st.velocity.norm_squared() + b.inertia * st.omega * st.omega)
        })
        .sum()
}

/// V = −Σ m g · r over the dynamic bodies + Σ ½ k (|d| − L₀)² over the springs.
pub fn potential_energy(scene: &BodiesScene, s: &BodiesState) -> f64 {
    let gravity: f64 = (scene.dynamic_bodies().iter())
        .map(|&i| -scene.bodies()[i].mass * scene.gravity().dot(&s.bodies[i].position))
        .sum();
    let springs: f64 = (scene.springs().iter())
        .map(|spring| {
            let [a, b] = spring.bodies.map(|i| &s.bodies[i]);
            let length = (b.point(spring.anchors[1]) - a.point(spring.anchors[0])).norm();
            let stretch = length - spring.rest_length;
            0.5 * spring.stiffness * stretch * stretch
        })
        .sum();
    gravity + springs
}

/// E = T + V.
pub fn total_energy(scene: &BodiesScene, s: &BodiesState) -> f64 {
    kinetic_energy(scene, s) + potential_energy(scene, s)
}
