//! Drives and steering in rapier against the bodies' reference: a car driven through a
//! steering schedule by the geometric step, its position error and its order as dt halves.

use nalgebra::Vector2;
use nhfork::methods::MethodName;
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;

use crate::common::scenario;
use crate::reference::bodies_drive::Car;

/// The car steered left, right and straight again over 3 s (rows on whole seconds, so on the
/// steps' ends at every dt here) under a drive that rises from 0.5 N to 1 N by t = 2.
fn slalom(dt: f64) -> Scenario {
    scenario(
        &Car {
            methods: "methods = [\"chaplygin\", \"rapier-geometric-f64\"]",
            steer: "[[0.0, 0.0], [1.0, 0.3], [2.0, -0.3], [3.0, 0.0]]",
            delta0: 0.0,
            drive: "[[0.0, 0.5, 0.0, 0.0], [2.0, 1.0, 0.0, 0.0]]",
            speed: 1.0,
            duration: 4.0,
            dt,
            rest: "",
        }
        .text(),
    )
}

/// The metrics of `method` on `s` against the reference.
fn metrics(s: &Scenario, method: &str) -> Metrics {
    let m = MethodName::find(method).unwrap();
    let r = nhfork::methods::reference_of(s);
    let (run, reference) = (run_method(s, m), run_method(s, r));
    assert!(run.stop.is_none(), "{method} dt {}: {:?}", s.dt, run.stop);
    Metrics::of(s, &run, &reference)
}

#[test]
fn the_geometric_step_drives_and_steers_the_car_at_second_order() {
    let all: Vec<Metrics> = (0..4)
        .map(|k| {
            metrics(
                &slalom(1.0 / (60.0 * f64::powi(2.0, k))),
                "rapier-geometric-f64",
            )
        })
        .collect();
    let e: Vec<f64> = all.iter().map(|m| m.max_position_error.unwrap()).collect();
    let ratios: Vec<f64> = e.windows(2).map(|w| w[0] / w[1]).collect();
    // Measured: e = 5.61e-5, 1.40e-5, 3.50e-6, 8.75e-7 m; ratios 4.0025, 4.0013, 4.0006.
    assert!(
        ratios.iter().all(|r| (r - 4.0).abs() < 0.01),
        "{e:?} {ratios:?}"
    );
    assert!(e[0] < 1.7e-4, "{e:?}");
    // The blades hold to round-off at the steps' ends (measured 5.6e-16 m/s at every dt).
    assert!(all.iter().all(|m| m.max_constraint_violation < 1e-14));
}

#[test]
fn the_geometric_step_holds_the_steering_angle_and_rate_at_each_steps_end() {
    let s = slalom(1.0 / 60.0);
    let run = run_method(&s, MethodName::find("rapier-geometric-f64").unwrap());
    let steering = &s.bodies().scene.steerings()[0];
    let (mut angle, mut rate) = (0.0f64, 0.0f64);
    for sample in &run.samples {
        let st = sample.bodies_state().unwrap();
        let wanted = steering.at(sample.t);
        let [c, w] = [st.bodies[0], st.bodies[1]];
        angle = angle.max((w.angle - c.angle - wanted.angle).abs());
        rate = rate.max((w.omega - c.omega - wanted.rate).abs());
    }
    // The plugin imposes the motor's target at the step's end, so this checks the engine's
    // wiring (δ(t₁) and δ̇(t₁) of the right step, into the right joint), not the solve: a
    // target a step late would miss by δ̇ dt ~ 1e-2. Measured 5.0e-16 rad and 1.1e-16 rad/s.
    assert!(angle < 1e-14 && rate < 1e-14, "{angle:e} {rate:e}");
    assert_eq!(run.samples.len(), 41);
}

/// A body (m = 2) from rest pushed at 0.8 N along its x axis for 2 s at dt = 1/60, on a blade
/// along x when `blade`, else free (no joint: the drive goes through rapier's user force).
fn pushed(blade: bool) -> Scenario {
    let edge = if blade {
        "[[knife_edge]]\nbody = \"puck\"\npoint = [0.0, 0.0]\nblade = [1.0, 0.0]\n\n"
    } else {
        ""
    };
    scenario(&format!(
        "system = \"bodies\"\nduration = 2.0\ndt = 0.016666666666666666\nsample_every = 0.5\n\
         methods = [\"chaplygin\", \"rapier-geometric-f64\"]\n\n\
         [[body]]\nname = \"puck\"\nmass = 2.0\ninertia = 0.3\nposition = [0.0, 0.0]\n\
         angle = 0.0\nvelocity = [0.0, 0.0]\nomega = 0.0\n\n{edge}\
         [[drive]]\nbody = \"puck\"\nschedule = [[0.0, 0.8, 0.0, 0.0]]\n"
    ))
}

#[test]
fn a_drive_speeds_a_body_up_at_f_over_m_in_the_field_and_through_rapier() {
    for blade in [true, false] {
        let s = pushed(blade);
        let run = run_method(&s, MethodName::find("rapier-geometric-f64").unwrap());
        let end = run.samples.last().unwrap();
        let b = end.bodies_state().unwrap().bodies[0];
        // v = F t / m = 0.8 at t = 2: a constant force, which either integrates exactly
        // (measured 1.9e-15 in the field, 4.9e-15 through rapier: round-off over 120 steps).
        assert!((end.t - 2.0).abs() < 1e-12, "{}", end.t);
        assert!(
            (b.velocity - Vector2::new(0.8, 0.0)).norm() < 1e-14,
            "{b:?}"
        );
        // x = a t²/2 (a = F/m = 0.4): the field's step integrates it exactly (measured
        // 1.1e-16); rapier's symplectic Euler, over its 4 substeps of h = dt/4, leads by
        // a h t / 2 = 1/600 (measured within 6e-16 of it).
        let lead = if blade {
            0.0
        } else {
            0.4 * (1.0 / 240.0) * 2.0 / 2.0
        };
        let x = 0.5 * 0.4 * 4.0 + lead;
        assert!((b.position.x - x).abs() < 1e-14, "blade {blade}: {b:?}");
    }
}
