//! One step of McLachlan & Perlmutter's (4.18) for any [`ConstrainedSystem`], with λ found by
//! Newton's method on the K end-of-step constraints.

use nalgebra::{Const, DimMin, SMatrix, SVector};

use crate::reference::ConstrainedSystem;

/// Newton iterations allowed per step before the step is given up.
pub const MAX_NEWTON_ITERATIONS: usize = 50;

/// Newton has converged when its update changes v1 by at most this many units of round-off of
/// v1's largest component.
const ROUND_OFF_ULPS: f64 = 4.0;

/// Below this fraction of |v1|, an update that shrank by less than a factor 4 is round-off
/// noise: Newton with an exact Jacobian converges quadratically until it reaches that floor.
const NOISE_FLOOR: f64 = 1e-8;

/// The state after one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult<const N: usize, const K: usize> {
    /// q1.
    pub q: SVector<f64, N>,
    /// v1.
    pub v: SVector<f64, N>,
    /// λ: the constraint forces of the step, acting through A(q½)ᵀ.
    pub lambda: SVector<f64, K>,
    /// q½, where λ acts.
    pub q_half: SVector<f64, N>,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Why a step could not be taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepFailure {
    /// Newton did not reach round-off within [`MAX_NEWTON_ITERATIONS`]; `update` is the size of
    /// its last velocity update relative to |v1|.
    NotConverged {
        /// The last relative update.
        update: f64,
    },
    /// The Jacobian of A(q1) v1 in λ was singular (dependent rows at q½ or q1, or a step too
    /// long for the motion).
    Singular {
        /// The Newton iteration at which it happened (from 1).
        iteration: usize,
    },
    /// A non-finite value appeared in the iteration.
    NonFinite {
        /// The Newton iteration at which it happened (from 1).
        iteration: usize,
    },
}

impl StepFailure {
    /// The stop the run loop reports for this failure in the step after `now`. A singular
    /// Jacobian is not a loss of the rows' rank (the Jacobian tends to h A M⁻¹ Aᵀ as h → 0):
    /// only a step too long for the motion makes it singular.
    pub fn stop_reason(self, now: f64) -> crate::method::StopReason {
        use crate::method::StopReason;
        match self {
            StepFailure::NotConverged { update } => StopReason::Integrator {
                detail: format!(
                    "Newton for λ did not converge in {MAX_NEWTON_ITERATIONS} iterations in the \
                     step after t = {now} (last update {update:.3e} of |v1|)"
                ),
            },
            StepFailure::Singular { iteration } => StopReason::Integrator {
                detail: format!(
                    "singular Newton Jacobian of A(q1) v1 in λ at iteration {iteration}, in the \
                     step after t = {now}"
                ),
            },
            StepFailure::NonFinite { iteration } => StopReason::Diverged {
                detail: format!(
                    "non-finite value at Newton iteration {iteration}, in the step after t = {now}"
                ),
            },
        }
    }
}

/// One step of length `h` from (`q0`, `v0`), Newton started at `lambda_guess`:
///
/// q½ = q0 + h/2 v0, M v1 = M v0 + h (F(q½) + A(q½)ᵀ λ), q1 = q½ + h/2 v1, A(q1) v1 = 0.
///
/// v1 is affine in λ, v1 = w + B λ with B = h M⁻¹ A(q½)ᵀ, and q1 depends on λ through v1, so the
/// Jacobian of the residual A(q1) v1 is (A(q1) + h/2 ∂(A(q)v1)/∂q|q1) B.
pub fn mclachlan_step<S, const N: usize, const K: usize>(
    system: &S,
    q0: &SVector<f64, N>,
    v0: &SVector<f64, N>,
    lambda_guess: &SVector<f64, K>,
    h: f64,
) -> Result<StepResult<N, K>, StepFailure>
where
    S: ConstrainedSystem<N, K>,
    Const<K>: DimMin<Const<K>, Output = Const<K>>,
{
    let inverse_mass = system.mass_diagonal().map(|m| 1.0 / m);
    let q_half = q0 + 0.5 * h * v0;
    let free = v0 + h * inverse_mass.component_mul(&system.forces(&q_half));
    let mut b: SMatrix<f64, N, K> = system.constraint_rows(&q_half).transpose();
    for (i, mut row) in b.row_iter_mut().enumerate() {
        row *= h * inverse_mass[i];
    }
    let mut lambda = *lambda_guess;
    let mut last_update = f64::INFINITY;
    for iteration in 1..=MAX_NEWTON_ITERATIONS {
        let v1 = free + b * lambda;
        let q1 = q_half + 0.5 * h * v1;
        let rows = system.constraint_rows(&q1);
        let residual = rows * v1;
        let jacobian = (rows + 0.5 * h * system.constraint_rows_derivative(&q1, &v1)) * b;
        if !(residual.iter().all(|x| x.is_finite()) && jacobian.iter().all(|x| x.is_finite())) {
            return Err(StepFailure::NonFinite { iteration });
        }
        let delta = jacobian
            .lu()
            .solve(&-residual)
            .ok_or(StepFailure::Singular { iteration })?;
        lambda += delta;
        let scale = v1.amax();
        let update = (b * delta).amax();
        if !update.is_finite() {
            return Err(StepFailure::NonFinite { iteration });
        }
        let at_round_off = update <= ROUND_OFF_ULPS * f64::EPSILON * scale;
        let at_noise = update <= NOISE_FLOOR * scale && update > 0.25 * last_update;
        if at_round_off || at_noise {
            let v = free + b * lambda;
            return Ok(StepResult {
                q: q_half + 0.5 * h * v,
                v,
                lambda,
                q_half,
                iterations: iteration,
            });
        }
        last_update = update;
    }
    let v1 = free + b * lambda;
    Err(StepFailure::NotConverged {
        update: last_update / v1.amax().max(f64::MIN_POSITIVE),
    })
}
