//! A group's bodies as the solver sees them, in f64, and the joints' rows at any configuration
//! of them: the rows where the bodies are, and where a step predicts them.

use nalgebra::Vector2;

use super::holonomic::{Axis, LockedAxis};
use super::joint::{Blade, JointKind};
use super::rapier::prelude::{RigidBody, RigidBodyHandle};
use super::wide;

/// A velocity of one body: linear (of the centre of mass) and angular.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Vel {
    pub lin: Vector2<f64>,
    pub ang: f64,
}

impl Vel {
    pub fn scaled(self, s: f64) -> Self {
        Self {
            lin: self.lin * s,
            ang: self.ang * s,
        }
    }

    pub fn plus(self, o: Self) -> Self {
        Self {
            lin: self.lin + o.lin,
            ang: self.ang + o.ang,
        }
    }

    pub fn is_finite(&self) -> bool {
        self.lin.x.is_finite() && self.lin.y.is_finite() && self.ang.is_finite()
    }
}

/// Where a body is: its centre of mass and its rotation as (cos, sin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Pose {
    pub com: Vector2<f64>,
    pub cos: f64,
    pub sin: f64,
}

impl Default for Pose {
    fn default() -> Self {
        Self {
            com: Vector2::zeros(),
            cos: 1.0,
            sin: 0.0,
        }
    }
}

impl Pose {
    /// The pose after moving with `vel` for `dt` (a drift, as rapier's position update).
    pub fn drifted(&self, vel: Vel, dt: f64) -> Self {
        if vel.ang == 0.0 {
            // Point masses never turn: spare the sine and cosine.
            return Self {
                com: self.com + vel.lin * dt,
                ..*self
            };
        }
        let (s, c) = (vel.ang * dt).sin_cos();
        Self {
            com: self.com + vel.lin * dt,
            cos: self.cos * c - self.sin * s,
            sin: self.sin * c + self.cos * s,
        }
    }

    pub fn rotate(&self, v: Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
        )
    }
}

/// One body of a group: its pose, velocity and inverse mass, in f64. A fixed or kinematic body
/// has zero inverse mass: it moves as it is told and takes no impulse.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct BodyState {
    pub handle: RigidBodyHandle,
    pub pose: Pose,
    pub vel: Vel,
    /// Inverse mass per axis (zero on a locked axis or a non-dynamic body).
    pub inv_mass: Vector2<f64>,
    pub inv_inertia: f64,
    /// The centre of mass in the body's frame, from its origin.
    pub local_com: Vector2<f64>,
    pub dynamic: bool,
    /// The forces rapier would apply over the step, held constant: gravity (with the body's
    /// scale) and the user force, on the centre of mass; and the user torque.
    pub force: Vector2<f64>,
    pub torque: f64,
}

pub(super) fn v64(v: super::rapier::math::Vector) -> Vector2<f64> {
    Vector2::new(wide(v.x), wide(v.y))
}

/// The body's velocity as the solver reads it.
pub(super) fn v64_of(rb: &RigidBody) -> Vel {
    Vel {
        lin: v64(rb.linvel()),
        ang: wide(rb.angvel()),
    }
}

impl BodyState {
    /// The body now, under `gravity`.
    #[inline]
    pub fn of(handle: RigidBodyHandle, rb: &RigidBody, gravity: Vector2<f64>) -> Self {
        Self::read(handle, rb, Some(gravity))
    }

    /// The body now, its force and torque left zero: for a stage that applies no force (a
    /// projection), which then reads none of the body's force fields.
    #[inline]
    pub fn without_forces(handle: RigidBodyHandle, rb: &RigidBody) -> Self {
        Self::read(handle, rb, None)
    }

    #[inline(always)]
    fn read(handle: RigidBodyHandle, rb: &RigidBody, gravity: Option<Vector2<f64>>) -> Self {
        let rot = rb.rotation();
        let mp = rb.mass_properties();
        let dynamic = rb.is_dynamic();
        let (inv_mass, inv_inertia) = if dynamic {
            (
                v64(mp.effective_inv_mass),
                wide(mp.effective_world_inv_inertia),
            )
        } else {
            (Vector2::zeros(), 0.0)
        };
        Self {
            handle,
            // From the pose, not rapier's cached world centre of mass, which a body without
            // mass (a fixed pivot) leaves at the origin until a step.
            pose: Pose {
                com: v64(rb.translation() + *rot * mp.local_mprops.local_com),
                cos: wide(rot.cos()),
                sin: wide(rot.sin()),
            },
            // Rapier never moves a fixed body, whatever velocity it was given.
            vel: if rb.is_fixed() {
                Vel::default()
            } else {
                v64_of(rb)
            },
            inv_mass,
            inv_inertia,
            local_com: v64(mp.local_mprops.local_com),
            dynamic,
            force: match gravity {
                Some(g) if dynamic => {
                    g * (wide(rb.mass()) * wide(rb.gravity_scale())) + v64(rb.user_force())
                }
                _ => Vector2::zeros(),
            },
            torque: match gravity {
                Some(_) if dynamic => wide(rb.user_torque()),
                _ => 0.0,
            },
        }
    }

    /// M⁻¹ applied to an impulse.
    pub fn respond(&self, lin: Vector2<f64>, ang: f64) -> Vel {
        Vel {
            lin: self.inv_mass.component_mul(&lin),
            ang: self.inv_inertia * ang,
        }
    }

    /// True when the body has no mass at all although it is dynamic.
    #[inline]
    pub fn massless(&self) -> bool {
        self.dynamic && self.inv_mass == Vector2::zeros() && self.inv_inertia == 0.0
    }
}

/// One body's part of a row: J's linear and angular entries for that body's velocity.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Entry {
    pub slot: usize,
    pub lin: Vector2<f64>,
    pub ang: f64,
}

/// A constraint row: at most two bodies' entries.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Row {
    pub entries: [Option<Entry>; 2],
}

impl Row {
    /// Calls `f` on each body's entry (one or two), without an iterator's overhead: these
    /// loops run several times per row per step.
    #[inline]
    pub fn each(&self, mut f: impl FnMut(&Entry)) {
        if let Some(e) = &self.entries[0] {
            f(e);
        }
        if let Some(e) = &self.entries[1] {
            f(e);
        }
    }

    /// Σ |J| |v|: the size of J v's terms, against which its round-off is judged.
    #[inline]
    pub fn magnitude(&self, vel: &[Vel]) -> f64 {
        let mut s = 0.0;
        self.each(|e| {
            s += e.lin.norm() * vel[e.slot].lin.norm() + (e.ang * vel[e.slot].ang).abs();
        });
        s
    }

    /// J v for the velocities `vel` (indexed by slot).
    #[inline]
    pub fn apply(&self, vel: &[Vel]) -> f64 {
        let mut s = 0.0;
        self.each(|e| s += e.lin.dot(&vel[e.slot].lin) + e.ang * vel[e.slot].ang);
        s
    }
}

/// The derivative of a knife-edge row's value n · u_P with respect to the poses, for a fixed
/// velocity: ∂/∂θ of the blade body and ∂/∂x of its centre and of the other body's centre.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct RowGradient {
    pub slot: usize,
    pub d_angle: f64,
    pub d_com: Vector2<f64>,
    pub other: Option<(usize, Vector2<f64>)>,
    /// ∂/∂θ of the other body (a contact's friction row's; 0, and skipped, for a knife edge).
    pub other_angle: f64,
}

impl RowGradient {
    /// The change of the row's value when body `slot` moves by `d` (δx = d.lin, δθ = d.ang).
    #[inline]
    pub fn apply_slot(&self, slot: usize, d: Vel) -> f64 {
        let mut s = 0.0;
        if slot == self.slot {
            s += self.d_com.dot(&d.lin) + self.d_angle * d.ang;
        }
        if let Some((o, g)) = self.other
            && o == slot
        {
            s += g.dot(&d.lin);
            if self.other_angle != 0.0 {
                s += self.other_angle * d.ang;
            }
        }
        s
    }
}

/// A knife edge's row: its normal n for the body's velocity and lever × n for its spin.
fn knife_row(slot: usize, n: Vector2<f64>, lever: Vector2<f64>) -> Row {
    Row {
        entries: [
            Some(Entry {
                slot,
                lin: n,
                ang: lever.x * n.y - lever.y * n.x,
            }),
            None,
        ],
    }
}

/// What a row constrains: one of the set's joints, or one locked axis of a rapier joint.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) enum RowKind {
    Joint(JointKind),
    Locked(LockedAxis),
}

/// One row of a group, and which slots its bodies take in the group.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct JointSlots {
    pub kind: RowKind,
    pub slots: [Option<usize>; 2],
}

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// A knife edge's unit normal, its lever arm from the centre of mass to the blade point, and
/// for a blade along or across a line, the line's unit direction and length.
type KnifeGeometry = (Vector2<f64>, Vector2<f64>, Option<(Vector2<f64>, f64)>);

/// The geometry of a knife edge at `pose`.
#[inline]
fn knife_geometry(
    local_point: Vector2<f64>,
    blade: &Blade,
    body: &BodyState,
    pose: &Pose,
    other: Option<&Pose>,
) -> KnifeGeometry {
    let lever = pose.rotate(local_point - body.local_com);
    match (*blade, other) {
        (Blade::Fixed(d), _) => (perp(pose.rotate(v64(d))), lever, None),
        (Blade::AlongLineTo(_), Some(o)) | (Blade::AcrossLineTo(_), Some(o)) => {
            let d = o.com - pose.com;
            let len = d.norm();
            if len == 0.0 {
                // Coincident centres (a line from a body to itself) give the blade no
                // direction: a zero row, whose lost rank the solve reports.
                return (Vector2::zeros(), lever, None);
            }
            let e = d / len;
            let n = if matches!(blade, Blade::AlongLineTo(_)) {
                perp(e)
            } else {
                -e
            };
            (n, lever, Some((e, len)))
        }
        _ => (Vector2::new(f64::NAN, f64::NAN), lever, None),
    }
}

impl JointSlots {
    /// The rate the row's velocity must have, G v = rate: a steered angle's δ̇, else 0.
    #[inline]
    pub fn rate(&self) -> f64 {
        match &self.kind {
            RowKind::Locked(axis) => axis.rate,
            RowKind::Joint(_) => 0.0,
        }
    }

    /// A held contact's coefficient of friction, for its friction row ([`Axis::Tangent`]),
    /// and the number of normal rows before it whose forces bound it.
    #[inline]
    pub fn friction(&self) -> Option<(f64, usize)> {
        match &self.kind {
            RowKind::Locked(axis) if axis.axis == Axis::Tangent => {
                Some((axis.friction, axis.normals))
            }
            _ => None,
        }
    }

    /// Whether the row is a held contact's normal, whose force only pushes.
    #[inline]
    pub fn unilateral(&self) -> bool {
        matches!(&self.kind, RowKind::Locked(axis) if axis.unilateral)
    }

    /// A knife edge's lateral force limit, if it has one.
    #[inline]
    pub fn lateral_limit(&self) -> Option<f64> {
        match &self.kind {
            RowKind::Joint(kind) => super::joint::lateral_limit(kind),
            RowKind::Locked(_) => None,
        }
    }

    /// True for rows that depend only on positions (knife edges), which the geometric step
    /// can take (its Newton solve needs their derivative with respect to the poses).
    #[inline]
    pub fn is_geometric(&self) -> bool {
        matches!(
            self.kind,
            RowKind::Joint(JointKind::KnifeEdge(_)) | RowKind::Locked(_)
        )
    }

    /// A locked axis of a rapier joint, with its two slots.
    #[inline]
    pub fn locked(&self) -> Option<(&LockedAxis, [usize; 2])> {
        match (&self.kind, self.slots) {
            (RowKind::Locked(axis), [Some(a), Some(b)]) => Some((axis, [a, b])),
            _ => None,
        }
    }

    /// A locked axis' Φ at `poses`; None for any other row.
    #[inline]
    pub fn position_error(&self, states: &[BodyState], poses: &[Pose]) -> Option<f64> {
        let (axis, [a, b]) = self.locked()?;
        Some(axis.position_error([&states[a], &states[b]], [&poses[a], &poses[b]]))
    }

    /// The row at the poses `poses` (indexed by slot), for velocities `vel` where the row
    /// depends on them (the orthogonality row). A joint without its slots (which the groups
    /// never build) gets an empty row, which the solve reports as dependent.
    #[inline(always)]
    pub fn row(&self, states: &[BodyState], poses: &[Pose], vel: &[Vel]) -> Row {
        match (&self.kind, self.slots) {
            (RowKind::Joint(JointKind::KnifeEdge(_)), _) => self
                .knife(states, poses)
                .map_or_else(Row::default, |(b, (n, lever, _))| knife_row(b, n, lever)),
            (RowKind::Joint(JointKind::Orthogonality(_)), [Some(a), Some(b)]) => Row {
                entries: [
                    Some(Entry {
                        slot: a,
                        lin: vel[b].lin,
                        ang: 0.0,
                    }),
                    Some(Entry {
                        slot: b,
                        lin: vel[a].lin,
                        ang: 0.0,
                    }),
                ],
            },
            (RowKind::Locked(_), _) => self.locked_row(states, poses),
            _ => Row::default(),
        }
    }

    /// A locked axis' row, out of the knife edges' way.
    #[cold]
    #[inline(never)]
    fn locked_row(&self, states: &[BodyState], poses: &[Pose]) -> Row {
        self.locked().map_or_else(Row::default, |(axis, [a, b])| {
            axis.row([&states[a], &states[b]], [&poses[a], &poses[b]], [a, b])
        })
    }

    /// A held contact's friction row at `poses` and its value's gradient with respect to the
    /// poses at the velocities `vel`; None for any other row.
    #[inline]
    pub fn friction_row_and_gradient(
        &self,
        states: &[BodyState],
        poses: &[Pose],
        vel: &[Vel],
    ) -> Option<(Row, RowGradient)> {
        let (axis, [a, b]) = self.locked()?;
        if axis.axis != Axis::Tangent {
            return None;
        }
        let (st, at) = ([&states[a], &states[b]], [&poses[a], &poses[b]]);
        let row = axis.row(st, at, [a, b]);
        Some((row, axis.tangent_gradient(st, at, [a, b], [vel[a], vel[b]])))
    }

    /// A knife edge's body slot, normal, lever arm and line (see [`knife_geometry`]).
    #[inline(always)]
    fn knife(&self, states: &[BodyState], poses: &[Pose]) -> Option<(usize, KnifeGeometry)> {
        let RowKind::Joint(JointKind::KnifeEdge(k)) = &self.kind else {
            return None;
        };
        let b = self.slots[0]?;
        let other = self.slots[1].map(|o| &poses[o]);
        Some((
            b,
            knife_geometry(v64(k.local_point), &k.blade, &states[b], &poses[b], other),
        ))
    }

    /// A knife edge's body slot and its row at the bodies' own poses: the normal n and the
    /// spin entry lever × n, as [`Self::row`] makes them.
    #[inline(always)]
    pub fn knife_here(&self, states: &[BodyState]) -> Option<(usize, Vector2<f64>, f64)> {
        let RowKind::Joint(JointKind::KnifeEdge(k)) = &self.kind else {
            return None;
        };
        let b = self.slots[0]?;
        let other = self.slots[1].map(|o| &states[o].pose);
        let body = &states[b];
        let (n, lever, _) = knife_geometry(v64(k.local_point), &k.blade, body, &body.pose, other);
        Some((b, n, lever.x * n.y - lever.y * n.x))
    }

    /// A knife edge's row at `poses` and the gradient of its value at the velocity `vel`
    /// with respect to the poses; None for a row without a geometric derivative.
    #[inline]
    pub fn knife_row_and_gradient(
        &self,
        states: &[BodyState],
        poses: &[Pose],
        vel: &[Vel],
    ) -> Option<(Row, RowGradient)> {
        let (b, (n, lever, line)) = self.knife(states, poses)?;
        let RowKind::Joint(JointKind::KnifeEdge(k)) = &self.kind else {
            return None;
        };
        let row = knife_row(b, n, lever);
        // u_P = v + ω perp(lever); rotating the body turns the lever (and a fixed blade).
        let w = vel[b].ang;
        let point_vel = vel[b].lin + perp(lever) * w;
        let mut d_angle = -w * n.dot(&lever);
        let mut grad = RowGradient {
            slot: b,
            ..Default::default()
        };
        match (line, self.slots[1]) {
            (Some((e, len)), Some(o)) => {
                // δe = perp(e) (perp(e) · δd) / |d|, δd = δx_other − δx_body.
                let along = matches!(k.blade, Blade::AlongLineTo(_));
                let across_speed = if along {
                    e.dot(&point_vel)
                } else {
                    perp(e).dot(&point_vel)
                };
                let c = -across_speed / len;
                let g = perp(e) * c;
                grad.d_com = -g;
                grad.other = Some((o, g));
            }
            _ => d_angle += perp(n).dot(&point_vel),
        }
        grad.d_angle = d_angle;
        Some((row, grad))
    }
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A frame's world rotation, as (cos, sin): its body's pose, then its rotation in the body.
fn world_frame(pose: &Pose, (c, s): (f64, f64)) -> (f64, f64) {
    (pose.cos * c - pose.sin * s, pose.sin * c + pose.cos * s)
}

/// What a locked axis needs at some poses: each body's lever from its centre of mass to its
/// anchor, the anchors' separation d = P₂ − P₁, and the first frame's world rotation.
struct Geometry {
    levers: [Vector2<f64>; 2],
    d: Vector2<f64>,
    frame1: (f64, f64),
}

impl LockedAxis {
    fn geometry(&self, states: [&BodyState; 2], poses: [&Pose; 2]) -> Geometry {
        let lever = |k: usize| poses[k].rotate(self.anchors[k] - states[k].local_com);
        let levers = [lever(0), lever(1)];
        let d = poses[1].com + levers[1] - poses[0].com - levers[0];
        Geometry {
            levers,
            d,
            frame1: world_frame(poses[0], self.frames[0]),
        }
    }

    /// The direction that a linear row locks, in the world: the first frame's axis, or the
    /// line between the anchors for a distance.
    fn direction(&self, g: &Geometry) -> Vector2<f64> {
        let x = Vector2::new(g.frame1.0, g.frame1.1);
        match self.axis {
            Axis::LinY => perp(x),
            Axis::Distance => g.d / g.d.norm(),
            _ => x,
        }
    }

    /// Φ at the poses: the anchors' separation along the axis (m), or the frames' relative
    /// angle (rad, in (−π, π]).
    pub fn position_error(&self, states: [&BodyState; 2], poses: [&Pose; 2]) -> f64 {
        if self.axis == Axis::Tangent {
            // A velocity row: no position to hold.
            return 0.0;
        }
        if self.axis == Axis::Ang {
            let (c1, s1) = world_frame(poses[0], self.frames[0]);
            let (c2, s2) = world_frame(poses[1], self.frames[1]);
            // The second frame in the first: conj(R₁) R₂.
            return (c1 * s2 - s1 * c2).atan2(c1 * c2 + s1 * s2);
        }
        let g = self.geometry(states, poses);
        if self.axis == Axis::Distance {
            return g.d.norm() - self.length;
        }
        self.direction(&g).dot(&g.d)
    }

    /// A held contact's normal n (along d for a disk's, else the first frame's), its tangent
    /// t = perp(n), and the levers from each body's centre of mass to the contact point C
    /// (the second origin less the rounding along n).
    fn contact_frame(
        &self,
        g: &Geometry,
        poses: [&Pose; 2],
    ) -> (Vector2<f64>, Vector2<f64>, [Vector2<f64>; 2]) {
        let n = if self.length > 0.0 {
            g.d / g.d.norm()
        } else {
            Vector2::new(g.frame1.0, g.frame1.1)
        };
        let r2 = g.levers[1] - n * self.rounding;
        let r1 = poses[1].com - poses[0].com + r2;
        (n, perp(n), [r1, r2])
    }

    /// A held contact's friction row: the slip t · (u_C2 − u_C1) of the bodies' material
    /// points at the contact point C (the second origin less the rounding along n), t = perp(n).
    fn tangent_row(&self, g: &Geometry, poses: [&Pose; 2], slots: [usize; 2]) -> Row {
        let (_, t, [r1, r2]) = self.contact_frame(g, poses);
        let entry = |slot, lin, ang| Some(Entry { slot, lin, ang });
        Row {
            entries: [
                entry(slots[0], -t, -cross(r1, t)),
                entry(slots[1], t, cross(r2, t)),
            ],
        }
    }

    /// The gradient of [`Self::tangent_row`]'s value t · w with respect to the poses, at the
    /// velocities `vel`, w the points' relative velocity at C. The points' levers turn with
    /// their bodies (t · perp(δr) = n · δr); t turns with the first frame, or with d for a
    /// disk's contact (δt = −n (t · δd) / |d|).
    fn tangent_gradient(
        &self,
        states: [&BodyState; 2],
        poses: [&Pose; 2],
        slots: [usize; 2],
        vel: [Vel; 2],
    ) -> RowGradient {
        let g = self.geometry(states, poses);
        let disk = self.length > 0.0;
        let (n, t, [r1, r2]) = self.contact_frame(&g, poses);
        let (w1, w2) = (vel[0].ang, vel[1].ang);
        let slip = vel[1].lin + perp(r2) * w2 - vel[0].lin - perp(r1) * w1;
        let mut d_com = [n * w1, -n * w1];
        let mut d_angle = [0.0, (w2 - w1) * cross(g.levers[1], n)];
        if disk {
            let c = -n.dot(&slip) / g.d.norm();
            d_com[0] -= t * c;
            d_com[1] += t * c;
            d_angle[0] -= c * n.dot(&g.levers[0]);
            d_angle[1] += c * n.dot(&g.levers[1]);
        } else {
            d_angle[0] -= n.dot(&slip);
        }
        RowGradient {
            slot: slots[0],
            d_angle: d_angle[0],
            d_com: d_com[0],
            other: Some((slots[1], d_com[1])),
            other_angle: d_angle[1],
        }
    }

    /// G = ∂Φ/∂q at the poses, on the slots `slots`: for a linear axis along e,
    /// [−eᵀ, perp(e)·d − r₁ × e] on the first body and [eᵀ, r₂ × e] on the second (for a
    /// distance, e = d/|d| turns with neither frame: no perp(e)·d).
    pub fn row(&self, states: [&BodyState; 2], poses: [&Pose; 2], slots: [usize; 2]) -> Row {
        let entry = |slot, lin, ang| Some(Entry { slot, lin, ang });
        if self.axis == Axis::Ang {
            return Row {
                entries: [
                    entry(slots[0], Vector2::zeros(), -1.0),
                    entry(slots[1], Vector2::zeros(), 1.0),
                ],
            };
        }
        let g = self.geometry(states, poses);
        if self.axis == Axis::Tangent {
            return self.tangent_row(&g, poses, slots);
        }
        let e = self.direction(&g);
        let turn = if self.axis == Axis::Distance {
            0.0
        } else {
            perp(e).dot(&g.d)
        };
        Row {
            entries: [
                entry(slots[0], -e, turn - cross(g.levers[0], e)),
                entry(slots[1], e, cross(g.levers[1], e)),
            ],
        }
    }
}
