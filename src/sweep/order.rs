//! The fitted order p of a fixed-step method: the least-squares slope of log error against
//! log dt over the points of its asymptotic range.
//!
//! # Which points
//!
//! A point is in the asymptotic range when it did not fail and its error lies between
//!
//! - [`ROUND_OFF_FACTOR`] × the floor max(ε · √N, τ) · L, where
//!   - ε is the machine epsilon of the method's arithmetic (f32 for the `-f32` engine methods,
//!     f64 otherwise) and N the point's steps: round-off of N steps adds up like a random
//!     walk (measured on the paper scene: RK4 in f64 levels off near 1e-12, and
//!     rapier-geometric-f32 near 3e-5, after which its error grows as dt shrinks);
//!   - τ is the reference's tolerance where the reference is the adaptive method (0 for the
//!     closed form): it is itself only accurate to about τ · L (on the spring scene, RK4
//!     against DOP853 at 1e-12 levels off at 7e-12);
//!   - L is the scene's length scale, the largest |r1|, |r2| of the reference (at least 1);
//!
//!   closer to the floor, the floor bends the curve away from the truncation error;
//! - and [`LARGE_ERROR`] × L: above that, the step is too coarse for the leading term to
//!   dominate (the error can no longer grow as dt^p when it is as large as the scene).
//!
//! The fit needs [`MIN_POINTS`] such points with at least two distinct steps; otherwise no
//! order is given.

use super::{Outcome, Precision, SweepPoint};

/// A point is in the asymptotic range only if its error is above this many times its floor,
/// max(ε · √N, τ) · L.
pub const ROUND_OFF_FACTOR: f64 = 100.0;

/// A point is in the asymptotic range only if its error is below this fraction of L.
pub const LARGE_ERROR: f64 = 0.1;

/// The fewest points an order is fitted over.
pub const MIN_POINTS: usize = 3;

/// A method's fitted order.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderFit {
    /// The method.
    pub method: &'static str,
    /// The slope of log error against log dt, if enough points are in the asymptotic range.
    pub order: Option<f64>,
    /// The steps of the points fitted over, in the sweep's order.
    pub dts: Vec<f64>,
}

/// The machine epsilon of a method's arithmetic: f32 for the `-f32` methods, else f64.
pub fn epsilon(method: &str) -> f64 {
    if method.ends_with("-f32") {
        f64::from(f32::EPSILON)
    } else {
        f64::EPSILON
    }
}

/// The errors between which a point is in its method's asymptotic range.
pub fn asymptotic_range(point: &SweepPoint, length_scale: f64) -> (f64, f64) {
    let round_off = epsilon(point.method.name) * (point.steps.max(1) as f64).sqrt();
    let floor = round_off.max(point.reference_tolerance.unwrap_or(0.0));
    (
        ROUND_OFF_FACTOR * floor * length_scale,
        LARGE_ERROR * length_scale,
    )
}

/// True where a point is in its method's asymptotic range.
pub fn in_range(point: &SweepPoint, length_scale: f64) -> bool {
    let (low, high) = asymptotic_range(point, length_scale);
    matches!(
        (&point.precision, &point.outcome),
        (Precision::Dt(_), Outcome::Measured(m))
            if m.max_position_error > low && m.max_position_error < high
    )
}

/// The least-squares slope of y against x (None with fewer than two distinct x).
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The order of `method` from its fixed-step points among `points`.
pub fn fit(method: &'static str, points: &[SweepPoint], length_scale: f64) -> OrderFit {
    let used: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.method.name == method && in_range(p, length_scale))
        .filter_map(|p| Some((p.precision.value(), p.measured()?.max_position_error)))
        .collect();
    let logs: Vec<(f64, f64)> = used.iter().map(|(d, e)| (d.ln(), e.ln())).collect();
    let order = if used.len() >= MIN_POINTS {
        slope(&logs)
    } else {
        None
    };
    OrderFit {
        method,
        order,
        dts: used.iter().map(|(d, _)| *d).collect(),
    }
}
