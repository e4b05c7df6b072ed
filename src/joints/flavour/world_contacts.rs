//! Contacts from rapier's world: every collider that the joints' bodies, and the plain bodies
//! they may push, can touch within a step, found over rapier's broad phase; and their contacts
//! by parry's queries at the poses the step asks about.

use super::Real;
use super::contacts::{Coefficients, ContactField, ObstacleContact, Surface};
use super::forces::BodyPoses;
use super::rapier::math::{Pose, Vector};
use super::rapier::parry::bounding_volume::BoundingVolume;
use super::rapier::parry::query::{self, NonlinearRigidMotion};
use super::rapier::prelude::{
    ActiveHooks, BroadPhaseBvh, Collider, ColliderHandle, ColliderSet, ImpulseJointSet,
    InteractionGroups, NarrowPhase, PairFilterContext, PhysicsHooks, QueryFilter, RigidBodyHandle,
    RigidBodySet, ShapeType, SharedShape, SolverFlags,
};
use super::set::NonholonomicJointSet;

/// The parts of a rapier world that the contacts are read from.
#[derive(Clone, Copy)]
pub(super) struct WorldParts<'a> {
    pub bodies: &'a RigidBodySet,
    pub colliders: &'a ColliderSet,
    pub impulse_joints: &'a ImpulseJointSet,
    pub broad_phase: &'a BroadPhaseBvh,
    pub narrow_phase: &'a NarrowPhase,
    pub hooks: &'a dyn PhysicsHooks,
}

/// Whether rapier's broad phase lacks an enabled collider: one added or enabled since
/// rapier's last step, or every one before its first (rapier fills the tree only in its
/// step). A collider in a slot freed and reused since is not told apart, nor one whose body
/// was moved since (its box is where rapier last saw it).
pub(super) fn broad_phase_lacks_colliders(world: WorldParts) -> bool {
    let dispatcher = world.narrow_phase.query_dispatcher();
    let (bodies, colliders, filter) = (world.bodies, world.colliders, QueryFilter::default());
    let tree = (world
        .broad_phase
        .as_query_pipeline(dispatcher, bodies, colliders, filter))
    .bvh;
    (colliders.iter_enabled()).any(|(h, _)| tree.leaf_node(h.into_raw_parts().0).is_none())
}

/// One collider of a pair: with its body if that body moves with the group (dynamic or
/// kinematic), or still where it is (a fixed body's collider, or one with no body).
#[derive(Clone)]
struct Side {
    body: Option<RigidBodyHandle>,
    /// The collider's body, moving or not.
    owner: Option<RigidBodyHandle>,
    handle: ColliderHandle,
    shape: SharedShape,
    /// Relative to the body's frame if it has one that moves, else in the world.
    pose: Pose,
    coefficients: Coefficients,
}

impl Side {
    /// The side at `pose` in the world, as the contacts take it.
    fn surface(&self, pose: Pose) -> Surface<'_> {
        Surface {
            shape: self.shape.as_ref(),
            pose,
            coefficients: self.coefficients,
        }
    }
}

/// The contacts of one step: the pairs of colliders in reach of each other, the first of each
/// pair on a body that moves with a group.
#[derive(Clone, Default)]
pub(crate) struct WorldContacts {
    sides: Vec<Side>,
    pairs: Vec<[usize; 2]>,
    reach: Vec<[RigidBodyHandle; 2]>,
    /// The bodies whose contacts the joints solve this step (rapier must not).
    moving: Vec<RigidBodyHandle>,
    /// The bodies of the pairs' sides, sorted (see [`ContactField::may_touch`]).
    touching: Vec<RigidBodyHandle>,
    /// A searched collider was not in rapier's broad phase, which rapier fills only inside
    /// its step: the search missed what rapier has not yet stepped (a world's first step, a
    /// collider added since).
    unseen: bool,
}

/// How far a step of `h` may take any point of a collider of a body moving at `speed` and
/// `spin`, `radius` from its centre of mass, under `gravity`.
fn reach_of(speed: Real, spin: Real, radius: Real, gravity: Real, h: Real) -> Real {
    (speed + spin.abs() * radius + gravity * h) * h
}

// Parry's shapes have no `Debug`: the lists' sizes stand for them.
impl std::fmt::Debug for WorldContacts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WorldContacts")
            .field("sides", &self.sides.len())
            .field("pairs", &self.pairs.len())
            .field("moving", &self.moving)
            .finish_non_exhaustive()
    }
}

impl WorldContacts {
    /// The pairs in reach within a step of `h` under `gravity`, in place of the last search's
    /// (its buffers kept): from each dynamic body of the enabled joints (and the bodies joined
    /// to them by rapier's impulse joints), every collider whose box rapier's broad phase holds
    /// within the body's reach; a plain dynamic body met joins, and its own reach is searched
    /// in turn. `groups` gives a collider's solver groups as the user set them (the solver
    /// holds some at none).
    // The search's inputs, each its own: rapier's queries take theirs one by one too.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn search(
        &mut self,
        scratch: &mut SearchScratch,
        joints: &NonholonomicJointSet,
        world: WorldParts,
        h: Real,
        gravity: Vector,
        margin: Real,
        every_body: bool,
        groups: &dyn Fn(ColliderHandle, &Collider) -> InteractionGroups,
    ) {
        self.clear();
        scratch.begin();
        let mut found = Finder {
            world,
            h,
            gravity: gravity.length(),
            margin: margin + others_reach(world.bodies, h),
            groups,
            contacts: self,
            marks: scratch,
        };
        found.seed(joints);
        if every_body {
            let awake = world.bodies.iter().filter(|(_, b)| !b.is_sleeping());
            for (h, _) in awake {
                found.visit(h);
            }
        }
        while let Some(body) = found.marks.queue.pop() {
            found.search(body);
        }
        self.index_touching();
    }

    /// Empties the lists, keeping their room.
    fn clear(&mut self) {
        self.sides.clear();
        self.pairs.clear();
        self.reach.clear();
        self.moving.clear();
        self.touching.clear();
        self.unseen = false;
    }

    /// Sorts the bodies of the pairs' sides into `touching`.
    fn index_touching(&mut self) {
        let sides = self.pairs.iter().flatten().map(|&k| &self.sides[k]);
        let bodies = sides.flat_map(|s| [s.body, s.owner]).flatten();
        self.touching.extend(bodies);
        self.touching.sort_by_key(|h| h.into_raw_parts());
        self.touching.dedup();
    }

    /// Whether a searched collider was not in rapier's broad phase (see `unseen`).
    pub(super) fn missed_unstepped_colliders(&self) -> bool {
        self.unseen
    }

    /// The bodies whose contacts the joints solve this step.
    pub(super) fn moving_bodies(&self) -> &[RigidBodyHandle] {
        &self.moving
    }

    /// The side's rigid motion from its pose at `at`.
    fn motion_of(
        &self,
        side: &Side,
        at: &BodyPoses,
        motion: &dyn Fn(RigidBodyHandle) -> Option<(Vector, Real)>,
    ) -> Option<NonlinearRigidMotion> {
        let pose = self.pose_at(side, at)?;
        let Some(body) = side.body else {
            return Some(NonlinearRigidMotion::constant_position(pose));
        };
        let com = at.center_of_mass(body)?;
        let (linvel, angvel) = motion(body).unwrap_or((Vector::ZERO, 0.0));
        let local_center = pose.inverse_transform_point(com);
        Some(NonlinearRigidMotion::new(
            pose,
            local_center,
            linvel,
            angvel,
        ))
    }

    fn pose_at(&self, side: &Side, at: &BodyPoses) -> Option<Pose> {
        match side.body {
            Some(b) => at.frame(b).map(|frame| frame * side.pose),
            None => Some(side.pose),
        }
    }
}

/// A pair's number, the same from step to step: its colliders' indices.
fn pair_key(a: ColliderHandle, b: ColliderHandle) -> usize {
    let (a, b) = (a.into_raw_parts().0 as usize, b.into_raw_parts().0 as usize);
    (a << 32) | b
}

/// The fastest any awake body's centre moves over a step of `h` (the boxes in rapier's broad
/// phase are where the bodies were at the end of the last step).
fn others_reach(bodies: &RigidBodySet, h: Real) -> Real {
    let fastest = bodies
        .iter()
        .filter(|(_, b)| !b.is_fixed() && !b.is_sleeping())
        .map(|(_, b)| b.linvel().length())
        .fold(0.0, Real::max);
    fastest * h
}

/// What the search keeps from one step to the next, so that it allocates nothing once grown:
/// marks by the slot of a collider or a body in rapier's arenas, each valid for the search that
/// set it (a slot is one collider or body while the world holds still).
#[derive(Clone, Debug, Default)]
pub(crate) struct SearchScratch {
    /// The search under way; a mark of an earlier one is stale.
    epoch: u64,
    /// Per collider slot: the search that made its side, and the side.
    side_of: Vec<(u64, usize)>,
    /// Per body slot: the search that met it, and the one that counted it among the moving.
    seen: Vec<u64>,
    moving: Vec<u64>,
    /// Per side: its last pair (NONE for none); per pair, each side's pair before it.
    last_pair: Vec<usize>,
    earlier_pair: Vec<[usize; 2]>,
    queue: Vec<RigidBodyHandle>,
}

/// No pair.
const NONE: usize = usize::MAX;

impl SearchScratch {
    /// A new search: every mark stale, the lists empty.
    fn begin(&mut self) {
        self.epoch += 1;
        self.last_pair.clear();
        self.earlier_pair.clear();
        self.queue.clear();
    }

    /// Marks `slot` of `marks` for the search `epoch`; false if it was already.
    fn mark(marks: &mut Vec<u64>, slot: usize, epoch: u64) -> bool {
        if slot >= marks.len() {
            marks.resize(slot + 1, 0);
        }
        let fresh = marks[slot] != epoch;
        marks[slot] = epoch;
        fresh
    }

    /// The side already made for the collider `handle` in this search.
    fn side(&self, handle: ColliderHandle) -> Option<usize> {
        let (epoch, k) = *self.side_of.get(slot(handle))?;
        (epoch == self.epoch).then_some(k)
    }

    /// Notes `k` as the side of the collider `handle` in this search.
    fn set_side(&mut self, handle: ColliderHandle, k: usize) {
        let i = slot(handle);
        if i >= self.side_of.len() {
            self.side_of.resize(i + 1, (0, 0));
        }
        self.side_of[i] = (self.epoch, k);
        self.last_pair.push(NONE);
    }

    /// Whether the sides `a` and `b` already make a pair, either way round.
    fn paired(&self, pairs: &[[usize; 2]], a: usize, b: usize) -> bool {
        let mut p = self.last_pair[a];
        while p != NONE {
            let [x, y] = pairs[p];
            if (x, y) == (a, b) || (x, y) == (b, a) {
                return true;
            }
            p = self.earlier_pair[p][usize::from(x != a)];
        }
        false
    }

    /// Records pair `p` of the sides `[a, b]` in both sides' lists.
    fn add_pair(&mut self, p: usize, [a, b]: [usize; 2]) {
        self.earlier_pair
            .push([self.last_pair[a], self.last_pair[b]]);
        self.last_pair[a] = p;
        self.last_pair[b] = p;
    }
}

/// A collider's slot in rapier's arena.
pub(super) fn slot(handle: ColliderHandle) -> usize {
    handle.into_raw_parts().0 as usize
}

/// A body's slot in rapier's arena.
fn body_slot(handle: RigidBodyHandle) -> usize {
    handle.into_raw_parts().0 as usize
}

/// The search of [`WorldContacts::search`].
struct Finder<'a, 'g, 's> {
    world: WorldParts<'a>,
    h: Real,
    gravity: Real,
    margin: Real,
    groups: &'g dyn Fn(ColliderHandle, &Collider) -> InteractionGroups,
    contacts: &'s mut WorldContacts,
    marks: &'s mut SearchScratch,
}

impl Finder<'_, '_, '_> {
    /// The dynamic bodies of the enabled joints, and those rapier's joints tie to them.
    fn seed(&mut self, joints: &NonholonomicJointSet) {
        for (_, j) in joints.iter().filter(|(_, j)| j.enabled) {
            for body in j.kind.bodies().into_iter().flatten() {
                self.visit(body);
            }
        }
        let mut k = 0;
        while k < self.marks.queue.len() {
            let body = self.marks.queue[k];
            for (a, b, _, _) in self.world.impulse_joints.attached_joints(body) {
                self.visit(if a == body { b } else { a });
            }
            k += 1;
        }
    }

    /// Queues a dynamic body not yet met.
    fn visit(&mut self, body: RigidBodyHandle) {
        let dynamic = self
            .world
            .bodies
            .get(body)
            .is_some_and(|b| b.is_dynamic() && b.is_enabled());
        let epoch = self.marks.epoch;
        if dynamic && SearchScratch::mark(&mut self.marks.seen, body_slot(body), epoch) {
            self.marks.queue.push(body);
        }
    }

    /// Every collider in reach of `body`'s colliders.
    fn search(&mut self, body: RigidBodyHandle) {
        let world = self.world;
        let rb = &world.bodies[body];
        let (speed, spin) = (rb.linvel().length(), rb.angvel());
        let com = rb.center_of_mass();
        let pipeline = world.broad_phase.as_query_pipeline(
            world.narrow_phase.query_dispatcher(),
            world.bodies,
            world.colliders,
            QueryFilter::default().exclude_sensors(),
        );
        for &ch in rb.colliders() {
            let Some(co) = world
                .colliders
                .get(ch)
                .filter(|c| c.is_enabled() && !c.is_sensor())
            else {
                continue;
            };
            let radius = co.compute_aabb().center().distance(com)
                + co.shape().compute_local_bounding_sphere().radius;
            let reach = reach_of(speed, spin, radius, self.gravity, self.h) + self.margin;
            let aabb = co.compute_aabb().loosened(reach);
            let mut seen = false;
            for (oh, other) in pipeline.intersect_aabb_conservative(aabb) {
                seen |= oh == ch;
                if other.parent() != Some(body) && self.may_touch(ch, co, oh, other) {
                    self.pair(body, ch, co, oh, other);
                }
            }
            self.contacts.unseen |= !seen;
        }
    }

    /// Whether rapier would let the two colliders touch and respond: their collision and
    /// (the user's) solver groups, neither a half-space on a moving body, no joint between
    /// their bodies that turns contacts off, and the user's contact filter where either
    /// collider asks for it.
    fn may_touch(
        &self,
        ch: ColliderHandle,
        co: &Collider,
        oh: ColliderHandle,
        other: &Collider,
    ) -> bool {
        co.collision_groups().test(other.collision_groups())
            && (self.groups)(ch, co).test((self.groups)(oh, other))
            && co.shape().shape_type() != ShapeType::HalfSpace
            && !self.joined_without_contacts(co, other)
            && self.filter_lets_through(ch, co, oh, other)
    }

    /// Whether one of rapier's impulse joints between the two colliders' bodies turns their
    /// contacts off (`contacts_enabled(false)`, a hitch), as rapier's narrow phase reads it.
    fn joined_without_contacts(&self, co: &Collider, other: &Collider) -> bool {
        let (Some(a), Some(b)) = (co.parent(), other.parent()) else {
            return false;
        };
        (self.world.impulse_joints.joints_between(a, b)).any(|(_, j)| !j.data.contacts_enabled)
    }

    /// The user's `filter_contact_pair`, as rapier's narrow phase calls it: a pair it drops, or
    /// whose contacts it keeps from the solver, has none for the joints either.
    fn filter_lets_through(
        &self,
        ch: ColliderHandle,
        co: &Collider,
        oh: ColliderHandle,
        other: &Collider,
    ) -> bool {
        let asks = |c: &Collider| c.active_hooks().contains(ActiveHooks::FILTER_CONTACT_PAIRS);
        if !asks(co) && !asks(other) {
            return true;
        }
        let context = PairFilterContext {
            bodies: self.world.bodies,
            colliders: self.world.colliders,
            collider1: ch,
            collider2: oh,
            rigid_body1: co.parent(),
            rigid_body2: other.parent(),
        };
        let flags = self.world.hooks.filter_contact_pair(&context);
        flags.is_some_and(|f| f.contains(SolverFlags::COMPUTE_RIGID_IMPULSES))
    }

    /// The pair of `co` on `body` with `other`, once; a dynamic or kinematic body of `other`
    /// is in reach of `body` (a dynamic one is searched in turn).
    fn pair(
        &mut self,
        body: RigidBodyHandle,
        ch: ColliderHandle,
        co: &Collider,
        oh: ColliderHandle,
        other: &Collider,
    ) {
        let sides = (self.marks.side(ch), self.marks.side(oh));
        if let (Some(a), Some(b)) = sides
            && self.marks.paired(&self.contacts.pairs, a, b)
        {
            return;
        }
        let moving = other
            .parent()
            .filter(|b| self.world.bodies.get(*b).is_some_and(|b| !b.is_fixed()));
        if let Some(o) = moving {
            if other.shape().shape_type() == ShapeType::HalfSpace {
                return;
            }
            self.visit(o);
        }
        // A body with still obstacles alone is a group of its own for the step.
        self.contacts.reach.push([body, moving.unwrap_or(body)]);
        let a = self.side(ch, co, Some(body));
        let b = self.side(oh, other, moving);
        self.marks.add_pair(self.contacts.pairs.len(), [a, b]);
        self.contacts.pairs.push([a, b]);
        let epoch = self.marks.epoch;
        for b in [Some(body), moving].into_iter().flatten() {
            if SearchScratch::mark(&mut self.marks.moving, body_slot(b), epoch) {
                self.contacts.moving.push(b);
            }
        }
    }

    fn side(
        &mut self,
        handle: ColliderHandle,
        co: &Collider,
        body: Option<RigidBodyHandle>,
    ) -> usize {
        if let Some(k) = self.marks.side(handle) {
            return k;
        }
        let pose = match body {
            Some(_) => co.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY),
            None => *co.position(),
        };
        self.contacts.sides.push(Side {
            body,
            owner: co.parent(),
            handle,
            shape: co.shared_shape().clone(),
            pose,
            coefficients: Coefficients::of(co),
        });
        let k = self.contacts.sides.len() - 1;
        self.marks.set_side(handle, k);
        k
    }
}

impl ContactField for WorldContacts {
    fn may_touch(&self, body: RigidBodyHandle) -> bool {
        let key = body.into_raw_parts();
        (self.touching)
            .binary_search_by_key(&key, |h| h.into_raw_parts())
            .is_ok()
    }

    fn contacts(&self, at: &BodyPoses, prediction: Real, out: &mut Vec<ObstacleContact>) {
        for &[a, b] in &self.pairs {
            let (sa, sb) = (&self.sides[a], &self.sides[b]);
            let Some(body) = sa.body.filter(|h| at.frame(*h).is_some()) else {
                continue;
            };
            let (Some(pa), Some(pb)) = (self.pose_at(sa, at), self.pose_at(sb, at)) else {
                continue;
            };
            let pair = pair_key(sa.handle, sb.handle);
            let (mine, theirs) = (sa.surface(pa), sb.surface(pb));
            ObstacleContact::between((body, sb.owner), pair, mine, theirs, prediction, out);
        }
    }

    fn pairs_in_reach(&self, out: &mut Vec<[RigidBodyHandle; 2]>) {
        out.extend_from_slice(&self.reach);
    }

    /// By parry's nonlinear shape cast, pair by pair (a pair with a half-space, which parry
    /// 0.31 cannot cast, is left to the end's check: nothing crosses a half-space).
    fn first_touch(
        &self,
        at: &BodyPoses,
        motion: &dyn Fn(RigidBodyHandle) -> Option<(Vector, Real)>,
        duration: Real,
    ) -> Option<Real> {
        let mut first: Option<Real> = None;
        for &[a, b] in &self.pairs {
            let (sa, sb) = (&self.sides[a], &self.sides[b]);
            if sa.body.is_none_or(|h| at.frame(h).is_none()) {
                continue;
            }
            let (Some(ma), Some(mb)) = (
                self.motion_of(sa, at, motion),
                self.motion_of(sb, at, motion),
            ) else {
                continue;
            };
            let cast = query::cast_shapes_nonlinear(
                &mb,
                sb.shape.as_ref(),
                &ma,
                sa.shape.as_ref(),
                0.0,
                duration,
                false,
            );
            if let Ok(Some(hit)) = cast
                && hit.time_of_impact > 0.0
                && hit.time_of_impact < duration
            {
                first = Some(first.map_or(hit.time_of_impact, |t| t.min(hit.time_of_impact)));
            }
        }
        first
    }
}
