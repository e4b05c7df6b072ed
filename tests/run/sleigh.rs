//! The sleigh's metrics, measured on samples made by hand so that each figure is known: the
//! position error over the centre of mass and the blade point, the blade's residual, the
//! energy with gravity, the reaction against the formula, and no first integrals.

use std::time::Duration;

use nalgebra::Vector2;
use nhfork::method::{Method, Sample, Stop};
use nhfork::methods::{MethodInfo, MethodName};
use nhfork::run::{MethodRun, Metrics, run_method, run_scenario};
use nhfork::sleigh::{SleighState, perp, reaction, residual, rotate};

use crate::common::{scenario, sleigh_text};

/// A run of `method` made of the given samples.
fn made(method: &'static MethodInfo, samples: Vec<Sample>) -> MethodRun {
    MethodRun {
        method,
        samples,
        stop: None,
        steps: 0,
        wall: Duration::ZERO,
        impacts: Vec::new(),
    }
}

/// The schema's sleigh with gravity (0, −1) over 0.01 s, one sample interval.
fn incline() -> nhfork::scenario::Scenario {
    let t = sleigh_text(
        "methods = [\"chaplygin\"]",
        "\n[forces]\ngravity = [0.0, -1.0]\n",
    )
    .replace("duration = 1.0", "duration = 0.01");
    scenario(&t)
}

#[test]
fn position_error_is_the_larger_of_the_centre_and_the_blade_points() {
    let s = incline();
    let scene = *s.sleigh();
    let start = scene.initial_state();
    let chaplygin = MethodName::find("chaplygin").unwrap();
    let reference = made(chaplygin, vec![Sample::sleigh(0.0, start, None)]);
    // Turned by δ about C: C has no error, the blade point |p| · 2 sin(δ/2).
    let delta = 0.1;
    let turned = SleighState {
        theta: start.theta + delta,
        ..start
    };
    let m = Metrics::of(
        &s,
        &made(chaplygin, vec![Sample::sleigh(0.0, turned, None)]),
        &reference,
    );
    let p = scene.params.blade_point.norm();
    let expected = p * 2.0 * (0.5 * delta).sin();
    assert!(
        (m.max_position_error.unwrap() - expected).abs() < 1e-15,
        "{m:?}"
    );
    // Shifted by d: both points are d off.
    let shifted = SleighState {
        x: start.x + 0.25,
        ..start
    };
    let m = Metrics::of(
        &s,
        &made(chaplygin, vec![Sample::sleigh(0.0, shifted, None)]),
        &reference,
    );
    assert!((m.max_position_error.unwrap() - 0.25).abs() < 1e-15);
}

#[test]
fn constraint_violation_is_the_blade_points_velocity_across_the_blade_and_energy_has_gravity() {
    let s = incline();
    let scene = *s.sleigh();
    let start = scene.initial_state();
    let chaplygin = MethodName::find("chaplygin").unwrap();
    // Off the constraint by w across the blade, and 0.5 lower on the incline.
    let w = 0.03;
    let n = rotate(start.theta, perp(scene.params.blade));
    let off = SleighState {
        vx: start.vx + w * n.x,
        vy: start.vy + w * n.y,
        y: start.y - 0.5,
        ..start
    };
    let run = made(chaplygin, vec![Sample::sleigh(0.0, off, None)]);
    let m = Metrics::of(&s, &run, &run);
    assert!(
        (m.max_constraint_violation - w).abs() < 1e-15,
        "{}",
        m.max_constraint_violation
    );
    assert_eq!(
        m.series[0].residuals.sleigh(),
        Some(residual(&scene.params, &off))
    );
    assert!(m.series[0].residuals.fork().is_none());
    // E = T − m g · r_C, which is T + m y for g = (0, −1); E0 at the file's initial state.
    let kinetic = |st: &SleighState| {
        0.5 * (scene.params.mass * st.velocity().norm_squared()
            + scene.params.inertia * st.omega * st.omega)
    };
    let e0 = kinetic(&start) + scene.params.mass * start.y;
    let e = kinetic(&off) + scene.params.mass * off.y;
    assert!((m.max_energy_drift - (e - e0).abs() / e0.abs()).abs() < 1e-15);
    // The sleigh has no first integrals and no R1·R2.
    assert!(m.drifts.is_none() && m.series[0].integrals.is_none());
    assert!(m.max_reaction_orthogonality.is_none());
}

#[test]
fn the_reaction_error_is_against_the_formula_at_the_references_state() {
    let s = incline();
    let scene = *s.sleigh();
    let start = scene.initial_state();
    let chaplygin = MethodName::find("chaplygin").unwrap();
    let formula = reaction(&scene.params, &scene.forces, &start);
    let reference = made(chaplygin, vec![Sample::sleigh(0.0, start, Some(formula))]);
    let off = Vector2::new(0.01, -0.02);
    let run = made(
        chaplygin,
        vec![Sample::sleigh(0.0, start, Some(formula + off))],
    );
    let m = Metrics::of(&s, &run, &reference);
    assert!((m.max_reaction_error.unwrap() - off.norm()).abs() < 1e-15);
    // A run that reports no reaction has no reaction error.
    let bare = made(chaplygin, vec![Sample::sleigh(0.0, start, None)]);
    assert!(
        Metrics::of(&s, &bare, &reference)
            .max_reaction_error
            .is_none()
    );
}

#[test]
fn a_sleigh_run_passes_its_tolerances_and_a_tight_one_fails() {
    let base = sleigh_text("methods = [\"mclachlan-perlmutter\"]", "");
    let measured = run_scenario(&scenario(&base)).metrics()[0]
        .max_position_error
        .unwrap();
    // With a zero error both tolerances pass and the flip below shows nothing.
    assert!(measured > 0.0);
    for (factor, pass) in [(0.5, false), (2.0, true)] {
        let t = format!(
            "{base}\n[tolerances.mclachlan-perlmutter]\nmax_position_error = {:e}\n",
            measured * factor
        );
        let run = run_scenario(&scenario(&t));
        assert_eq!(run.reference.method.name, "closed-form");
        assert_eq!(run.metrics()[0].verdict.ok(), pass);
    }
}

/// A method that reports a fork sample whatever it runs.
struct Confused;

impl Method for Confused {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let fork = nhfork::fork::PaperCoords::from_array([0.0, 0.0, 1.0, 0.0, 1.0, 1.0]).to_state();
        Ok(Sample::fork(t, fork, None))
    }

    fn steps(&self) -> u64 {
        0
    }
}

static CONFUSED: MethodInfo = MethodInfo {
    name: "confused",
    summary: "reports the fork in a sleigh scenario",
    fixed_step: true,
    engine: None,
    fork: None,
    sleigh: Some(|_| Box::new(Confused)),
    bodies: None,
};

#[test]
#[should_panic(expected = "reported a sample of another system")]
fn a_sample_of_the_other_system_is_a_bug_that_stops_the_run() {
    run_method(&scenario(&sleigh_text("", "")), &CONFUSED);
}

#[test]
#[should_panic(expected = "does not run the sleigh")]
fn building_a_fork_only_method_on_a_sleigh_is_a_bug() {
    MethodName::find("vakonomic")
        .unwrap()
        .build(&scenario(&sleigh_text("", "")));
}
