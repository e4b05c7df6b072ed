//! Accuracy of the rapier methods against the reference: orders, the geometric goal, energy,
//! f32 against f64.

use nhfork::method::MethodName;
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;

use crate::common::comparison;

/// The scenario at step `dt`, sampled every 1/6 s over [0, 5].
fn at_dt(s: &Scenario, dt: f64) -> Scenario {
    let mut s = s.clone();
    s.dt = dt;
    s.sample_every = 1.0 / 6.0;
    s.duration = 5.0;
    s
}

/// Metrics of `method` in scene `file` at step `dt`.
fn measure(file: &str, method: &str, dt: f64) -> Metrics {
    let s = at_dt(&comparison(file), dt);
    let (m, r) = (MethodName::find(method).unwrap(), s.reference);
    let (run, reference) = (run_method(&s, m), run_method(&s, r));
    assert!(
        run.stop.is_none(),
        "{method} in {file} at dt = {dt}: {:?}",
        run.stop
    );
    Metrics::of(&s, &run, &reference)
}

fn error(file: &str, method: &str, dt: f64) -> f64 {
    measure(file, method, dt).max_position_error.unwrap()
}

const DT: f64 = 1.0 / 60.0;

#[test]
fn motor_and_projection_are_first_order() {
    for method in ["rapier-motor-f64", "rapier-projection-f64"] {
        for file in ["paper.toml", "gravity.toml", "spring.toml"] {
            let ratio = error(file, method, DT / 2.0) / error(file, method, DT / 4.0);
            assert!(
                (1.7..=2.4).contains(&ratio),
                "{method} {file}: ratio {ratio}"
            );
        }
    }
}

#[test]
fn geometric_is_second_order_in_every_scene() {
    for file in ["paper.toml", "circle.toml", "gravity.toml", "spring.toml"] {
        let ratio =
            error(file, "rapier-geometric-f64", DT) / error(file, "rapier-geometric-f64", DT / 2.0);
        assert!(ratio >= 3.5, "{file}: ratio {ratio}");
    }
}

#[test]
fn geometric_meets_its_goal_on_the_paper_scene_at_dt_1_60() {
    let geometric = error("paper.toml", "rapier-geometric-f64", DT);
    let motor = error("paper.toml", "rapier-motor-f64", DT);
    assert!(geometric <= 5e-4, "{geometric:e}");
    assert!(
        motor / geometric >= 100.0,
        "motor {motor:e} / geometric {geometric:e}"
    );
}

#[test]
fn geometric_conserves_energy_to_round_off_without_forces() {
    for file in ["paper.toml", "circle.toml", "line.toml"] {
        let drift = measure(file, "rapier-geometric-f64", DT).max_energy_drift;
        assert!(drift <= 1e-12, "{file}: {drift:e}");
    }
    // Projection loses speed by the cosine of each step's turn: far from round-off.
    let lost = measure("paper.toml", "rapier-projection-f64", DT).max_energy_drift;
    assert!(lost > 1e-3, "{lost:e}");
}

#[test]
fn geometric_conserves_energy_to_round_off_with_gravity_and_the_spring() {
    for file in ["gravity.toml", "spring.toml"] {
        for dt in [DT, DT / 4.0] {
            let drift = measure(file, "rapier-geometric-f64", dt).max_energy_drift;
            assert!(drift <= 1e-12, "{file} at dt = {dt}: {drift:e}");
        }
        // In single precision, to single precision.
        let drift = measure(file, "rapier-geometric-f32", DT).max_energy_drift;
        assert!(drift <= 1e-4, "{file} f32: {drift:e}");
    }
}

#[test]
fn f32_agrees_with_f64_where_dt_dominates_the_error() {
    for scheme in ["motor", "projection", "geometric"] {
        let (e64, e32) = (
            error("paper.toml", &format!("rapier-{scheme}-f64"), DT),
            error("paper.toml", &format!("rapier-{scheme}-f32"), DT),
        );
        assert!(
            (e32 - e64).abs() <= 0.05 * e64,
            "{scheme}: f32 {e32:e} against f64 {e64:e}"
        );
        let c32 =
            measure("paper.toml", &format!("rapier-{scheme}-f32"), DT).max_constraint_violation;
        assert!(
            c32 <= 1e-6 || scheme == "motor",
            "{scheme}: f32 constraint violation {c32:e}"
        );
    }
}

#[test]
fn f32_error_floors_at_single_precision_where_dt_does_not_dominate() {
    // On the line the motion is exact for every step, so what is left is the precision.
    let (e64, e32) = (
        error("line.toml", "rapier-projection-f64", DT),
        error("line.toml", "rapier-projection-f32", DT),
    );
    assert!(e64 < 1e-10, "{e64:e}");
    assert!(
        e32 > 1e-6 && e32 < 1e-2,
        "{e32:e}: the error of f32 over a few thousand steps"
    );
}
