//! The velocity constraints J(q) v = 0: knife edges and revolutes, their J̇ v, residuals and
//! gaps, and the factor of J M⁻¹ Jᵀ that refuses dependent rows.

use nalgebra::{DMatrix, DVector, Vector2, linalg::Cholesky};

use super::error::{ConstraintRow, RankLoss};
use super::scene::BodiesScene;
use super::state::{BodiesState, perp, rotate};

/// A pivot of the Cholesky factor of J M⁻¹ Jᵀ below this fraction of its row's diagonal
/// (L_ii² / A_ii) means the row depends on the rows before it, to about 1e-5 rad: beyond
/// round-off (1e-16) by far, and still far from any scene whose rows are independent by
/// construction.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// The rows of J, in order: every knife edge, then both axes of every revolute, then every
/// steering.
pub fn constraint_rows(scene: &BodiesScene) -> Vec<ConstraintRow> {
    let knives = (0..scene.knife_edges().len()).map(ConstraintRow::KnifeEdge);
    let joints = (0..scene.revolutes().len())
        .flat_map(|revolute| (0..2).map(move |axis| ConstraintRow::Revolute { revolute, axis }));
    let steers = (0..scene.steerings().len()).map(ConstraintRow::Steering);
    knives.chain(joints).chain(steers).collect()
}

/// What each row of J v holds at `s.time`: δ̇(t) for a steering, 0 for the others.
pub fn row_targets(scene: &BodiesScene, s: &BodiesState) -> DVector<f64> {
    let rows = constraint_rows(scene);
    DVector::from_iterator(
        rows.len(),
        rows.iter().map(|row| match *row {
            ConstraintRow::Steering(k) => scene.steerings()[k].at(s.time).rate,
            _ => 0.0,
        }),
    )
}

/// A knife edge's world normal n = R perp(b).
fn knife_normal(scene: &BodiesScene, s: &BodiesState, k: usize) -> Vector2<f64> {
    let e = &scene.knife_edges()[k];
    rotate(s.bodies[e.body].angle, perp(e.blade))
}

/// Adds `sign` · [I₂, perp(R a)] (axis `axis`) of body `i` to `row`, unless `i` is fixed.
fn add_anchor(
    scene: &BodiesScene,
    s: &BodiesState,
    i: usize,
    a: Vector2<f64>,
    sign: f64,
    axis: usize,
    row: &mut [f64],
) {
    if let Some(o) = scene.dof(i) {
        row[o + axis] += sign;
        row[o + 2] += sign * perp(rotate(s.bodies[i].angle, a))[axis];
    }
}

/// J(q) on the dynamic bodies' dofs (a fixed body's part of a row dropped). A knife edge's row
/// is [nᵀ, b · p] on its body; a revolute's two rows are [I₂, perp(R₀ a₀)] on its first body
/// and −[I₂, perp(R₁ a₁)] on its second.
pub fn jacobian(scene: &BodiesScene, s: &BodiesState) -> DMatrix<f64> {
    let rows = constraint_rows(scene);
    let mut j = DMatrix::zeros(rows.len(), scene.dof_count());
    for (r, row) in rows.iter().enumerate() {
        let mut entries = vec![0.0; scene.dof_count()];
        match *row {
            ConstraintRow::KnifeEdge(k) => {
                let e = &scene.knife_edges()[k];
                let o = scene.dof(e.body).expect("a knife edge's body is dynamic");
                let n = knife_normal(scene, s, k);
                entries[o..o + 3].copy_from_slice(&[n.x, n.y, e.blade.dot(&e.point)]);
            }
            ConstraintRow::Revolute { revolute, axis } => {
                let joint = &scene.revolutes()[revolute];
                for (side, sign) in [(0, 1.0), (1, -1.0)] {
                    let (i, a) = (joint.bodies[side], joint.anchors[side]);
                    add_anchor(scene, s, i, a, sign, axis, &mut entries);
                }
            }
            ConstraintRow::Steering(k) => {
                let joint = &scene.revolutes()[scene.steerings()[k].revolute];
                for (side, sign) in [(0, -1.0), (1, 1.0)] {
                    if let Some(o) = scene.dof(joint.bodies[side]) {
                        entries[o + 2] += sign;
                    }
                }
            }
            // Not among `constraint_rows`: the active contacts' rows are stacked after these
            // ([`crate::bodies::accelerations_in_contact`]).
            ConstraintRow::Contact(_) => {}
        }
        j.row_mut(r).copy_from_slice(&entries);
    }
    j
}

/// J̇ v − ċ, c the rows' targets ([`row_targets`]): ω perp(n) · v for a knife edge;
/// −ω₀² R₀ a₀ + ω₁² R₁ a₁ for a revolute's two rows; −δ̈(t) for a steering (its J is
/// constant), so that J v̇ + (J̇ v − ċ) = 0 keeps J v = c.
pub fn jacobian_dot_v(scene: &BodiesScene, s: &BodiesState) -> DVector<f64> {
    let rows = constraint_rows(scene);
    DVector::from_iterator(
        rows.len(),
        rows.iter().map(|row| match *row {
            ConstraintRow::KnifeEdge(k) => {
                let b = &s.bodies[scene.knife_edges()[k].body];
                b.omega * perp(knife_normal(scene, s, k)).dot(&b.velocity)
            }
            ConstraintRow::Revolute { revolute, axis } => {
                let joint = &scene.revolutes()[revolute];
                let centripetal = |side: usize| {
                    let b = &s.bodies[joint.bodies[side]];
                    b.omega * b.omega * rotate(b.angle, joint.anchors[side])
                };
                (centripetal(1) - centripetal(0))[axis]
            }
            ConstraintRow::Steering(k) => -scene.steerings()[k].at(s.time).acceleration,
            ConstraintRow::Contact(_) => 0.0,
        }),
    )
}

/// Each knife edge's residual n · v_P: its blade point's velocity across the blade (unit n).
pub fn knife_edge_residuals(scene: &BodiesScene, s: &BodiesState) -> Vec<f64> {
    (scene.knife_edges().iter().enumerate())
        .map(|(k, e)| knife_normal(scene, s, k).dot(&s.bodies[e.body].point_velocity(e.point)))
        .collect()
}

/// Each knife edge's slip angle: the angle between its blade and its point's velocity,
/// atan2(|n · v_P|, |t · v_P|) in [0, π/2] (a car's drift angle at a skidding axle; 0 for a
/// point at rest).
pub fn knife_edge_slip_angles(scene: &BodiesScene, s: &BodiesState) -> Vec<f64> {
    (scene.knife_edges().iter().enumerate())
        .map(|(k, e)| {
            let n = knife_normal(scene, s, k);
            let v = s.bodies[e.body].point_velocity(e.point);
            let along = Vector2::new(n.y, -n.x).dot(&v);
            n.dot(&v).abs().atan2(along.abs())
        })
        .collect()
}

/// Each revolute's gap: the distance between its two anchors in the world.
pub fn revolute_gaps(scene: &BodiesScene, s: &BodiesState) -> Vec<f64> {
    (scene.revolutes().iter())
        .map(|r| {
            let at = |side: usize| s.bodies[r.bodies[side]].point(r.anchors[side]);
            (at(0) - at(1)).norm()
        })
        .collect()
}

/// The last pivot ratio L_kk² / A_kk of the Cholesky factor of `a` restricted to `rows`
/// (0 when it fails or the row is zero).
fn last_pivot_ratio(a: &DMatrix<f64>, rows: &[usize]) -> f64 {
    let sub = a.select_rows(rows).select_columns(rows);
    let last = rows.len() - 1;
    let diagonal = sub[(last, last)];
    match Cholesky::new(sub) {
        Some(c) if diagonal > 0.0 => c.l_dirty()[(last, last)].powi(2) / diagonal,
        _ => 0.0,
    }
}

/// The Cholesky factor of A = J M⁻¹ Jᵀ (`m` the mass diagonal), or the rows that depend on
/// the rows before them.
pub fn factor(
    scene: &BodiesScene,
    j: &DMatrix<f64>,
    m: &DVector<f64>,
) -> Result<Cholesky<f64, nalgebra::Dyn>, RankLoss> {
    factor_rows(constraint_rows(scene), j, m)
}

/// [`factor`] for the rows `labels` of `j` (the knife edges and revolutes, then any active
/// contacts), which name the dependent ones.
pub fn factor_rows(
    labels: Vec<ConstraintRow>,
    j: &DMatrix<f64>,
    m: &DVector<f64>,
) -> Result<Cholesky<f64, nalgebra::Dyn>, RankLoss> {
    let j_minv = DMatrix::from_fn(j.nrows(), j.ncols(), |r, c| j[(r, c)] / m[c]);
    let a = &j_minv * j.transpose();
    if let Some(c) = Cholesky::new(a.clone()) {
        let l = c.l_dirty();
        if (0..a.nrows()).all(|i| l[(i, i)].powi(2) >= RANK_TOLERANCE * a[(i, i)]) {
            return Ok(c);
        }
    }
    let (mut kept, mut dependent) = (Vec::new(), Vec::new());
    for (r, label) in labels.into_iter().enumerate() {
        kept.push(r);
        if last_pivot_ratio(&a, &kept) < RANK_TOLERANCE {
            kept.pop();
            dependent.push(label);
        }
    }
    Err(RankLoss { rows: dependent })
}

/// How far one body's velocity moved in the projection.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VelocityMove {
    /// |Δv| of the centre of mass.
    pub linear: f64,
    /// |Δω|.
    pub angular: f64,
}

/// The projected state and how far each body's velocity moved (by body index; zero for fixed
/// bodies).
#[derive(Clone, Debug, PartialEq)]
pub struct Projection {
    /// The state with J v = 0.
    pub state: BodiesState,
    /// By body index.
    pub moved: Vec<VelocityMove>,
}

/// The velocities projected onto J v = c in the kinetic metric (c = [`row_targets`]: 0 but
/// for the steerings' δ̇), the nearest feasible ones in ‖·‖_M:
/// v ← v − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ (J v − c). Positions are kept. A knife edge with a lateral
/// force limit is left out of J: a finite force gives no impulse, so its slip stays, and the
/// blade skids on it ([`crate::bodies::start_modes`]).
pub fn project_velocities(scene: &BodiesScene, s: &BodiesState) -> Result<Projection, RankLoss> {
    let (mut j, m) = (jacobian(scene, s), scene.mass_diagonal());
    let mut labels = constraint_rows(scene);
    let mut targets = row_targets(scene, s);
    if scene.has_lateral_limits() {
        let edges = scene.knife_edges();
        let kept: Vec<usize> = (0..j.nrows())
            .filter(|&r| edges.get(r).is_none_or(|e| e.max_lateral_force.is_none()))
            .collect();
        labels = kept.iter().map(|&r| labels[r]).collect();
        j = j.select_rows(&kept);
        targets = targets.select_rows(&kept);
    }
    let v = s.velocities(scene);
    let mut projected = v.clone();
    if j.nrows() > 0 {
        let mu = factor_rows(labels, &j, &m)?.solve(&(&j * &v - targets));
        let correction = j.transpose() * mu;
        projected -= correction.component_div(&m);
    }
    let state = s.with_velocities(scene, &projected);
    let moved = (s.bodies.iter().zip(&state.bodies))
        .map(|(a, b)| VelocityMove {
            linear: (a.velocity - b.velocity).norm(),
            angular: (a.omega - b.omega).abs(),
        })
        .collect();
    Ok(Projection { state, moved })
}
