//! The plugin's types through serde (feature `serde`): a saved joint set solves as the original.
#![cfg(feature = "serde")]

use nhfork::engine::RapierSettings;
use nhfork::joints::f64::{
    Blade, Integrator, KnifeEdge, NonholonomicJoint, NonholonomicJointSet, Orthogonality,
};
use rapier2d_f64::prelude::*;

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
    let mut set = NonholonomicJointSet::with_integrator(Integrator::Projection);
    let fixed =
        KnifeEdge::new(a, Blade::Fixed(Vector::new(3.0, 4.0))).local_point(Vector::new(-0.5, 0.2));
    set.insert(NonholonomicJoint::new(fixed).user_data(u128::MAX));
    set.insert(KnifeEdge::new(b, Blade::AlongLineTo(c)));
    set.insert(NonholonomicJoint::new(Orthogonality::new(a, c)).enabled(false));
    let removed = set.insert(KnifeEdge::new(c, Blade::AcrossLineTo(a)));
    set.remove(removed);
    // A first solve, so that the set holds impulses and built caches when it is saved.
    set.project(&mut bodies).unwrap();

    let json = serde_json::to_string(&set).unwrap();
    let mut back: NonholonomicJointSet = serde_json::from_str(&json).unwrap();
    assert_eq!(back.integrator(), Integrator::Projection);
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
    set.project(&mut bodies).unwrap();
    back.project(&mut copy).unwrap();
    for h in [a, b, c] {
        assert_eq!(bodies[h].linvel(), copy[h].linvel());
        assert_eq!(bodies[h].angvel(), copy[h].angvel());
    }
    // Measured 8.3e-17; bound 1e-12.
    assert!(set.max_residual(&bodies) < 1e-12, "the solve acted");
    assert!(set.impulses().eq(back.impulses()));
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
