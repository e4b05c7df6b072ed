//! Blades that skid: a knife edge with a lateral force limit F holds while the force its row
//! needs is within F; beyond it the blade slides, the force −F sign(w) along its row opposing
//! the slip w = J_k v. The blades' modes, the index-1 equations with the skidding rows out of
//! J and their forces in F, the friction's power, and the modes a state settles to.

use nalgebra::DVector;

use super::active::held_rows;
use super::constraints::knife_edge_residuals;
use super::contacts::Contact;
use super::equations::{Accelerations, Rows, accelerations_under, state_rate};
use super::error::RankLoss;
use super::forces::applied_forces;
use super::scene::BodiesScene;
use super::state::BodiesState;
use super::{accelerations_in_contact, jacobian};

/// Whether a knife edge holds (its row is one of J's) or skids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BladeMode {
    /// The row holds: w = 0, its force λ from the equations (|λ| ≤ F for a limited blade).
    Holding,
    /// The blade slides across itself, its slip w of sign `slip`, under the force −F · slip.
    Skidding {
        /// +1 or −1: the sign of the slip w = n · v_P.
        slip: f64,
    },
}

impl BladeMode {
    /// True while it skids.
    pub fn skids(self) -> bool {
        matches!(self, Self::Skidding { .. })
    }
}

/// Every knife edge holding.
pub fn holding(scene: &BodiesScene) -> Vec<BladeMode> {
    vec![BladeMode::Holding; scene.knife_edges().len()]
}

/// The force along knife edge `k`'s row while it skids, −F · slip; None while it holds.
fn skid_force(scene: &BodiesScene, k: usize, mode: BladeMode) -> Option<f64> {
    match mode {
        BladeMode::Holding => None,
        BladeMode::Skidding { slip } => {
            let limit = scene.knife_edges()[k].max_lateral_force;
            Some(-slip * limit.expect("only a limited blade skids"))
        }
    }
}

/// The skidding blades' generalised force Σ J_kᵀ (−F_k · slip_k), on the dofs.
pub fn friction_forces(scene: &BodiesScene, s: &BodiesState, modes: &[BladeMode]) -> DVector<f64> {
    let j = jacobian(scene, s);
    let mut f = DVector::zeros(scene.dof_count());
    for (k, &mode) in modes.iter().enumerate() {
        if let Some(force) = skid_force(scene, k, mode) {
            f += j.row(k).transpose() * force;
        }
    }
    f
}

/// The power of the skidding blades' forces on the bodies, Σ (−F_k · slip_k) w_k: −Σ F_k |w_k|
/// while each slip keeps its sign, the rate at which friction takes energy.
pub fn friction_power(scene: &BodiesScene, s: &BodiesState, modes: &[BladeMode]) -> f64 {
    let w = knife_edge_residuals(scene, s);
    (modes.iter().enumerate())
        .filter_map(|(k, &mode)| skid_force(scene, k, mode).map(|f| f * w[k]))
        .sum()
}

/// `rows` without the skidding blades' (a knife edge's row is row k of J).
fn without_skidding(rows: Rows, modes: &[BladeMode]) -> Rows {
    let kept: Vec<usize> = (0..rows.j.nrows())
        .filter(|&r| modes.get(r).is_none_or(|m| !m.skids()))
        .collect();
    Rows {
        labels: kept.iter().map(|&r| rows.labels[r]).collect(),
        j: rows.j.select_rows(&kept),
        j_dot_v: rows.j_dot_v.select_rows(&kept),
    }
}

/// The index-1 equations with the `active` contacts held and the blades in `modes`: a
/// skidding blade's row leaves J and its force −F · slip joins F. The multipliers are laid out
/// as [`accelerations_in_contact`]'s, a skidding blade's entry its force −F · slip: entry k is
/// knife edge k's lateral force in either mode. With every blade holding, exactly
/// [`accelerations_in_contact`].
pub fn accelerations_skidding(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
    modes: &[BladeMode],
) -> Result<Accelerations, RankLoss> {
    if !modes.iter().any(|m| m.skids()) {
        return accelerations_in_contact(scene, s, active);
    }
    let all = held_rows(scene, s, active);
    let total = all.j.nrows();
    let force = applied_forces(scene, s) + friction_forces(scene, s, modes);
    let acc = accelerations_under(scene, without_skidding(all, modes), force)?;
    let mut held = acc.multipliers.iter();
    let multipliers = DVector::from_iterator(
        total,
        (0..total).map(
            |r| match modes.get(r).and_then(|&m| skid_force(scene, r, m)) {
                Some(force) => force,
                None => *held.next().expect("a held row's multiplier"),
            },
        ),
    );
    Ok(Accelerations {
        dv: acc.dv,
        multipliers,
    })
}

/// Each active contact's normal force at `s` with the blades in `modes` (in `active`'s order).
pub fn normal_forces_skidding(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
    modes: &[BladeMode],
) -> Result<Vec<f64>, RankLoss> {
    let acc = accelerations_skidding(scene, s, active, modes)?;
    let first = acc.multipliers.len() - active.len();
    Ok(acc.multipliers.as_slice()[first..].to_vec())
}

/// dy/dt of y = (q, v) with the `active` contacts held and the blades in `modes`.
pub fn rhs_skidding(
    scene: &BodiesScene,
    active: &[Contact],
    modes: &[BladeMode],
    y: &DVector<f64>,
) -> Result<DVector<f64>, RankLoss> {
    let s = BodiesState::from_vector(scene, y);
    let acc = accelerations_skidding(scene, &s, active, modes)?;
    Ok(state_rate(y, &acc.dv))
}

/// The modes at the start `s`: a limited blade whose blade point slides (w ≠ 0) skids that
/// way (no finite force stops a slip at once), the rest hold; then [`settle_modes`].
pub fn start_modes(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
) -> Result<Vec<BladeMode>, RankLoss> {
    let w = knife_edge_residuals(scene, s);
    let modes: Vec<BladeMode> = (scene.knife_edges().iter().zip(&w))
        .map(|(e, &w)| match e.max_lateral_force {
            Some(_) if w != 0.0 => BladeMode::Skidding { slip: w.signum() },
            _ => BladeMode::Holding,
        })
        .collect();
    settle_modes(scene, s, active, modes)
}

/// The modes `modes` settled at `s`: while some holding blade needs more than its limit, the
/// one that needs the most (relative to its limit) skids, its slip −sign λ (the way the force
/// it cannot give would have held it), and the others' forces are solved again. Skidding blades
/// stay so: each round adds one, so at most one round per blade.
pub fn settle_modes(
    scene: &BodiesScene,
    s: &BodiesState,
    active: &[Contact],
    mut modes: Vec<BladeMode>,
) -> Result<Vec<BladeMode>, RankLoss> {
    loop {
        let lambda = accelerations_skidding(scene, s, active, &modes)?.multipliers;
        let worst = (scene.knife_edges().iter().enumerate())
            .filter(|(k, _)| !modes[*k].skids())
            .filter_map(|(k, e)| e.max_lateral_force.map(|f| (k, lambda[k].abs() / f)))
            .filter(|&(_, excess)| excess > 1.0)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((k, _)) = worst else {
            return Ok(modes);
        };
        modes[k] = BladeMode::Skidding {
            slip: -lambda[k].signum(),
        };
    }
}
