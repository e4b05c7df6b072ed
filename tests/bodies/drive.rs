//! A drive's load on its body, and a steering's row, as the model's equations take them.

use nalgebra::Vector2;
use nhfork::bodies::{
    BodiesScene, BodiesSpec, Drive, Revolute, Steering, accelerations, drive_load, jacobian_dot_v,
    row_targets,
};

use super::{body, moving};

/// One free body (m = 2, I = 0.5) at angle 0.3 under a drive `[fx, fy, τ]` at body point `p`.
fn driven(p: [f64; 2], row: [f64; 3]) -> BodiesScene {
    BodiesScene::new(BodiesSpec {
        bodies: vec![moving(
            body("puck", 2.0, 0.5, [0.0, 0.0], 0.3),
            [0.0, 0.0],
            0.0,
        )],
        drives: vec![Drive {
            body: 0,
            point: Vector2::from(p),
            schedule: vec![[0.0, row[0], row[1], row[2]]],
        }],
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn a_drive_pushes_along_the_body_axes_and_turns_the_body_by_its_moment() {
    // f = (0, 1) in the body frame at p = (0.5, 0), τ = 0.2: in the world R f = (−sin, cos) 0.3,
    // and the moment p × f = 0.5 adds to τ: θ̈ = 0.7 / I.
    let scene = driven([0.5, 0.0], [0.0, 1.0, 0.2]);
    let s = scene.initial_state();
    let load = drive_load(&scene.drives()[0], &s);
    let world = Vector2::new(-0.3f64.sin(), 0.3f64.cos());
    // Measured: exactly 0 (the same rotation); the bound is round-off of O(1) values.
    assert!((load.force - world).norm() < 1e-15, "{load:?}");
    assert!((load.torque - 0.7).abs() < 1e-15, "{load:?}");
    let dv = accelerations(&scene, &s).unwrap().dv;
    // Measured: each exactly 0 here; the bound is round-off of O(1) values.
    assert!((dv[0] - world.x / 2.0).abs() < 1e-15 && (dv[1] - world.y / 2.0).abs() < 1e-15);
    assert!((dv[2] - 0.7 / 0.5).abs() < 1e-15, "{dv}");
}

#[test]
fn a_steerings_row_holds_the_rate_and_its_acceleration_at_the_states_time() {
    // Two bodies on a revolute, steered from 0 to 0.4 over [0, 2]: at t = 0.5 (s = 1/4),
    // δ̇ = 0.4 · 6 s (1 − s)/2 = 0.225 and δ̈ = 0.4 (6 − 12 s)/4 = 0.3.
    let scene = BodiesScene::new(BodiesSpec {
        bodies: vec![
            moving(body("a", 1.0, 0.1, [0.0, 0.0], 0.0), [0.0, 0.0], 0.0),
            moving(body("b", 1.0, 0.1, [1.0, 0.0], 0.0), [0.0, 0.0], 0.0),
        ],
        revolutes: vec![Revolute {
            bodies: [0, 1],
            anchors: [Vector2::new(0.5, 0.0), Vector2::new(-0.5, 0.0)],
        }],
        steerings: vec![Steering {
            revolute: 0,
            schedule: vec![[0.0, 0.0], [2.0, 0.4]],
        }],
        ..Default::default()
    })
    .unwrap();
    let mut s = scene.initial_state();
    s.time = 0.5;
    let (c, jdv) = (row_targets(&scene, &s), jacobian_dot_v(&scene, &s));
    // Rows: the revolute's x and y, then the steering.
    assert_eq!(&c.as_slice()[..2], [0.0, 0.0]);
    // Measured: 2.8e-17 and 5.6e-17 (round-off of the cubic's arithmetic).
    assert!(
        (c[2] - 0.225).abs() < 1e-15 && (jdv[2] + 0.3).abs() < 1e-15,
        "{c} {jdv}"
    );
    let dv = accelerations(&scene, &s).unwrap().dv;
    // ω̇_b − ω̇_a = δ̈: measured exactly 0.3.
    assert!((dv[5] - dv[2] - 0.3).abs() < 1e-15, "{dv}");
}
