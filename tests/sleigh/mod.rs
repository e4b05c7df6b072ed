//! The Chaplygin sleigh: model, reference, closed form.

mod closed_form;
mod model;
mod reference;

use nalgebra::Vector2;
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::sleigh::SleighReference;
use nhfork::sleigh::{SleighForces, SleighInitial, SleighParams, SleighState};

use crate::common::Rng;

/// The sleigh of the scenario schema's example: m = 1, I = 0.2, p = (−0.5, 0), b = (1, 0).
pub fn schema_params() -> SleighParams {
    SleighParams::new(1.0, 0.2, Vector2::new(-0.5, 0.0), Vector2::new(1.0, 0.0)).unwrap()
}

/// The schema example's initial data: at the origin, speed 1, ω = 0.5.
pub const SCHEMA_INITIAL: SleighInitial = SleighInitial {
    x: 0.0,
    y: 0.0,
    theta: 0.0,
    speed: 1.0,
    omega: 0.5,
};

/// Sample times 0, 0.01, …, `end`.
pub fn times(end: f64) -> impl Iterator<Item = f64> {
    let n = (end / 0.01).round() as usize;
    (0..=n).map(move |k| k as f64 * 0.01)
}

/// The reference at REFERENCE_TOLERANCE at every sample time up to `end`.
pub fn reference_run(
    params: SleighParams,
    forces: SleighForces,
    start: SleighState,
    end: f64,
) -> Vec<(f64, SleighState)> {
    let mut r = SleighReference::new(params, forces, start, REFERENCE_TOLERANCE);
    times(end).map(|t| (t, r.advance_to(t).unwrap())).collect()
}

/// A seeded sleigh with its initial data. With `on_line` the blade point lies on the blade's
/// line through C (d = 0); otherwise anywhere in the unit square around C.
pub fn random_sleigh(rng: &mut Rng, on_line: bool) -> (SleighParams, SleighInitial) {
    let angle = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    let blade = Vector2::new(angle.cos(), angle.sin());
    let point = if on_line {
        rng.range(-1.0, 1.0) * blade
    } else {
        Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0))
    };
    let params =
        SleighParams::new(rng.range(0.5, 2.0), rng.range(0.05, 0.5), point, blade).unwrap();
    let initial = SleighInitial {
        x: rng.range(-1.0, 1.0),
        y: rng.range(-1.0, 1.0),
        theta: rng.range(-3.0, 3.0),
        speed: rng.range(-1.5, 1.5),
        omega: rng.range(-2.0, 2.0),
    };
    (params, initial)
}

/// The largest |a − b| over position, heading and velocity (v_C and ω), separately.
pub fn differences(a: &SleighState, b: &SleighState) -> [f64; 3] {
    [
        (a.position() - b.position()).norm(),
        (a.theta - b.theta).abs(),
        (a.velocity() - b.velocity())
            .norm()
            .max((a.omega - b.omega).abs()),
    ]
}
