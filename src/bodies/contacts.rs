//! The bodies' contacts: walls and other bodies' colliders (disks, or boxes), their gaps by
//! parry, and for disks their rows G and the impact law of ideal constraints through every
//! knife edge and joint (the reference solvers model disks alone; a scene with a box is
//! refused by them).

use nalgebra::{DMatrix, DVector, Vector2};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::contact::contact_ball_ball;
use parry2d_f64::shape::{Ball, Cuboid, HalfSpace, Shape};

use super::constraints::{constraint_rows, factor_rows, jacobian};
use super::error::{ConstraintRow, RankLoss};
use super::scene::{BodiesScene, Body};
use super::state::BodiesState;

/// The signed gap between two disks (parry's ball–ball contact): positive while apart.
pub fn disk_gap(c0: Vector2<f64>, r0: f64, c1: Vector2<f64>, r1: f64) -> f64 {
    let d = c1 - c0;
    let relative = Pose::from_translation(Vector::new(d.x, d.y));
    contact_ball_ball(&relative, &Ball::new(r0), &Ball::new(r1), f64::MAX)
        .map_or(f64::INFINITY, |c| c.dist)
}

/// A pair that may touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    /// The collider of `body` and wall `wall`.
    Wall {
        /// Index of the body.
        body: usize,
        /// Index of the wall.
        wall: usize,
    },
    /// The colliders of two bodies (the first index the smaller), at least one of them
    /// dynamic.
    Pair {
        /// The two bodies.
        bodies: [usize; 2],
    },
}

/// Every pair that may touch: each dynamic body's collider with each wall, then each pair of
/// colliders with a dynamic one among them.
pub fn contacts(scene: &BodiesScene) -> Vec<Contact> {
    let b = scene.bodies();
    let solid: Vec<usize> = (0..b.len()).filter(|&i| shape(&b[i]).is_some()).collect();
    let mut out = Vec::new();
    for &body in solid.iter().filter(|&&i| !b[i].fixed) {
        out.extend((0..scene.walls().len()).map(|wall| Contact::Wall { body, wall }));
    }
    for (k, &i) in solid.iter().enumerate() {
        for &j in &solid[k + 1..] {
            if !(b[i].fixed && b[j].fixed) {
                out.push(Contact::Pair { bodies: [i, j] });
            }
        }
    }
    out
}

/// A body's collider as parry's shape: its disk or its box.
pub fn shape(b: &Body) -> Option<Box<dyn Shape>> {
    match (b.radius, b.half_extents) {
        (Some(r), _) => Some(Box::new(Ball::new(r))),
        (None, Some(e)) => Some(Box::new(Cuboid::new(Vector::new(e.x, e.y)))),
        (None, None) => None,
    }
}

fn radius(scene: &BodiesScene, i: usize) -> f64 {
    scene.bodies()[i]
        .radius
        .expect("a disks' contact's body has a disk")
}

/// The contact's signed gap at `s`: for disks exactly as the reference's impact law takes
/// it, for a box by parry's contact query between the shapes where the bodies are.
pub fn contact_gap(scene: &BodiesScene, s: &BodiesState, c: Contact) -> f64 {
    let b = scene.bodies();
    match c {
        Contact::Wall { body, wall } if b[body].radius.is_some() => {
            scene.walls()[wall].gap(s.bodies[body].position, radius(scene, body))
        }
        Contact::Pair { bodies: [i, j] } if b[i].radius.is_some() && b[j].radius.is_some() => {
            disk_gap(
                s.bodies[i].position,
                radius(scene, i),
                s.bodies[j].position,
                radius(scene, j),
            )
        }
        Contact::Wall { body, wall } => {
            let w = &scene.walls()[wall];
            let plane = HalfSpace::new(Vector::new(w.normal.x, w.normal.y));
            let at = Pose::from_translation(Vector::new(w.point.x, w.point.y));
            shapes_gap((&at, &plane), body_shape(scene, s, body))
        }
        Contact::Pair { bodies: [i, j] } => {
            let (pi, si) = body_shape(scene, s, i);
            shapes_gap((&pi, si.as_ref()), body_shape(scene, s, j))
        }
    }
}

/// A body's pose at `s` and its collider.
fn body_shape(scene: &BodiesScene, s: &BodiesState, i: usize) -> (Pose, Box<dyn Shape>) {
    let p = &s.bodies[i];
    let pose = Pose::new(Vector::new(p.position.x, p.position.y), p.angle);
    (
        pose,
        shape(&scene.bodies()[i]).expect("a contact's body has a collider"),
    )
}

/// The signed gap between two placed shapes (positive apart; infinite if parry finds none).
fn shapes_gap((p1, s1): (&Pose, &dyn Shape), (p2, s2): (Pose, Box<dyn Shape>)) -> f64 {
    parry2d_f64::query::contact(p1, s1, &p2, s2.as_ref(), f64::MAX)
        .ok()
        .flatten()
        .map_or(f64::INFINITY, |c| c.dist)
}

/// The contact's normal: the wall's, or the unit vector from the first disk's centre to the
/// second's.
pub fn contact_normal(scene: &BodiesScene, s: &BodiesState, c: Contact) -> Vector2<f64> {
    match c {
        Contact::Wall { wall, .. } => scene.walls()[wall].normal,
        Contact::Pair { bodies: [i, j] } => {
            (s.bodies[j].position - s.bodies[i].position).normalize()
        }
    }
}

/// The contact's row G on the dofs: G v is the normal separation speed (positive apart).
/// [nᵀ, 0] on a body against a wall; [−nᵀ, 0] on i and [nᵀ, 0] on j for two disks (the disks
/// are centred on the centres of mass, so no torque); a fixed body's part dropped.
pub fn contact_row(scene: &BodiesScene, s: &BodiesState, c: Contact) -> DVector<f64> {
    let n = contact_normal(scene, s, c);
    let mut g = DVector::zeros(scene.dof_count());
    let sides: Vec<(usize, f64)> = match c {
        Contact::Wall { body, .. } => vec![(body, 1.0)],
        Contact::Pair { bodies: [i, j] } => vec![(i, -1.0), (j, 1.0)],
    };
    for (i, sign) in sides {
        if let Some(o) = scene.dof(i) {
            g[o] = sign * n.x;
            g[o + 1] = sign * n.y;
        }
    }
    g
}

/// Why an impact law does not apply.
#[derive(Clone, Debug, PartialEq)]
pub enum NoImpact {
    /// The pair is not approaching (G v ≥ 0).
    Separating,
    /// G W Gᵀ = 0: the constraints allow no normal motion, so the contact takes no impulse.
    Blocked,
    /// The constraint rows lost rank.
    RankLoss(RankLoss),
}

/// The velocities after an impact of contact `c` at `s`, by the law of ideal constraints: with
/// W = M⁻¹ − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J M⁻¹ through every knife edge and joint,
/// u⁺ = u⁻ − (1 + e) (G u⁻) / (G W Gᵀ) W Gᵀ; then J u⁺ = J u⁻ and G u⁺ = −e G u⁻.
pub fn impact(scene: &BodiesScene, s: &BodiesState, c: Contact) -> Result<BodiesState, NoImpact> {
    let held = (jacobian(scene, s), constraint_rows(scene));
    impact_through(scene, s, c, held, scene.restitution())
}

/// [`impact`] through the rows `held` (J with their labels) at restitution `e`.
pub(super) fn impact_through(
    scene: &BodiesScene,
    s: &BodiesState,
    c: Contact,
    held: (DMatrix<f64>, Vec<ConstraintRow>),
    e: f64,
) -> Result<BodiesState, NoImpact> {
    let g = contact_row(scene, s, c);
    let u = s.velocities(scene);
    let approach = g.dot(&u);
    if approach >= 0.0 {
        return Err(NoImpact::Separating);
    }
    let m = scene.mass_diagonal();
    let minv_g = g.component_div(&m);
    let (j, labels) = held;
    let w_g = if j.nrows() == 0 {
        minv_g
    } else {
        let a = factor_rows(labels, &j, &m).map_err(NoImpact::RankLoss)?;
        let mu = a.solve(&(&j * &minv_g));
        &minv_g - (j.transpose() * mu).component_div(&m)
    };
    let g_w_g = g.dot(&w_g);
    if g_w_g.is_nan() || g_w_g <= 0.0 {
        return Err(NoImpact::Blocked);
    }
    let after = u - (1.0 + e) * approach / g_w_g * w_g;
    Ok(s.with_velocities(scene, &after))
}
