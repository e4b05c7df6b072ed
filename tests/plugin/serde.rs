//! The plugin's types through serde (feature `serde`): a saved joint set solves as the original.
#![cfg(feature = "serde")]

use nhfork::engine::RapierSettings;
use nhfork::joints::f64::prelude::*;

/// Three free bodies with arbitrary velocities, none on the joints.
fn bodies() -> (RigidBodySet, [RigidBodyHandle; 3]) {
    let mut bodies = RigidBodySet::new();
    let colliders = ColliderSet::new();
    let mut body = |x: f64, v: Vector, w: f64| {
        let h = bodies.insert(
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0 + x, 0.3))
                .translation(Vector::new(x, 0.5 * x))
                .linvel(v)
                .angvel(w),
        );
        bodies[h].recompute_mass_properties_from_colliders(&colliders);
        h
    };
    let handles = [
        body(0.0, Vector::new(1.0, 0.3), 0.7),
        body(1.0, Vector::new(-0.4, 0.9), -0.2),
        body(2.5, Vector::new(0.2, -1.1), 0.4),
    ];
    (bodies, handles)
}

#[test]
fn a_joint_set_read_back_from_json_solves_as_the_original() {
    let (mut bodies, [a, b, c]) = bodies();
    let mut set = NonholonomicJointSet::new();
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let fixed =
        KnifeEdge::new(a, Blade::Fixed(Vector::new(3.0, 4.0))).local_point(Vector::new(-0.5, 0.2));
    set.insert(NonholonomicJoint::new(fixed).user_data(u128::MAX));
    set.insert(KnifeEdge::new(b, Blade::AlongLineTo(c)));
    set.insert(NonholonomicJoint::new(Orthogonality::new(a, c)).enabled(false));
    let removed = set.insert(KnifeEdge::new(c, Blade::AcrossLineTo(a)));
    set.remove(removed);
    // A first solve, so that the set holds impulses and built caches when it is saved.
    solver
        .project(&mut set, &mut bodies, &mut ImpulseJointSet::new())
        .unwrap();

    let json = serde_json::to_string(&set).unwrap();
    let mut back: NonholonomicJointSet = serde_json::from_str(&json).unwrap();
    assert_eq!(back.len(), 3);
    for ((h, j), (hb, jb)) in set.iter().zip(back.iter()) {
        assert_eq!((h, j), (hb, jb));
    }
    assert!(
        !back.contains(removed),
        "a removed joint's handle stays dead"
    );

    // Kick the bodies off the joints, then solve with each set: the read-back set, whose
    // caches were left out, must rebuild them and give the same velocities, bit for bit.
    for (_, body) in bodies.iter_mut() {
        body.set_linvel(body.linvel() + Vector::new(0.3, -0.2), true);
        body.set_angvel(body.angvel() - 0.1, true);
    }
    let mut copy = bodies.clone();
    // The kick must break the joints, or the residual after the solve shows nothing (measured
    // 0.35).
    let kicked = set.max_residual(&bodies);
    assert!(kicked > 0.1, "{kicked:e}");
    solver
        .project(&mut set, &mut bodies, &mut ImpulseJointSet::new())
        .unwrap();
    NonholonomicSolver::new()
        .project(&mut back, &mut copy, &mut ImpulseJointSet::new())
        .unwrap();
    for h in [a, b, c] {
        assert_eq!(bodies[h].linvel(), copy[h].linvel());
        assert_eq!(bodies[h].angvel(), copy[h].angvel());
    }
    // Measured 8.3e-17; bound 1e-12.
    assert!(set.max_residual(&bodies) < 1e-12, "the solve acted");
    assert!(set.impulses().eq(back.impulses()));
}

/// A sleigh-like body on a knife edge 0.5 behind its centre, turning: the geometric step's
/// Newton iteration needs its warm start here.
fn turning_skate() -> (RigidBodySet, RigidBodyHandle, NonholonomicJointSet) {
    let mut bodies = RigidBodySet::new();
    let body = bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
            .linvel(Vector::new(1.0, 0.0))
            .angvel(0.8)
            .can_sleep(false),
    );
    bodies[body].recompute_mass_properties_from_colliders(&ColliderSet::new());
    let mut joints = NonholonomicJointSet::new();
    let blade = KnifeEdge::new(body, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0));
    joints.insert(blade);
    (bodies, body, joints)
}

/// One geometric step of `dt` with a bare drift for rapier's step.
fn geometric_step(
    solver: &mut NonholonomicSolver,
    joints: &mut NonholonomicJointSet,
    bodies: &mut RigidBodySet,
) {
    let params = IntegrationParameters {
        dt: 1.0 / 60.0,
        ..Default::default()
    };
    let drift = |bodies: &mut RigidBodySet, _: &mut ImpulseJointSet, _: Vector| {
        for (_, b) in bodies.iter_mut() {
            let p = b.translation() + b.linvel() * params.dt;
            let turned = Rotation::new(b.rotation().angle() + b.angvel() * params.dt);
            b.set_position(Pose::from_parts(p, turned), false);
        }
    };
    solver
        .step(
            joints,
            bodies,
            &mut ImpulseJointSet::new(),
            &params,
            Vector::ZERO,
            &(),
            drift,
        )
        .unwrap();
}

#[test]
fn a_joint_set_read_back_keeps_its_warm_start_and_steps_as_the_original_bit_for_bit() {
    let (mut bodies, body, mut set) = turning_skate();
    let mut solver = NonholonomicSolver::new();
    for _ in 0..10 {
        geometric_step(&mut solver, &mut set, &mut bodies);
    }
    let mut back: NonholonomicJointSet =
        serde_json::from_str(&serde_json::to_string(&set).unwrap()).unwrap();
    let mut copy = bodies.clone();
    // The original steps on with its solver; the one read back with a fresh solver, from the
    // multipliers it was saved with.
    geometric_step(&mut solver, &mut set, &mut bodies);
    geometric_step(&mut NonholonomicSolver::new(), &mut back, &mut copy);
    assert_eq!(bodies[body].linvel(), copy[body].linvel());
    assert_eq!(bodies[body].angvel(), copy[body].angvel());
    // Without the warm start the same step differs (the premise of the test): a set whose
    // multipliers were cleared ends elsewhere.
    let (mut cold_bodies, _, mut cold) = turning_skate();
    let mut cold_solver = NonholonomicSolver::new();
    for _ in 0..10 {
        geometric_step(&mut cold_solver, &mut cold, &mut cold_bodies);
    }
    let handle = cold.iter().next().unwrap().0;
    let joint = *cold.get(handle).unwrap();
    cold.remove(handle);
    cold.insert(NonholonomicJoint::new(joint.kind));
    geometric_step(&mut cold_solver, &mut cold, &mut cold_bodies);
    assert_ne!(bodies[body].angvel(), cold_bodies[body].angvel());
}

#[test]
fn rapier_settings_go_through_json_unchanged() {
    let settings = RapierSettings {
        substeps: 8,
        max_linear_velocity: Some(50.0),
        ..RapierSettings::default()
    };
    let json = serde_json::to_string(&settings).unwrap();
    assert!(json.contains("\"substeps\":8"), "{json}");
    assert_eq!(
        serde_json::from_str::<RapierSettings>(&json).unwrap(),
        settings
    );
}
