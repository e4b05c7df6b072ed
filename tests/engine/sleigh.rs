//! The sleigh as one rapier body with a knife edge: the plugin's general step on a body with
//! its rotation and inertia, against the sleigh's DOP853 reference.

use nalgebra::Vector2;
use nhfork::engine::{RapierSettings, Scheme};
use nhfork::engine::{f32, f64};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::sleigh::SleighReference;
use nhfork::sleigh::{SleighForces, SleighInitial, SleighParams, SleighState};

/// A sleigh scene: the schema's data, with gravity and the blade point as given.
pub struct Scene {
    pub params: SleighParams,
    pub forces: SleighForces,
    pub start: SleighState,
    pub duration: f64,
}

pub fn scene(
    blade_point: [::core::primitive::f64; 2],
    gravity: [::core::primitive::f64; 2],
) -> Scene {
    let params = SleighParams::new(1.0, 0.2, Vector2::from(blade_point), Vector2::new(1.0, 0.0))
        .expect("valid sleigh");
    let initial = SleighInitial {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
        speed: 1.0,
        omega: 0.5,
    };
    Scene {
        start: initial.to_state(&params),
        params,
        forces: SleighForces {
            gravity: Vector2::from(gravity),
        },
        duration: 8.0,
    }
}

/// The three sleigh scenes: standard, on an incline, blade point off the blade's line.
pub fn scenes() -> [(&'static str, Scene); 3] {
    [
        ("sleigh", scene([-0.5, 0.0], [0.0, 0.0])),
        ("incline", scene([-0.5, 0.0], [0.0, -1.0])),
        ("offset", scene([-0.5, 0.2], [0.0, 0.0])),
    ]
}

/// Max over samples every 1/30 s of the distance between the engine's and the reference's
/// centre of mass and blade point.
fn error_with(
    sc: &Scene,
    dt: ::core::primitive::f64,
    mut step: impl FnMut() -> SleighState,
) -> ::core::primitive::f64 {
    let mut reference = SleighReference::new(sc.params, sc.forces, sc.start, REFERENCE_TOLERANCE);
    let per_sample = (1.0 / 30.0 / dt).round() as usize;
    let samples = (sc.duration * 30.0).round() as usize;
    let mut worst: ::core::primitive::f64 = 0.0;
    for k in 1..=samples {
        let mut s = sc.start;
        for _ in 0..per_sample {
            s = step();
        }
        let r = reference
            .advance_to(k as ::core::primitive::f64 / 30.0)
            .expect("reference");
        let d = (s.position() - r.position())
            .norm()
            .max((s.blade_point(&sc.params) - r.blade_point(&sc.params)).norm());
        worst = worst.max(d);
    }
    worst
}

/// The error of the sleigh in one flavour's rapier world (`f64` or `f32`).
macro_rules! error_in {
    ($name:ident, $flavour:ident) => {
        pub fn $name(
            sc: &Scene,
            scheme: Scheme,
            dt: ::core::primitive::f64,
        ) -> ::core::primitive::f64 {
            let mut w = $flavour::sleigh::RapierSleigh::new(
                &sc.params,
                &sc.start,
                &sc.forces,
                scheme,
                dt,
                &RapierSettings::default(),
            );
            error_with(sc, dt, || {
                w.step().expect("the sleigh steps");
                w.state()
            })
        }
    };
}

error_in!(error64, f64);
error_in!(error32, f32);

const DT: ::core::primitive::f64 = 1.0 / 60.0;

/// The largest residual right after each solve over 480 steps of 1/60 (8 s).
fn worst_solve_residual(sc: &Scene, scheme: Scheme) -> ::core::primitive::f64 {
    let mut w = f64::sleigh::RapierSleigh::new(
        &sc.params,
        &sc.start,
        &sc.forces,
        scheme,
        DT,
        &RapierSettings::default(),
    );
    let mut worst: ::core::primitive::f64 = 0.0;
    for _ in 0..480 {
        w.step().unwrap();
        worst = worst.max(w.solve_residual());
    }
    worst
}

#[test]
fn the_geometric_step_is_second_order_on_every_sleigh() {
    for (name, sc) in scenes() {
        let (coarse, fine) = (
            error64(&sc, Scheme::Geometric, DT),
            error64(&sc, Scheme::Geometric, DT / 2.0),
        );
        assert!(coarse / fine >= 3.5, "{name}: {coarse:e} / {fine:e}");
    }
}

#[test]
fn projection_and_motor_are_first_order_on_the_sleigh() {
    let sc = scene([-0.5, 0.0], [0.0, 0.0]);
    for scheme in [Scheme::Projection, Scheme::Motor] {
        let ratio = error64(&sc, scheme, DT / 2.0) / error64(&sc, scheme, DT / 4.0);
        assert!((1.7..=2.4).contains(&ratio), "{scheme:?}: {ratio}");
    }
}

#[test]
fn f32_agrees_with_f64_on_the_sleigh_where_dt_dominates() {
    // At dt = 1/30, f32 against f64: 1.14e-4 / 1.26e-4 (sleigh), 9.78e-4 / 9.69e-4 (incline),
    // 1.386e-4 / 1.385e-4 (offset). At dt = 1/60 f32's round-off (9e-5 over 8 s on the offset
    // sleigh) already exceeds the step's error. Bounds: 3x the worst difference (1.15e-5) and
    // 3x the worst f32 error, rounded up.
    for (name, sc) in scenes() {
        let dt = 1.0 / 30.0;
        let (e64, e32) = (
            error64(&sc, Scheme::Geometric, dt),
            error32(&sc, Scheme::Geometric, dt),
        );
        assert!(
            (e32 - e64).abs() <= 3.5e-5,
            "{name}: f32 {e32:e} against f64 {e64:e}"
        );
        assert!(e32 <= 3e-3, "{name}: f32 {e32:e}");
    }
}

#[test]
fn the_blade_point_does_not_slip_right_after_each_solve() {
    for (name, sc) in scenes() {
        for scheme in [Scheme::Projection, Scheme::Geometric] {
            let worst = worst_solve_residual(&sc, scheme);
            // Measured at most 2.8e-16 (incline, geometric); bound the round-off floor, 1e-14.
            assert!(worst <= 1e-14, "{name} {scheme:?}: {worst:e}");
        }
    }
}

#[test]
fn the_sleighs_body_has_its_mass_and_inertia_and_no_collider() {
    let sc = scene([-0.5, 0.2], [0.0, -1.0]);
    let w = f64::sleigh::RapierSleigh::new(
        &sc.params,
        &sc.start,
        &sc.forces,
        Scheme::Geometric,
        DT,
        &RapierSettings::default(),
    );
    assert_eq!(w.colliders().len(), 0);
    let (_, body) = w.bodies().iter().next().unwrap();
    assert!((body.mass() - 1.0).abs() < 1e-15);
    // Fails if the body's mass or inertia is taken from a collider or the default. Measured 0.
    assert!((body.mass_properties().effective_world_inv_inertia - 1.0 / 0.2).abs() < 1e-15);
}

#[test]
fn the_motor_solves_for_the_blade_point_within_rapiers_substeps() {
    // Rapier solves the motor once per substep, at the blade point as the substep moves it;
    // the residual at the step's end, along the axis set at its start, is small but not
    // round-off, and grows with the blade point's distance from the centre. Measured over 480
    // steps at dt = 1/60: 3.8e-6 (sleigh), 9.8e-6 (incline), 2.04e-4 (offset); bounds 3x,
    // rounded up.
    for ((name, sc), bound) in scenes().into_iter().zip([2e-5, 3e-5, 7e-4]) {
        let worst = worst_solve_residual(&sc, Scheme::Motor);
        assert!(worst <= bound, "{name}: {worst:e}");
    }
}
