//! The Lagrange–d'Alembert equations with multipliers, at index 1.

use nalgebra::{DMatrix, DVector};

use super::constraints::{constraint_rows, factor_rows, jacobian, jacobian_dot_v};
use super::error::{ConstraintRow, RankLoss};
use super::forces::applied_forces;
use super::scene::BodiesScene;
use super::state::BodiesState;

/// The accelerations v̇ (in dof order) and the multipliers λ (in row order) at a state.
#[derive(Clone, Debug, PartialEq)]
pub struct Accelerations {
    /// v̇ = M⁻¹ (F + Jᵀ λ).
    pub dv: DVector<f64>,
    /// λ = −(J M⁻¹ Jᵀ)⁻¹ (J M⁻¹ F + J̇ v).
    pub multipliers: DVector<f64>,
}

/// M v̇ = F + Jᵀ λ with λ = −(J M⁻¹ Jᵀ)⁻¹ (J M⁻¹ F + J̇ v), so that J v̇ + J̇ v = 0.
pub fn accelerations(scene: &BodiesScene, s: &BodiesState) -> Result<Accelerations, RankLoss> {
    let rows = Rows {
        labels: constraint_rows(scene),
        j: jacobian(scene, s),
        j_dot_v: jacobian_dot_v(scene, s),
    };
    accelerations_on(scene, s, rows)
}

/// The rows of the index-1 equations: their labels, J and J̇ v.
pub(super) struct Rows {
    pub(super) labels: Vec<ConstraintRow>,
    pub(super) j: DMatrix<f64>,
    pub(super) j_dot_v: DVector<f64>,
}

/// [`accelerations`] on the given rows (the knife edges and revolutes, and any active contacts).
pub(super) fn accelerations_on(
    scene: &BodiesScene,
    s: &BodiesState,
    rows: Rows,
) -> Result<Accelerations, RankLoss> {
    accelerations_under(scene, rows, applied_forces(scene, s))
}

/// [`accelerations_on`] under the generalised force `force` (the applied forces, and the
/// skidding blades' friction, [`super::skid`]).
pub(super) fn accelerations_under(
    scene: &BodiesScene,
    rows: Rows,
    force: DVector<f64>,
) -> Result<Accelerations, RankLoss> {
    let m = scene.mass_diagonal();
    let minv_f = force.component_div(&m);
    let j = rows.j;
    if j.nrows() == 0 {
        return Ok(Accelerations {
            dv: minv_f,
            multipliers: DVector::zeros(0),
        });
    }
    let a = factor_rows(rows.labels, &j, &m)?;
    let multipliers = -a.solve(&(&j * &minv_f + rows.j_dot_v));
    let dv = minv_f + (j.transpose() * &multipliers).component_div(&m);
    Ok(Accelerations { dv, multipliers })
}

/// dy/dt of the equations' state y = (q, v) ([`BodiesState::to_vector`]): (v, v̇).
pub fn rhs(scene: &BodiesScene, y: &DVector<f64>) -> Result<DVector<f64>, RankLoss> {
    let s = BodiesState::from_vector(scene, y);
    let acc = accelerations(scene, &s)?;
    Ok(state_rate(y, &acc.dv))
}

/// (v, v̇) from y = (q, v) and the accelerations v̇; and ṫ = 1 when y carries the time.
pub(super) fn state_rate(y: &DVector<f64>, dv: &DVector<f64>) -> DVector<f64> {
    let n = dv.len();
    let mut dy = DVector::zeros(y.len());
    if y.len() > 2 * n {
        dy[2 * n] = 1.0;
    }
    dy.rows_mut(0, n).copy_from(&y.rows(n, n));
    dy.rows_mut(n, n).copy_from(dv);
    dy
}
