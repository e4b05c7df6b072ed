//! An adaptive DOP853 stepper with its 7th-order dense output (Hairer, Nørsett & Wanner,
//! Solving ODEs I, 2nd ed., section II.10), one step at a time.
//!
//! The coefficients come from the `differential-equations` crate's tableau. Its own stepper is
//! not used: in version 0.7 its dense output evaluates the 5th–7th-order terms with `s` and
//! `1 − s` swapped, which limits interpolated values to about 1e-7 on the paper scene at
//! rtol = 1e-12 (measured: 3.8e-7 max position error against the closed form; 3e-12 here).
//!
//! One stepper, [`Dop853Stepper`], serves every size: it is generic over its state's storage
//! ([`StateVector`]), a fixed-size array (the fork and the sleigh, [`Dop853`]) or a
//! [`DVector`] whose length is known only at run time (the planar bodies). The arithmetic is
//! the same, in the same order, for both.

use differential_equations::tableau::ButcherTableau;
use nalgebra::DVector;

/// An autonomous system y' = f(y) of dimension N.
pub trait System<const N: usize> {
    /// f(y).
    fn rhs(&self, y: &[f64; N]) -> [f64; N];
}

/// An autonomous system y' = f(y) on states stored as `Y`. Every [`System`] of dimension N is
/// one on `[f64; N]`.
pub trait Dynamics<Y> {
    /// f(y).
    fn derivative(&self, y: &Y) -> Y;
}

impl<const N: usize, S: System<N>> Dynamics<[f64; N]> for S {
    fn derivative(&self, y: &[f64; N]) -> [f64; N] {
        self.rhs(y)
    }
}

/// The storage of a state: a vector of f64 of fixed length once made.
pub trait StateVector: Clone {
    /// A vector of zeros of the same length.
    fn zeros_like(&self) -> Self;
    /// The components.
    fn components(&self) -> &[f64];
    /// The components, to write.
    fn components_mut(&mut self) -> &mut [f64];
}

impl<const N: usize> StateVector for [f64; N] {
    fn zeros_like(&self) -> Self {
        [0.0; N]
    }
    fn components(&self) -> &[f64] {
        self
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self
    }
}

impl StateVector for DVector<f64> {
    fn zeros_like(&self) -> Self {
        DVector::zeros(self.len())
    }
    fn components(&self) -> &[f64] {
        self.as_slice()
    }
    fn components_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// Why the stepper cannot go on.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// The step size fell below round-off of the time.
    StepTooSmall {
        /// Time reached.
        t: f64,
    },
    /// A stage produced a non-finite value and shrinking the step did not help.
    NonFinite {
        /// Time reached.
        t: f64,
    },
}

const STAGES: usize = 12;
const ALL_STAGES: usize = 16;
const SAFETY: f64 = 0.9;
const MIN_SHRINK: f64 = 1.0 / 3.0;
const MAX_GROWTH: f64 = 6.0;
const MAX_NON_FINITE_RETRIES: u32 = 40;

/// DOP853 on fixed-size states of dimension N: the fork's and the sleigh's.
pub type Dop853<const N: usize> = Dop853Stepper<[f64; N]>;

/// DOP853 with step-size control at `rtol`, `atol` and dense output on the last step, on
/// states stored as `Y`.
pub struct Dop853Stepper<Y: StateVector> {
    tab: ButcherTableau<f64, STAGES, ALL_STAGES>,
    rtol: f64,
    atol: f64,
    t: f64,
    y: Y,
    f: Y,
    h: f64,
    t_prev: f64,
    h_prev: f64,
    cont: [Y; 8],
    accepted: u64,
    rejected: u64,
    last_rejected: bool,
}

fn combine<Y: StateVector>(y: &Y, h: f64, coef: &[f64], k: &[Y]) -> Y {
    let mut out = y.clone();
    let o = out.components_mut();
    for (c, kj) in coef.iter().zip(k) {
        if *c != 0.0 {
            for (oi, ki) in o.iter_mut().zip(kj.components()) {
                *oi += h * c * ki;
            }
        }
    }
    out
}

impl<Y: StateVector> Dop853Stepper<Y> {
    /// Starts at (t0, y0), choosing the first step as Hairer's HINIT does.
    pub fn new(system: &impl Dynamics<Y>, t0: f64, y0: Y, rtol: f64, atol: f64) -> Self {
        let f = system.derivative(&y0);
        let zeros = y0.zeros_like();
        let mut s = Self {
            tab: ButcherTableau::dop853(),
            rtol,
            atol,
            t: t0,
            cont: std::array::from_fn(|_| zeros.clone()),
            y: y0,
            f,
            h: 0.0,
            t_prev: t0,
            h_prev: 0.0,
            accepted: 0,
            rejected: 0,
            last_rejected: false,
        };
        s.cont[0] = s.y.clone();
        s.h = s.initial_step(system);
        s
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    fn rms(&self, v: &Y, y: &Y) -> f64 {
        let (v, y) = (v.components(), y.components());
        (v.iter()
            .zip(y)
            .map(|(v, y)| (v / self.scale(*y, *y)).powi(2))
            .sum::<f64>()
            / y.len() as f64)
            .sqrt()
    }

    fn initial_step(&self, system: &impl Dynamics<Y>) -> f64 {
        let (d0, d1) = (self.rms(&self.y, &self.y), self.rms(&self.f, &self.y));
        let h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let y1 = combine(&self.y, h0, &[1.0], std::slice::from_ref(&self.f));
        let mut df = system.derivative(&y1);
        for (d, f) in df.components_mut().iter_mut().zip(self.f.components()) {
            *d -= f;
        }
        let d2 = self.rms(&df, &self.y) / h0;
        let m = d1.max(d2);
        let h1 = if m <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / m).powf(1.0 / 8.0)
        };
        let h = (100.0 * h0).min(h1);
        if h.is_finite() && h > 0.0 { h } else { 1e-6 }
    }

    /// Time of the last accepted step.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// State at [`Dop853Stepper::t`].
    pub fn y(&self) -> &Y {
        &self.y
    }

    /// Start of the last accepted step.
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Accepted steps so far.
    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Rejected steps so far.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// The scaled error estimate of a step of size `h` with stages `k` and end `y_new`.
    fn error_estimate(&self, h: f64, k: &[Y], y_new: &Y) -> f64 {
        let tab = &self.tab;
        let er = tab.er.expect("DOP853 has an error estimator");
        let bh = tab.bh.expect("DOP853 has an embedded 3rd-order weight");
        let (y, y_new) = (self.y.components(), y_new.components());
        let (mut err, mut err2) = (0.0, 0.0);
        for i in 0..y.len() {
            let sk = self.scale(y[i], y_new[i]);
            let e5: f64 = (0..STAGES).map(|j| er[j] * k[j].components()[i]).sum();
            let e3: f64 = (0..STAGES)
                .map(|j| (tab.b[j] - bh[j]) * k[j].components()[i])
                .sum();
            err += (e5 / sk).powi(2);
            err2 += (e3 / sk).powi(2);
        }
        let deno = if err + 0.01 * err2 > 0.0 {
            err + 0.01 * err2
        } else {
            1.0
        };
        h * err * (1.0 / (y.len() as f64 * deno)).sqrt()
    }

    /// Takes one accepted step (retrying rejected ones), never longer than `h_max`.
    pub fn step(&mut self, system: &impl Dynamics<Y>, h_max: f64) -> Result<(), StepError> {
        let mut non_finite = 0;
        loop {
            let h = self.h.min(h_max);
            if h <= 10.0 * f64::EPSILON * self.t.abs().max(1.0) {
                return Err(StepError::StepTooSmall { t: self.t });
            }
            let mut k: Vec<Y> = vec![self.f.clone()];
            for i in 1..STAGES {
                let stage = combine(&self.y, h, &self.tab.a[i][..i], &k[..i]);
                k.push(system.derivative(&stage));
            }
            let y_new = combine(&self.y, h, &self.tab.b, &k[..STAGES]);
            let err = self.error_estimate(h, &k, &y_new);
            if !err.is_finite() || !y_new.components().iter().all(|v| v.is_finite()) {
                non_finite += 1;
                if non_finite > MAX_NON_FINITE_RETRIES {
                    return Err(StepError::NonFinite { t: self.t });
                }
                self.h = h * 0.1;
                self.rejected += 1;
                self.last_rejected = true;
                continue;
            }
            let fac11 = err.powf(0.125);
            let shrink = (fac11 / SAFETY).clamp(1.0 / MAX_GROWTH, 1.0 / MIN_SHRINK);
            if err > 1.0 {
                self.h = h / (fac11 / SAFETY).min(1.0 / MIN_SHRINK);
                self.rejected += 1;
                self.last_rejected = true;
                continue;
            }
            self.accept(system, h, shrink, y_new, k);
            return Ok(());
        }
    }

    /// Completes an accepted step: the extra stages, the dense output and the next size.
    fn accept(&mut self, system: &impl Dynamics<Y>, h: f64, shrink: f64, y_new: Y, mut k: Vec<Y>) {
        let f_new = system.derivative(&y_new);
        k.push(f_new.clone());
        for i in STAGES + 1..ALL_STAGES {
            let stage = combine(&self.y, h, &self.tab.a[i][..i], &k[..i]);
            k.push(system.derivative(&stage));
        }
        self.dense_output(h, &y_new, &f_new, &k);
        self.t_prev = self.t;
        self.h_prev = h;
        self.t += h;
        self.y = y_new;
        self.f = f_new;
        let mut h_new = h / shrink;
        if self.last_rejected {
            h_new = h_new.min(h);
        }
        self.h = h_new;
        self.last_rejected = false;
        self.accepted += 1;
    }

    fn dense_output(&mut self, h: f64, y_new: &Y, f_new: &Y, k: &[Y]) {
        let bi = self.tab.bi.expect("DOP853 has dense output");
        let (y, y_new, f_new) = (self.y.components(), y_new.components(), f_new.components());
        for i in 0..y.len() {
            let dy = y_new[i] - y[i];
            let bspl = h * k[0].components()[i] - dy;
            let [c0, c1, c2, c3, rest @ ..] = &mut self.cont;
            c0.components_mut()[i] = y[i];
            c1.components_mut()[i] = dy;
            c2.components_mut()[i] = bspl;
            c3.components_mut()[i] = dy - h * f_new[i] - bspl;
            for (row, c) in bi.iter().skip(4).zip(rest.iter_mut()) {
                c.components_mut()[i] = h
                    * (0..ALL_STAGES)
                        .map(|j| row[j] * k[j].components()[i])
                        .sum::<f64>();
            }
        }
    }

    /// The state at `t` in the last step [t_prev, t]: the step's end exactly, else its dense
    /// output.
    pub fn state_at(&self, t: f64) -> Y {
        if t == self.t {
            self.y.clone()
        } else {
            self.interpolate(t)
        }
    }

    /// The dense output at `t` in the last step [t_prev, t] (clamped to it).
    pub fn interpolate(&self, t: f64) -> Y {
        if self.h_prev == 0.0 {
            return self.y.clone();
        }
        let s = ((t - self.t_prev) / self.h_prev).clamp(0.0, 1.0);
        let s1 = 1.0 - s;
        let c: [&[f64]; 8] = std::array::from_fn(|j| self.cont[j].components());
        let mut out = self.y.zeros_like();
        for (i, o) in out.components_mut().iter_mut().enumerate() {
            let conpar = c[4][i] + s * (c[5][i] + s1 * (c[6][i] + s * c[7][i]));
            *o = c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * conpar)));
        }
        out
    }
}
