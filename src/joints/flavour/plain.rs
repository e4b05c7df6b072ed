//! The fast path for the commonest groups: one or two bodies held by one or two of the set's
//! own joints (knife edges without a force limit; for the projection, Chetayev's
//! orthogonality too), with no rapier joint and no contact among them: a sleigh, a fork, a
//! cart. Their solve is a few hundred floating-point operations, fewer than the general
//! path's sizing of its buffers and dispatch; here it runs on fixed-size arrays on the stack.
//!
//! Each stage is the general path's (`group.rs`) with what a plain group never has taken out
//! (limits, rates, locked axes, take-backs), its arithmetic in the same order: the same bits,
//! which the results records (comparisons/results) hold the scenes to.

use super::forces::{BodyPoses, ForceFieldInF64};
use super::group::{
    GroupFailure, MAX_NEWTON, NEWTON_TOLERANCE, REFINE_SHARE, diagonal_entry, factor_gram, gram,
    newton_jacobian, newton_update, respond, velocity_free,
};
use super::joint::{JointImpulse, JointKind, lateral_limit};
use super::snapshot::{BodyState, JointSlots, Pose, Row, RowGradient, RowKind, Vel};
use crate::joints::dense;

/// The most rows and bodies a plain group has.
pub(super) const MAX_PLAIN: usize = 2;

/// Whether a group of `bodies` bodies with these rows takes the fast path.
pub(super) fn is_plain(rows: &[JointSlots], bodies: usize) -> bool {
    let own = |j: &JointSlots| {
        matches!(&j.kind, RowKind::Joint(kind) if lateral_limit(kind).is_none())
            && j.slots[0].is_some()
    };
    (1..=MAX_PLAIN).contains(&rows.len()) && bodies <= MAX_PLAIN && rows.iter().all(own)
}

/// Whether a plain group's rows are all knife edges (the geometric step's rows).
pub(super) fn knife_edges_only(joints: &[JointSlots]) -> bool {
    let knife = |j: &JointSlots| matches!(j.kind, RowKind::Joint(JointKind::KnifeEdge(_)));
    joints.iter().all(knife)
}

/// A plain group's rows at some poses and velocities, and J M⁻¹ Jᵀ: as computed (`g0`; its
/// diagonal alone for rows on bodies of their own) and factored (`g`, `scales`, `factor`; a
/// diagonal keeps d in `g`, and its scales are not set).
struct Factored {
    rows: [Row; MAX_PLAIN],
    g0: [f64; MAX_PLAIN * MAX_PLAIN],
    g: [f64; MAX_PLAIN * MAX_PLAIN],
    scales: [f64; MAX_PLAIN],
    factor: dense::Factor,
}

impl Factored {
    #[inline(always)]
    fn at(
        joints: &[JointSlots],
        states: &[BodyState],
        poses: &[Pose],
        vel: &[Vel],
        diagonal: bool,
    ) -> Result<Self, GroupFailure> {
        let m = joints.len();
        let mut f = Self {
            rows: [Row::default(); MAX_PLAIN],
            g0: [0.0; MAX_PLAIN * MAX_PLAIN],
            g: [0.0; MAX_PLAIN * MAX_PLAIN],
            scales: [0.0; MAX_PLAIN],
            factor: dense::Factor::Diagonal,
        };
        for (r, j) in f.rows.iter_mut().zip(joints) {
            *r = j.row(states, poses, vel);
        }
        let rows = &f.rows[..m];
        if diagonal {
            for (i, row) in rows.iter().enumerate() {
                let d = diagonal_entry(states, row, i)?;
                f.g0[i * m + i] = d;
                // A diagonal solve divides by d itself, and reads no scale.
                f.g[i * m + i] = d;
            }
        } else {
            gram(states, rows, rows, &mut f.g0[..m * m]);
            f.g[..m * m].copy_from_slice(&f.g0[..m * m]);
            f.factor = factor_gram(rows, &mut f.g[..m * m], &mut f.scales[..m])?;
        }
        Ok(f)
    }

    /// `vel` projected M-orthogonally onto the rows (J v = 0); the multipliers into `lambda`.
    #[inline(always)]
    fn project(&self, states: &[BodyState], vel: &mut [Vel], lambda: &mut [f64], again: bool) {
        let (m, rows) = (lambda.len(), &self.rows[..lambda.len()]);
        for (l, r) in lambda.iter_mut().zip(rows) {
            *l = -r.apply(vel);
        }
        dense::solve_factored(&self.g, &self.scales, self.factor, lambda, m);
        respond(states, rows, lambda, vel);
        if again {
            let solve = |b: &mut [f64]| {
                dense::solve_factored(&self.g, &self.scales, self.factor, b, m);
            };
            solve_again(states, rows, vel, lambda, solve);
        }
    }
}

/// The general path's second solve of what the first left (`project_onto_rows`): if a row
/// keeps more than [`REFINE_SHARE`] of its terms, the residuals solved by `solve` are taken
/// off too, their multipliers added to `lambda`.
#[inline(always)]
fn solve_again(
    states: &[BodyState],
    rows: &[Row],
    vel: &mut [Vel],
    lambda: &mut [f64],
    solve: impl Fn(&mut [f64]),
) {
    let m = rows.len();
    let (mut left, mut off) = ([0.0; MAX_PLAIN], false);
    for (a, r) in left.iter_mut().zip(rows) {
        *a = -r.apply(vel);
        off = off || a.abs() > REFINE_SHARE * (r.magnitude(vel) + 0.0);
    }
    if off {
        solve(&mut left[..m]);
        respond(states, rows, &left[..m], vel);
        for (l, a) in lambda.iter_mut().zip(&left) {
            *l += a;
        }
    }
}

/// A plain group's bodies' own poses.
#[inline]
fn poses_of(states: &[BodyState]) -> [Pose; MAX_PLAIN] {
    let mut poses = [Pose::default(); MAX_PLAIN];
    for (p, s) in poses.iter_mut().zip(states) {
        *p = s.pose;
    }
    poses
}

/// The projection of a plain group's velocities `vel` onto its rows, M-orthogonally, with
/// the impulses added to `impulses` (`GroupSolver::project`).
pub(super) fn project(
    joints: &[JointSlots],
    states: &[BodyState],
    vel: &mut [Vel],
    impulses: &mut [JointImpulse],
    diagonal: bool,
) -> Result<(), GroupFailure> {
    // A diagonal group's rows are knife edges, each on a body of its own (`Group::diagonal`).
    if diagonal {
        return project_diagonal(joints, states, vel, impulses);
    }
    // Two rows on two bodies (Chetayev's fork) with the loops unrolled: the same arithmetic.
    match (joints.len(), states.len()) {
        (2, 2) => project_on_gram(
            &joints[..2],
            &states[..2],
            &mut vel[..2],
            impulses,
            diagonal,
        ),
        _ => project_on_gram(joints, states, vel, impulses, diagonal),
    }
}

/// [`project`] through the rows' Gram matrix J M⁻¹ Jᵀ, factored.
#[inline(always)]
fn project_on_gram(
    joints: &[JointSlots],
    states: &[BodyState],
    vel: &mut [Vel],
    impulses: &mut [JointImpulse],
    diagonal: bool,
) -> Result<(), GroupFailure> {
    let m = joints.len();
    let poses = poses_of(states);
    let f = Factored::at(joints, states, &poses[..states.len()], vel, diagonal)?;
    let mut lambda = [0.0; MAX_PLAIN];
    f.project(states, vel, &mut lambda[..m], velocity_free(joints));
    check_finite(vel)?;
    // The general path sums the multipliers into zeros: 0 + λ (a negative zero turns positive).
    let impulse = lambda.map(|l| 0.0 + l);
    add_impulses(&f.rows[..m], &impulse[..m], impulses);
    Ok(())
}

/// [`project`] for knife edges each on a body of its own (J M⁻¹ Jᵀ diagonal: a fork, a
/// sleigh): row by row, in [`project`]'s arithmetic (the same bits) without the Gram
/// matrix's buffers. The rows are independent, so each is solved where it is made.
#[inline]
pub(super) fn project_diagonal(
    joints: &[JointSlots],
    states: &[BodyState],
    vel: &mut [Vel],
    impulses: &mut [JointImpulse],
) -> Result<(), GroupFailure> {
    let m = joints.len();
    let (mut knives, mut lambda) = ([Knife::default(); MAX_PLAIN], [0.0; MAX_PLAIN]);
    for (i, joint) in joints.iter().enumerate() {
        let k = Knife::at(joint, states, i)?;
        lambda[i] = k.solve(-k.apply(vel));
        k.respond(states, lambda[i], vel);
        knives[i] = k;
    }
    let knives = &knives[..m];
    // The second solve of what the first left (`solve_again`), for the whole group at once.
    let (mut left, mut off) = ([0.0; MAX_PLAIN], false);
    for (a, k) in left.iter_mut().zip(knives) {
        *a = -k.apply(vel);
        off = off || a.abs() > REFINE_SHARE * (k.magnitude(vel) + 0.0);
    }
    if off {
        for ((k, a), l) in knives.iter().zip(&left).zip(&mut lambda) {
            let a = k.solve(*a);
            k.respond(states, a, vel);
            *l += a;
        }
    }
    check_finite(vel)?;
    for ((k, imp), &l) in knives.iter().zip(impulses.iter_mut()).zip(&lambda) {
        k.add_impulse(0.0 + l, imp);
    }
    Ok(())
}

/// A knife edge of a diagonal group at the bodies' poses: its body's slot, its row (normal
/// n, spin entry a) and J M⁻¹ Jᵀ, each as the general path's [`Row`] computes them.
#[derive(Clone, Copy, Default)]
struct Knife {
    slot: usize,
    n: nalgebra::Vector2<f64>,
    a: f64,
    d: f64,
}

impl Knife {
    /// Row `i`, refused as [`diagonal_entry`] refuses it.
    #[inline(always)]
    fn at(joint: &JointSlots, states: &[BodyState], i: usize) -> Result<Self, GroupFailure> {
        let dependent = || GroupFailure::Dependent {
            rows: vec![i],
            pivot: 0.0,
        };
        let (slot, n, a) = joint.knife_here(states).ok_or_else(dependent)?;
        let st = &states[slot];
        let d = 0.0 + (n.dot(&st.inv_mass.component_mul(&n)) + st.inv_inertia * a * a);
        if !d.is_finite() {
            return Err(GroupFailure::NonFinite { slot });
        }
        if d <= 0.0 {
            return Err(dependent());
        }
        Ok(Self { slot, n, a, d })
    }

    /// J v ([`Row::apply`]).
    #[inline(always)]
    fn apply(&self, vel: &[Vel]) -> f64 {
        let v = &vel[self.slot];
        0.0 + (self.n.dot(&v.lin) + self.a * v.ang)
    }

    /// Σ |J| |v| ([`Row::magnitude`]).
    #[inline(always)]
    fn magnitude(&self, vel: &[Vel]) -> f64 {
        let v = &vel[self.slot];
        0.0 + (self.n.norm() * v.lin.norm() + (self.a * v.ang).abs())
    }

    /// b / (J M⁻¹ Jᵀ), as `dense::solve_factored` divides on a diagonal.
    #[inline(always)]
    fn solve(&self, b: f64) -> f64 {
        b / self.d
    }

    /// M⁻¹ Jᵀ λ added to the body's velocity ([`respond`]).
    #[inline(always)]
    fn respond(&self, states: &[BodyState], lambda: f64, vel: &mut [Vel]) {
        let d = states[self.slot].respond(self.n * lambda, self.a * lambda);
        vel[self.slot] = vel[self.slot].plus(d);
    }

    /// The impulse λ along the row added to the joint's ([`add_impulses`]).
    #[inline(always)]
    fn add_impulse(&self, lambda: f64, imp: &mut JointImpulse) {
        use super::rapier::math::Vector;
        use super::real;
        let d = self.n * lambda;
        imp.linear1 += Vector::new(real(d.x), real(d.y));
        imp.angular1 += real(self.a * lambda);
    }
}

/// The geometric step's end for a plain group of knife edges (`GroupSolver::end`): the half
/// kick `kick` again, and the velocities projected onto the rows where the drift left the
/// bodies; `kick` keeps the velocities before the projection. None for a group with other rows.
pub(super) fn end(
    joints: &[JointSlots],
    states: &[BodyState],
    vel: &mut [Vel],
    kick: &mut [Vel],
    impulses: &mut [JointImpulse],
    diagonal: bool,
) -> Option<Result<(), GroupFailure>> {
    if !knife_edges_only(joints) {
        return None;
    }
    kick_again(vel, kick);
    Some(project(joints, states, vel, impulses, diagonal))
}

/// The end's half kick: `kick` added to `vel` again, and `kick` then keeps the velocities
/// before the end's projection.
#[inline(always)]
pub(super) fn kick_again(vel: &mut [Vel], kick: &mut [Vel]) {
    for (v, k) in vel.iter_mut().zip(kick.iter_mut()) {
        *v = v.plus(*k);
        *k = *v;
    }
}

/// Adds impulses λ along `rows` to `out`, as `GroupSolver::add_impulses` does.
#[inline]
fn add_impulses(rows: &[Row], lambda: &[f64], out: &mut [JointImpulse]) {
    use super::rapier::math::Vector;
    use super::real;
    let add = |v: Vector, d: nalgebra::Vector2<f64>| v + Vector::new(real(d.x), real(d.y));
    for ((imp, row), &l) in out.iter_mut().zip(rows).zip(lambda) {
        if let Some(e) = &row.entries[0] {
            imp.linear1 = add(imp.linear1, e.lin * l);
            imp.angular1 += real(e.ang * l);
        }
        if let Some(e) = &row.entries[1] {
            imp.linear2 = add(imp.linear2, e.lin * l);
        }
    }
}

#[inline]
fn check_finite(vel: &[Vel]) -> Result<(), GroupFailure> {
    match vel.iter().position(|v| !v.is_finite()) {
        Some(slot) => Err(GroupFailure::NonFinite { slot }),
        None => Ok(()),
    }
}

/// The geometric step's start for a plain group of knife edges (`GroupSolver::start`, the
/// whole step one piece): Newton's method on λ for A(q₁) u = 0 from the warm start
/// `lambda`, where λ goes; `vel` becomes the drift velocity v₀ + K, `kick` the half kick K.
/// None for a group with other rows.
pub(super) fn start(
    group: Plain,
    h: f64,
    field: &dyn ForceFieldInF64,
    lambda: &mut [f64],
) -> Option<Result<(), GroupFailure>> {
    if !knife_edges_only(group.joints) {
        return None;
    }
    Some(group.start(h, field, lambda))
}

/// A plain group's parts, for its geometric start.
pub(super) struct Plain<'a> {
    pub joints: &'a [JointSlots],
    pub states: &'a [BodyState],
    pub vel: &'a mut [Vel],
    pub kick: &'a mut [Vel],
    pub impulses: &'a mut [JointImpulse],
    pub diagonal: bool,
}

/// The Newton iteration's buffers: the end velocity u, the rows at the predicted end q₁ and
/// their gradients, the right-hand side and the Jacobian.
#[derive(Default)]
struct Newton {
    u: [Vel; MAX_PLAIN],
    poses: [Pose; MAX_PLAIN],
    rows: [Row; MAX_PLAIN],
    grads: [RowGradient; MAX_PLAIN],
    rhs: [f64; MAX_PLAIN],
    jac: [f64; MAX_PLAIN * MAX_PLAIN],
}

impl Plain<'_> {
    fn start(
        self,
        h: f64,
        field: &dyn ForceFieldInF64,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        // A fork's and a sleigh's sizes with their loops unrolled (the same arithmetic).
        match (self.joints.len(), self.states.len()) {
            (2, 2) => self.start_sized(h, field, lambda, 2, 2),
            (1, 1) => self.start_sized(h, field, lambda, 1, 1),
            (m, k) => self.start_sized(h, field, lambda, m, k),
        }
    }

    /// [`Self::start`] for `m` rows on `k` bodies.
    #[inline(always)]
    fn start_sized(
        self,
        h: f64,
        field: &dyn ForceFieldInF64,
        lambda: &mut [f64],
        m: usize,
        k: usize,
    ) -> Result<(), GroupFailure> {
        let mut half = [Pose::default(); MAX_PLAIN];
        for (i, st) in self.states.iter().enumerate() {
            half[i] = st.pose.drifted(st.vel, 0.5 * h);
            self.vel[i] = st.vel;
        }
        if h == 0.0 {
            self.kick.fill(Vel::default());
            return Ok(());
        }
        let at = BodyPoses::new(self.states, &half[..k]);
        for (slot, st) in self.states.iter().enumerate() {
            let (f, t) = field.force_in_f64(st.handle, &at);
            self.kick[slot] = st.respond(st.force + f, st.torque + t).scaled(0.5 * h);
        }
        let mid = Factored::at(
            self.joints,
            self.states,
            &half[..k],
            self.vel,
            self.diagonal,
        )?;
        let mut mu = [0.0; MAX_PLAIN];
        mu[..m].copy_from_slice(lambda);
        self.newton(&mid, h, &mut mu[..m], k)?;
        // Accept: K += h/2 M⁻¹ A½ᵀ λ, v = v₀ + K, impulses h λ along the rows at q½.
        let (mut col, mut impulse) = ([0.0; MAX_PLAIN], [0.0; MAX_PLAIN]);
        for i in 0..m {
            col[i] = 0.5 * h * mu[i];
            impulse[i] = h * mu[i];
        }
        respond(self.states, &mid.rows[..m], &col[..m], self.kick);
        for (v, kk) in self.vel.iter_mut().zip(self.kick.iter()) {
            *v = v.plus(*kk);
        }
        lambda.copy_from_slice(&mu[..m]);
        check_finite(self.vel)?;
        add_impulses(&mid.rows[..m], &impulse[..m], self.impulses);
        Ok(())
    }

    /// `GroupSolver::solve_mid_step` for a plain group, with the rows at q½ in `mid`.
    #[inline(always)]
    fn newton(&self, mid: &Factored, h: f64, mu: &mut [f64], k: usize) -> Result<(), GroupFailure> {
        let (m, states, joints) = (mu.len(), &self.states[..k], &self.joints[..mu.len()]);
        let mut n = Newton::default();
        let (mut residual, mut scale) = (f64::INFINITY, 0.0f64);
        let size = self
            .states
            .iter()
            .fold(1.0f64, |a, s| a.max(s.pose.com.abs().max()));
        let floor = 16.0 * f64::EPSILON * size / h;
        for iteration in 0..MAX_NEWTON {
            self.end_velocity(mid, h, mu, &mut n.u[..k]);
            for (i, st) in states.iter().enumerate() {
                let drift = st.vel.plus(n.u[i]).scaled(0.5);
                n.poses[i] = st.pose.drifted(drift, h);
            }
            for (i, joint) in joints.iter().enumerate() {
                let (row, grad) = joint
                    .knife_row_and_gradient(states, &n.poses[..k], &n.u[..k])
                    .ok_or(GroupFailure::Unsupported { row: i })?;
                (n.rows[i], n.grads[i]) = (row, grad);
                n.rhs[i] = -row.apply(&n.u[..k]);
                if iteration == 0 {
                    scale = scale.max(row.magnitude(&n.u[..k]));
                }
            }
            residual = n.rhs[..m].iter().fold(0.0f64, |a, r| a.max(r.abs()));
            if !residual.is_finite() {
                return Err(GroupFailure::NonFinite { slot: 0 });
            }
            let tolerance = NEWTON_TOLERANCE * scale.max(f64::MIN_POSITIVE);
            if residual <= tolerance {
                return Ok(());
            }
            let (rows, grads) = (&n.rows[..m], &n.grads[..m]);
            let jac = &mut n.jac[..m * m];
            if self.diagonal {
                newton_jacobian::<true>(states, &mid.rows[..m], rows, grads, h, jac);
            } else {
                newton_jacobian::<false>(states, &mid.rows[..m], rows, grads, h, jac);
            }
            if dense::solve_general(&mut n.jac[..m * m], &mut n.rhs[..m], m).is_none() {
                break;
            }
            if newton_update(mu, &n.rhs[..m], &mid.g0[..m * m], h, scale) {
                return Ok(());
            }
        }
        if residual <= floor {
            return Ok(());
        }
        Err(GroupFailure::NotConverged { residual })
    }

    /// u = v₀ + 2K + h M⁻¹ A½ᵀ λ.
    #[inline]
    fn end_velocity(&self, mid: &Factored, h: f64, mu: &[f64], u: &mut [Vel]) {
        for (u, (v, kk)) in u.iter_mut().zip(self.vel.iter().zip(self.kick.iter())) {
            *u = v.plus(kk.scaled(2.0));
        }
        let mut col = [0.0; MAX_PLAIN];
        for (c, l) in col.iter_mut().zip(mu) {
            *c = h * l;
        }
        respond(self.states, &mid.rows[..mu.len()], &col[..mu.len()], u);
    }
}
