//! The Lagrange–d'Alembert equations with multipliers, at index 1.

use nalgebra::DVector;

use super::constraints::{factor, jacobian, jacobian_dot_v};
use super::error::RankLoss;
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
    let m = scene.mass_diagonal();
    let minv_f = applied_forces(scene, s).component_div(&m);
    let j = jacobian(scene, s);
    if j.nrows() == 0 {
        return Ok(Accelerations {
            dv: minv_f,
            multipliers: DVector::zeros(0),
        });
    }
    let a = factor(scene, &j, &m)?;
    let multipliers = -a.solve(&(&j * &minv_f + jacobian_dot_v(scene, s)));
    let dv = minv_f + (j.transpose() * &multipliers).component_div(&m);
    Ok(Accelerations { dv, multipliers })
}

/// dy/dt of the equations' state y = (q, v) ([`BodiesState::to_vector`]): (v, v̇).
pub fn rhs(scene: &BodiesScene, y: &DVector<f64>) -> Result<DVector<f64>, RankLoss> {
    let n = scene.dof_count();
    let s = BodiesState::from_vector(scene, y);
    let acc = accelerations(scene, &s)?;
    let mut dy = DVector::zeros(2 * n);
    dy.rows_mut(0, n).copy_from(&y.rows(n, n));
    dy.rows_mut(n, n).copy_from(&acc.dv);
    Ok(dy)
}
