//! Contacts in a group's solve: the impact law of ideal constraints, solved with the joints
//! (frictionless here; with friction in `friction.rs`), and the geometric step split at each
//! time of impact.

use nalgebra::Vector2;

use super::RANK_TOLERANCE;
use super::contacts::{ContactField, ContactId, ImpactInF64, ObstacleContact};
use super::forces::{BodyPoses, ForceFieldInF64};
use super::group::{GroupFailure, GroupSolver, gram, respond};
use super::groups::RowOwner;
use super::joint::JointImpulse;
use super::rapier::math::Vector;
use super::rapier::prelude::RigidBodyHandle;
use super::resting::HeldContact;
use super::snapshot::{BodyState, Entry, JointSlots, Pose, Row, Vel};
use super::touch::ContactFace;
use super::{Real, real, wide};
use crate::joints::dense;

/// Contacts that would close within this share of the step at the fastest body's speed (or
/// within the touch tolerance) at an impact are met in it together: a box squeezed between a
/// pusher and a wall, whose two impacts would otherwise follow each other by a billionth of
/// the step, on and on.
const SIMULTANEOUS: f64 = 1e-6;

/// Impacts allowed in one step of one group; more means they accumulate (a body coming to
/// rest on an obstacle), which an impact law does not describe.
pub const MAX_IMPACTS_PER_STEP: usize = 16;

/// Iterations of the time-of-impact search (each is one step of the scheme).
const TOI_ITERATIONS: usize = 100;

/// What a contact-aware stage needs besides the joints: the contacts, and where the impacts
/// go.
pub(super) struct ContactStage<'c> {
    pub field: &'c dyn ContactField,
    /// The forces of the step (beside rapier's own on the bodies): with the rows, what
    /// presses a contact.
    pub forces: &'c dyn ForceFieldInF64,
    pub impacts: &'c mut Vec<ImpactInF64>,
    /// The pairs held at rest (rows of the group): no impact, no search.
    pub held: &'c [ContactId],
    /// The same contacts' held forms.
    pub held_faces: &'c [HeldContact],
    /// Where contacts an impact leaves at rest go, if this stage holds them (the geometric
    /// step's), and the step's length.
    pub resting: Option<(&'c mut Vec<HeldContact>, f64)>,
    /// Who owns each of the group's rows: a held contact's row may be left out of a
    /// projection where it turned dependent ([`GroupSolver::project_with_contacts`]).
    pub owners: &'c [RowOwner],
}

impl ContactStage<'_> {
    /// Whether `pair` is held, or was held in this stage.
    fn holds(&self, id: ContactId) -> bool {
        self.held.contains(&id)
            || (self.resting.as_ref()).is_some_and(|(new, _)| new.iter().any(|c| c.id == id))
    }

    /// Whether the pair of `c` is held at two points already: in the plane two rows hold a
    /// pair's approach and its rocking, and a third would be dependent on them.
    fn holds_pair_fully(&self, c: &HeldContact) -> bool {
        let new = self.resting.iter().flat_map(|(new, _)| new.iter());
        let same_pair = |o: &&HeldContact| o.id.0 == c.id.0 && o.id != c.id;
        self.held_faces.iter().chain(new).filter(same_pair).count() >= 2
    }

    /// Whether `c` is the point of a pair already held there by another of its features: a
    /// disk held on a box's corner that reaches its face (or on its face that reaches the
    /// corner) touches it at one point, which the held row holds until it vanishes from the
    /// contacts at the step's end and the new feature is met afresh.
    fn covers(&self, c: &ObstacleContact) -> bool {
        let new = self.resting.iter().flat_map(|(new, _)| new.iter());
        let held = (self.held_faces.iter().chain(new)).map(|o| (o.id, o.distance > 0.0));
        covered_by(held, c)
    }

    /// The pairs held, and newly held.
    fn held_pairs(&self) -> impl Iterator<Item = ContactId> + '_ {
        let new = self
            .resting
            .iter()
            .flat_map(|(new, _)| new.iter().map(|c| c.id));
        self.held.iter().copied().chain(new)
    }
}

/// What the impact law's trials share: the joints' rows, the touching contacts with their
/// rows, their normal speeds before, and the speed below which a contact counts as closing.
pub(super) struct ImpactLaw<'a> {
    pub joint_rows: &'a [Row],
    pub touching: &'a [(ObstacleContact, Row)],
    pub before: &'a [f64],
    pub closing: f64,
    /// The closing speed a contact may keep after the law: what stays within the touch
    /// tolerance over the step (round-off's: 7.6e-9 m/s at 1 m/s in f32's robot, where a
    /// contact the held rows already hold closes as they leave it).
    pub creep: f64,
}

impl ImpactLaw<'_> {
    /// Whether the velocities `after` the law stop every contact that closed: none still
    /// closes faster than [`Self::creep`]. A contact that the joints hold, closed by a motion
    /// that they drive (a group pinned to a kinematic body, which leaves it no freedom, pushed
    /// into a floor), is passed as one they hold, or takes an impulse that only round-off
    /// bounds (7e10 N·s against a closing speed of 2.9 m/s), and is not stopped: the body
    /// went on into the floor step after step, and the impulses' round-off was left on a knife
    /// edge, 3.8e-9 m/s at 3.7 m/s (issue 22, world 8,944 of seed 1798160123620216391). Such
    /// a contact's row depends on the joints': the step fails with them. A contact that no
    /// body of the group answers (a kinematic body's with a floor) is left to close, as
    /// rapier leaves it, and so is a group without joint rows, which has no joint to name (a
    /// plain body that a kinematic one squeezes into a floor: world 6,376 of seed
    /// 1798166474496159845).
    pub(super) fn check_met(
        &self,
        states: &[BodyState],
        after: &[Vel],
    ) -> Result<(), GroupFailure> {
        let answered = |r: &Row| {
            let mut d = [0.0];
            gram(
                states,
                std::slice::from_ref(r),
                std::slice::from_ref(r),
                &mut d,
            );
            d[0] > 0.0
        };
        let closed = |&((_, r), &b): &(&(ObstacleContact, Row), &f64)| {
            b < -self.closing && r.apply(after) < -self.creep && answered(r)
        };
        if self.joint_rows.is_empty() || !self.touching.iter().zip(self.before).any(|c| closed(&c))
        {
            return Ok(());
        }
        Err(GroupFailure::Dependent {
            rows: (0..self.joint_rows.len()).collect(),
            pivot: 0.0,
        })
    }
}

/// The impact law solved for one active set: the rows, their impulses, and the velocities
/// after them.
struct ImpactSolution {
    rows: Vec<Row>,
    lambda: Vec<f64>,
    after: Vec<Vel>,
}

/// What one contact's impact took: its normal and tangential impulses, the speed it closed
/// at, the group's kinetic energy change, and its time in the step.
#[derive(Clone, Copy)]
pub(super) struct TakenImpact {
    pub impulse: [f64; 2],
    pub closing: f64,
    pub energy_change: f64,
    pub time: f64,
}

/// A time-of-impact search over the rest of a step: its length, the gap tolerance, the
/// smallest gap at the whole piece's end (below −touch), and the contacts left out.
struct Search<'a> {
    rest: f64,
    touch: f64,
    end_gap: f64,
    ignore: &'a [ContactId],
}

/// A check for a body crossed within a piece: the piece's length, the gap tolerance and the
/// contacts left out.
struct Crossing<'a> {
    rest: f64,
    touch: f64,
    ignore: &'a [ContactId],
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The kinetic energy `after` less that `before`, ½u⁺ᵀMu⁺ − ½u⁻ᵀMu⁻, summed axis by axis as
/// ½ Δu (u⁺ + u⁻) / m⁻¹ (no cancellation of the two energies). An axis of inverse mass 0 (a
/// fixed or kinematic body, a locked axis) takes no impulse and is left out.
pub(super) fn energy_change(states: &[BodyState], before: &[Vel], after: &[Vel]) -> f64 {
    let axis = |inv: f64, a: f64, b: f64| {
        if inv > 0.0 {
            0.5 * (b - a) * (b + a) / inv
        } else {
            0.0
        }
    };
    let body = |(st, (u, v)): (&BodyState, (&Vel, &Vel))| {
        axis(st.inv_mass.x, u.lin.x, v.lin.x)
            + axis(st.inv_mass.y, u.lin.y, v.lin.y)
            + axis(st.inv_inertia, u.ang, v.ang)
    };
    states.iter().zip(before.iter().zip(after)).map(body).sum()
}

/// The angle that turns `from` onto `to`, in (−π, π].
fn turn(from: &Pose, to: &Pose) -> f64 {
    let (c, s) = (
        from.cos * to.cos + from.sin * to.sin,
        from.cos * to.sin - from.sin * to.cos,
    );
    s.atan2(c)
}

impl GroupSolver<'_> {
    /// The tolerance of gaps: a gap within it is a touch. Relative to the size of the
    /// coordinates in the engine's precision, and to the motion over the step.
    fn touch_tolerance(&self, h: f64) -> f64 {
        let mut size = 1.0f64;
        let mut speed = 0.0f64;
        for (p, v) in self.s.q0.iter().zip(&self.s.v0) {
            size = size.max(p.com.abs().max());
            speed = speed.max(v.lin.norm());
        }
        (16.0 * wide(Real::EPSILON) * size).max(1e-10 * speed * h)
    }

    /// The field's contacts with the bodies at `probe` into the scratch's list.
    fn contacts_at(&mut self, field: &dyn ContactField, prediction: f64) {
        self.s.contacts.clear();
        let at = BodyPoses::new(self.states, &self.s.probe);
        field.contacts(&at, real(prediction), &mut self.s.contacts);
    }

    fn slot_of(&self, body: RigidBodyHandle) -> Option<usize> {
        self.states.iter().position(|s| s.handle == body)
    }

    /// A contact's row at `probe`: the normal for the body's velocity, lever × normal for its
    /// spin; and the opposite for the other body's, if it is one of the group's (equal and
    /// opposite impulses, so that the pair's momentum along the normal is kept).
    pub(super) fn contact_row(&self, c: &ObstacleContact) -> Option<Row> {
        let (_, normal, _, _) = c.in_f64();
        self.contact_row_along(c, normal)
    }

    /// A contact's row along `direction` (its normal, or its tangent), as [`Self::contact_row`]:
    /// the relative velocity of the two contact points along it.
    pub(super) fn contact_row_along(
        &self,
        c: &ObstacleContact,
        normal: Vector2<f64>,
    ) -> Option<Row> {
        let slot = self.slot_of(c.body)?;
        let (point, _, _, _) = c.in_f64();
        let entry = |slot: usize, point: Vector2<f64>, sign: f64| Entry {
            slot,
            lin: normal * sign,
            ang: sign * cross(point - self.s.probe[slot].com, normal),
        };
        let other = c.other.and_then(|b| self.slot_of(b)).map(|k| {
            let p = c.other_point;
            entry(k, Vector2::new(wide(p.x), wide(p.y)), -1.0)
        });
        Some(Row {
            entries: [Some(entry(slot, point, 1.0)), other],
        })
    }

    /// The smallest gap at `probe` among the contacts not in `ignore` (infinite if none is
    /// within `prediction`), a grazing contact's counted from `touch` inside.
    fn penetration(
        &mut self,
        field: &dyn ContactField,
        (prediction, touch): (f64, f64),
        ignore: &[ContactId],
    ) -> f64 {
        self.contacts_at(field, prediction);
        let covered = |c: &ObstacleContact| covered_by(self.s.covering.iter().copied(), c);
        let gaps = (self.s.contacts.iter()).filter(|c| !ignore.contains(&c.id()) && !covered(c));
        let grazing = &self.s.grazing;
        gaps.map(|c| {
            wide(c.dist)
                + if grazing.contains(&c.id()) {
                    touch
                } else {
                    0.0
                }
        })
        .fold(f64::INFINITY, f64::min)
    }

    /// The impact law of ideal constraints at `probe` for the velocities `vel`: the joints'
    /// rows as equalities and the touching contacts' rows with their restitution, solved
    /// together, u⁺ = u⁻ + M⁻¹Jᵀλ with A u⁺ = 0 and G u⁺ = −e G u⁻ on each closing contact
    /// (0 on a touching one the others would push in), every contact impulse ≥ 0. With one
    /// contact this is u⁺ = u⁻ − (1 + e)(G u⁻)/(G W Gᵀ) W Gᵀ, W the inverse mass through the
    /// joints. Returns false when no contact was closing (the velocities are left alone).
    /// Where a touching contact has friction, the frictional law (`friction.rs`) instead.
    fn impact_law(
        &mut self,
        joints: &[JointSlots],
        (touch, near): (f64, f64),
        time: f64,
        stage: &mut ContactStage,
    ) -> Result<bool, GroupFailure> {
        let speed = self.vel.iter().fold(0.0f64, |a, v| a.max(v.lin.norm()));
        let closing = 1e-12 * speed.max(f64::MIN_POSITIVE);
        let touching: Vec<(ObstacleContact, Row)> = self
            .s
            .contacts
            .iter()
            .filter(|c| wide(c.dist) <= touch.max(near))
            .filter(|c| !stage.holds(c.id()) && !stage.covers(c))
            .filter_map(|c| Some((*c, self.contact_row(c)?)))
            .collect();
        let before: Vec<f64> = touching.iter().map(|(_, r)| r.apply(self.vel)).collect();
        let mut active: Vec<usize> = (0..touching.len())
            .filter(|&i| before[i] < -closing)
            .collect();
        if active.is_empty() {
            return Ok(false);
        }
        let joint_rows: Vec<Row> = joints
            .iter()
            .map(|j| j.row(self.states, &self.s.probe, self.vel))
            .collect();
        // The step's length: the geometric stage's, or the projection's, whose impacts are
        // timed at the step's end.
        let step = stage.resting.as_ref().map_or(time, |(_, h)| *h);
        let law = ImpactLaw {
            joint_rows: &joint_rows,
            touching: &touching,
            before: &before,
            closing,
            creep: self.touch_tolerance(step) / step,
        };
        if touching.iter().any(|(c, _)| c.friction > 0.0) {
            return self.frictional_impact(&law, time, stage);
        }
        for _ in 0..=2 * touching.len() {
            let Some(solved) = self.try_active_set(&law, &mut active)? else {
                continue;
            };
            law.check_met(self.states, &solved.after)?;
            self.accept_impact(&law, &active, &solved, time, stage);
            return Ok(true);
        }
        Err(GroupFailure::Dependent {
            rows: (0..joint_rows.len()).collect(),
            pivot: 0.0,
        })
    }

    /// One trial of the impact law's active set: the rows (the joints', then the active
    /// contacts') and their impulses if every contact pushes and none is pushed in; None after
    /// changing the set (a grazing or pulling contact out, a pushed-in one in).
    fn try_active_set(
        &self,
        law: &ImpactLaw,
        active: &mut Vec<usize>,
    ) -> Result<Option<ImpactSolution>, GroupFailure> {
        let nj = law.joint_rows.len();
        let mut rows = law.joint_rows.to_vec();
        rows.extend(active.iter().map(|&i| law.touching[i].1));
        let m = rows.len();
        let mut rhs: Vec<f64> = rows[..nj].iter().map(|r| -r.apply(self.vel)).collect();
        rhs.extend(active.iter().map(|&i| {
            let (_, _, _, e) = law.touching[i].0.in_f64();
            -law.before[i] - e * law.before[i].min(0.0)
        }));
        let (mut g, mut scales) = (vec![0.0; m * m], vec![0.0; m]);
        gram(self.states, &rows, &rows, &mut g);
        let factor = match dense::factor_spd(&mut g, &mut scales, m, RANK_TOLERANCE) {
            Ok(f) => f,
            // A contact the joints already hold (it grazes): it needs no impulse.
            Err(dep) if dep.row >= nj => {
                active.remove(dep.row - nj);
                return Ok(None);
            }
            Err(dep) => {
                return Err(GroupFailure::Dependent {
                    rows: vec![dep.row],
                    pivot: dep.pivot,
                });
            }
        };
        dense::solve_factored(&g, &scales, factor, &mut rhs, m);
        // A contact that would pull is released, the most pulling first.
        let pulling = (nj..m)
            .filter(|&i| rhs[i] < 0.0)
            .min_by(|&a, &b| rhs[a].total_cmp(&rhs[b]));
        if let Some(i) = pulling {
            active.remove(i - nj);
            return Ok(None);
        }
        let mut after = self.vel.to_vec();
        respond(self.states, &rows, &rhs, &mut after);
        // A touching contact the impulses push in joins the solve (with nothing to restore:
        // its target is rest).
        let pushed = (0..law.touching.len())
            .find(|i| !active.contains(i) && law.touching[*i].1.apply(&after) < -law.closing);
        if let Some(i) = pushed {
            active.push(i);
            return Ok(None);
        }
        Ok(Some(ImpactSolution {
            rows,
            lambda: rhs,
            after,
        }))
    }

    /// The impact law's solution taken: the velocities after it, the impacts, the joints' rows
    /// and impulses.
    fn accept_impact(
        &mut self,
        law: &ImpactLaw,
        active: &[usize],
        solved: &ImpactSolution,
        time: f64,
        stage: &mut ContactStage,
    ) {
        let nj = law.joint_rows.len();
        let (rows, lambda) = (&solved.rows, &solved.lambda);
        let energy_change = energy_change(self.states, self.vel, &solved.after);
        self.vel.copy_from_slice(&solved.after);
        let mut holding = self.holding_rows(law.joint_rows, stage);
        for (k, &i) in active.iter().enumerate() {
            let (c, row) = law.touching[i];
            let taken = TakenImpact {
                impulse: [lambda[nj + k], 0.0],
                closing: -law.before[i],
                energy_change,
                time,
            };
            self.take_impact(&c, row, taken, stage, &mut holding);
        }
        self.s.rows[..nj].copy_from_slice(&rows[..nj]);
        for (imp, l) in self.s.impulse.iter_mut().zip(&lambda[..nj]) {
            *imp += l;
        }
    }

    /// One contact's impact taken: held at rest from the next step if it pushed and comes to
    /// rest (its row independent of `holding`, which it then joins), and reported. One that
    /// comes to rest but whose row the held rows already hold is passed by for the rest of
    /// the step: they keep it closed, and each search would stop on it where it starts, its
    /// closing speed the last impact's round-off (the full yard's step 247: a box on a
    /// tractor, 16 impacts at one instant, each closing 1e-14 times slower).
    pub(super) fn take_impact(
        &mut self,
        c: &ObstacleContact,
        row: Row,
        taken: TakenImpact,
        stage: &mut ContactStage,
        holding: &mut Vec<Row>,
    ) {
        let step = stage.resting.as_ref().map(|(_, h)| *h);
        if let Some(h) = step
            && taken.impulse[0] > 0.0
            && self.comes_to_rest(c, taken.closing, h, (holding, stage.forces))
            && let Some(mut held) = self.held_form(c)
            && !stage.holds_pair_fully(&held)
        {
            if self.holdable(holding, (c, row), &mut held, stage) {
                if let Some((new, _)) = &mut stage.resting {
                    new.push(held);
                }
            } else if !self.s.passed.contains(&c.id()) {
                self.s.passed.push(c.id());
            }
        }
        let (point, normal, _, _) = c.in_f64();
        stage.impacts.push(ImpactInF64 {
            body: c.body,
            other: c.other,
            time: taken.time,
            point,
            normal,
            impulse: taken.impulse[0],
            tangent_impulse: taken.impulse[1],
            energy_change: taken.energy_change,
            closing_speed: taken.closing,
            pair: c.pair,
        });
    }

    /// The rows a contact held now must be independent of: the joints' (held contacts' among
    /// them) and those of the contacts held earlier in this step, where the bodies are.
    pub(super) fn holding_rows(&self, joint_rows: &[Row], stage: &ContactStage) -> Vec<Row> {
        let mut rows = joint_rows.to_vec();
        let Some((new, _)) = &stage.resting else {
            return rows;
        };
        for (k, h) in new.iter().enumerate() {
            let Some(c) = self.s.contacts.iter().find(|c| c.id() == h.id) else {
                continue;
            };
            rows.extend(self.contact_row(c));
            let earlier = stage.held_faces.iter().chain(&new[..k]);
            if adds_friction_row(h, earlier) {
                rows.extend(self.tangent_row(c));
            }
        }
        rows
    }

    /// A contact's tangential row (along perp(n)): the slip its held friction row holds.
    fn tangent_row(&self, c: &ObstacleContact) -> Option<Row> {
        let (_, n, _, _) = c.in_f64();
        self.contact_row_along(c, Vector2::new(-n.y, n.x))
    }

    /// Whether contact `c` (with its normal row), to be held as `held`, can be: its normal
    /// row independent of `holding`, which it then joins. So must its friction row be, if
    /// holding it adds one: where the held rows already fix its slip (a box jammed by a
    /// tractor against a wall, the tractor's and the wall's contacts held with friction, the
    /// tractor on its knife edge), it is held without friction, the others holding its slip,
    /// or the group's rows would lose rank (the 2 × 3 yard's step 553).
    pub(super) fn holdable(
        &self,
        holding: &mut Vec<Row>,
        (c, row): (&ObstacleContact, Row),
        held: &mut HeldContact,
        stage: &ContactStage,
    ) -> bool {
        if !self.independent(holding, row) {
            return false;
        }
        let new = stage.resting.iter().flat_map(|(new, _)| new.iter());
        if adds_friction_row(held, stage.held_faces.iter().chain(new))
            && self
                .tangent_row(c)
                .is_none_or(|t| !self.independent(holding, t))
        {
            held.friction = 0.0;
        }
        true
    }

    /// At a touch where nothing closes (a body placed on a floor, or pressed onto it from
    /// rest): the touching contacts the forces push in are held at rest (if `hold`), as if an
    /// impact had left them closed; those whose row the held ones already hold are passed by.
    fn hold_pressed(
        &mut self,
        joints: &[JointSlots],
        touch: f64,
        stage: &mut ContactStage,
        hold: bool,
    ) {
        let forces = stage.forces;
        let pressed = |solver: &Self, c: &ObstacleContact, rows: &[Row]| {
            wide(c.dist) <= touch && solver.pressing(c, rows, forces).is_some_and(|p| p > 0.0)
        };
        self.hold_where(joints, stage, pressed, (hold, true));
    }

    /// The contacts that grazed at the piece's start and that its motion took in beyond the
    /// touch tolerance: held at rest, whatever pressed them (the forces, or another body
    /// through a joint or a held contact), before the impact law sees their slight closing.
    fn hold_grazing(&mut self, joints: &[JointSlots], touch: f64, stage: &mut ContactStage) {
        let grazed_in = |solver: &Self, c: &ObstacleContact, _: &[Row]| {
            wide(c.dist) < -touch && solver.s.grazing.contains(&c.id())
        };
        self.hold_where(joints, stage, grazed_in, (true, false));
    }

    /// The grazing contacts the motion took in that neither close nor could be held (their
    /// row a combination of the held ones, which then move them): the rest of the step's
    /// searches pass them by, or each would stop where it starts, on and on.
    fn pass_unheld_grazing(&mut self, touch: f64, stage: &ContactStage) {
        let s = &mut *self.s;
        for c in &s.contacts {
            let unheld = wide(c.dist) < -touch && s.grazing.contains(&c.id());
            if unheld && !stage.holds(c.id()) && !s.passed.contains(&c.id()) {
                s.passed.push(c.id());
            }
        }
    }

    /// The contacts found at `probe` that `pressed` picks and that are not held yet, held at
    /// rest where they can be (a face on a point, a row independent of those held) if
    /// `hold`; with `pass_dependent`, those whose row the held ones hold are passed by.
    fn hold_where(
        &mut self,
        joints: &[JointSlots],
        stage: &mut ContactStage,
        pressed: impl Fn(&Self, &ObstacleContact, &[Row]) -> bool,
        (hold, pass_dependent): (bool, bool),
    ) {
        if stage.resting.is_none() {
            return;
        }
        let joint_rows: Vec<Row> = joints
            .iter()
            .map(|j| j.row(self.states, &self.s.probe, self.vel))
            .collect();
        let mut holding = self.holding_rows(&joint_rows, stage);
        let pressed: Vec<(ObstacleContact, Row)> = (self.s.contacts.iter())
            .filter(|c| !stage.holds(c.id()) && !stage.covers(c) && pressed(self, c, &holding))
            .filter_map(|c| Some((*c, self.contact_row(c)?)))
            .collect();
        for (c, row) in pressed {
            let Some(mut held) = self.held_form(&c) else {
                continue;
            };
            if stage.holds_pair_fully(&held) {
                continue;
            }
            if !self.holdable(&mut holding, (&c, row), &mut held, stage) {
                // The held rows already hold it (a box's second corner on a box held at its
                // first, through a knife edge): closed by them, its gap moves by round-off,
                // and each of the step's searches would stop on it.
                if pass_dependent && !self.s.passed.contains(&c.id()) {
                    self.s.passed.push(c.id());
                }
                continue;
            }
            if hold && let Some((new, _)) = &mut stage.resting {
                new.push(held);
            }
        }
    }

    /// Whether `row` is independent of `rows` (then it joins them): a contact whose row the
    /// others already hold (a box's side flat on a wall along its knife edge) is not held,
    /// or the group's rows would lose rank; the others keep it closed.
    pub(super) fn independent(&self, rows: &mut Vec<Row>, row: Row) -> bool {
        rows.push(row);
        let m = rows.len();
        let (mut g, mut scales) = (vec![0.0; m * m], vec![0.0; m]);
        gram(self.states, rows, rows, &mut g);
        let ok = dense::factor_spd(&mut g, &mut scales, m, RANK_TOLERANCE).is_ok();
        if !ok {
            rows.pop();
        }
        ok
    }

    /// The projection where the bodies are and, if a contact touches and closes, the impact
    /// law there after it: the projection integrator's stage after rapier's step, and the geometric
    /// step's end (after its `kick`). Impacts are timed `time` into the step.
    pub fn project_with_contacts(
        &mut self,
        joints: &[JointSlots],
        stage: ContactStage,
        time: f64,
        kick: bool,
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        // The velocities onto the joints first: the impact law acts on a motion they allow.
        if kick {
            self.end_with_held_contacts(joints, stage.owners, lambda)?;
        } else {
            self.project(joints, time, lambda)?;
        }
        // Where the projection settled the poses onto rapier's joints, the impact law acts
        // there: the rows at the bodies' unsettled poses would leave the knife edges off
        // where the step puts the bodies (issue 22, finding D).
        for i in 0..self.states.len() {
            let pose = if self.s.settled {
                self.s.poses[i]
            } else {
                self.states[i].pose
            };
            (self.s.q0[i], self.s.v0[i]) = (pose, self.vel[i]);
        }
        self.s.probe.clone_from(&self.s.q0);
        let touch = self.touch_tolerance(0.0);
        self.contacts_at(stage.field, touch);
        let mut stage = stage;
        let hit = self.impact_law(joints, (touch, touch), time, &mut stage)?;
        // What the first solves left on the rows is taken off (`refine.rs`), and in the
        // projection what the impact law's impulses left: through rows near dependent they
        // leave their round-off (5e11 N·s at 2.8e-6 m/s left a knife edge 3.7e-9 m/s off at
        // 3.2e-3 m/s: world 872 of seed 1798185771314506681). The geometric end leaves out the
        // held rows that turned dependent (`end_with_held_contacts`), which a second solve
        // after its impacts would meet again (the 1 × 9 yard's step 220).
        if !hit || !kick {
            self.solve_holding_rows_again(joints);
        }
        self.check_finite()
    }

    /// The geometric step's end ([`Self::end`]) where held contacts' rows may have turned
    /// dependent over the step (two held points of a pair that slid together, a box's corner
    /// onto a tractor's: the full yard's step 173): the end projects the velocities onto
    /// J v = 0, the same set whichever dependent rows are left out, so such a row is, its
    /// impulse 0 (it then does not pull, and stays held). A dependent row of a joint's is a
    /// lost rank still.
    fn end_with_held_contacts(
        &mut self,
        joints: &[JointSlots],
        owners: &[RowOwner],
        lambda: &[f64],
    ) -> Result<(), GroupFailure> {
        // The end's input kept in buffers the stage overwrites after it.
        self.prepare(joints.len());
        self.s.u.copy_from_slice(self.vel);
        self.s.v0.copy_from_slice(self.kick);
        let failure = match self.end(joints, lambda) {
            Err(f @ GroupFailure::Dependent { .. }) => f,
            other => return other,
        };
        let held = |r: usize| matches!(owners[r], RowOwner::Contact(_) | RowOwner::Friction(_));
        let GroupFailure::Dependent { rows, .. } = &failure else {
            unreachable!("matched above")
        };
        let Some(&first) = rows.last().filter(|&&r| held(r)) else {
            return Err(failure);
        };
        self.vel.copy_from_slice(&self.s.u);
        self.kick.copy_from_slice(&self.s.v0);
        self.end_leaving_out(joints, lambda, first, held)
    }

    /// [`Self::end`] with held row `first` left out, and each further dependent held row the
    /// factor meets: their impulses fixed at 0, as a sliding row's is fixed at its bound.
    fn end_leaving_out(
        &mut self,
        joints: &[JointSlots],
        lambda: &[f64],
        first: usize,
        held: impl Fn(usize) -> bool,
    ) -> Result<(), GroupFailure> {
        for (v, k) in self.vel.iter_mut().zip(self.kick.iter_mut()) {
            *v = v.plus(*k);
            *k = *v;
        }
        // The rows and their Gram matrix are in the buffers whether or not they factor.
        match self.rows_and_factor(joints) {
            Ok(()) | Err(GroupFailure::Dependent { .. }) => {}
            Err(f) => return Err(f),
        }
        self.slides_of(joints, lambda);
        self.s.slips.fill(0.0);
        self.s.slides[first] = 1.0;
        loop {
            match self.project_with_fixed_rows() {
                Ok(()) => break,
                Err(GroupFailure::Dependent { rows, pivot }) => {
                    let row = rows.last().copied().filter(|&r| held(r));
                    match row.filter(|&r| self.s.slides[r] == 0.0) {
                        Some(r) => self.s.slides[r] = 1.0,
                        None => return Err(GroupFailure::Dependent { rows, pivot }),
                    }
                }
                Err(f) => return Err(f),
            }
        }
        self.drift_on_knife_edges(joints);
        self.check_finite()
    }

    /// The geometric step ([`Self::start`]) with contacts: a step whose predicted end puts a
    /// body into an obstacle is split at the time of impact, found by a root search on the
    /// scheme's own motion (each trial a step of the trial length); there the impact law
    /// turns the velocities, and the step goes on from the touch. The drift velocity left in
    /// `vel` takes each body from its start to where the pieces end, so that rapier's single
    /// drift lands it there; `kick` then holds what turns rapier's velocity into the last
    /// piece's end velocity. The pieces' joint impulses are added to `out`.
    pub fn start_with_contacts(
        &mut self,
        joints: &[JointSlots],
        h: f64,
        field: &dyn ForceFieldInF64,
        mut stage: ContactStage,
        lambda: &mut [f64],
        out: &mut [JointImpulse],
    ) -> Result<(), GroupFailure> {
        self.start(joints, h, field, lambda)?;
        self.s.passed.clear();
        let (mut done, mut pieces) = (0.0, 0);
        let touch = self.touch_tolerance(h);
        let speed = self.s.v0.iter().fold(0.0f64, |a, v| a.max(v.lin.norm()));
        let near = touch.max(SIMULTANEOUS * speed * h);
        loop {
            let rest = h - done;
            let ignore = self.begin_piece(rest, touch, &stage, lambda);
            for (p, (q, v)) in self
                .s
                .probe
                .iter_mut()
                .zip(self.s.q0.iter().zip(&*self.vel))
            {
                *p = q.drifted(*v, rest);
            }
            let mut end_gap = self.penetration(stage.field, (0.0, touch), &ignore);
            let mut until = rest;
            if end_gap >= -touch {
                let crossing = Crossing {
                    rest,
                    touch,
                    ignore: &ignore,
                };
                let Some((t, gap)) = self.crossed(joints, crossing, field, stage.field, lambda)?
                else {
                    self.add_impulses(out);
                    break;
                };
                (until, end_gap) = (t, gap);
            }
            let search = Search {
                rest: until,
                touch,
                end_gap,
                ignore: &ignore,
            };
            let tau = self.time_of_impact(joints, search, field, stage.field, lambda)?;
            self.add_impulses(out);
            for i in 0..self.states.len() {
                self.s.probe[i] = self.s.q0[i].drifted(self.vel[i], tau);
                self.vel[i] = self.vel[i].plus(self.kick[i]);
            }
            let before = PieceOutcome::of(&stage, &self.s.passed);
            self.meet(joints, (touch, near), done + tau, &mut stage, out)?;
            if tau == 0.0 && before == PieceOutcome::of(&stage, &self.s.passed) {
                self.fail_stalled(joints, (rest, field), stage.field, &ignore, lambda)?;
            }
            pieces += 1;
            if pieces >= MAX_IMPACTS_PER_STEP {
                let body = stage.impacts.last().map(|i| i.body);
                return Err(GroupFailure::ImpactsAccumulate { body });
            }
            done += tau;
            self.s.q0.clone_from(&self.s.probe);
            self.s.v0.copy_from_slice(self.vel);
            self.s.horizon = h - done;
            lambda.copy_from_slice(&self.s.warm);
            self.piece(joints, h - done, field, lambda)?;
        }
        if pieces > 0 {
            self.drift_over_pieces(h, h - done);
        }
        self.check_finite()
    }

    /// A piece that stopped where it began and met nothing there (no impulse, nothing held or
    /// passed by, the velocities as they were): the next would repeat it exactly, so the step
    /// fails now, naming the body of the deepest contact at the whole piece's end (a pair whose
    /// touch parry names by the other body's face as soon as the bodies move: the full yard's
    /// step 317). Returns `Ok` where the velocities did change.
    fn fail_stalled(
        &mut self,
        joints: &[JointSlots],
        (rest, force): (f64, &dyn ForceFieldInF64),
        field: &dyn ContactField,
        ignore: &[ContactId],
        lambda: &mut [f64],
    ) -> Result<(), GroupFailure> {
        if self.vel[..] != self.s.v0[..] {
            return Ok(());
        }
        lambda.copy_from_slice(&self.s.warm);
        self.piece(joints, rest, force, lambda)?;
        for i in 0..self.states.len() {
            self.s.probe[i] = self.s.q0[i].drifted(self.vel[i], rest);
        }
        self.contacts_at(field, 0.0);
        let covered = |c: &ObstacleContact| covered_by(self.s.covering.iter().copied(), c);
        let body = (self.s.contacts.iter())
            .filter(|c| !ignore.contains(&c.id()) && !covered(c))
            .min_by(|a, b| a.dist.total_cmp(&b.dist))
            .map(|c| c.body);
        Err(GroupFailure::Stalled { body })
    }

    /// Where a piece stops (`probe`, at `time` in the step): the impact law, its impulses
    /// added to `out`; or, where no contact took an impulse (nothing closed, or nothing did
    /// once the law's projection put the velocities on the joints), a touch, held where
    /// pressed.
    fn meet(
        &mut self,
        joints: &[JointSlots],
        (touch, near): (f64, f64),
        time: f64,
        stage: &mut ContactStage,
        out: &mut [JointImpulse],
    ) -> Result<(), GroupFailure> {
        self.contacts_at(stage.field, near);
        self.s.impulse.fill(0.0);
        self.hold_grazing(joints, touch, stage);
        let impacts = stage.impacts.len();
        let hit = self.impact_law(joints, (touch, near), time, stage)?;
        if hit {
            self.add_impulses(out);
        }
        if stage.impacts.len() == impacts {
            // Where the law ran, its projection stopped the contacts: the pressed ones are
            // not held anew there (held, the 2 × 2 yard's lost rank in step 235), only passed
            // by if the held rows hold them.
            self.hold_pressed(joints, touch, stage, !hit);
            self.pass_unheld_grazing(touch, stage);
        }
        Ok(())
    }

    /// A piece of `rest` from `q0` begins: its trials' horizon and warm start, the contacts
    /// held at its start, and those its search passes by (returned: the held ones, and those
    /// already in without closing).
    fn begin_piece(
        &mut self,
        rest: f64,
        touch: f64,
        stage: &ContactStage,
        lambda: &[f64],
    ) -> Vec<ContactId> {
        self.s.horizon = rest;
        self.s.warm.clear();
        self.s.warm.extend_from_slice(lambda);
        self.s.covering.clear();
        let mut ignore = self.penetrating_apart(stage.field, touch);
        ignore.extend(stage.held_pairs());
        ignore.extend_from_slice(&self.s.passed);
        let covering = (stage.held_faces.iter())
            .chain(stage.resting.iter().flat_map(|(new, _)| new.iter()))
            .map(|o| (o.id, o.distance > 0.0));
        self.s.covering.extend(covering);
        ignore
    }

    /// A body crossed within the piece though its end is clear: where parry's cast of the
    /// piece's rigid motion finds a first touch, the scheme's own motion is tried a little
    /// after it (1/256 of the rest of the piece, then doubling) until a trial penetrates.
    /// Returns that trial's length and gap, or None, the piece then solved again whole.
    fn crossed(
        &mut self,
        joints: &[JointSlots],
        crossing: Crossing,
        force: &dyn ForceFieldInF64,
        field: &dyn ContactField,
        lambda: &mut [f64],
    ) -> Result<Option<(f64, f64)>, GroupFailure> {
        let Crossing {
            rest,
            touch,
            ignore,
        } = crossing;
        let (states, vel) = (self.states, &*self.vel);
        let motion = |b: RigidBodyHandle| {
            let v = vel[states.iter().position(|s| s.handle == b)?];
            Some((Vector::new(real(v.lin.x), real(v.lin.y)), real(v.ang)))
        };
        let at = BodyPoses::new(self.states, &self.s.q0);
        let Some(hit) = field.first_touch(&at, &motion, real(rest)).map(wide) else {
            return Ok(None);
        };
        for k in (1..=8).rev() {
            let t = hit + (rest - hit) * 0.5f64.powi(k);
            lambda.copy_from_slice(&self.s.warm);
            self.piece(joints, t, force, lambda)?;
            for i in 0..self.states.len() {
                self.s.probe[i] = self.s.q0[i].drifted(self.vel[i], t);
            }
            let gap = self.penetration(field, (0.0, touch), ignore);
            if gap < -touch {
                return Ok(Some((t, gap)));
            }
        }
        lambda.copy_from_slice(&self.s.warm);
        self.piece(joints, rest, force, lambda)?;
        Ok(None)
    }

    /// The contacts already penetrating beyond `touch` at the piece's start `q0` without
    /// closing (left behind by a late step): they do not start a search, nor does another
    /// feature of the pair of such a disk. Those within `touch` that do not close go into
    /// `grazing`.
    fn penetrating_apart(&mut self, field: &dyn ContactField, touch: f64) -> Vec<ContactId> {
        self.s.probe.clone_from(&self.s.q0);
        self.contacts_at(field, touch);
        let contacts = std::mem::take(&mut self.s.contacts);
        let speed = self.s.v0.iter().fold(0.0f64, |a, v| a.max(v.lin.norm()));
        let closing = 1e-12 * speed.max(f64::MIN_POSITIVE);
        // The scratch's own buffer, taken out while `opening` reads the solver.
        let mut grazing = std::mem::take(&mut self.s.grazing);
        let opening = |c: &&ObstacleContact, limit: f64| {
            self.contact_row(c)
                .is_none_or(|r| r.apply(&self.s.v0) >= limit)
        };
        let ignore: Vec<ContactId> = (contacts.iter())
            .filter(|c| wide(c.dist) < -touch && opening(c, 0.0))
            .map(|c| c.id())
            .collect();
        // A contact the impact law sees as not closing and not left out: a touch, or one in
        // already but for its round-off's speed into it (a box the held rows pressed into a
        // wall, at 1e-323 m/s): the search stops where the motion takes it in, and there it
        // is held, or passed by if it cannot be (`pass_unheld_grazing`).
        grazing.clear();
        grazing.extend(
            (contacts.iter())
                .filter(|c| wide(c.dist) <= touch && opening(c, -closing))
                .map(|c| c.id())
                .filter(|id| !ignore.contains(id)),
        );
        self.s.grazing = grazing;
        // A disk's pair touches at one point, whichever feature parry names it by next.
        let round = (contacts.iter())
            .filter(|c| ignore.contains(&c.id()) && (c.rounding > 0.0 || c.other_rounding > 0.0))
            .map(|c| (c.id(), true));
        self.s.covering.extend(round);
        self.s.contacts = contacts;
        ignore
    }

    /// The time in (0, `rest`] at which the first contact touches, on the motion of the
    /// scheme's steps from `q0`: Illinois' regula falsi on the smallest gap at the end of a
    /// trial step, bracketed by the start (apart) and the whole piece (penetrating, at the
    /// search's `end_gap`). Leaves the step to the time found (apart, within the tolerance) in
    /// the buffers.
    fn time_of_impact(
        &mut self,
        joints: &[JointSlots],
        search: Search,
        force: &dyn ForceFieldInF64,
        field: &dyn ContactField,
        lambda: &mut [f64],
    ) -> Result<f64, GroupFailure> {
        let Search {
            rest,
            touch,
            end_gap,
            ignore,
        } = search;
        let speed = self.s.v0.iter().fold(0.0f64, |a, v| a.max(v.lin.norm()));
        let prediction = 4.0 * speed * rest + touch;
        let mut gap_at = |solver: &mut Self, t: f64| -> Result<f64, GroupFailure> {
            lambda.copy_from_slice(&solver.s.warm);
            solver.piece(joints, t, force, lambda)?;
            for i in 0..solver.states.len() {
                solver.s.probe[i] = solver.s.q0[i].drifted(solver.vel[i], t);
            }
            Ok(solver.penetration(field, (prediction, touch), ignore) + touch)
        };
        let (mut lo, mut hi) = (0.0, rest);
        let (mut f_lo, mut f_hi) = (gap_at(self, lo)?, end_gap + touch);
        let mut side = 0;
        for _ in 0..TOI_ITERATIONS {
            if hi - lo <= 4.0 * f64::EPSILON * rest {
                break;
            }
            let secant = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            let t = if f_lo.is_finite() && secant > lo && secant < hi {
                secant
            } else {
                0.5 * (lo + hi)
            };
            let f = gap_at(self, t)?;
            if f < 0.0 {
                (hi, f_hi) = (t, f);
                if side == -1 {
                    f_lo *= 0.5;
                }
                side = -1;
            } else {
                (lo, f_lo) = (t, f);
                if side == 1 {
                    f_hi *= 0.5;
                }
                side = 1;
                if f <= touch {
                    break;
                }
            }
        }
        gap_at(self, lo)?;
        Ok(lo)
    }

    /// After split pieces: the drift velocity that takes each body from its pose at the step's
    /// start to the end of the last piece (of length `last`) in one drift of `h`, and the kick
    /// that turns it into the last piece's end velocity v₀ + 2K.
    fn drift_over_pieces(&mut self, h: f64, last: f64) {
        for i in 0..self.states.len() {
            let end = self.s.q0[i].drifted(self.vel[i], last);
            let start = self.states[i].pose;
            let drift = Vel {
                lin: (end.com - start.com) / h,
                ang: turn(&start, &end) / h,
            };
            let end_velocity = self.vel[i].plus(self.kick[i]);
            self.kick[i] = end_velocity.plus(drift.scaled(-1.0));
            self.vel[i] = drift;
        }
    }
}

/// What a piece's stop changed in its stage: the impacts, the contacts held and those passed
/// by (each only grows within a step).
#[derive(PartialEq)]
struct PieceOutcome {
    impacts: usize,
    held: usize,
    passed: usize,
}

impl PieceOutcome {
    fn of(stage: &ContactStage, passed: &[ContactId]) -> Self {
        PieceOutcome {
            impacts: stage.impacts.len(),
            held: stage.resting.as_ref().map_or(0, |(new, _)| new.len()),
            passed: passed.len(),
        }
    }
}

/// Whether holding `c` adds a friction row to its group: it has friction, and no point of its
/// pair held on a face before it (`earlier`) has the pair's friction row already (see
/// [`super::resting::held_members`]).
fn adds_friction_row<'h>(
    c: &HeldContact,
    mut earlier: impl Iterator<Item = &'h HeldContact>,
) -> bool {
    c.friction > 0.0
        && !earlier
            .any(|o| o.id.0 == c.id.0 && o.id != c.id && o.distance == 0.0 && c.distance == 0.0)
}

/// Whether `c` is the point of a pair held there by another of its features: `held` gives the
/// held contacts (or those passed by) and whether each holds a point (a disk's); a contact on
/// no face (a rounded point on a point) is covered by any of its pair's.
fn covered_by(mut held: impl Iterator<Item = (ContactId, bool)>, c: &ObstacleContact) -> bool {
    let point = c.face == Some(ContactFace::Neither);
    held.any(|(id, held_point)| id.0 == c.pair && id != c.id() && (held_point || point))
}
