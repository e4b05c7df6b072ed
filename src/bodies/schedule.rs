//! What the scene's time drives: a force and torque on a body, and a steered revolute's angle,
//! each from a schedule of rows. A scene with either is not autonomous: its state carries the
//! time ([`super::BodiesState::time`]).

use nalgebra::Vector2;

/// A force (body frame) and a torque on `body`, at its body point `point` (from the centre of
/// mass, body frame), from `schedule`: rows `[t, fx, fy, torque]`, times increasing from 0,
/// linear between rows, held after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    /// Index of the body.
    pub body: usize,
    /// Where the force acts, body frame.
    pub point: Vector2<f64>,
    /// Rows `[t, fx, fy, torque]`.
    pub schedule: Vec<[f64; 4]>,
}

/// The revolute `revolute`'s relative angle θ₁ − θ₀ (second body's minus first's) held at
/// δ(t) from `schedule`: rows `[t, angle]`, times increasing from 0, a smooth step between
/// rows (zero rate at each row, so δ is C¹), held after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct Steering {
    /// Index of the revolute.
    pub revolute: usize,
    /// Rows `[t, angle]`.
    pub schedule: Vec<[f64; 2]>,
}

/// δ(t) and its first two derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteerAngle {
    /// δ.
    pub angle: f64,
    /// δ̇.
    pub rate: f64,
    /// δ̈.
    pub acceleration: f64,
}

/// The row of `rows` (sorted by their first entry) whose interval holds `t`: Some(k) with
/// rows[k].t ≤ t < rows[k + 1].t, None before the first or from the last on.
fn interval<const N: usize>(rows: &[[f64; N]], t: f64) -> Option<usize> {
    let k = rows.partition_point(|r| r[0] <= t);
    (k > 0 && k < rows.len()).then(|| k - 1)
}

impl Drive {
    /// The force (body frame) and torque at `t`.
    pub fn at(&self, t: f64) -> (Vector2<f64>, f64) {
        let rows = &self.schedule;
        let row = match interval(rows, t) {
            Some(k) => {
                let (a, b) = (rows[k], rows[k + 1]);
                let s = (t - a[0]) / (b[0] - a[0]);
                std::array::from_fn::<f64, 4, _>(|i| a[i] + s * (b[i] - a[i]))
            }
            None if t < rows[0][0] => rows[0],
            None => rows[rows.len() - 1],
        };
        (Vector2::new(row[1], row[2]), row[3])
    }
}

impl Steering {
    /// δ(t), δ̇(t), δ̈(t): between rows (t₀, δ₀) and (t₁, δ₁), with s = (t − t₀)/(t₁ − t₀),
    /// δ = δ₀ + (δ₁ − δ₀)(3s² − 2s³); constant outside them.
    pub fn at(&self, t: f64) -> SteerAngle {
        let rows = &self.schedule;
        let Some(k) = interval(rows, t) else {
            let row = if t < rows[0][0] {
                rows[0]
            } else {
                rows[rows.len() - 1]
            };
            return SteerAngle {
                angle: row[1],
                rate: 0.0,
                acceleration: 0.0,
            };
        };
        let ([t0, a0], [t1, a1]) = (rows[k], rows[k + 1]);
        let (span, rise) = (t1 - t0, a1 - a0);
        let s = (t - t0) / span;
        SteerAngle {
            angle: a0 + rise * s * s * (3.0 - 2.0 * s),
            rate: rise * 6.0 * s * (1.0 - s) / span,
            acceleration: rise * (6.0 - 12.0 * s) / (span * span),
        }
    }
}
