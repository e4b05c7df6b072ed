//! One group of joints that share dynamic bodies, solved on its own: the projection, and the
//! two stages of the geometric step around rapier's drift.

use nalgebra::Vector2;

use super::RANK_TOLERANCE;
use super::forces::{BodyPoses, ForceFieldInF64};
use super::joint::JointImpulse;
use super::joint::JointKind;
use super::rapier::math::Vector;
use super::rapier::prelude::RigidBodyHandle;
use super::snapshot::{BodyState, JointSlots, Pose, Row, RowGradient, RowKind, Vel};
use super::{Real, real, wide};
use crate::joints::dense;

/// Newton iterations allowed for the step's equations (1–2 are used).
pub(super) const MAX_NEWTON: usize = 12;

/// Residual of the step's equations, relative to the size of their terms, at which Newton
/// stops. It only sets the drift (the end of the step projects exactly), so 1e-12 moves a
/// body by about 1e-12 · h |v| per step.
pub(super) const NEWTON_TOLERANCE: f64 = 1e-12;

/// The share of a row's terms (Σ |J| |v|, and its rate) that a projection's residual may keep
/// before a second solve takes it off (see [`GroupSolver::project_onto_rows`]): the bound the
/// joints are held to. Below it the first solve stands, as it did before the second was
/// added (a threshold at the round-off, 64 ε, moved the committed scenes, and a second
/// solve of a Chetayev row, which depends on the velocity it projects, is not its own).
pub(super) const REFINE_SHARE: f64 = 1e-9;

/// A piece of the step at most this share of what is left of it (a trial of the time of
/// impact's search) takes a locked axis' motion at first order: its Φ(q₁) − Φ(q₀), from
/// positions rounded to their ulp, would carry a round-off of ε |q| / h into the equations,
/// which at small steps passes Newton's tolerance and sets a skidding row's slip flickering
/// (at dt = 1/3840, a trial of 5e-10 s); the first order's own error there, O(h²) in the
/// equations, moves a trial's end by O(h³).
const LINEAR_PIECE: f64 = 1e-3;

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
    /// A step met too many impacts; the last was this body's.
    ImpactsAccumulate { body: Option<RigidBodyHandle> },
    /// A piece of the geometric step stopped where it began and met nothing there; the
    /// body of the deepest contact at the piece's end, if one was found.
    Stalled { body: Option<RigidBodyHandle> },
    /// The frictional impact law found no impulses (see `friction.rs`): at a contact of this
    /// body's, the sweeps' last relative change (infinite: no consistent stick or slip).
    FrictionUnsolved { slot: usize, residual: f64 },
}

/// Buffers for one group's solve, reused for every group and every step.
#[derive(Clone, Debug, Default)]
pub(super) struct Scratch {
    /// Multipliers of the last stage, per row: the impulses along the rows.
    pub(super) impulse: Vec<f64>,
    /// The poses the rows are taken at (the bodies', or where a stage predicts them).
    pub(super) poses: Vec<Pose>,
    /// Whether the last projection moved the poses onto rapier's joints.
    pub(super) settled: bool,
    /// The buffers of that projection (see [`super::settle`]).
    pub(super) subset: SubsetScratch,
    pub(super) u: Vec<Vel>,
    /// The velocities a projection was given, for its check of the second solve.
    pub(super) given: Vec<Vel>,
    pub(super) rows: Vec<Row>,
    rows0: Vec<Row>,
    grads: Vec<RowGradient>,
    pub(super) g: Vec<f64>,
    pub(super) g0: Vec<f64>,
    pub(super) jac: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    pub(super) scales: Vec<f64>,
    pub(super) factor: dense::Factor,
    pub(super) mu: Vec<f64>,
    pub(super) col: Vec<f64>,
    /// Per row: its lateral force limit (infinite for none), whether it skids in the current
    /// stage (0 holding, else the sign of its force), and its value at the step's end.
    pub(super) limits: Vec<f64>,
    /// Per row: a held contact's friction row's μ and number of normal rows (its limit μ
    /// times the normal forces of the rows before it), else 0.
    pub(super) frictions: Vec<(f64, usize)>,
    /// Per row: whether it is a held contact's normal, released where its force would pull.
    pub(super) unilateral: Vec<bool>,
    /// Per row: how often the current solve released it (`release.rs`).
    pub(super) releases: Vec<u8>,
    /// Per row: the rate its velocity must have (a steered angle's δ̇), else 0.
    pub(super) rates: Vec<f64>,
    pub(super) slides: Vec<f64>,
    pub(super) slips: Vec<f64>,
    /// Where the current piece of the step starts (the bodies' poses and velocities unless an
    /// impact split the step).
    pub(super) q0: Vec<Pose>,
    pub(super) v0: Vec<Vel>,
    /// What is left of the step from `q0`: a piece shorter than it (a trial of the time of
    /// impact's search) takes back only its share of the locked axes' error there (`phi0`),
    /// so that a short trial does not demand the whole take-back (an impulse without bound
    /// as the trial shrinks), and the trials' motions are one motion cut short.
    pub(super) horizon: f64,
    pub(super) phi0: Vec<f64>,
    /// The share of `phi0` the current piece leaves at its end, 1 − length / horizon (0 for
    /// a piece to the end of the step).
    keep: f64,
    /// The multipliers at the start of the current piece: each trial starts from them, not
    /// from the last trial's (whose force, over a short trial, can be far larger).
    pub(super) warm: Vec<f64>,
    /// Poses where contacts are looked for, and the contacts found there.
    pub(super) probe: Vec<Pose>,
    pub(super) contacts: Vec<super::contacts::ObstacleContact>,
    /// The contacts that touch at the current piece's start without closing (within the
    /// touch tolerance): the search for the next impact counts them only once they go in
    /// beyond it, and then they are pressed (a box pushed by a robot, through another box);
    /// one that opens never stops the search.
    pub(super) grazing: Vec<super::contacts::ContactId>,
    /// The grazing contacts this step's motion took in that could not be held: the rest of
    /// the step's searches pass them by (`impact.rs`).
    pub(super) passed: Vec<super::contacts::ContactId>,
    /// The contacts held at the current piece's start, and whether each holds a point (a
    /// disk's), with a disk's contacts already in without closing: another feature of such a
    /// pair does not stop the search (`impact.rs`).
    pub(super) covering: Vec<(super::contacts::ContactId, bool)>,
    /// The last slide set Newton solved, with its λ and slips (`skid.rs`).
    pub(super) solved: SolvedSlides,
    /// Whether Newton takes the friction rows' turn with q₁, and its active set releases the
    /// normals that pull (`skid.rs`, `release.rs`: only where it failed without, and in the
    /// pieces after such a solve released one).
    pub(super) exact_friction: bool,
    /// The (bodies, rows) the buffers were last sized for.
    sized: (usize, usize),
}

/// A solved slide set of the step's equations: per row, whether it slides, its λ and slip.
#[derive(Clone, Debug, Default)]
pub(super) struct SolvedSlides {
    pub slides: Vec<f64>,
    pub mu: Vec<f64>,
    pub slips: Vec<f64>,
}

/// The buffers of a solve of some of a group's rows apart from the rest: the projection of
/// poses onto rapier's joints (`settle.rs`: the locked rows, −Φ then ν, the moves M⁻¹Gᵀν)
/// and the holding rows' second solve (`refine.rs`: what they left, then its multipliers).
/// The rows' indices, their rows, G M⁻¹ Gᵀ and its scales.
#[derive(Clone, Debug, Default)]
pub(super) struct SubsetScratch {
    pub picked: Vec<usize>,
    pub rows: Vec<Row>,
    pub g: Vec<f64>,
    pub scales: Vec<f64>,
    pub phi: Vec<f64>,
    pub moves: Vec<Vel>,
}

/// One group's solve: the scratch buffers, and the group's bodies as the set gathered them.
pub(super) struct GroupSolver<'a> {
    pub(super) s: &'a mut Scratch,
    /// The group's bodies as loaded.
    pub(super) states: &'a [BodyState],
    /// The velocities being built (the bodies' own on entry); the result of each stage.
    pub(super) vel: &'a mut [Vel],
    /// Half the step's kick, h/2 M⁻¹ F, with the forces at the predicted mid-step: the start
    /// computes it before the drift and the end applies it again after it.
    pub(super) kick: &'a mut [Vel],
    /// Every row on a body of its own (see [`super::groups::Group`]).
    pub(super) diagonal: bool,
}

/// Makes `v` n long, keeping what it holds (every buffer is written before it is read).
fn fit<T: Clone + Default>(v: &mut Vec<T>, n: usize) {
    if v.len() != n {
        v.resize(n, T::default());
    }
}

/// G = J M⁻¹ Kᵀ of two row lists into `g` (row-major, rows.len() × other.len()).
pub(super) fn gram(states: &[BodyState], rows: &[Row], other: &[Row], g: &mut [f64]) {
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

/// A row's rate less its value, as the projection's right-hand side (the value alone, negated,
/// for the rows with no rate: the same bits as before rates were).
#[inline]
pub(super) fn target_minus(rate: f64, value: f64) -> f64 {
    if rate == 0.0 { -value } else { rate - value }
}

/// vel += M⁻¹ Jᵀ λ.
#[inline]
pub(super) fn respond(states: &[BodyState], rows: &[Row], lambda: &[f64], vel: &mut [Vel]) {
    for (r, &l) in rows.iter().zip(lambda) {
        r.each(|e| {
            let d = states[e.slot].respond(e.lin * l, e.ang * l);
            vel[e.slot] = vel[e.slot].plus(d);
        });
    }
}

/// Row `i`'s entry of J M⁻¹ Jᵀ on the diagonal, refused if it is not finite or not positive.
#[inline(always)]
pub(super) fn diagonal_entry(
    states: &[BodyState],
    row: &Row,
    i: usize,
) -> Result<f64, GroupFailure> {
    let mut d = 0.0;
    row.each(|e| {
        let st = &states[e.slot];
        d += e.lin.dot(&st.inv_mass.component_mul(&e.lin)) + st.inv_inertia * e.ang * e.ang;
    });
    if !d.is_finite() {
        let slot = row.entries[0].map_or(0, |e| e.slot);
        return Err(GroupFailure::NonFinite { slot });
    }
    if d <= 0.0 {
        return Err(GroupFailure::Dependent {
            rows: vec![i],
            pivot: 0.0,
        });
    }
    Ok(d)
}

/// Factors the Gram matrix `g` of `rows` (m × m, from [`gram`]) in place, refusing a
/// non-finite entry and dependent rows (named with the rows they combine).
pub(super) fn factor_gram(
    rows: &[Row],
    g: &mut [f64],
    scales: &mut [f64],
) -> Result<dense::Factor, GroupFailure> {
    let m = rows.len();
    if let Some(i) = g.iter().position(|x| !x.is_finite()) {
        let slot = rows[i / m.max(1)].entries[0].map_or(0, |e| e.slot);
        return Err(GroupFailure::NonFinite { slot });
    }
    dense::factor_spd(g, scales, m, RANK_TOLERANCE).map_err(|dep| {
        let mut coef = vec![0.0; m];
        dense::dependency(g, dep, m, &mut coef);
        let big = coef.iter().fold(0.0f64, |a, c| a.max(c.abs()));
        let mut rows: Vec<usize> = (0..dep.row)
            .filter(|&i| coef[i].abs() > 1e-6 * big)
            .collect();
        rows.push(dep.row);
        GroupFailure::Dependent {
            rows,
            pivot: dep.pivot,
        }
    })
}

/// ∂/∂λ of A(q₁) u into `jac` (row-major, m × m): h A₁ M⁻¹ A½ᵀ, plus the rows' turn with
/// q₁, which moves by h²/2 M⁻¹ A½ᵀ per unit of λ; `mid` holds the rows at q½, `rows` and
/// `grads` those at q₁ and their gradients. `DIAGONAL` where each row of `mid` is a knife
/// edge on a body of its own (one entry each: the loops over a row's bodies drop out).
#[inline(always)]
pub(super) fn newton_jacobian<const DIAGONAL: bool>(
    states: &[BodyState],
    mid: &[Row],
    rows: &[Row],
    grads: &[RowGradient],
    h: f64,
    jac: &mut [f64],
) {
    let m = rows.len();
    for j in 0..m {
        // Row j's response M⁻¹ A½ⱼᵀ, on its one or two bodies.
        let mut response = [(0, Vel::default()); 2];
        let mut bodies = 0;
        if DIAGONAL {
            if let Some(e) = &mid[j].entries[0] {
                response[0] = (e.slot, states[e.slot].respond(e.lin, e.ang));
                bodies = 1;
            }
        } else {
            mid[j].each(|e| {
                response[bodies] = (e.slot, states[e.slot].respond(e.lin, e.ang));
                bodies += 1;
            });
        }
        for i in 0..m {
            let (row, grad) = (&rows[i], &grads[i]);
            let (mut value, mut turn) = (0.0, 0.0);
            for &(slot, d) in &response[..bodies] {
                row.each(|e| {
                    if e.slot == slot {
                        value += e.lin.dot(&d.lin) + e.ang * d.ang;
                    }
                });
                turn += grad.apply_slot(slot, d);
            }
            jac[i * m + j] = h * value + 0.5 * h * h * turn;
        }
    }
}

/// Whether no row depends on the velocities (a Chetayev orthogonality's does).
pub(super) fn velocity_free(joints: &[JointSlots]) -> bool {
    let chetayev = |j: &JointSlots| matches!(j.kind, RowKind::Joint(JointKind::Orthogonality(_)));
    !joints.iter().any(chetayev)
}

/// Adds Newton's update `delta` to `mu`; true if it has converged: the update's own effect
/// on the rows, h G½ δλ (G's diagonal from `g0`, m × m), is below √tolerance of the terms'
/// `scale`. Newton converges quadratically, so the residual after it is below the tolerance
/// and needs no second evaluation.
#[inline]
pub(super) fn newton_update(mu: &mut [f64], delta: &[f64], g0: &[f64], h: f64, scale: f64) -> bool {
    let m = mu.len();
    let mut change = 0.0f64;
    for (i, (l, d)) in mu.iter_mut().zip(delta).enumerate() {
        *l += d;
        change = change.max((h * g0[i * m + i] * d).abs());
    }
    change <= NEWTON_TOLERANCE.sqrt() * scale.max(f64::MIN_POSITIVE)
}

impl<'a> GroupSolver<'a> {
    /// The solve of one group: its bodies `states`, their velocities `vel` (the bodies' own
    /// on entry) and the step's half kick `kick`, with the set's scratch buffers.
    pub fn new(
        s: &'a mut Scratch,
        states: &'a [BodyState],
        vel: &'a mut [Vel],
        kick: &'a mut [Vel],
        diagonal: bool,
    ) -> Self {
        Self {
            s,
            states,
            vel,
            kick,
            diagonal,
        }
    }

    /// Sizes the buffers for `m` rows; the states must be loaded.
    pub(super) fn prepare(&mut self, m: usize) {
        let k = self.states.len();
        self.s.poses.clear();
        self.s.poses.extend(self.states.iter().map(|s| s.pose));
        self.s.impulse.clear();
        self.s.impulse.resize(m, 0.0);
        if self.s.sized == (k, m) {
            return;
        }
        self.s.sized = (k, m);
        fit(&mut self.s.u, k);
        fit(&mut self.s.q0, k);
        fit(&mut self.s.v0, k);
        fit(&mut self.s.probe, k);
        fit(&mut self.s.frictions, m);
        fit(&mut self.s.unilateral, m);
        fit(&mut self.s.releases, m);
        fit(&mut self.s.rows, m);
        fit(&mut self.s.rows0, m);
        fit(&mut self.s.grads, m);
        for v in [&mut self.s.g, &mut self.s.g0, &mut self.s.jac] {
            fit(v, m * m);
        }
        for v in [
            &mut self.s.rhs,
            &mut self.s.scales,
            &mut self.s.mu,
            &mut self.s.col,
            &mut self.s.limits,
            &mut self.s.rates,
            &mut self.s.slides,
            &mut self.s.slips,
            &mut self.s.phi0,
        ] {
            fit(v, m);
        }
    }

    /// Rows of `joints` at `poses` and the current `vel` into `rows`; G factored into `g`.
    pub(super) fn rows_and_factor(&mut self, joints: &[JointSlots]) -> Result<(), GroupFailure> {
        for ((r, rate), j) in self.s.rows.iter_mut().zip(&mut self.s.rates).zip(joints) {
            *r = j.row(self.states, &self.s.poses, self.vel);
            *rate = j.rate();
        }
        let m = joints.len();
        if self.diagonal {
            return self.diagonal_factor(m);
        }
        gram(self.states, &self.s.rows, &self.s.rows, &mut self.s.g);
        self.s.g0.copy_from_slice(&self.s.g);
        self.s.factor = factor_gram(&self.s.rows, &mut self.s.g, &mut self.s.scales)?;
        Ok(())
    }

    /// J M⁻¹ Jᵀ's diagonal, all there is of it for rows on bodies of their own.
    fn diagonal_factor(&mut self, m: usize) -> Result<(), GroupFailure> {
        for (i, row) in self.s.rows.iter().enumerate() {
            let d = diagonal_entry(self.states, row, i)?;
            self.s.g0[i * m + i] = d;
            self.s.g[i * m + i] = d;
            self.s.scales[i] = d.sqrt();
        }
        self.s.factor = dense::Factor::Diagonal;
        Ok(())
    }

    /// Projects `vel` M-orthogonally onto the factored rows (G v = each row's rate); the
    /// multipliers are added to `impulse`. A second solve takes off what the first left
    /// beyond [`REFINE_SHARE`] of the velocities it leaves: in a nearly locked group of very
    /// unequal masses the first's impulses are large and the velocities small, and its
    /// round-off, ε |G| |λ|, was a tenth of them (2.3e-10 m/s at 2.2e-9 m/s: a 0.015 kg body
    /// welded to 28 and 952 kg ones, three knife edges on the three).
    /// Not `again` for rows that depend on the velocities (Chetayev's): their row at the new
    /// velocities is another row.
    pub(super) fn project_onto_rows(&mut self, again: bool) -> Result<(), GroupFailure> {
        let m = self.s.rows.len();
        if again {
            self.s.given.clear();
            self.s.given.extend_from_slice(self.vel);
        }
        for pass in 0..1 + usize::from(again) {
            let v: &mut [Vel] = self.vel;
            let mut off = false;
            for (i, r) in self.s.rows.iter().enumerate() {
                let rate = self.s.rates[i];
                self.s.rhs[i] = target_minus(rate, r.apply(v));
                off = off
                    || pass > 0
                        && self.s.rhs[i].abs() > REFINE_SHARE * (r.magnitude(v) + rate.abs());
            }
            if pass > 0 && !off {
                return Ok(());
            }
            dense::solve_factored(&self.s.g, &self.s.scales, self.s.factor, &mut self.s.rhs, m);
            respond(self.states, &self.s.rows, &self.s.rhs, v);
            for (imp, l) in self.s.impulse.iter_mut().zip(&self.s.rhs) {
                *imp += l;
            }
        }
        if again {
            // The second solve ran: it must have held the rows (`refine.rs`).
            return self.check_second_solve();
        }
        Ok(())
    }

    /// The projection: the poses onto rapier's joints, if the group has any, and the
    /// velocities onto the rows there.
    /// A blade's impulse is at most its limit times `h`; beyond it the blade skids, and its
    /// λ (impulse / h) goes into `lambda`.
    pub fn project(
        &mut self,
        joints: &[JointSlots],
        h: f64,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        self.prepare(joints.len());
        self.settle_positions(joints, f64::EPSILON)?;
        self.rows_and_factor(joints)?;
        if self.load_limits(joints) {
            // No step length (a user's projection with contacts): limits bound no impulse.
            let h = if h > 0.0 { h } else { f64::INFINITY };
            self.project_within_limits(h, lambda)?;
        } else {
            self.project_onto_rows(velocity_free(joints))?;
        }
        self.check_finite()
    }

    /// The velocities kicked by `h` times the field's forces where the bodies are (the
    /// projection integrator's kick; rapier applies gravity and user forces itself).
    pub fn field_kick(&mut self, h: f64, field: &dyn ForceFieldInF64) {
        self.prepare(0);
        let at = BodyPoses::new(self.states, &self.s.poses);
        for (slot, st) in self.states.iter().enumerate() {
            let (f, t) = field.force_in_f64(st.handle, &at);
            self.vel[slot] = self.vel[slot].plus(st.respond(f, t).scaled(h));
        }
    }

    /// `kick` = h/2 M⁻¹ F with the forces at the current `poses`.
    fn half_kick(&mut self, h: f64, field: &dyn ForceFieldInF64) {
        let at = BodyPoses::new(self.states, &self.s.poses);
        for (slot, st) in self.states.iter().enumerate() {
            let (f, t) = field.force_in_f64(st.handle, &at);
            self.kick[slot] = st.respond(st.force + f, st.torque + t).scaled(0.5 * h);
        }
    }

    /// Start of the geometric step, McLachlan & Perlmutter's discrete Lagrange–d'Alembert
    /// step (their (4.18)): with q½ = q₀ + h/2 v₀ and the half kick
    /// K = h/2 M⁻¹ (F(q½) + A(q½)ᵀ λ), λ solves A(q₁)(v₀ + 2K) = 0 at q₁ = q₀ + h (v₀ + K), by
    /// Newton's method from `lambda`, the group's λ of its last step (zeros at first), where
    /// the result goes. Leaves the drift velocity v₀ + K in `vel` and K in `kick`.
    pub fn start(
        &mut self,
        joints: &[JointSlots],
        h: f64,
        field: &dyn ForceFieldInF64,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        if let Some(row) = joints.iter().position(|j| !j.is_geometric()) {
            return Err(GroupFailure::Unsupported { row });
        }
        self.prepare(joints.len());
        for ((q, v), st) in self.s.q0.iter_mut().zip(&mut self.s.v0).zip(self.states) {
            (*q, *v) = (st.pose, st.vel);
        }
        self.s.horizon = h;
        self.piece(joints, h, field, lambda)
    }

    /// [`Self::start`]'s step of `h` from the poses `q0` and velocities `v0` of the scratch
    /// (the bodies' own, or where an impact left them); the buffers must be sized.
    pub(super) fn piece(
        &mut self,
        joints: &[JointSlots],
        h: f64,
        field: &dyn ForceFieldInF64,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        self.s.impulse.fill(0.0);
        for (i, p) in self.s.poses.iter_mut().enumerate() {
            *p = self.s.q0[i].drifted(self.s.v0[i], 0.5 * h);
            self.vel[i] = self.s.v0[i];
        }
        if h == 0.0 {
            // No motion and no kick (Newton's Jacobian would vanish).
            self.kick.fill(Vel::default());
            return Ok(());
        }
        self.half_kick(h, field);
        self.share_of_take_back(joints, h);
        // The rows at q½, where the reactions act; their factor tests their rank.
        self.rows_and_factor(joints)?;
        std::mem::swap(&mut self.s.rows0, &mut self.s.rows);
        self.s.mu.copy_from_slice(lambda);
        if self.load_slides(joints) {
            self.solve_with_slides(joints, h)?;
        } else {
            self.solve_mid_step(joints, h)?;
        }
        self.accept(h);
        lambda.copy_from_slice(&self.s.mu);
        // The impulses lie along the rows at q½.
        std::mem::swap(&mut self.s.rows0, &mut self.s.rows);
        self.check_finite()
    }

    /// The locked axes' errors at the piece's start, and the share of them a piece of `h`
    /// leaves at its end: the take-back spread evenly over what is left of the step (a
    /// steered angle's error is to its value at the step's end, so it turns evenly too).
    fn share_of_take_back(&mut self, joints: &[JointSlots], h: f64) {
        self.s.keep = 0.0;
        if self.s.horizon > h {
            self.s.keep = 1.0 - h / self.s.horizon;
            for (phi, j) in self.s.phi0.iter_mut().zip(joints) {
                *phi = j.position_error(self.states, &self.s.q0).unwrap_or(0.0);
            }
        }
    }

    /// Newton's method on λ for A(q₁) u = 0, u = v₀ + 2K(λ), the skidding rows' λ held at
    /// their limits; on success `mu` holds λ (for [`Self::accept`]).
    pub(super) fn solve_mid_step(
        &mut self,
        joints: &[JointSlots],
        h: f64,
    ) -> Result<(), GroupFailure> {
        let m = joints.len();
        let mut residual = f64::INFINITY;
        let mut scale = 0.0f64;
        // A residual that moves the step's end by less than the round-off of the positions is
        // as small as it can be: bodies held still, where the terms' scale vanishes, end there.
        let size = self
            .s
            .q0
            .iter()
            .fold(1.0f64, |a, p| a.max(p.com.abs().max()));
        let floor = 16.0 * f64::EPSILON * size / h;
        for iteration in 0..MAX_NEWTON {
            self.end_velocity(h);
            for (i, p) in self.s.poses.iter_mut().enumerate() {
                let drift = self.s.v0[i].plus(self.s.u[i]).scaled(0.5);
                *p = self.s.q0[i].drifted(drift, h);
            }
            for (i, joint) in joints.iter().enumerate() {
                let (row, grad, value) = self
                    .step_row(i, joint, h)
                    .ok_or(GroupFailure::Unsupported { row: i })?;
                self.s.rows[i] = row;
                self.s.grads[i] = grad;
                self.s.rhs[i] = -value;
                if self.s.slides[i] != 0.0 {
                    // A sliding row's λ is its bound: its value is the slip, and its residual
                    // how far λ is off the bound (a friction row's moves with its normals), as
                    // the velocity that would make.
                    let off = h * self.s.g0[i * m + i] * self.off_bound(i);
                    (self.s.slips[i], self.s.rhs[i]) = (value, off);
                }
                if iteration == 0 {
                    scale = scale.max(row.magnitude(&self.s.u));
                }
            }
            residual = self.s.rhs.iter().fold(0.0f64, |a, r| a.max(r.abs()));
            if !residual.is_finite() {
                return Err(GroupFailure::NonFinite { slot: 0 });
            }
            let tolerance = NEWTON_TOLERANCE * scale.max(f64::MIN_POSITIVE);
            if residual <= tolerance {
                return Ok(());
            }
            self.jacobian(h);
            self.hold_skidding_rows(m);
            if dense::solve_general(&mut self.s.jac, &mut self.s.rhs, m).is_none() {
                break;
            }
            if newton_update(&mut self.s.mu, &self.s.rhs, &self.s.g0, h, scale) {
                return Ok(());
            }
        }
        if residual <= floor {
            return Ok(());
        }
        Err(GroupFailure::NotConverged { residual })
    }

    /// A row of the step's equations at the predicted end q₁ (the scratch poses) with the
    /// end velocity u: the row, its value's gradient in the poses, and the value. A knife
    /// edge's value is A(q₁) u; a locked axis' is 2Φ(q₁)/h, whose derivative in λ is then
    /// h G(q₁) M⁻¹ A½ᵀ like a knife edge's (q₁ moves by h²/2 M⁻¹ A½ᵀ per unit of λ), with no
    /// turn of the row to add.
    #[inline]
    fn step_row(&self, i: usize, joint: &JointSlots, h: f64) -> Option<(Row, RowGradient, f64)> {
        if let Some((row, grad)) =
            joint.knife_row_and_gradient(self.states, &self.s.poses, &self.s.u)
        {
            return Some((row, grad, row.apply(&self.s.u)));
        }
        if joint.friction().is_some() {
            if self.s.exact_friction
                && let Some((row, grad)) =
                    joint.friction_row_and_gradient(self.states, &self.s.poses, &self.s.u)
            {
                return Some((row, grad, row.apply(&self.s.u)));
            }
            // A velocity row whose turn with q₁ Newton leaves out (it then converges linearly).
            let row = joint.row(self.states, &self.s.poses, &self.s.u);
            return Some((row, RowGradient::default(), row.apply(&self.s.u)));
        }
        let phi = joint.position_error(self.states, &self.s.poses)?;
        let row = joint.row(self.states, &self.s.poses, &self.s.u);
        if self.s.keep <= 0.0 {
            return Some((row, RowGradient::default(), 2.0 * phi / h));
        }
        let taken_back = 2.0 * (1.0 - self.s.keep) * self.s.phi0[i] / h;
        if h > LINEAR_PIECE * self.s.horizon {
            let moved = 2.0 * (phi - self.s.phi0[i]) / h;
            return Some((row, RowGradient::default(), moved + taken_back));
        }
        // A piece this short moves Φ by G(q½) (v₀ + u) h / 2 to round-off, which the
        // difference of the two Φ, each rounded to the positions' ulp, would swamp.
        let mean = self.s.rows0[i].apply(&self.s.v0) + self.s.rows0[i].apply(&self.s.u);
        Some((row, RowGradient::default(), mean + taken_back))
    }

    /// u = v₀ + 2K(λ) = v₀ + h M⁻¹ (F(q½) + A(q½)ᵀ λ) into `u` (`kick` holds h/2 M⁻¹ F(q½)).
    fn end_velocity(&mut self, h: f64) {
        for (u, (v, k)) in self
            .s
            .u
            .iter_mut()
            .zip(self.vel.iter().zip(self.kick.iter()))
        {
            *u = v.plus(k.scaled(2.0));
        }
        for (c, l) in self.s.col.iter_mut().zip(&self.s.mu) {
            *c = h * l;
        }
        respond(self.states, &self.s.rows0, &self.s.col, &mut self.s.u);
    }

    /// The converged λ: K into `kick`, v₀ + K into `vel`, h λ into the impulses.
    fn accept(&mut self, h: f64) {
        for (i, l) in self.s.mu.iter().enumerate() {
            self.s.col[i] = 0.5 * h * l;
            self.s.impulse[i] = h * l;
        }
        respond(self.states, &self.s.rows0, &self.s.col, self.kick);
        for (v, k) in self.vel.iter_mut().zip(self.kick.iter()) {
            *v = v.plus(*k);
        }
    }

    /// [`newton_jacobian`] of the scratch's rows into `jac`.
    fn jacobian(&mut self, h: f64) {
        let s = &mut *self.s;
        newton_jacobian::<false>(self.states, &s.rows0, &s.rows, &s.grads, h, &mut s.jac);
    }

    /// End of the geometric step, where rapier's drift took the bodies: the poses settled onto
    /// rapier's joints where they are open, the start's half kick `kick` again, and the
    /// velocities projected onto the rows here (a correction of the
    /// order of Newton's tolerance, or of what rapier's own joints and contacts did, or the
    /// locked axes' velocity). Leaves in `kick` what the next step drifts with (`carry.rs`):
    /// the velocities before the projection, put on the knife edges' rows alone.
    /// A blade that skidded in the start (its λ in `lambda` at its limit) is left out: its
    /// force is in the kick, and its slip stays.
    pub fn end(&mut self, joints: &[JointSlots], lambda: &[f64]) -> Result<(), GroupFailure> {
        self.prepare(joints.len());
        // Rapier's joints closed where the drift left them open: the start's Newton holds
        // Φ(q₁) = 0 only to its residual, which in a badly conditioned group stalls above its
        // tolerance (masses 3e-3 to 8e2 kg: 1e-6 m/s after its 12 iterations, a revolute
        // left 4.2e-8 m open; issue 22). Nothing moves below the projection's tolerance, or
        // the round-off of the poses rapier's drift wrote (in f32, 1e-7 m at every step).
        self.settle_positions(joints, wide(Real::EPSILON))?;
        for (v, k) in self.vel.iter_mut().zip(self.kick.iter_mut()) {
            *v = v.plus(*k);
            *k = *v;
        }
        self.rows_and_factor(joints)?;
        if self.slides_of(joints, lambda) {
            self.s.slips.fill(0.0);
            self.project_with_fixed_rows()?;
        } else {
            self.project_onto_rows(true)?;
        }
        self.drift_on_knife_edges(joints);
        self.check_finite()
    }

    /// `kick` projected M-orthogonally onto the knife edges' rows at q₁ (their Gram block of
    /// `g0`), the locked axes' left free: the end met the knife edges only where Newton's q₁
    /// was, and rapier's drift (in f32, say) lands beside it. Without locked axes, nothing is
    /// carried and nothing is done; a singular block carries the projected velocities. So
    /// does a group with a steered angle: its target may jump between frames, and the jump's
    /// velocity, carried, would go on (a car's energy grew 5 % in 3 s after a 0.35 rad turn
    /// of the wheel); projected, the order stays second (`tests/plugin/steering.rs`).
    pub(super) fn drift_on_knife_edges(&mut self, joints: &[JointSlots]) {
        let m = joints.len();
        if (0..m).all(|i| joints[i].locked().is_none()) {
            return;
        }
        if (0..m).any(|i| joints[i].locked().is_some_and(|(a, _)| a.steered)) {
            self.kick.copy_from_slice(self.vel);
            return;
        }
        // A skidding blade is no row of the carry either (taken out, not copied: no allocation).
        let slides = std::mem::take(&mut self.s.slides);
        let knife = |i: usize| joints[i].locked().is_none() && slides[i] == 0.0;
        let n = (0..m).filter(|&i| knife(i)).count();
        for (a, i) in (0..m).filter(|&i| knife(i)).enumerate() {
            self.s.col[a] = -self.s.rows[i].apply(self.kick);
            for (b, j) in (0..m).filter(|&j| knife(j)).enumerate() {
                self.s.jac[a * n + b] = self.s.g0[i * m + j];
            }
        }
        if dense::solve_general(&mut self.s.jac[..n * n], &mut self.s.col[..n], n).is_none() {
            self.kick.copy_from_slice(self.vel);
        } else {
            for (a, i) in (0..m).filter(|&i| knife(i)).enumerate() {
                let l = self.s.col[a];
                self.s.rows[i].each(|e| {
                    let d = self.states[e.slot].respond(e.lin * l, e.ang * l);
                    self.kick[e.slot] = self.kick[e.slot].plus(d);
                });
            }
        }
        self.s.slides = slides;
    }

    /// Adds the last stage's impulses to `out`, row by row: on each row's first body (linear,
    /// angular) and on its second (linear).
    pub fn add_impulses(&self, out: &mut [JointImpulse]) {
        let add = |v: Vector, d: Vector2<f64>| v + Vector::new(real(d.x), real(d.y));
        for ((imp, row), &l) in out.iter_mut().zip(&self.s.rows).zip(&self.s.impulse) {
            if let Some(e) = &row.entries[0] {
                imp.linear1 = add(imp.linear1, e.lin * l);
                imp.angular1 += real(e.ang * l);
            }
            if let Some(e) = &row.entries[1] {
                imp.linear2 = add(imp.linear2, e.lin * l);
            }
        }
    }

    pub(super) fn check_finite(&self) -> Result<(), GroupFailure> {
        match self.vel.iter().position(|v| !v.is_finite()) {
            Some(slot) => Err(GroupFailure::NonFinite { slot }),
            None => Ok(()),
        }
    }
}
