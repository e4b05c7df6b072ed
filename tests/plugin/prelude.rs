//! One glob line per flavour gives rapier and the joints. Every public name of the plugin is
//! named here beside rapier's own prelude, glob-imported too: a name that clashed with
//! rapier's would be ambiguous, a compile error.

/// Asserts that each of the plugin's public types, named through the globs, is the flavour's
/// own (`nhfork::joints::<flavour>`), and that rapier's names still resolve.
macro_rules! every_name_is_the_plugins {
    ($flavour:ident) => {
        use std::any::type_name;

        let plugin = concat!("nhfork::joints::", stringify!($flavour), "::");
        let names = [
            type_name::<BodyPoses<'static>>(),
            type_name::<Blade>(),
            type_name::<ColliderContacts>(),
            type_name::<dyn ContactField>(),
            type_name::<dyn ForceField>(),
            type_name::<Impact>(),
            type_name::<Integrator>(),
            type_name::<JointImpulse>(),
            type_name::<JointKind>(),
            type_name::<KnifeEdge>(),
            type_name::<NonholonomicError>(),
            type_name::<NonholonomicJoint>(),
            type_name::<NonholonomicJointHandle>(),
            type_name::<NonholonomicJointSet>(),
            type_name::<NonholonomicSolver>(),
            type_name::<ObstacleContact>(),
            type_name::<Orthogonality>(),
        ];
        for name in names {
            assert!(name.contains(plugin), "{name} is not under {plugin}");
        }
        assert!(MAX_IMPACTS_PER_STEP > 0 && RANK_TOLERANCE > 0.0);
        // rapier's own scalar: the plugin's `Real` is the same item, not a second one.
        let _: Real = IntegrationParameters::default().dt;
        assert_eq!(RigidBodySet::new().len(), 0);
    };
}

#[cfg(feature = "f64")]
#[test]
fn the_f64_prelude_names_nothing_that_rapiers_prelude_names() {
    use nhfork::joints::f64::prelude::*;
    // Here for its clashes: every name it brings resolves through the plugin's glob too.
    #[allow(unused_imports)]
    use rapier2d_f64::prelude::*;
    every_name_is_the_plugins!(f64);
}

#[cfg(feature = "f32")]
#[test]
fn the_f32_prelude_names_nothing_that_rapiers_prelude_names() {
    use nhfork::joints::f32::prelude::*;
    // Here for its clashes: every name it brings resolves through the plugin's glob too.
    #[allow(unused_imports)]
    use rapier2d::prelude::*;
    every_name_is_the_plugins!(f32);
}
