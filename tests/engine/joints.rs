//! The joint set and the fork's world: residuals right after the solve, rank loss, no colliders.

use nhfork::engine::Scheme;
use nhfork::engine::{f32, f64};
use nhfork::method::StopReason;
use nhfork::run::run_method;

use crate::common::comparison;

#[test]
fn projection_and_motor_residuals_vanish_right_after_the_solve() {
    for file in ["paper.toml", "gravity.toml", "spring.toml"] {
        let s = comparison(file);
        for scheme in [Scheme::Projection, Scheme::Motor, Scheme::Geometric] {
            let mut world = f64::fork::RapierForks::new(&s, Some(scheme), 1.0 / 60.0, 1);
            let mut worst: ::core::primitive::f64 = 0.0;
            for _ in 0..200 {
                world.step().unwrap();
                worst = worst.max(world.solve_residual());
            }
            // Measured at most 2.2e-16; bound the round-off floor of O(1) values, 1e-14.
            assert!(worst <= 1e-14, "{file} {scheme:?}: {worst:e}");
            // The motor's velocities sit on the axes it solved for, which the step then turned:
            // the residual at the new configuration is of order |v| Δφ, not round-off.
            if scheme == Scheme::Motor {
                let off = nhfork::fork::Residuals::of(&world.state(0)).max_knife();
                // Measured 3.8e-3 (paper) to 1.29e-2; bound a third of the least, 1e-3.
                assert!(
                    off > 1e-3,
                    "{file}: the motor's end-of-step residual {off:e}"
                );
            }
        }
    }
}

#[test]
fn the_f32_flavour_solves_to_single_precision() {
    let s = comparison("paper.toml");
    let mut world = f32::fork::RapierForks::new(&s, Some(Scheme::Projection), 1.0 / 60.0, 1);
    for _ in 0..200 {
        world.step().unwrap();
    }
    let r = world.solve_residual();
    // Measured 3.0e-9; bound 1e-8.
    assert!(r <= 1e-8, "{r:e}");
}

#[test]
fn chetayev_loses_rank_where_v1_vanishes_and_says_so() {
    let s = comparison("line.toml");
    assert_eq!(s.fork().initial.u, 0.0, "line.toml starts with v1 = 0");
    for name in ["rapier-chetayev-f64", "rapier-chetayev-f32"] {
        let m = nhfork::methods::MethodName::find(name).unwrap();
        let run = run_method(&s, m);
        let stop = run.stop.expect("Chetayev's rows are dependent at v1 = 0");
        assert!(
            matches!(stop.reason, StopReason::LostRank { .. }),
            "{name}: {stop}"
        );
        assert_eq!(stop.t, 0.0);
        assert!(stop.to_string().contains("lost constraint rank"), "{stop}");
        assert!(run.samples.iter().all(|smp| smp.state.is_finite()));
    }
    // The knife-edge formulation has no such trouble on the same scene.
    let m = nhfork::methods::MethodName::find("rapier-projection-f64").unwrap();
    assert!(run_method(&s, m).stop.is_none());
}

#[test]
fn the_forks_bodies_carry_no_colliders() {
    let s = comparison("paper.toml");
    for scheme in [
        Scheme::Projection,
        Scheme::Motor,
        Scheme::Chetayev,
        Scheme::Geometric,
    ] {
        let world = f64::fork::RapierForks::new(&s, Some(scheme), s.dt, 3);
        assert_eq!(world.colliders().len(), 0);
        assert!(world.bodies().iter().all(|(_, b)| b.colliders().is_empty()));
        let dynamic = world
            .bodies()
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .count();
        assert_eq!(dynamic, 6, "{scheme:?}: two point masses per fork");
    }
}

#[test]
fn forks_in_one_world_move_independently_and_alike() {
    let s = comparison("paper.toml");
    for scheme in [Scheme::Projection, Scheme::Motor, Scheme::Geometric] {
        let mut world = f64::fork::RapierForks::new(&s, Some(scheme), 1.0 / 60.0, 4);
        for _ in 0..120 {
            world.step().unwrap();
        }
        let first = world.state(0);
        for k in 1..world.count() {
            let other = world.state(k);
            let shift = other.r1 - first.r1;
            // Forks that share rows or impulses part by far more than the round-off of their
            // different positions: measured 1.12e-13 (position), 3.3e-14 (velocity); bounds 4e-13
            // and 1.2e-13.
            assert!(
                (other.r2 - first.r2 - shift).norm() < 4e-13,
                "{scheme:?} fork {k}"
            );
            assert!(
                (other.v1 - first.v1).norm() < 1.2e-13 && (other.v2 - first.v2).norm() < 1.2e-13,
                "{scheme:?} fork {k}"
            );
        }
    }
}

#[test]
fn a_bare_world_ignores_the_knife_edges() {
    let s = comparison("paper.toml");
    let mut world = f64::fork::RapierForks::new(&s, None, 1.0 / 60.0, 1);
    for _ in 0..60 {
        world.step().unwrap();
    }
    let st = world.state(0);
    // Free particles: straight lines at the initial velocities.
    let s0 = s.fork().initial_state();
    // Measured 3.6e-15; bound 1.1e-14.
    assert!((st.r1 - (s0.r1 + s0.v1 * 1.0)).norm() < 1.1e-14);
    assert_eq!(world.joints().iter().count(), 0);
}

#[test]
fn chetayev_rank_test_does_not_depend_on_the_speed_scale() {
    // near-rest.toml: the paper's data with speeds of 1e-8. The orthogonality row [v2ᵀ, v1ᵀ]
    // is then 1e-8 long beside the knife edge's unit row; the rows are still independent.
    let s = comparison("near-rest.toml");
    assert!(s.fork().initial.xi_dot.abs() < 1e-6);
    let m = nhfork::methods::MethodName::find("rapier-chetayev-f64").unwrap();
    let run = run_method(&s, m);
    assert!(run.stop.is_none(), "{:?}", run.stop);
}

/// Runs each of `methods` on the paper's fork with masses `mass` on a spring of `stiffness`
/// (rest length 0, stretched 1 m), for 0.1 s at dt = 0.01, and checks that each stops as
/// diverged on finite samples; whether rapier quarantined a body, per method. A file may hold no
/// number beyond 1e50, so the stiffness is set after loading.
fn overflowing_spring_quarantines(methods: &[&str], mass: f64, stiffness: f64) -> Vec<bool> {
    let mut s = crate::common::scenario(&crate::common::text(
        [1.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        &format!(
            "duration = 0.1\ndt = 0.01\nsample_every = 0.01\nmethods = [{m:?}]\nreference = {m:?}\n[bodies]\nm1 = {mass:?}\nm2 = {mass:?}",
            m = methods[0]
        ),
        "[forces]\nspring = { stiffness = 1.0, rest_length = 0.0 }",
    ));
    s.fork_mut().forces.spring.as_mut().unwrap().stiffness = stiffness;
    let stop_of = |name: &&str| {
        let run = run_method(&s, nhfork::methods::MethodName::find(name).unwrap());
        let stop = run.stop.expect("the overflow stops the method");
        assert!(
            matches!(stop.reason, StopReason::Diverged { .. }),
            "{name}: {stop}"
        );
        assert!(run.samples.iter().all(|smp| smp.state.is_finite()));
        stop.to_string().contains("quarantined")
    };
    methods.iter().map(stop_of).collect()
}

#[test]
fn a_body_rapier_quarantines_is_reported_as_diverged() {
    // Masses of 1e-300 on a spring of 1e308: the first step's velocities overflow inside
    // rapier, which rolls the bodies back, zeroes their velocities and disables them. That
    // state is finite, so only the quarantine report can tell; the method must stop on it.
    let methods = ["rapier-projection-f64", "rapier-motor-f64"];
    let quarantined = overflowing_spring_quarantines(&methods, 1e-300, 1e308);
    assert_eq!(quarantined, [true, true], "{methods:?}");
}

#[test]
fn a_spring_force_beyond_f32_stops_the_f32_methods_before_rapier_quarantines_a_body() {
    // Masses of 1 on a spring of 1e40 N/m: its force is finite in f64 and an infinity in f32,
    // which rapier would take as a user force and quarantine the body for. It is refused first.
    let methods = [
        "rapier-projection-f32",
        "rapier-chetayev-f32",
        "rapier-motor-f32",
    ];
    let quarantined = overflowing_spring_quarantines(&methods, 1.0, 1e40);
    assert_eq!(quarantined, [false, false, false], "{methods:?}");
}

#[test]
fn a_scene_with_walls_gives_the_masses_disks_and_the_walls_half_spaces() {
    // wall.toml: one floor, disks of radius 0.1. Two forks: four balls (no density: the masses
    // stay the model's) and one fixed body with a half-space.
    let s = comparison("wall.toml");
    let world = f64::fork::RapierForks::new(&s, Some(Scheme::Motor), s.dt, 2);
    let colliders = world.colliders();
    assert_eq!(colliders.len(), 5);
    let balls: Vec<_> = colliders
        .iter()
        .filter_map(|(_, c)| c.shape().as_ball())
        .collect();
    assert_eq!(balls.len(), 4);
    assert!(balls.iter().all(|b| (b.radius - 0.1).abs() < 1e-15));
    let walls = colliders
        .iter()
        .filter(|(_, c)| c.shape().as_halfspace().is_some())
        .count();
    assert_eq!(walls, 1);
    assert!(
        colliders
            .iter()
            .all(|(_, c)| c.friction() == 0.0 && c.restitution() == 1.0)
    );
    for (_, b) in world.bodies().iter().filter(|(_, b)| b.is_dynamic()) {
        assert!((b.mass() - 1.0).abs() < 1e-15, "{}", b.mass());
    }
}
