//! One step of (4.18) for a scene of bodies: λ by Newton's method on the knife rows' velocity
//! at q₁ and the revolutes' positions at q₁, then the end velocity projected onto every row.
//! The projected velocity is the step's result; the next step drifts with the unprojected one,
//! as SHAKE does (the revolutes held at position level).

use nalgebra::{DMatrix, DVector};

use super::failure::{BodiesStepFailure, MAX_NEWTON_ITERATIONS};
use crate::bodies::{
    BodiesScene, BodiesState, applied_forces, factor, jacobian, project_velocities,
};

/// Newton has settled when its update moves v₁ by at most this many units of round-off of
/// v₁'s largest component.
const ROUND_OFF_ULPS: f64 = 4.0;

/// Below this fraction of |v₁|, an update that shrank by less than a factor 4 is round-off
/// noise: with an exact Jacobian Newton converges quadratically down to that floor.
const NOISE_FLOOR: f64 = 1e-8;

/// The state after one step.
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesStep {
    /// q₁, the dynamic bodies' (x, y, θ) in dof order.
    pub q: DVector<f64>,
    /// v₁, projected onto every row at q₁.
    pub v: DVector<f64>,
    /// v₀ + 2K before the projection, on the knife edges at q₁ but not on the revolutes' rows:
    /// what the next step drifts with.
    pub v_drift: DVector<f64>,
    /// λ in row order ([`crate::bodies::constraint_rows`]), acting through A(q½)ᵀ.
    pub lambda: DVector<f64>,
    /// Newton iterations taken (0 for a scene without rows).
    pub iterations: usize,
}

/// The bodies' state at configuration `q` and velocity `v` (dof order).
pub fn state_of(scene: &BodiesScene, q: &DVector<f64>, v: &DVector<f64>) -> BodiesState {
    let n = scene.dof_count();
    let mut y = DVector::zeros(2 * n);
    y.rows_mut(0, n).copy_from(q);
    y.rows_mut(n, n).copy_from(v);
    BodiesState::from_vector(scene, &y)
}

/// Φ(q): each revolute's anchor offset r₀ + R₀ a₀ − r₁ − R₁ a₁, two entries a revolute, in
/// the order of its rows.
fn revolute_offsets(scene: &BodiesScene, s: &BodiesState) -> Vec<f64> {
    (scene.revolutes().iter())
        .flat_map(|r| {
            let at = |side: usize| s.bodies[r.bodies[side]].point(r.anchors[side]);
            let d = at(0) - at(1);
            [d.x, d.y]
        })
        .collect()
}

/// The end of the step as a function of λ: v₁ = `free` + `push` λ, q₁ = q½ + h/2 v₁.
struct StepInLambda<'a> {
    scene: &'a BodiesScene,
    q_half: DVector<f64>,
    /// v₀ + h M⁻¹ F(q½).
    free: DVector<f64>,
    /// ∂v₁/∂λ = h M⁻¹ A(q½)ᵀ.
    push: DMatrix<f64>,
    h: f64,
}

impl StepInLambda<'_> {
    fn end(&self, lambda: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let v1 = &self.free + &self.push * lambda;
        (&self.q_half + 0.5 * self.h * &v1, v1)
    }

    /// The residual (knife rows A_k(q₁) v₁, revolute rows 2 Φ(q₁)/h) and its Jacobian in λ.
    /// With ∂q₁/∂λ = h/2 ∂v₁/∂λ, a revolute row's is Φ_q(q₁) ∂v₁/∂λ (Φ_q its rows of A); a
    /// knife row's adds h/2 ∂(A_k(q) v₁)/∂θ ∂θ₁/∂λ, where ∂(n · v)/∂θ = perp(n) · v.
    fn linearised(&self, lambda: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let (q1, v1) = self.end(lambda);
        let s1 = state_of(self.scene, &q1, &v1);
        let rows = jacobian(self.scene, &s1);
        let knives = self.scene.knife_edges();
        let mut residual = &rows * &v1;
        for (r, offset) in revolute_offsets(self.scene, &s1).into_iter().enumerate() {
            residual[knives.len() + r] = 2.0 * offset / self.h;
        }
        let mut jac = &rows * &self.push;
        for (k, edge) in knives.iter().enumerate() {
            let o = self
                .scene
                .dof(edge.body)
                .expect("a knife edge's body is dynamic");
            let turn = -rows[(k, o + 1)] * v1[o] + rows[(k, o)] * v1[o + 1];
            let along = self.push.row(o + 2) * (0.5 * self.h * turn);
            let mut row = jac.row_mut(k);
            row += along;
        }
        (residual, jac)
    }
}

/// True when Newton's update `update` (with `last` before it) is at round-off of `scale`.
fn settled(update: f64, last: f64, scale: f64) -> bool {
    let at_round_off = update <= ROUND_OFF_ULPS * f64::EPSILON * scale;
    let at_noise = update <= NOISE_FLOOR * scale && update > 0.25 * last;
    at_round_off || at_noise
}

/// λ by Newton's method from `guess`, with the iterations taken.
fn solve_multipliers(
    step: &StepInLambda,
    guess: &DVector<f64>,
) -> Result<(DVector<f64>, usize), BodiesStepFailure> {
    let mut lambda = guess.clone();
    let mut last = f64::INFINITY;
    for iteration in 1..=MAX_NEWTON_ITERATIONS {
        let (residual, jac) = step.linearised(&lambda);
        if !(residual.iter().chain(jac.iter()).all(|x| x.is_finite())) {
            return Err(BodiesStepFailure::NonFinite { iteration });
        }
        let delta =
            (jac.lu().solve(&-residual)).ok_or(BodiesStepFailure::Singular { iteration })?;
        lambda += &delta;
        let update = (&step.push * &delta).amax();
        if !update.is_finite() {
            return Err(BodiesStepFailure::NonFinite { iteration });
        }
        if settled(update, last, step.end(&lambda).1.amax()) {
            return Ok((lambda, iteration));
        }
        last = update;
    }
    let scale = step.end(&lambda).1.amax().max(f64::MIN_POSITIVE);
    Err(BodiesStepFailure::NotConverged {
        update: last / scale,
    })
}

/// One step of length `h` from (`q0`, `v0`), Newton started at `lambda_guess` (row order):
///
/// q½ = q₀ + h/2 v₀, K = h/2 M⁻¹ (F(q½) + A(q½)ᵀ λ), q₁ = q₀ + h (v₀ + K) (θ moves by an
/// exact rotation: it is a coordinate), with λ such that A_k(q₁) (v₀ + 2K) = 0 for the knife
/// edges and Φ(q₁) = 0 for the revolutes; then v₁ = v₀ + 2K projected M-orthogonally onto
/// A(q₁) v = 0 ([`project_velocities`]), every row at velocity level (nonholonomic RATTLE).
///
/// Give it as `v0` the last step's [`BodiesStep::v_drift`], not its projected `v`: the
/// projection moves the velocity along the revolutes' rows at q₁, which the next reaction (at
/// its q½) does not take back, and the step is then not symmetric (on a pendulum its error
/// carries an odd term, a h² (1 − 61 h)). Drifting with the unprojected velocity, the step is
/// SHAKE on the revolutes, symmetric, and the projection only reports the velocity.
pub fn bodies_step(
    scene: &BodiesScene,
    q0: &DVector<f64>,
    v0: &DVector<f64>,
    lambda_guess: &DVector<f64>,
    h: f64,
) -> Result<BodiesStep, BodiesStepFailure> {
    let m = scene.mass_diagonal();
    let q_half = q0 + 0.5 * h * v0;
    let half = state_of(scene, &q_half, v0);
    let rows = jacobian(scene, &half);
    if rows.nrows() > 0 {
        factor(scene, &rows, &m)?;
    }
    let step = StepInLambda {
        scene,
        free: v0 + h * applied_forces(scene, &half).component_div(&m),
        push: DMatrix::from_fn(m.len(), rows.nrows(), |i, r| h * rows[(r, i)] / m[i]),
        q_half,
        h,
    };
    let (lambda, iterations) = if rows.nrows() > 0 {
        solve_multipliers(&step, lambda_guess)?
    } else {
        (DVector::zeros(0), 0)
    };
    let (q, v_unprojected) = step.end(&lambda);
    let end = project_velocities(scene, &state_of(scene, &q, &v_unprojected))?.state;
    let v = end.velocities(scene);
    if !(q.iter().chain(v.iter()).all(|x| x.is_finite())) {
        return Err(BodiesStepFailure::NonFinite { iteration: 0 });
    }
    Ok(BodiesStep {
        q,
        v,
        v_drift: v_unprojected,
        lambda,
        iterations,
    })
}
