//! Blades that skid, in rapier against the bodies' reference: the position error of the
//! geometric step and its order as dt halves, on a skate that holds then skids, one that
//! skids then holds, and a sleigh whose slip reverses; a skidding blade's slip is reported as
//! slip, not as violation.

use nhfork::methods::MethodName;
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;

use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;

use crate::common::scenario;
use crate::reference::bodies_skid::Skate;

/// The turning skate in gravity (blade at its centre): holds, then skids from t = π/6 (and
/// reverses its slip at t = 3.665, past the runs here).
fn turning() -> String {
    let phi = std::f64::consts::FRAC_PI_6;
    Skate {
        omega: 1.0,
        limit: 1.5,
        gravity: [phi.cos(), phi.sin()],
        ..Skate::default()
    }
    .text()
}

/// The skate launched sideways: skids, then holds from t = 3.24.
pub fn sideways() -> String {
    Skate {
        mass: 2.0,
        inertia: 0.3,
        velocity: [1.0, 0.81],
        limit: 0.5,
        duration: 5.0,
        ..Skate::default()
    }
    .text()
}

/// The sleigh (blade 0.5 behind its centre) launched sliding: skids, reverses its slip at
/// t = 0.546, holds from t = 2.698.
fn sleigh() -> String {
    Skate {
        point: [-0.5, 0.0],
        velocity: [1.0, 1.5],
        omega: 0.8,
        limit: 0.3,
        duration: 4.0,
        ..Skate::default()
    }
    .text()
}

/// `text` at step `dt`, sampled every 1/10 s, over [0, `until`].
fn at_dt(text: &str, dt: f64, until: f64) -> Scenario {
    let mut s = scenario(text);
    (s.dt, s.sample_every, s.duration) = (dt, 0.1, until);
    s
}

/// The metrics of `method` on `s` against the reference.
fn metrics(s: &Scenario, method: &str) -> Metrics {
    let (m, r) = (
        MethodName::find(method).unwrap(),
        nhfork::methods::reference_of(s),
    );
    let (run, reference) = (run_method(s, m), run_method(s, r));
    assert!(run.stop.is_none(), "{method} dt {}: {:?}", s.dt, run.stop);
    Metrics::of(s, &run, &reference)
}

/// The largest position error over [0, `until`] at dt = 1/60, 1/120, 1/240, 1/480.
fn errors(text: &str, method: &str, until: f64) -> [f64; 4] {
    std::array::from_fn(|k| {
        let s = at_dt(text, 1.0 / (60.0 * f64::powi(2.0, k as i32)), until);
        metrics(&s, method).max_position_error.unwrap()
    })
}

fn ratios(e: [f64; 4]) -> [f64; 3] {
    [e[0] / e[1], e[1] / e[2], e[2] / e[3]]
}

/// dt = 1/60, 1/120, 1/240, 1/480.
fn steps() -> [f64; 4] {
    std::array::from_fn(|k| 1.0 / (60.0 * f64::powi(2.0, k as i32)))
}

/// The time of the reference's first change of a blade's mode in `text`.
fn first_change(text: &str) -> f64 {
    let s = scenario(text);
    let b = s.bodies();
    let mut r = BodiesReference::new(b.scene.clone(), &b.start, REFERENCE_TOLERANCE);
    r.advance_to(s.duration).unwrap();
    r.blade_changes()[0].bracket[1]
}

/// Where `t` falls in its step of `h`: (t − t_n)/h, t_n the last step's start before it.
fn phase(t: f64, h: f64) -> f64 {
    let n = (t / h).floor();
    (t - n * h) / h
}

#[test]
fn the_geometric_step_is_second_order_while_the_blade_holds_and_as_it_starts_to_skid() {
    // Holding over [0, 0.5]. Measured 4.0002, 4.00004, 4.00002 (e(1/60) = 2.26e-5 m).
    let r = ratios(errors(&turning(), "rapier-geometric-f64", 0.5));
    assert!(r.iter().all(|x| (x - 4.0).abs() < 0.01), "{r:?}");
    // Through the onset at π/6, where the force is continuous (λ reaches F, then stays at F):
    // the step that holds past the onset errs by O(h²), whose constant depends on where the
    // onset falls in its step, so the ratios scatter about 4 (measured 12.1, 1.90, 4.19). Its
    // figure e/h² stays put: measured 0.285, 0.094, 0.198, 0.190 (a first-order error would
    // grow 8-fold over these dt); the bounds are 0.75 times the least and 1.4 the largest.
    let e = errors(&turning(), "rapier-geometric-f64", 2.0);
    let per_h2: Vec<f64> = e.iter().zip(steps()).map(|(e, h)| e / (h * h)).collect();
    assert!(per_h2.iter().all(|c| (0.07..0.4).contains(c)), "{per_h2:?}");
}

#[test]
fn a_skidding_skate_that_stops_costs_the_geometric_step_a_h2_s_1_minus_s_over_2() {
    // Skidding at a constant force F/m = a, the step integrates it exactly (measured 5.8e-14 m
    // over [0, 3.2]). The step in which the slip stops (at t* = 3.24, a fraction s into it)
    // holds the blade, ending at zero slip as the motion does, but with its position halfway:
    // h v₀/2 for the slip v₀ = a s h at its start, against the motion's v₀²/2a. The error
    // after is a h² s (1 − s)/2: second order, its constant set by the phase s.
    let (a, stop) = (0.5 / 2.0, 3.24);
    assert!(
        errors(&sideways(), "rapier-geometric-f64", 3.2)
            .iter()
            .all(|e| *e < 2e-13)
    );
    let e = errors(&sideways(), "rapier-geometric-f64", 5.0);
    for (e, h) in e.iter().zip(steps()) {
        let s = phase(stop, h);
        let predicted = 0.5 * a * h * h * s * (1.0 - s);
        // Measured: within 7.0e-14 m of it at every dt (s = 0.4, 0.8, 0.6, 0.2).
        assert!(
            (e - predicted).abs() < 2e-13,
            "dt {h}: {e:e} against {predicted:e}"
        );
    }
}

#[test]
fn a_slip_that_reverses_costs_the_geometric_step_a_first_order_error() {
    // Skidding, the step is second order (measured 4.0001, 3.99999, 3.9999 over [0, 0.5]).
    let r = ratios(errors(&sleigh(), "rapier-geometric-f64", 0.5));
    assert!(r.iter().all(|x| (x - 4.0).abs() < 0.01), "{r:?}");
    // The slip reaches 0 at t_r = 0.546, where the force that would hold the blade is past F,
    // and the blade skids the other way. The step containing t_r ends holding, its slip 0,
    // where the motion has slipped the other way since t_r; it skids from the next step on.
    // That costs a slip of order |ẇ| (1 − s) h, s the phase of t_r in its step: first order.
    // Measured e / ((1 − s) h) = 1.61, 1.55, 1.63, 1.64 m/s (e(1/60) = 7.2e-3 m, ratios 1.04,
    // 14.2, 1.00 as s = 0.73, 0.46, 0.93, 0.86); the bounds 10 % beyond those.
    let reversal = first_change(&sleigh());
    let e = errors(&sleigh(), "rapier-geometric-f64", 2.0);
    for (e, h) in e.iter().zip(steps()) {
        let late = (1.0 - phase(reversal, h)) * h;
        assert!(
            (1.4..1.8).contains(&(e / late)),
            "dt {h}: {e:e} over {late:e}"
        );
    }
}

#[test]
fn a_skidding_blades_slip_is_reported_as_slip_not_as_violation() {
    // The turning skate holds, then skids: its slip grows to 1.47 m/s over [0, 2].
    let s = at_dt(&turning(), 1.0 / 60.0, 2.0);
    let (engine, reference) = (
        metrics(&s, "rapier-geometric-f64"),
        metrics(&s, "chaplygin"),
    );
    let (slip, reference_slip) = (engine.max_slip.unwrap(), reference.max_slip.unwrap());
    // Measured: 1.4698296 against the reference's 1.4698284 m/s (7.7e-7 of it); the largest
    // holding residual 3.3e-16 (the engine) and 4.1e-12 (the reference's drift).
    assert!(
        slip > 1.0 && (slip / reference_slip - 1.0).abs() < 3e-6,
        "{slip} {reference_slip}"
    );
    assert!(
        engine.max_constraint_violation < 1e-15,
        "{:e}",
        engine.max_constraint_violation
    );
    assert!(reference.max_constraint_violation < 1.3e-11);
    // The skates that start sliding: their slip at t = 0 (the scene's, not a method's) is
    // slip too, the engine's before its first step included (measured: violations 0).
    for text in [sideways(), sleigh()] {
        let s = at_dt(&text, 1.0 / 60.0, 2.0);
        for method in ["rapier-geometric-f64", "chaplygin"] {
            let m = metrics(&s, method);
            assert!(
                m.max_constraint_violation < 1e-15 && m.max_slip.unwrap() > 0.5,
                "{method}"
            );
        }
    }
}

/// The projection scheme skids too (`NonholonomicSolver::project_over` bounds the blade's
/// impulse by its limit times the step): the sideways skate, at first order.
#[test]
fn the_projection_scheme_skids_at_first_order() {
    let e = errors(&sideways(), "rapier-projection-f64", 5.0);
    // Measured: 6.76e-3, 3.38e-3, 1.69e-3, 8.44e-4 m (ratios 2.002, 2.000, 2.000); before
    // project_over the blade had no grip and the error stayed 0.5 m.
    let r = ratios(e);
    assert!(e[0] < 2e-2, "{e:?}");
    assert!(r.iter().all(|x| (x - 2.0).abs() < 0.05), "{r:?}");
}
