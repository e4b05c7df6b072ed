//! Accuracy of the rapier methods against the reference: orders, the geometric goal, energy,
//! f32 against f64.

use nhfork::methods::MethodName;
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
    let (m, r) = (
        MethodName::find(method).unwrap(),
        nhfork::methods::reference_of(&s),
    );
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
    // Measured ratios per halving from dt = 1/120: 1.94 (projection, spring) to 1.99.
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
fn geometric_is_mclachlan_perlmutter_to_round_off() {
    // Two implementations of (4.18) that share no code: the plugin's (Newton on the rows at
    // q½, rapier's drift) and the reference side's (nalgebra, its own drift). Their
    // trajectories agree to the Newton tolerances, so the engine's error is (4.18)'s. A wrong
    // row, force, rotation or order of stages would part them by the step's own error
    // (1e-8 and more: rapier's linearised rotation alone, left uncorrected, gives 4e-8 on the
    // sleigh). Measured: worst 1.60e-12 (gravity.toml at 1/60); bound 3x, 5e-12.
    let geometric = MethodName::find("rapier-geometric-f64").unwrap();
    let mp = MethodName::find("mclachlan-perlmutter").unwrap();
    for file in SCENES {
        for dt in [DT, DT / 2.0] {
            let s = at_dt(&comparison(file), dt);
            let (ours, theirs) = (run_method(&s, geometric), run_method(&s, mp));
            let apart = Metrics::of(&s, &ours, &theirs).max_position_error.unwrap();
            assert!(apart <= 5e-12, "{file} at dt = {dt}: {apart:e} apart");
        }
    }
}

#[test]
fn geometric_meets_its_goal_on_the_paper_scene_at_dt_1_60() {
    let geometric = error("paper.toml", "rapier-geometric-f64", DT);
    let motor = error("paper.toml", "rapier-motor-f64", DT);
    // The goal itself, not a tolerance: measured 9.55e-5. Motor / geometric measured 699.
    assert!(geometric <= 1e-4, "{geometric:e}");
    assert!(
        motor / geometric >= 100.0,
        "motor {motor:e} / geometric {geometric:e}"
    );
}

#[test]
fn geometric_keeps_the_forks_energy_without_forces_though_it_imposes_nothing() {
    // (4.18) imposes no energy: on the sleigh it drifts by 4e-6 in 10 s (tests/plugin). On
    // the force-free fork it keeps it to round-off, as the exact flow does (each mass keeps
    // its speed). Measured at dt = 1/60: 1.72e-13 (paper), 1.33e-15 (circle), 7.11e-15
    // (line); bound 3x the worst, 6e-13.
    for file in ["paper.toml", "circle.toml", "line.toml"] {
        let drift = measure(file, "rapier-geometric-f64", DT).max_energy_drift;
        assert!(drift <= 6e-13, "{file}: {drift:e}");
    }
    // Projection loses speed by the cosine of each step's turn: far from round-off, so a drift
    // measure blind to it fails. Measured 1.35e-2; bound a third of it, 4e-3.
    let lost = measure("paper.toml", "rapier-projection-f64", DT).max_energy_drift;
    assert!(lost > 4e-3, "{lost:e}");
}

#[test]
fn geometric_keeps_each_speed_without_forces_though_it_imposes_neither() {
    // ξ̇ and ξφ̇ are the two masses' speeds, first integrals of the force-free fork that the
    // step does not impose. Measured at dt = 1/60: 8.6e-14 (paper), 6.7e-16 (circle); bound
    // 3x the worst, 3e-13.
    for file in ["paper.toml", "circle.toml"] {
        let m = measure(file, "rapier-geometric-f64", DT);
        let d = m.drifts.expect("the fork has first integrals");
        let drift = d.xi_dot.max(d.xi_phi_dot);
        assert!(drift <= 3e-13, "{file}: {drift:e}");
    }
}

#[test]
fn geometric_energy_error_with_forces_is_second_order_and_small() {
    // The energy error is the scheme's own. Measured at dt = 1/60: 1.86e-4 (gravity),
    // 2.04e-4 (spring), both with ratio 4.00 per halving; bounds 3x, rounded up.
    for (file, bound) in [("gravity.toml", 6e-4), ("spring.toml", 7e-4)] {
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
    // Relative difference of the position errors at dt = 1/60 on paper.toml, measured: motor
    // 1.36e-4, projection 1.34e-4 (first order: the step's error is 6.7e-2), geometric
    // 5.9e-2 (its error is 9.5e-5, and f32's round-off over 300 steps is 5.6e-6 of it).
    // Bounds 3x, rounded up.
    for (scheme, bound) in [("motor", 5e-4), ("projection", 5e-4), ("geometric", 0.18)] {
        let (e64, e32) = (
            error("paper.toml", &format!("rapier-{scheme}-f64"), DT),
            error("paper.toml", &format!("rapier-{scheme}-f32"), DT),
        );
        assert!(
            (e32 - e64).abs() <= bound * e64,
            "{scheme}: f32 {e32:e} against f64 {e64:e}"
        );
        // The f32 projection and geometric steps end on the constraint (measured 3.8e-8 and
        // 2.0e-8; bound 1.2e-7); the motor leaves |v| Δφ off it (measured 1.42e-2; bound 5e-2).
        let c32 =
            measure("paper.toml", &format!("rapier-{scheme}-f32"), DT).max_constraint_violation;
        let c_bound = if scheme == "motor" { 5e-2 } else { 1.2e-7 };
        assert!(c32 <= c_bound, "{scheme}: f32 constraint violation {c32:e}");
    }
}

#[test]
fn f32_error_floors_at_single_precision_where_dt_does_not_dominate() {
    // On the line the motion is exact for every step, so what is left is the precision.
    // Measured: f64 8.4e-14 (bound 3e-13), f32 2.33e-5 (bounds a third and 3x of it, rounded
    // outward): an f32 world that ran in f64, or a step error on the line, fails.
    let (e64, e32) = (
        error("line.toml", "rapier-projection-f64", DT),
        error("line.toml", "rapier-projection-f32", DT),
    );
    assert!(e64 < 3e-13, "{e64:e}");
    assert!(
        e32 > 7e-6 && e32 < 8e-5,
        "{e32:e}: the error of f32 over a few thousand steps"
    );
}
