//! An adaptive DOP853 stepper with its 7th-order dense output (Hairer, Nørsett & Wanner,
//! Solving ODEs I, 2nd ed., section II.10), one step at a time.
//!
//! The coefficients come from the `differential-equations` crate's tableau. Its own stepper is
//! not used: in version 0.7 its dense output evaluates the 5th–7th-order terms with `s` and
//! `1 − s` swapped, which limits interpolated values to about 1e-7 on the paper scene at
//! rtol = 1e-12 (measured: 3.8e-7 max position error against the closed form; 3e-12 here).

use differential_equations::tableau::ButcherTableau;

/// An autonomous system y' = f(y) of dimension N.
pub trait System<const N: usize> {
    /// f(y).
    fn rhs(&self, y: &[f64; N]) -> [f64; N];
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

/// DOP853 with step-size control at `rtol`, `atol` and dense output on the last step.
pub struct Dop853<const N: usize> {
    tab: ButcherTableau<f64, STAGES, ALL_STAGES>,
    rtol: f64,
    atol: f64,
    t: f64,
    y: [f64; N],
    f: [f64; N],
    h: f64,
    t_prev: f64,
    h_prev: f64,
    cont: [[f64; N]; 8],
    accepted: u64,
    rejected: u64,
    last_rejected: bool,
}

fn combine<const N: usize>(y: &[f64; N], h: f64, coef: &[f64], k: &[[f64; N]]) -> [f64; N] {
    let mut out = *y;
    for (c, kj) in coef.iter().zip(k) {
        if *c != 0.0 {
            for i in 0..N {
                out[i] += h * c * kj[i];
            }
        }
    }
    out
}

impl<const N: usize> Dop853<N> {
    /// Starts at (t0, y0), choosing the first step as Hairer's HINIT does.
    pub fn new(system: &impl System<N>, t0: f64, y0: [f64; N], rtol: f64, atol: f64) -> Self {
        let f = system.rhs(&y0);
        let mut s = Self {
            tab: ButcherTableau::dop853(),
            rtol,
            atol,
            t: t0,
            y: y0,
            f,
            h: 0.0,
            t_prev: t0,
            h_prev: 0.0,
            cont: [[0.0; N]; 8],
            accepted: 0,
            rejected: 0,
            last_rejected: false,
        };
        s.cont[0] = y0;
        s.h = s.initial_step(system);
        s
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    fn rms(&self, v: &[f64; N], y: &[f64; N]) -> f64 {
        (v.iter()
            .zip(y)
            .map(|(v, y)| (v / self.scale(*y, *y)).powi(2))
            .sum::<f64>()
            / N as f64)
            .sqrt()
    }

    fn initial_step(&self, system: &impl System<N>) -> f64 {
        let (d0, d1) = (self.rms(&self.y, &self.y), self.rms(&self.f, &self.y));
        let h0 = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let y1 = combine(&self.y, h0, &[1.0], &[self.f]);
        let f1 = system.rhs(&y1);
        let df: [f64; N] = std::array::from_fn(|i| f1[i] - self.f[i]);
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

    /// State at [`Dop853::t`].
    pub fn y(&self) -> &[f64; N] {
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

    /// Takes one accepted step (retrying rejected ones), never longer than `h_max`.
    pub fn step(&mut self, system: &impl System<N>, h_max: f64) -> Result<(), StepError> {
        let mut non_finite = 0;
        loop {
            let h = self.h.min(h_max);
            if h <= 10.0 * f64::EPSILON * self.t.abs().max(1.0) {
                return Err(StepError::StepTooSmall { t: self.t });
            }
            let tab = &self.tab;
            let mut k = [[0.0; N]; ALL_STAGES];
            k[0] = self.f;
            for i in 1..STAGES {
                k[i] = system.rhs(&combine(&self.y, h, &tab.a[i][..i], &k[..i]));
            }
            let y_new = combine(&self.y, h, &tab.b, &k[..STAGES]);
            let er = tab.er.expect("DOP853 has an error estimator");
            let bh = tab.bh.expect("DOP853 has an embedded 3rd-order weight");
            let (mut err, mut err2) = (0.0, 0.0);
            for i in 0..N {
                let sk = self.scale(self.y[i], y_new[i]);
                let e5: f64 = (0..STAGES).map(|j| er[j] * k[j][i]).sum();
                let e3: f64 = (0..STAGES).map(|j| (tab.b[j] - bh[j]) * k[j][i]).sum();
                err += (e5 / sk).powi(2);
                err2 += (e3 / sk).powi(2);
            }
            let deno = if err + 0.01 * err2 > 0.0 {
                err + 0.01 * err2
            } else {
                1.0
            };
            let err = h * err * (1.0 / (N as f64 * deno)).sqrt();
            if !err.is_finite() || !y_new.iter().all(|v| v.is_finite()) {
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
            let f_new = system.rhs(&y_new);
            k[STAGES] = f_new;
            for i in STAGES + 1..ALL_STAGES {
                k[i] = system.rhs(&combine(&self.y, h, &tab.a[i][..i], &k[..i]));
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
            return Ok(());
        }
    }

    fn dense_output(
        &mut self,
        h: f64,
        y_new: &[f64; N],
        f_new: &[f64; N],
        k: &[[f64; N]; ALL_STAGES],
    ) {
        let bi = self.tab.bi.expect("DOP853 has dense output");
        for i in 0..N {
            let dy = y_new[i] - self.y[i];
            let bspl = h * k[0][i] - dy;
            self.cont[0][i] = self.y[i];
            self.cont[1][i] = dy;
            self.cont[2][i] = bspl;
            self.cont[3][i] = dy - h * f_new[i] - bspl;
            for (row, c) in bi.iter().zip(self.cont.iter_mut()).skip(4) {
                c[i] = h * (0..ALL_STAGES).map(|j| row[j] * k[j][i]).sum::<f64>();
            }
        }
    }

    /// The state at `t` in the last step [t_prev, t]: the step's end exactly, else its dense
    /// output.
    pub fn state_at(&self, t: f64) -> [f64; N] {
        if t == self.t {
            self.y
        } else {
            self.interpolate(t)
        }
    }

    /// The dense output at `t` in the last step [t_prev, t] (clamped to it).
    pub fn interpolate(&self, t: f64) -> [f64; N] {
        if self.h_prev == 0.0 {
            return self.y;
        }
        let s = ((t - self.t_prev) / self.h_prev).clamp(0.0, 1.0);
        let s1 = 1.0 - s;
        let c = &self.cont;
        std::array::from_fn(|i| {
            let conpar = c[4][i] + s * (c[5][i] + s1 * (c[6][i] + s * c[7][i]));
            c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * conpar)))
        })
    }
}
