//! One group of joints that share dynamic bodies, solved on its own: the projection, and the
//! two stages of the geometric step around rapier's drift.

use nalgebra::Vector2;

use super::RANK_TOLERANCE;
use super::forces::{BodyPoses, ForceField};
use super::snapshot::{BodyState, JointSlots, Pose, Row, RowGradient, Vel};
use crate::engine::dense;

/// Newton iterations allowed for the mid-step equations (2–4 are used).
const MAX_NEWTON: usize = 12;

/// Residual of the mid-step equations, relative to the size of their terms, at which Newton
/// stops. It only sets the drift's direction (the end of the step projects exactly), so
/// 1e-12 moves a body by 1e-12 · h |v| per step.
const NEWTON_TOLERANCE: f64 = 1e-12;

/// Why a group's solve failed, in the group's own indices; the set names the joints.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum GroupFailure {
    /// These rows are dependent (the last one found so, and those it combines).
    Dependent { rows: Vec<usize>, pivot: f64 },
    /// The mid-step equations kept this residual.
    NotConverged { residual: f64 },
    /// A body's velocity or a row went non-finite.
    NonFinite { slot: usize },
    /// A row without a geometric step (v1 · v2 = 0).
    Unsupported { row: usize },
}

/// Buffers for one group's solve, reused for every group and every step.
#[derive(Clone, Debug, Default)]
pub(super) struct GroupSolver {
    /// The group's bodies as loaded.
    pub states: Vec<BodyState>,
    /// The velocities being built; the result of each stage.
    pub vel: Vec<Vel>,
    /// Multipliers of the last stage, per row: the impulses along the rows.
    pub impulse: Vec<f64>,
    /// Half the step's kick, h/2 M⁻¹ F, with the forces at the predicted mid-step: the start
    /// applies it before the drift and the end after it.
    pub kick: Vec<Vel>,
    poses: Vec<Pose>,
    u: Vec<Vel>,
    rows: Vec<Row>,
    rows0: Vec<Row>,
    grads: Vec<RowGradient>,
    g: Vec<f64>,
    g0: Vec<f64>,
    jac: Vec<f64>,
    rhs: Vec<f64>,
    scales: Vec<f64>,
    factor: dense::Factor,
    mu: Vec<f64>,
    col: Vec<f64>,
}

/// ½ vᵀ M v of a group's velocities.
fn kinetic(states: &[BodyState], vel: &[Vel]) -> f64 {
    states.iter().zip(vel).map(|(s, v)| s.kinetic(*v)).sum()
}

/// Makes `v` n long, keeping what it holds (every buffer is written before it is read).
fn fit<T: Clone + Default>(v: &mut Vec<T>, n: usize) {
    if v.len() != n {
        v.resize(n, T::default());
    }
}

/// G = J M⁻¹ Kᵀ of two row lists into `g` (row-major, rows.len() × other.len()).
fn gram(states: &[BodyState], rows: &[Row], other: &[Row], g: &mut [f64]) {
    let m = other.len();
    for (i, ri) in rows.iter().enumerate() {
        for (j, rj) in other.iter().enumerate() {
            let mut s = 0.0;
            ri.each(|a| {
                let st = &states[a.slot];
                let (wl, wa) = (st.inv_mass.component_mul(&a.lin), st.inv_inertia * a.ang);
                rj.each(|b| {
                    if b.slot == a.slot {
                        s += wl.dot(&b.lin) + wa * b.ang;
                    }
                });
            });
            g[i * m + j] = s;
        }
    }
}

/// vel += M⁻¹ Jᵀ λ.
fn respond(states: &[BodyState], rows: &[Row], lambda: &[f64], vel: &mut [Vel]) {
    for (r, &l) in rows.iter().zip(lambda) {
        r.each(|e| {
            let d = states[e.slot].respond(e.lin * l, e.ang * l);
            vel[e.slot] = vel[e.slot].plus(d);
        });
    }
}

/// Scales the dynamic bodies' velocities by `s` (the others move as they are told).
fn scale_dynamic(states: &[BodyState], vel: &mut [Vel], s: f64) {
    for (st, v) in states.iter().zip(vel) {
        if st.dynamic {
            *v = v.scaled(s);
        }
    }
}

/// √(a / b), or 1 where b vanishes (nothing moves: nothing to keep).
fn ratio_root(a: f64, b: f64) -> f64 {
    if b > 0.0 { (a / b).sqrt() } else { 1.0 }
}

impl GroupSolver {
    /// Sizes the buffers for `m` rows; the states must be loaded.
    fn prepare(&mut self, m: usize) {
        let k = self.states.len();
        self.poses.clear();
        self.poses.extend(self.states.iter().map(|s| s.pose));
        self.vel.clear();
        self.vel.extend(self.states.iter().map(|s| s.vel));
        fit(&mut self.u, k);
        fit(&mut self.kick, k);
        fit(&mut self.rows, m);
        fit(&mut self.rows0, m);
        fit(&mut self.grads, m);
        for v in [&mut self.g, &mut self.g0, &mut self.jac] {
            fit(v, m * m);
        }
        for v in [&mut self.rhs, &mut self.scales, &mut self.mu, &mut self.col] {
            fit(v, m);
        }
        fit(&mut self.impulse, m);
        self.impulse.iter_mut().for_each(|x| *x = 0.0);
    }

    /// Rows of `joints` at `poses` and the current `vel` into `rows`; G factored into `g`.
    fn rows_and_factor(&mut self, joints: &[JointSlots]) -> Result<(), GroupFailure> {
        for (r, j) in self.rows.iter_mut().zip(joints) {
            *r = j.row(&self.states, &self.poses, &self.vel);
        }
        let m = joints.len();
        gram(&self.states, &self.rows, &self.rows, &mut self.g);
        if let Some(i) = self.g.iter().position(|x| !x.is_finite()) {
            let slot = self.rows[i / m.max(1)].entries[0].map_or(0, |e| e.slot);
            return Err(GroupFailure::NonFinite { slot });
        }
        self.g0.copy_from_slice(&self.g);
        self.factor =
            dense::factor_spd(&mut self.g, &mut self.scales, m, RANK_TOLERANCE).map_err(|dep| {
                let mut coef = vec![0.0; m];
                dense::dependency(&self.g, dep, m, &mut coef);
                let big = coef.iter().fold(0.0f64, |a, c| a.max(c.abs()));
                let mut rows: Vec<usize> = (0..dep.row)
                    .filter(|&i| coef[i].abs() > 1e-6 * big)
                    .collect();
                rows.push(dep.row);
                GroupFailure::Dependent {
                    rows,
                    pivot: dep.pivot,
                }
            })?;
        Ok(())
    }

    /// Projects `vel` (or `kick`) M-orthogonally onto the factored rows; the multipliers are
    /// added to `impulse`.
    fn project_onto_rows(&mut self, kick: bool) {
        let m = self.rows.len();
        let v = if kick { &mut self.kick } else { &mut self.vel };
        for (i, r) in self.rows.iter().enumerate() {
            self.rhs[i] = -r.apply(v);
        }
        dense::solve_factored(&self.g, &self.scales, self.factor, &mut self.rhs, m);
        respond(&self.states, &self.rows, &self.rhs, v);
        for (imp, l) in self.impulse.iter_mut().zip(&self.rhs) {
            *imp += l;
        }
    }

    /// The projection: the velocities onto the rows where the bodies are.
    pub fn project(&mut self, joints: &[JointSlots]) -> Result<(), GroupFailure> {
        self.prepare(joints.len());
        self.rows_and_factor(joints)?;
        self.project_onto_rows(false);
        self.check_finite()
    }

    /// The velocities kicked by `h` times the field's forces where the bodies are (the
    /// projection integrator's kick; rapier applies gravity and user forces itself).
    pub fn field_kick(&mut self, h: f64, field: &dyn ForceField) {
        self.prepare(0);
        let at = BodyPoses::new(&self.states, &self.poses);
        for (slot, st) in self.states.iter().enumerate() {
            let (f, t) = field.force(st.handle, &at);
            self.vel[slot] = self.vel[slot].plus(st.respond(f, t).scaled(h));
        }
    }

    /// `kick` = h/2 M⁻¹ F with the forces at the current `poses`.
    fn half_kick(&mut self, h: f64, field: &dyn ForceField) {
        let at = BodyPoses::new(&self.states, &self.poses);
        for (slot, st) in self.states.iter().enumerate() {
            let (f, t) = field.force(st.handle, &at);
            self.kick[slot] = st.respond(st.force + f, st.torque + t).scaled(0.5 * h);
        }
    }

    /// Start of the geometric step: half a kick with the forces at the predicted mid-step
    /// poses q₀ + h/2 v₀ (kept in `kick` for the end), projected onto the blades here; then
    /// the mid-step turn (see [`Self::turn`]). Leaves the drift velocity in `vel`.
    /// `mu` is the mid-step turn's multipliers of the group's last step (zeros at first): the
    /// start of Newton's method, and where its result goes.
    pub fn start(
        &mut self,
        joints: &[JointSlots],
        h: f64,
        field: &dyn ForceField,
        mu: &mut [f64],
    ) -> Result<(), GroupFailure> {
        if let Some(row) = joints.iter().position(|j| !j.is_geometric()) {
            return Err(GroupFailure::Unsupported { row });
        }
        self.prepare(joints.len());
        for (p, st) in self.poses.iter_mut().zip(&self.states) {
            *p = st.pose.drifted(st.vel, 0.5 * h);
        }
        self.half_kick(h, field);
        for (v, k) in self.vel.iter_mut().zip(&self.kick) {
            *v = v.plus(*k);
        }
        for (p, st) in self.poses.iter_mut().zip(&self.states) {
            *p = st.pose;
        }
        self.rows_and_factor(joints)?;
        self.project_onto_rows(false);
        std::mem::swap(&mut self.rows0, &mut self.rows);
        self.mu.copy_from_slice(mu);
        self.turn(joints, h)?;
        mu.copy_from_slice(&self.mu);
        // The impulses lie along the rows where the step started.
        std::mem::swap(&mut self.rows0, &mut self.rows);
        self.check_finite()
    }

    /// The mid-step turn: u = w + M⁻¹ A₀ᵀ μ scaled back to w's kinetic energy, v_d = s u,
    /// with ½ (A(q₀) + A(q₀ + h v_d)) u = 0, by Newton's method on μ.
    fn turn(&mut self, joints: &[JointSlots], h: f64) -> Result<(), GroupFailure> {
        let m = joints.len();
        let kinetic_w = kinetic(&self.states, &self.vel);
        let mut residual = f64::INFINITY;
        let mut scale = 0.0f64;
        for iteration in 0..MAX_NEWTON {
            let (s, kinetic_u) = self.drift_velocity(kinetic_w);
            for (p, (st, u)) in self.poses.iter_mut().zip(self.states.iter().zip(&self.u)) {
                let vd = if st.dynamic { u.scaled(s) } else { *u };
                *p = st.pose.drifted(vd, h);
            }
            for (i, joint) in joints.iter().enumerate() {
                let (row, grad) = joint
                    .knife_row_and_gradient(&self.states, &self.poses, &self.u)
                    .ok_or(GroupFailure::Unsupported { row: i })?;
                self.rows[i] = row;
                self.grads[i] = grad;
                let a0u = self.rows0[i].apply(&self.u);
                self.rhs[i] = -(a0u + row.apply(&self.u));
                self.col[i] = a0u;
                if iteration == 0 {
                    scale = scale.max(row.magnitude(&self.u));
                }
            }
            residual = self.rhs.iter().fold(0.0f64, |a, r| a.max(r.abs()));
            if !residual.is_finite() {
                return Err(GroupFailure::NonFinite { slot: 0 });
            }
            let tolerance = NEWTON_TOLERANCE * scale.max(f64::MIN_POSITIVE);
            if residual <= tolerance {
                self.accept(s);
                return Ok(());
            }
            self.jacobian(h, s, kinetic_u);
            if dense::solve_general(&mut self.jac, &mut self.rhs, m).is_none() {
                break;
            }
            // The update's own effect on the rows, G₀ δμ. Newton converges quadratically: once
            // the update is below √tolerance of the terms, the residual after it is below the
            // tolerance, and needs no second evaluation (the fork's errors at dt = 1/60 kept
            // their three digits when this replaced it).
            let mut change = 0.0f64;
            for (i, (mu, d)) in self.mu.iter_mut().zip(&self.rhs).enumerate() {
                *mu += d;
                change = change.max((self.g0[i * m + i] * d).abs());
            }
            if change <= NEWTON_TOLERANCE.sqrt() * scale.max(f64::MIN_POSITIVE) {
                let (s, _) = self.drift_velocity(kinetic_w);
                self.accept(s);
                return Ok(());
            }
        }
        Err(GroupFailure::NotConverged { residual })
    }

    /// u = w + M⁻¹ A₀ᵀ μ into `u` (w in `vel`), and the scale s that gives it w's kinetic
    /// energy.
    fn drift_velocity(&mut self, kinetic_w: f64) -> (f64, f64) {
        self.u.copy_from_slice(&self.vel);
        respond(&self.states, &self.rows0, &self.mu, &mut self.u);
        let kinetic_u = kinetic(&self.states, &self.u);
        (ratio_root(kinetic_w, kinetic_u), kinetic_u)
    }

    /// The drift velocity s u into `vel`, and the turn's impulses.
    fn accept(&mut self, s: f64) {
        for (v, (st, u)) in self.vel.iter_mut().zip(self.states.iter().zip(&self.u)) {
            *v = if st.dynamic { u.scaled(s) } else { *u };
        }
        for (imp, l) in self.impulse.iter_mut().zip(&self.mu) {
            *imp += s * l;
        }
    }

    /// ∂/∂μ of (A₀ + A(q₁)) u into `jac`: A₀ M⁻¹ A₀ᵀ + A₁ M⁻¹ A₀ᵀ, plus the rows' turn with
    /// q₁ = q₀ + h s u, where ∂(s u)/∂μ_j = s M⁻¹ A₀ᵀ e_j + u ∂s/∂μ_j and
    /// ∂s/∂μ_j = −s (A₀ u)_j / (2 T(u)). `col` holds A₀ u.
    fn jacobian(&mut self, h: f64, s: f64, kinetic_u: f64) {
        let m = self.rows.len();
        gram(&self.states, &self.rows, &self.rows0, &mut self.jac);
        for (j, g) in self.jac.iter_mut().zip(&self.g0) {
            *j += g;
        }
        for i in 0..m {
            let grad = &self.grads[i];
            let along_u = grad.apply(&self.states, &self.u);
            for j in 0..m {
                let mut turn = 0.0;
                self.rows0[j].each(|e| {
                    let d = self.states[e.slot].respond(e.lin, e.ang);
                    turn += s * grad.apply_slot(e.slot, d);
                });
                if kinetic_u > 0.0 {
                    turn += -s * self.col[j] / (2.0 * kinetic_u) * along_u;
                }
                self.jac[i * m + j] += h * turn;
            }
        }
    }

    /// End of the geometric step, where rapier's drift took the bodies: the start's half kick
    /// `kick` again, and the turn onto the blades here. The velocity is projected onto the
    /// blades and scaled to the kinetic energy of "turn, then kick": the turn keeps the kinetic
    /// energy of the drift, the kick adds its projected part.
    pub fn end(&mut self, joints: &[JointSlots], kick: &[Vel]) -> Result<(), GroupFailure> {
        self.prepare(joints.len());
        self.kick.copy_from_slice(kick);
        self.rows_and_factor(joints)?;
        let kinetic_drift = kinetic(&self.states, &self.vel);
        self.project_onto_rows(false);
        self.project_onto_rows(true);
        let s1 = ratio_root(kinetic_drift, kinetic(&self.states, &self.vel));
        for (u, (v, k)) in self.u.iter_mut().zip(self.vel.iter().zip(&self.kick)) {
            *u = v.scaled(s1).plus(*k);
        }
        let target = kinetic(&self.states, &self.u);
        for (v, k) in self.vel.iter_mut().zip(&self.kick) {
            *v = v.plus(*k);
        }
        let s = ratio_root(target, kinetic(&self.states, &self.vel));
        scale_dynamic(&self.states, &mut self.vel, s);
        self.check_finite()
    }

    /// The impulse of row `i` in the last stage: on its first body (linear, angular) and on
    /// its second (linear).
    pub fn row_impulse(&self, i: usize) -> (Vector2<f64>, f64, Vector2<f64>) {
        let l = self.impulse[i];
        let [a, b] = self.rows[i].entries;
        let (lin1, ang1) = a.map_or((Vector2::zeros(), 0.0), |e| (e.lin * l, e.ang * l));
        (lin1, ang1, b.map_or(Vector2::zeros(), |e| e.lin * l))
    }

    fn check_finite(&self) -> Result<(), GroupFailure> {
        match self.vel.iter().position(|v| !v.is_finite()) {
            Some(slot) => Err(GroupFailure::NonFinite { slot }),
            None => Ok(()),
        }
    }
}
