//! The applied forces (gravity, springs) and the energy.

use nalgebra::{DVector, Vector2};

use super::scene::{BodiesScene, Spring};
use super::state::{BodiesState, rotate};

/// One body's applied load: the force at its centre of mass and the torque about it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Load {
    /// Force at the centre of mass.
    pub force: Vector2<f64>,
    /// Torque about the centre of mass.
    pub torque: f64,
}

/// The spring's world anchors P₀, P₁ and d = P₁ − P₀.
fn spring_span(s: &BodiesState, spring: &Spring) -> (Vector2<f64>, Vector2<f64>) {
    let at = |side: usize| s.bodies[spring.bodies[side]].point(spring.anchors[side]);
    (at(0), at(1) - at(0))
}

/// The spring's force on its first body, k (|d| − L₀) d/|d| (its second body gets the
/// opposite). Zero when the anchors coincide, where d/|d| has no direction.
pub fn spring_force(s: &BodiesState, spring: &Spring) -> Vector2<f64> {
    let (_, d) = spring_span(s, spring);
    let length = d.norm();
    if length == 0.0 {
        return Vector2::zeros();
    }
    spring.stiffness * (length - spring.rest_length) / length * d
}

/// Every body's load, by body index: m g at the centre of mass, and each spring's force at its
/// anchor with its torque (R a) × f. Fixed bodies get loads too (they do not move).
pub fn loads(scene: &BodiesScene, s: &BodiesState) -> Vec<Load> {
    let mut out: Vec<Load> = (scene.bodies().iter())
        .map(|b| Load {
            force: b.mass * scene.gravity(),
            torque: 0.0,
        })
        .collect();
    for spring in scene.springs() {
        let f = spring_force(s, spring);
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let i = spring.bodies[side];
            let arm = rotate(s.bodies[i].angle, spring.anchors[side]);
            out[i].force += sign * f;
            out[i].torque += sign * arm.perp(&f);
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
            let stretch = spring_span(s, spring).1.norm() - spring.rest_length;
            0.5 * spring.stiffness * stretch * stretch
        })
        .sum();
    gravity + springs
}

/// E = T + V.
pub fn total_energy(scene: &BodiesScene, s: &BodiesState) -> f64 {
    kinetic_energy(scene, s) + potential_energy(scene, s)
}
