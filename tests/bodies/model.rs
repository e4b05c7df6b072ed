//! The rows, their derivative, the forces, the projection and the impact law, each against an
//! independent computation.

use nalgebra::{DVector, Vector2};
use nhfork::bodies::{
    BodiesScene, BodiesState, Contact, accelerations, applied_forces, constraint_rows, contact_row,
    impact, jacobian, jacobian_dot_v, knife_edge_residuals, potential_energy, project_velocities,
    revolute_gaps,
};

use super::{joined_train, train};

/// The joined train with its velocities projected onto J v = 0.
fn on_the_constraints() -> (BodiesScene, BodiesState) {
    let scene = joined_train();
    let start = project_velocities(&scene, &scene.initial_state())
        .unwrap()
        .state;
    (scene, start)
}

/// `s` with its positions moved by `h` times its velocities (q + h v).
fn drifted(scene: &BodiesScene, s: &BodiesState, h: f64) -> BodiesState {
    let mut y = s.to_vector(scene);
    let n = scene.dof_count();
    let v = y.rows(n, n).clone_owned();
    y.rows_mut(0, n).axpy(h, &v, 1.0);
    BodiesState::from_vector(scene, &y)
}

#[test]
fn j_dot_v_is_the_derivative_of_j_along_the_motion() {
    let (scene, s) = on_the_constraints();
    let v = s.velocities(&scene);
    let h = 1e-5;
    let (ahead, behind) = (drifted(&scene, &s, h), drifted(&scene, &s, -h));
    let central = (jacobian(&scene, &ahead) - jacobian(&scene, &behind)) * &v / (2.0 * h);
    let error = (central - jacobian_dot_v(&scene, &s)).amax();
    // Measured 1.3e-12: the central difference's h² term and its round-off; bound 3e-12.
    assert!(error < 3e-12, "{error:e}");
    assert_eq!(constraint_rows(&scene).len(), 4);
}

#[test]
fn the_rows_give_the_residuals_and_the_revolute_rows_the_gaps_rate() {
    let scene = joined_train();
    let s = scene.initial_state();
    let jv = jacobian(&scene, &s) * s.velocities(&scene);
    let residuals = knife_edge_residuals(&scene, &s);
    for (k, r) in residuals.iter().enumerate() {
        // Measured 0: the row is the residual's own arithmetic; bound a few ε.
        assert!((jv[k] - r).abs() < 1e-15, "row {k}: {} against {r}", jv[k]);
    }
    // The unprojected velocities open the joint at the rate of its rows.
    let h = 1e-6;
    let opened = revolute_gaps(&scene, &drifted(&scene, &s, h))[0] / h;
    let rate = jv.rows(2, 2).norm();
    // Measured 2.1e-7 relative: the forward difference's O(h) term; bound 5e-7.
    assert!(
        (opened - rate).abs() < 5e-7 * rate,
        "{opened} against {rate}"
    );
}

#[test]
fn the_applied_forces_are_minus_the_gradient_of_the_potential() {
    let scene = BodiesScene::new(train()).unwrap();
    let s = scene.initial_state();
    let f = applied_forces(&scene, &s);
    let y = s.to_vector(&scene);
    let h = 1e-6;
    for dof in 0..scene.dof_count() {
        let at = |d: f64| {
            let mut y = y.clone();
            y[dof] += d;
            potential_energy(&scene, &BodiesState::from_vector(&scene, &y))
        };
        let gradient = (at(h) - at(-h)) / (2.0 * h);
        // Measured at most 4.6e-11 (round-off of V over 2h, and the h² term); bound 1e-10.
        assert!(
            (f[dof] + gradient).abs() < 1e-10,
            "dof {dof}: {} against {}",
            f[dof],
            -gradient
        );
    }
}

#[test]
fn the_accelerations_keep_the_constraints_rate_at_zero() {
    let (scene, s) = on_the_constraints();
    let acc = accelerations(&scene, &s).unwrap();
    let rate = jacobian(&scene, &s) * &acc.dv + jacobian_dot_v(&scene, &s);
    // Measured 5.3e-16, round-off of the solve on accelerations of order 1; bound 1.1e-15.
    assert!(rate.amax() < 1.1e-15, "{rate}");
}

#[test]
fn the_projection_is_the_least_move_in_the_kinetic_metric() {
    let scene = joined_train();
    let s = scene.initial_state();
    let p = project_velocities(&scene, &s).unwrap();
    let (v, v_proj) = (s.velocities(&scene), p.state.velocities(&scene));
    let j = jacobian(&scene, &s);
    let before = (&j * &v).amax();
    assert!(
        before > 0.1,
        "the train starts off its constraints ({before})"
    );
    // Measured 3.5e-17 (round-off on velocities of order 1); bound 1e-16.
    assert!((&j * &v_proj).amax() < 1e-16, "J v = {}", &j * &v_proj);
    assert!(
        p.moved.iter().all(|m| m.linear > 0.0 || m.angular > 0.0),
        "{:?}",
        p.moved
    );
    let m = scene.mass_diagonal();
    let kinetic = |d: &DVector<f64>| d.component_mul(d).dot(&m);
    let least = kinetic(&(&v_proj - &v));
    // A feasible direction: any velocity projected. Every feasible velocity moves farther.
    let other = s.with_velocities(&scene, &DVector::from_fn(6, |i, _| (i as f64 * 0.7).sin()));
    let feasible = project_velocities(&scene, &other)
        .unwrap()
        .state
        .velocities(&scene);
    // Measured 2.5e-16; bound 5e-16.
    assert!((&j * &feasible).amax() < 5e-16, "{}", &j * &feasible);
    for eps in [1e-3, -1e-3, 0.1, -0.5] {
        let w = &v_proj + eps * &feasible;
        let gain = kinetic(&(&w - &v)) - least;
        // Exactly eps² |δ|²_M when the move is M-orthogonal to the feasible set: measured at
        // most 2.8e-17 off; bound 6e-17.
        let expected = eps * eps * kinetic(&feasible);
        assert!(
            gain > 0.0 && (gain - expected).abs() < 6e-17,
            "eps {eps}: {gain:e} against {expected:e}"
        );
    }
}

#[test]
fn an_impact_reverses_the_normal_speed_by_e_and_keeps_the_constraints() {
    let (scene, s) = on_the_constraints();
    for (e, contact) in [
        (1.0, Contact::Wall { body: 0, wall: 0 }),
        (0.5, Contact::Wall { body: 1, wall: 0 }),
    ] {
        let mut spec = train();
        spec.restitution = e;
        spec.bodies = scene.bodies().to_vec();
        spec.revolutes = scene.revolutes().to_vec();
        spec.bodies[0].radius = Some(0.1);
        spec.bodies[1].radius = Some(0.1);
        let with_disks = BodiesScene::new(spec).unwrap();
        // Moving down onto the floor: give the train a downward velocity on its constraints.
        let mut down = s.clone();
        for b in &mut down.bodies {
            b.velocity += Vector2::new(0.0, -1.0);
        }
        let down = project_velocities(&with_disks, &down).unwrap().state;
        let g = contact_row(&with_disks, &down, contact);
        let before = g.dot(&down.velocities(&with_disks));
        assert!(before < 0.0, "approaching: {before}");
        let after = impact(&with_disks, &down, contact).unwrap();
        let u = after.velocities(&with_disks);
        // Measured 0 and, for J u⁺, at most 8.0e-16; bounds 1e-15 and 1.6e-15.
        assert!(
            (g.dot(&u) + e * before).abs() < 1e-15,
            "G u+ = {} against {}",
            g.dot(&u),
            -e * before
        );
        let j = jacobian(&with_disks, &down);
        assert!((&j * &u).amax() < 1.6e-15, "J u+ = {}", &j * &u);
    }
}

/// The joined train with its tractor's blade limited to `limit`, its velocities projected
/// (the limited blade left out, so that it slides), and the modes it starts in.
fn skidding_train(limit: f64) -> (BodiesScene, BodiesState, Vec<nhfork::bodies::BladeMode>) {
    let base = joined_train();
    let mut knives = base.knife_edges().to_vec();
    knives[0].max_lateral_force = Some(limit);
    let scene = BodiesScene::new(nhfork::bodies::BodiesSpec {
        bodies: base.bodies().to_vec(),
        knife_edges: knives,
        revolutes: base.revolutes().to_vec(),
        springs: base.springs().to_vec(),
        gravity: base.gravity(),
        walls: base.walls().to_vec(),
        restitution: base.restitution(),
        friction: base.friction(),
        ..Default::default()
    })
    .unwrap();
    let start = project_velocities(&scene, &scene.initial_state())
        .unwrap()
        .state;
    let modes = nhfork::bodies::start_modes(&scene, &start, &[]).unwrap();
    (scene, start, modes)
}

#[test]
fn a_skidding_blades_force_is_its_limit_against_the_slip_and_its_power_the_energys_rate() {
    use nhfork::bodies::{
        BladeMode, accelerations_in_contact, accelerations_skidding, friction_power, holding,
    };
    let (scene, s, modes) = skidding_train(0.2);
    let w = knife_edge_residuals(&scene, &s);
    // Measured: the tractor's blade slides at −0.0245 m/s; the trailer's holds (2.8e-17).
    assert_eq!(
        modes[0],
        BladeMode::Skidding {
            slip: w[0].signum()
        }
    );
    assert!(w[0].abs() > 0.02 && w[1].abs() < 1e-15, "{w:?}");
    let acc = accelerations_skidding(&scene, &s, &[], &modes).unwrap();
    assert_eq!(acc.multipliers[0], -0.2 * w[0].signum());
    // dE/dt = vᵀ (M v̇ − F): the holding rows do no work, so it is the friction's power.
    let (v, m) = (s.velocities(&scene), scene.mass_diagonal());
    let rate = v.dot(&(acc.dv.component_mul(&m) - applied_forces(&scene, &s)));
    let power = friction_power(&scene, &s, &modes);
    // Measured: −4.89e-3 W both, 1.4e-17 apart (round-off); bound 3 times that.
    assert!(
        power < 0.0 && (rate - power).abs() < 4.5e-17,
        "{rate:e} {power:e}"
    );
    // Every blade holding, the equations are the plain ones bit for bit.
    let all = holding(&scene);
    assert_eq!(
        accelerations_skidding(&scene, &s, &[], &all).unwrap(),
        accelerations_in_contact(&scene, &s, &[]).unwrap()
    );
}
