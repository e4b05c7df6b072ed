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

/// The fork's and the sleigh's scenes of the general step's order and accuracy goals.
const SCENES: [&str; 7] = [
    "paper.toml",
    "circle.toml",
    "gravity.toml",
    "spring.toml",
    "sleigh.toml",
    "sleigh-incline.toml",
    "sleigh-offset.toml",
];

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
    for file in SCENES {
        let ratio =
            error(file, "rapier-geometric-f64", DT) / error(file, "rapier-geometric-f64", DT / 2.0);
        assert!(ratio >= 3.5, "{file}: ratio {ratio}");
    }
}

#[test]
fn geometric_is_at_least_as_accurate_as_mclachlan_perlmutter_at_equal_dt() {
    // Measured at dt = 1/60 (geometric / (4.18)): paper 7.78e-5 / 9.55e-5, circle
    // 5.79e-5 / 1.16e-4, gravity 7.26e-5 / 9.80e-5, spring 4.59e-4 / 5.18e-4; the sleighs in
    // the README's table.
    for file in SCENES {
        for dt in [DT, DT / 2.0] {
            let ours = error(file, "rapier-geometric-f64", dt);
            let theirs = error(file, "mclachlan-perlmutter", dt);
            assert!(ours <= theirs, "{file} at dt = {dt}: {ours:e} > {theirs:e}");
        }
    }
}

#[test]
fn geometric_meets_its_goal_on_the_paper_scene_at_dt_1_60() {
    let geometric = error("paper.toml", "rapier-geometric-f64", DT);
    let motor = error("paper.toml", "rapier-motor-f64", DT);
    assert!(geometric <= 1e-4, "{geometric:e}");
    assert!(
        motor / geometric >= 100.0,
        "motor {motor:e} / geometric {geometric:e}"
    );
}

#[test]
fn geometric_keeps_the_kinetic_energy_without_forces_by_construction() {
    // Imposed, not evidence: the geometric step's turns keep the kinetic energy, and without
    // forces nothing else changes it. Its accuracy is judged by the position error above and
    // the invariants below, which it does not impose.
    for file in ["paper.toml", "circle.toml", "line.toml"] {
        let drift = measure(file, "rapier-geometric-f64", DT).max_energy_drift;
        assert!(drift <= 1e-12, "{file}: {drift:e}");
    }
    // Projection loses speed by the cosine of each step's turn: far from round-off.
    let lost = measure("paper.toml", "rapier-projection-f64", DT).max_energy_drift;
    assert!(lost > 1e-3, "{lost:e}");
}

#[test]
fn geometric_keeps_each_speed_without_forces_though_it_imposes_only_their_sum() {
    // ξ̇ and ξφ̇ are the two masses' speeds; the step keeps only the total kinetic energy.
    // Each is kept because both blades turn with the rod by the same angle, so the mid-step
    // and end turns scale both speeds alike. Measured at dt = 1/60: 2.4e-15 (paper), 2.9e-14
    // (circle); bound 1e-12.
    for file in ["paper.toml", "circle.toml"] {
        let m = measure(file, "rapier-geometric-f64", DT);
        let d = m.drifts.expect("the fork has first integrals");
        let drift = d.xi_dot.max(d.xi_phi_dot);
        assert!(drift <= 1e-12, "{file}: {drift:e}");
    }
}

#[test]
fn geometric_energy_error_with_forces_is_second_order_and_small() {
    // With forces nothing is imposed: the energy error is the scheme's own. Measured at
    // dt = 1/60: 1.99e-5 (gravity), 1.75e-4 (spring); bounds 3x, rounded up.
    for (file, bound) in [("gravity.toml", 6e-5), ("spring.toml", 6e-4)] {
        let coarse = measure(file, "rapier-geometric-f64", DT).max_energy_drift;
        let fine = measure(file, "rapier-geometric-f64", DT / 2.0).max_energy_drift;
        assert!(coarse <= bound, "{file}: {coarse:e}");
        assert!(coarse / fine >= 3.5, "{file}: ratio {}", coarse / fine);
        // In single precision, alike while dt dominates.
        let f32 = measure(file, "rapier-geometric-f32", DT).max_energy_drift;
        assert!(
            (f32 - coarse).abs() <= 0.2 * coarse,
            "{file} f32: {f32:e} against {coarse:e}"
        );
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
