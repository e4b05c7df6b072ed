//! Rapier neutralises a non-finite body silently (rolls it back, zeroes its velocity and
//! disables it), which the engine's own divergence check would take for a finite state. In the
//! blow-ups of the stiff spring at every default dt, no body is ever disabled: each failure is
//! one the engine reports itself.

use nhfork::engine::Scheme;
use nhfork::method::Method;
use nhfork::stability::{common_sample_every, default_dts};

use crate::common::comparison;

macro_rules! disabled_bodies {
    ($flavour:ident, $s:expr, $scheme:expr, $dt:expr) => {{
        let mut fork = nhfork::engine::$flavour::fork::RapierFork::with_dt($s, $scheme, $dt);
        let mut found = None;
        for k in 0..=$s.sample_intervals() {
            let step = fork.advance_to($s.sample_time(k));
            let disabled = fork
                .world()
                .bodies()
                .iter()
                .filter(|(_, b)| !b.is_enabled())
                .count();
            if disabled > 0 {
                found = Some(format!(
                    "{} {:?} {} dt = {}: {disabled} disabled by t = {}",
                    $s.name,
                    $scheme,
                    stringify!($flavour),
                    $dt,
                    $s.sample_time(k)
                ));
            }
            if found.is_some() || step.is_err() {
                break;
            }
        }
        found
    }};
}

#[test]
fn rapier_never_quarantines_a_body_in_the_stiff_spring_blow_ups() {
    let base = comparison("stiff-spring.toml");
    let dts = default_dts();
    let every = common_sample_every(&base, &dts).unwrap();
    let mut found = Vec::new();
    for dt in dts {
        let s = base.with_timing(dt, every).unwrap();
        for scheme in [
            Scheme::Motor,
            Scheme::Projection,
            Scheme::Chetayev,
            Scheme::Geometric,
        ] {
            found.extend(disabled_bodies!(f64, &s, scheme, dt));
            found.extend(disabled_bodies!(f32, &s, scheme, dt));
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn a_non_finite_body_is_what_rapier_disables_and_zeroes() {
    // The premise of the test above: rapier's quarantine shows as a disabled body, with a
    // finite pose and zero velocity, which no finiteness check of the state would catch.
    use nhfork::engine::f64::rapier::prelude::*;
    let mut bodies = RigidBodySet::new();
    let h = bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass(1.0)
            .linvel(Vector::new(1.0, 0.0))
            .can_sleep(false),
    );
    let params = IntegrationParameters::default();
    let (mut islands, mut broad, mut narrow) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut colliders, mut ij, mut mj) = (
        ColliderSet::new(),
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
    );
    let (mut soft, mut ccd, mut pipeline) =
        (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
    let mut step = |bodies: &mut RigidBodySet| {
        pipeline.step(
            Vector::ZERO,
            &params,
            &mut islands,
            &mut broad,
            &mut narrow,
            bodies,
            &mut colliders,
            &mut ij,
            &mut mj,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        )
    };
    step(&mut bodies);
    assert!(bodies[h].is_enabled());
    bodies[h].set_linvel(Vector::new(f64::NAN, 0.0), true);
    step(&mut bodies);
    let b = &bodies[h];
    assert!(
        !b.is_enabled(),
        "rapier no longer disables a non-finite body"
    );
    assert!(b.translation().is_finite() && b.linvel() == Vector::ZERO);
}
