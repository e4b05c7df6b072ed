//! Active contacts: a closed contact that pushes, held as one more row of the index-1
//! equations and of the impact law, its multiplier the normal force.

use nalgebra::{DMatrix, DVector, Vector2};

use super::constraints::{constraint_rows, jacobian, jacobian_dot_v};
use super::contacts::{Contact, NoImpact, contact_normal, contact_row, contacts, impact_through};
use super::equations::{Accelerations, Rows, accelerations_on, state_rate};
use super::error::{ConstraintRow, RankLoss};
use super::scene::BodiesScene;
use super::state::BodiesState;

/// Ġ v of contact `c`: 0 against a wall (G = [nᵀ, 0] is constant); for two disks, with
/// n = d/|d|, d = r_j − r_i and Δv = v_j − v_i, ṅ = (Δv − n (n · Δv))/|d|, so
/// Ġ v = ṅ · Δv = (|Δv|² − (n · Δv)²)/|d|.
pub fn contact_row_dot_v(scene: &BodiesScene, s: &BodiesState, c: Contact) -> f64 {
    match c {
        Contact::Wall { .. } => 0.0,
        Contact::Pair { bodies: [i, j] } => {
            let velocity =
                |k: usize| (scene.dof(k)).map_or(Vector2::zeros(), |_| s.bodies[k].velocity);
            let dv = velocity(j) - velocity(i);
            let distance = (s.bodies[j].position - s.bodies[i].position).norm();
            let along = contact_normal(scene, s, c).dot(&dv);
            (dv.norm_squared() - along * along) / distance
        }
    }
}

/// The rows held at `s`: J's (knife edges, revolutes), then each active contact's G, with
/// their labels and J̇ v.
pub(super) fn held_rows(scene: &BodiesScene, s: &BodiesState, active: &[Contact]) -> Rows {
    let (j, mut labels) = (jacobian(scene, s), constraint_rows(scene));
    let all = contacts(scene);
    let mut stacked = DMatrix::zeros(j.nrows() + active.len(), scene.dof_count());
    stacked.rows_mut(0, j.nrows()).copy_from(&j);
    let mut j_dot_v = jacobian_dot_v(scene, s).as_slice().to_vec();
    for (k, &c) in active.iter().enumerate() {
        stacked
            .row_mut(j.nrows() + k)
            .copy_from(&contact_row(scene, s, c).transpose());
        j_dot_v.push(contact_row_dot_v(scene, s, c));
        let index = all
            .iter()
            .position(|&o| o == c)
            .expect("a contact of the scene");
        labels.push(ConstraintRow::Contact(index));
    }
    Rows {
        labels,
        j: stacked,
        j_dot_v: DVector::from_vec(j_dot_v),
    }
}

/// The index-1 equations with the `active` contacts held: M v̇ = F + Jᵀ λ + Gᵀ μ with
/// [J; G] v̇ + [J̇ v; Ġ v] = 0. The multipliers are λ (in [`constraint_rows`] order), then μ,
/// one normal force per active contact in `active`'s order (≥ 0 while it pushes).
pub fn accelerations_in_contact(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
) -> Result<Accelerations, RankLoss> {
    accelerations_on(scene, s, held_rows(scene, s, active))
}

/// Each active contact's normal force μ at `s` (in `active`'s order).
pub fn normal_forces(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
) -> Result<Vec<f64>, RankLoss> {
    let acc = accelerations_in_contact(scene, s, active)?;
    let first = acc.multipliers.len() - active.len();
    Ok(acc.multipliers.as_slice()[first..].to_vec())
}

/// dy/dt of y = (q, v) with the `active` contacts held ([`accelerations_in_contact`]).
pub fn rhs_in_contact(
    scene: &BodiesScene,
    active: &[Contact],
    y: &DVector<f64>,
) -> Result<DVector<f64>, RankLoss> {
    let s = BodiesState::from_vector(scene, y);
    let acc = accelerations_in_contact(scene, &s, active)?;
    Ok(state_rate(y, &acc.dv))
}

/// The impact law of contact `c` ([`crate::bodies::impact`]) at restitution `e`, through the
/// knife edges, the joints and the `active` contacts: G_A u⁺ = G_A u⁻ for those, as for J.
pub fn impact_in_contact(
    scene: &BodiesScene,
    s: &BodiesState,
    c: Contact,
    active: &[Contact],
    e: f64,
) -> Result<BodiesState, NoImpact> {
    let rows = held_rows(scene, s, active);
    impact_through(scene, s, c, (rows.j, rows.labels), e)
}
