//! Drives and steering in rapier against the bodies' reference: a car driven through a
//! steering schedule by the geometric step, its position error and its order as dt halves.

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
