//! The small dense solves (`src/joints/dense.rs`) as the projection uses them: two coupled
//! rows (two knife edges on one body, or Chetayev's fork) are solved by the 2 × 2 inverse,
//! which must hold the rows and give the M-orthogonal projection at every angle between them
//! down to the rank test, where the factor takes over and names the dependent row.

use nalgebra::{Matrix2, Matrix2x3, Matrix3, Vector2, Vector3};
use nhfork::joints::f64::prelude::*;

/// The body: 2 kg, 0.3 kg m², at (0.7, −0.4) turned by 0.3 rad.
const MASS: f64 = 2.0;
const INERTIA: f64 = 0.3;
const ROTATION: f64 = 0.3;

/// Where both blades touch, in the body's frame.
const POINT: [f64; 2] = [0.45, -0.2];

/// The velocities projected: linear x, y, then angular; no row holds for any of them.
const VELOCITIES: [[f64; 3]; 4] = [
    [1.0, 0.5, 0.25],
    [-3.0, 0.01, 2.0],
    [0.2, -7.0, -0.6],
    [1e-3, 2e-3, -5e-4],
];

/// One body with two knife edges at `POINT`, the second blade turned `angle` from the first:
/// their rows [n, r × n] are dependent at angle 0, and their unit-diagonal pivot is about
/// sin² of the angle.
fn body_with_two_blades(
    angle: f64,
    vel: [f64; 3],
) -> (RigidBodySet, NonholonomicJointSet, RigidBodyHandle) {
    let mut bodies = RigidBodySet::new();
    let h = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.7, -0.4))
            .rotation(ROTATION)
            .linvel(Vector::new(vel[0], vel[1]))
            .angvel(vel[2])
            .additional_mass_properties(MassProperties::new(Vector::ZERO, MASS, INERTIA))
            .can_sleep(false),
    );
    bodies[h].recompute_mass_properties_from_colliders(&ColliderSet::new());
    let mut joints = NonholonomicJointSet::new();
    let point = Vector::new(POINT[0], POINT[1]);
    for a in [0.0, angle] {
        let blade = Blade::Fixed(Vector::new(a.cos(), a.sin()));
        joints.insert(KnifeEdge::new(h, blade).local_point(point));
    }
    (bodies, joints, h)
}

/// The rows J (world frame, at the centre of mass) of the two blades.
fn rows(angle: f64) -> Matrix2x3<f64> {
    let (s, c) = ROTATION.sin_cos();
    let r = Vector2::new(c * POINT[0] - s * POINT[1], s * POINT[0] + c * POINT[1]);
    let row = |a: f64| {
        let n = Vector2::new(-(a + ROTATION).sin(), (a + ROTATION).cos());
        [n.x, n.y, r.x * n.y - r.y * n.x]
    };
    let (r0, r1) = (row(0.0), row(angle));
    Matrix2x3::new(r0[0], r0[1], r0[2], r1[0], r1[1], r1[2])
}

/// The M-orthogonal projection of `v` onto J v = 0 by nalgebra's LU, independently of the
/// plugin: v − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J v.
fn projected(j: &Matrix2x3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let m_inv = Matrix3::from_diagonal(&Vector3::new(1.0 / MASS, 1.0 / MASS, 1.0 / INERTIA));
    let g: Matrix2<f64> = j * m_inv * j.transpose();
    let lambda = g.lu().solve(&(j * v)).expect("independent rows");
    v - m_inv * j.transpose() * lambda
}

/// The body's velocity after the plugin's projection, or its error.
fn project(angle: f64, vel: [f64; 3]) -> Result<Vector3<f64>, NonholonomicError> {
    let (mut bodies, mut joints, h) = body_with_two_blades(angle, vel);
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    solver.project(&mut joints, &mut bodies, &mut ImpulseJointSet::new())?;
    let (v, w) = (bodies[h].linvel(), bodies[h].angvel());
    Ok(Vector3::new(v.x, v.y, w))
}

/// The angles swept: sin² from 1 down to 1e-8, half a decade apart.
fn angles() -> impl Iterator<Item = f64> {
    (0..=16).map(|k| 10f64.powf(-0.5 * k as f64).sqrt().asin())
}

#[test]
fn two_coupled_rows_hold_and_project_at_every_angle_down_to_the_rank_test() {
    // Measured on 2026-12-25 (x86_64): the held residual times √pivot at most 2.1e-15 of the
    // rows' terms (1.97e-11 at a pivot of 1e-8, by the factor), the distance to the
    // independent projection times the pivot at most 8.4e-16 of |v|. Bounds: 32 ε and 16 ε.
    // The inverse alone, at every pivot, held 4.6e-10 at 1e-6 (4.6e-13 times √pivot).
    let (mut worst_residual, mut worst_distance) = (0.0f64, 0.0f64);
    for angle in angles() {
        let j = rows(angle);
        let pivot = angle.sin().powi(2);
        for vel in VELOCITIES {
            let v0 = Vector3::from(vel);
            let v = project(angle, vel).unwrap_or_else(|e| panic!("angle {angle:e}: {e}"));
            let terms = (j.abs() * v.abs()).max();
            let residual = (j * v).abs().max() / terms * pivot.sqrt();
            let distance = (v - projected(&j, &v0)).norm() / v0.norm() * pivot;
            worst_residual = worst_residual.max(residual);
            worst_distance = worst_distance.max(distance);
        }
    }
    println!("residual × √pivot {worst_residual:e}, distance × pivot {worst_distance:e}");
    assert!(worst_residual <= 32.0 * f64::EPSILON, "{worst_residual:e}");
    assert!(worst_distance <= 16.0 * f64::EPSILON, "{worst_distance:e}");
}

#[test]
fn two_rows_below_the_rank_test_fail_named_and_leave_the_body_alone() {
    // A pivot of about 1e-10, under RANK_TOLERANCE = 1e-9: the factor's test refuses it.
    let angle = 1e-5f64;
    let vel = VELOCITIES[0];
    let (mut bodies, mut joints, h) = body_with_two_blades(angle, vel);
    let second = joints.iter().map(|(handle, _)| handle).nth(1).unwrap();
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let err = solver
        .project(&mut joints, &mut bodies, &mut ImpulseJointSet::new())
        .unwrap_err();
    match err {
        NonholonomicError::LostRank { joints: named, .. } => {
            assert!(named.contains(&second), "{named:?}")
        }
        other => panic!("expected lost rank, got {other}"),
    }
    assert_eq!(bodies[h].linvel(), Vector::new(vel[0], vel[1]));
    assert_eq!(bodies[h].angvel(), vel[2]);
}
