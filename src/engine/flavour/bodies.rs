//! Planar bodies ([`crate::bodies`]) in rapier: each body a rapier body with its mass and
//! inertia, each knife edge a joint from [`super::joints`] (or a motor under
//! [`Scheme::Motor`]), each revolute rapier's own `RevoluteJoint`, each disk a ball collider
//! and each wall a half-space. One or more copies of the scene side by side (for benchmarks;
//! the first is the one reported).
//!
//! Under the plugin's schemes the solver takes every revolute into its solve
//! ([`RapierJoints::All`]), so a body hung on a revolute with no knife edge anywhere (a
//! pendulum) is stepped at the integrator's order too. A spring between bodies of one joint
//! group is a force field the geometric step evaluates at its stages; any other spring is a
//! rapier user force, set at each step's start (first order).
//!
//! Each drive is the plugin's [`Drive`] on its body, set before each step from its schedule at
//! the step's mid-time (a body in no joint group takes it as a rapier user force instead);
//! each steered revolute is a rapier revolute with a position motor, its target δ(t₁) and
//! target velocity δ̇(t₁) set before each step (t₁ the step's end), which the plugin holds as
//! the rheonomic row angle = δ.
//!
//! A knife edge with a `max_lateral_force` is the plugin's limited blade
//! ([`KnifeEdge::max_lateral_force`]); [`RapierBodies::skidding`] says which skid, so that the
//! metrics count their slip as slip, not as a violation.

use nalgebra::Vector2;

use super::joints::{
    Blade, BodyPoses, ContactField, Drive, Drives, ForceField, ForceFieldInF64, Impact, Integrator,
    KnifeEdge, NonholonomicError, NonholonomicJointHandle, NonholonomicJointSet,
    NonholonomicSolver, RapierJoints,
};
use super::rapier::math::Vector;
use super::rapier::prelude::*;
use super::world::Sets;
use super::{Real, real, wide};
use crate::bodies::{BodiesScene, BodiesState, BodyState, spring_load};
use crate::engine::{RapierSettings, Scheme};

#[cfg(feature = "reference")]
mod method;
#[cfg(feature = "reference")]
pub use method::{BodiesStepError, RapierBodiesMethod};

/// A steered revolute's motor stiffness: any positive value makes the plugin hold the angle
/// exactly (it never enters the plugin's solve); rapier's own solve, under the schemes that
/// leave the joint to it, pulls the angle to its target with it.
const STEER_STIFFNESS: Real = 1e4;

fn from64(v: Vector2<f64>) -> Vector {
    Vector::new(real(v.x), real(v.y))
}

fn to64(v: Vector) -> Vector2<f64> {
    Vector2::new(wide(v.x), wide(v.y))
}

/// Where each copy's bodies are, and which springs the geometric step takes as a field.
struct SpringField {
    scene: BodiesScene,
    /// Per rapier body (by its handle's index): its copy and its body index.
    body_of: Vec<Option<(usize, usize)>>,
    /// The handles, per copy, by body index.
    handles: Vec<Vec<RigidBodyHandle>>,
    /// Per spring: true when the field applies it (both ends in one group, or fixed).
    in_field: Vec<bool>,
    /// Every body at its start, for the fixed ones' poses (read at every stage: not rebuilt).
    start: Vec<BodyState>,
    /// The scene's drives on bodies of the joints' groups, set before each step.
    drives: Drives,
    /// Per drive: true when the field applies it (its body is in a joint group).
    drive_in_field: Vec<bool>,
}

impl SpringField {
    /// The field of `scene`'s copies at `handles` (the geometric step's when `geometric`:
    /// none of the springs or drives is in the field otherwise), `count` rapier bodies so far.
    fn new(
        scene: &BodiesScene,
        handles: Vec<Vec<RigidBodyHandle>>,
        geometric: bool,
        count: usize,
    ) -> Self {
        let labels = groups(scene);
        let in_field = (scene.springs().iter())
            .map(|s| geometric && spring_in_field(scene, &labels, s.bodies))
            .collect();
        let drive_in_field = (scene.drives().iter())
            .map(|d| geometric && labels[d.body].is_some())
            .collect();
        let mut body_of = vec![None; count + 1];
        for (copy, hs) in handles.iter().enumerate() {
            for (i, h) in hs.iter().enumerate() {
                let index = h.into_raw_parts().0 as usize;
                body_of.resize(body_of.len().max(index + 1), None);
                body_of[index] = Some((copy, i));
            }
        }
        Self {
            scene: scene.clone(),
            body_of,
            handles,
            in_field,
            start: scene.initial_state().bodies,
            drives: Drives::new(),
            drive_in_field,
        }
    }

    /// Body `i` of `copy` at this stage: from the group's poses, or the scene for a fixed one.
    fn end(&self, copy: usize, i: usize, at: &BodyPoses) -> Option<BodyState> {
        let b = &self.scene.bodies()[i];
        if b.fixed {
            return Some(self.start[i]);
        }
        let h = self.handles[copy][i];
        Some(BodyState {
            position: at.center_of_mass_in_f64(h)?,
            angle: at.angle_in_f64(h)?,
            velocity: Vector2::zeros(),
            omega: 0.0,
        })
    }
}

impl ForceFieldInF64 for SpringField {
    fn force_in_f64(&self, body: RigidBodyHandle, at: &BodyPoses) -> (Vector2<f64>, f64) {
        let (f, t) = self.drives.force(body, at);
        let mut total = (to64(f), wide(t));
        let index = body.into_raw_parts().0 as usize;
        let Some(Some((copy, i))) = self.body_of.get(index).copied() else {
            return total;
        };
        let springs = self.scene.springs().iter().zip(&self.in_field);
        for (spring, _) in springs.filter(|(s, f)| **f && s.bodies.contains(&i)) {
            let ends = spring.bodies.map(|j| self.end(copy, j, at));
            let [Some(a), Some(b)] = ends else { continue };
            for side in (0..2).filter(|&side| spring.bodies[side] == i) {
                let load = spring_load(spring, [&a, &b], side);
                total.0 += load.force;
                total.1 += load.torque;
            }
        }
        total
    }
}

/// The joint groups the solver will form: dynamic bodies joined by revolutes, each with a
/// knife edge or a revolute, as a label per body (None for a body in no group).
fn groups(scene: &BodiesScene) -> Vec<Option<usize>> {
    let n = scene.bodies().len();
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], mut i: usize) -> usize {
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    let dynamic = |i: usize| !scene.bodies()[i].fixed;
    let mut member = vec![false; n];
    for e in scene.knife_edges() {
        member[e.body] = true;
    }
    for r in scene.revolutes() {
        let [i, j] = r.bodies;
        member[i] |= dynamic(i);
        member[j] |= dynamic(j);
        if dynamic(i) && dynamic(j) {
            let (a, b) = (find(&mut root, i), find(&mut root, j));
            root[a] = b;
        }
    }
    (0..n)
        .map(|i| member[i].then(|| find(&mut root, i)))
        .collect()
}

/// True when the geometric step's field can apply the spring: its dynamic ends share a group.
fn spring_in_field(scene: &BodiesScene, labels: &[Option<usize>], bodies: [usize; 2]) -> bool {
    let ends: Vec<Option<usize>> = (bodies.iter())
        .filter(|&&i| !scene.bodies()[i].fixed)
        .map(|&i| labels[i])
        .collect();
    ends.iter().all(Option::is_some) && ends.windows(2).all(|w| w[0] == w[1])
}

/// One or more copies of a scene of planar bodies in one rapier world, advanced by a
/// [`Scheme`], or by bare pipeline steps without joints (`scheme = None`, the cost baseline).
pub struct RapierBodies {
    scheme: Option<Scheme>,
    sets: Sets,
    bodies: RigidBodySet,
    joints: NonholonomicJointSet,
    /// The first copy's knife edges, by knife-edge index (none under the motors).
    knives: Vec<NonholonomicJointHandle>,
    /// True once a step was taken.
    stepped: bool,
    solver: NonholonomicSolver,
    field: SpringField,
    /// Under [`Scheme::Motor`]: each copy's knife edges' motors, by knife-edge index.
    motors: Vec<Vec<ImpulseJointHandle>>,
    /// Each copy's steered revolutes, by steering index.
    steered: Vec<Vec<ImpulseJointHandle>>,
    /// The joints solve the disks' contacts, found in the world at each step.
    joints_solve_contacts: bool,
    /// Each body's angle of the first copy, unwrapped from step to step.
    angles: Vec<f64>,
    /// The bench's motor floor: the motors' frames are never re-aligned.
    motor_frames_held: bool,
    /// Steps taken, for the state's time.
    steps: u64,
    /// The step, in f64.
    dt: f64,
}

impl RapierBodies {
    /// `count` copies of `scene` starting from `start` (on the constraints), side by side in one
    /// world of `settings` stepping at `dt`; `scheme` None makes bare pipeline steps.
    pub fn new(
        scene: &BodiesScene,
        start: &BodiesState,
        settings: &RapierSettings,
        scheme: Option<Scheme>,
        dt: f64,
        count: usize,
    ) -> Self {
        let mut sets = Sets::new(dt, settings);
        let mut bodies = RigidBodySet::new();
        let integrator = match scheme {
            Some(Scheme::Geometric) => Integrator::Geometric,
            _ => Integrator::Projection,
        };
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        solver.set_rapier_joints(RapierJoints::All);
        // The science's comparison: every disk's impacts at their times, plain pucks' too.
        solver.set_every_contact(true);
        let spacing = Self::spacing(scene, start);
        let handles: Vec<Vec<RigidBodyHandle>> = (0..count)
            .map(|k| {
                let shift = Vector2::new(k as f64 * spacing, 0.0);
                Self::insert_bodies(scene, start, shift, &mut bodies, &mut sets)
            })
            .collect();
        let mut joints = NonholonomicJointSet::new();
        let mut knives = Vec::new();
        let mut motors = Vec::new();
        let ground =
            (scheme == Some(Scheme::Motor)).then(|| bodies.insert(RigidBodyBuilder::fixed()));
        let mut steered = Vec::new();
        for copy in &handles {
            steered.push(Self::insert_revolutes(
                scene,
                copy,
                &mut sets.impulse_joints,
            ));
            match (scheme, ground) {
                (Some(_), Some(g)) => motors.push(Self::insert_motors(scene, copy, g, &mut sets)),
                (Some(_), None) => {
                    let inserted = Self::insert_knife_edges(scene, copy, &mut joints);
                    if knives.is_empty() {
                        knives = inserted;
                    }
                }
                (None, _) => {}
            }
        }
        let geometric = scheme == Some(Scheme::Geometric);
        let field = SpringField::new(scene, handles, geometric, bodies.len());
        let mut world = Self {
            scheme,
            sets,
            bodies,
            joints,
            knives,
            stepped: false,
            solver,
            field,
            motors,
            steered,
            joints_solve_contacts: false,
            angles: start.bodies.iter().map(|b| b.angle).collect(),
            motor_frames_held: false,
            steps: 0,
            dt,
        };
        world.add_colliders();
        world.align_motors();
        world
    }

    /// How far apart the copies stand: past the scene's extent, so that no two copies' disks
    /// meet.
    fn spacing(scene: &BodiesScene, start: &BodiesState) -> f64 {
        let reach = (scene.bodies().iter().zip(&start.bodies))
            .map(|(b, s)| {
                s.position.norm() + b.radius.or(b.half_extents.map(|e| e.norm())).unwrap_or(0.0)
            })
            .fold(0.0, f64::max);
        4.0 * (reach + 1.0)
    }

    /// The scene's bodies, shifted by `shift`, by body index.
    fn insert_bodies(
        scene: &BodiesScene,
        start: &BodiesState,
        shift: Vector2<f64>,
        bodies: &mut RigidBodySet,
        sets: &mut Sets,
    ) -> Vec<RigidBodyHandle> {
        let parts = scene.bodies().iter().zip(&start.bodies);
        parts
            .map(|(b, s)| {
                let pose = Pose::new(from64(s.position + shift), real(s.angle));
                let builder = if b.fixed {
                    RigidBodyBuilder::fixed().pose(pose)
                } else {
                    RigidBodyBuilder::dynamic()
                        .pose(pose)
                        .linvel(from64(s.velocity))
                        .angvel(real(s.omega))
                        .additional_mass_properties(MassProperties::new(
                            Vector::ZERO,
                            real(b.mass),
                            real(b.inertia),
                        ))
                        .can_sleep(false)
                };
                let h = bodies.insert(builder);
                // Rapier applies additional mass inside its first step; the joints need it
                // before.
                bodies[h].recompute_mass_properties_from_colliders(&sets.colliders);
                h
            })
            .collect()
    }

    /// The revolutes of `copy`, a steered one with its position motor at δ(0); the steered
    /// ones' handles, by steering index.
    fn insert_revolutes(
        scene: &BodiesScene,
        copy: &[RigidBodyHandle],
        set: &mut ImpulseJointSet,
    ) -> Vec<ImpulseJointHandle> {
        let mut steered = vec![None; scene.steerings().len()];
        for (j, r) in scene.revolutes().iter().enumerate() {
            let mut joint = RevoluteJointBuilder::new()
                .local_anchor1(from64(r.anchors[0]))
                .local_anchor2(from64(r.anchors[1]));
            let steering = scene.steerings().iter().position(|s| s.revolute == j);
            if let Some(k) = steering {
                let delta = scene.steerings()[k].at(0.0).angle;
                joint = joint.motor_position(real(delta), STEER_STIFFNESS, 0.0);
            }
            let h = set.insert(copy[r.bodies[0]], copy[r.bodies[1]], joint, true);
            if let Some(k) = steering {
                steered[k] = Some(h);
            }
        }
        steered.into_iter().flatten().collect()
    }

    /// The drives and the steerings before a step from `t0`: each drive at the step's
    /// mid-time (in the field, or as a rapier user force when its body is in no group), each
    /// steering's target δ(t₁) and its rate δ̇(t₁) at the step's end t₁.
    fn set_schedules(&mut self) {
        let scene = &self.field.scene;
        if !scene.is_timed() {
            return;
        }
        let t0 = self.steps as f64 * self.dt;
        let (mid, end) = (t0 + 0.5 * self.dt, (self.steps + 1) as f64 * self.dt);
        for (copy, hs) in self.field.handles.iter().enumerate() {
            for d in scene.drives() {
                self.field.drives.set(hs[d.body], Drive::new());
            }
            for (d, &field) in scene.drives().iter().zip(&self.field.drive_in_field) {
                let (f, torque) = d.at(mid);
                // At the centre of mass (the body's origin here): the force, and its moment
                // p × f about it (rotations keep cross products).
                let torque = torque + d.point.perp(&f);
                let h = hs[d.body];
                if field {
                    // Two drives on one body add (their sum is set from zero each step).
                    let b = self.field.drives.get(h).copied().unwrap_or_default();
                    let (f0, t0) = (to64(b.force), wide(b.torque));
                    let drive = Drive::new().force(from64(f0 + f)).torque(real(t0 + torque));
                    self.field.drives.set(h, drive);
                } else {
                    let b = &mut self.bodies[h];
                    let world = crate::bodies::rotate(wide(b.rotation().angle()), f);
                    b.add_force(from64(world), true);
                    b.add_torque(real(torque), true);
                }
            }
            for (k, &j) in self.steered[copy].iter().enumerate() {
                let delta = scene.steerings()[k].at(end);
                if let Some(joint) = self.sets.impulse_joints.get_mut(j, false) {
                    let (angle, rate) = (real(delta.angle), real(delta.rate));
                    joint
                        .data
                        .set_motor(JointAxis::AngX, angle, rate, STEER_STIFFNESS, 0.0);
                }
            }
        }
    }

    /// The scene's knife edges on `copy`, each with its lateral force limit; their handles by
    /// knife-edge index.
    fn insert_knife_edges(
        scene: &BodiesScene,
        copy: &[RigidBodyHandle],
        joints: &mut NonholonomicJointSet,
    ) -> Vec<NonholonomicJointHandle> {
        (scene.knife_edges().iter())
            .map(|e| {
                let blade = Blade::Fixed(from64(e.blade));
                let mut knife = KnifeEdge::new(copy[e.body], blade).local_point(from64(e.point));
                if let Some(f) = e.max_lateral_force {
                    knife = knife.max_lateral_force(real(f));
                }
                joints.insert(knife)
            })
            .collect()
    }

    fn insert_motors(
        scene: &BodiesScene,
        copy: &[RigidBodyHandle],
        ground: RigidBodyHandle,
        sets: &mut Sets,
    ) -> Vec<ImpulseJointHandle> {
        (scene.knife_edges().iter())
            .map(|e| {
                let joint = super::world::knife_motor();
                sets.impulse_joints
                    .insert(ground, copy[e.body], joint, true)
            })
            .collect()
    }

    /// Each disk a ball, each wall a half-space on a fixed body. Under the plugin's schemes
    /// the joints solve the dynamic disks' contacts with everything in reach (the walls, the
    /// fixed disks and each other), found in the world at each step as `step_world` finds
    /// them; under the motors (and bare steps) rapier solves them.
    fn add_colliders(&mut self) {
        let scene = &self.field.scene;
        let (e, mu) = (real(scene.restitution()), real(scene.friction()));
        let collider = |shape: ColliderBuilder| shape.friction(mu).restitution(e).density(0.0);
        let mut movers = false;
        for copy in &self.field.handles {
            for (i, b) in scene.bodies().iter().enumerate() {
                let shape = match (b.radius, b.half_extents) {
                    (Some(r), _) => ColliderBuilder::ball(real(r)),
                    (None, Some(e)) => ColliderBuilder::cuboid(real(e.x), real(e.y)),
                    (None, None) => continue,
                };
                let solid = collider(shape);
                (self.sets.colliders).insert_with_parent(solid, copy[i], &mut self.bodies);
                movers |= !b.fixed;
            }
        }
        let walls = scene.walls().iter().map(|w| (w.point, w.normal));
        super::world::insert_walls(&mut self.sets, &mut self.bodies, walls, (e, mu));
        let joints_solve = matches!(self.scheme, Some(Scheme::Projection | Scheme::Geometric));
        self.joints_solve_contacts = joints_solve && movers;
    }

    /// From now on the motors' frames stay where they are (the bench's motor floor).
    pub fn hold_motor_frames(&mut self) {
        self.motor_frames_held = true;
    }

    /// Turns each motor's free axis X onto its blade's normal at its blade point.
    fn align_motors(&mut self) {
        if self.motor_frames_held {
            return;
        }
        let scene = &self.field.scene;
        for (copy, motors) in self.field.handles.iter().zip(&self.motors) {
            for (e, &m) in scene.knife_edges().iter().zip(motors) {
                let b = &self.bodies[copy[e.body]];
                let point = b.translation() + *b.rotation() * from64(e.point);
                let normal = *b.rotation() * from64(crate::bodies::perp(e.blade.normalize()));
                if let Some(j) = self.sets.impulse_joints.get_mut(m, false) {
                    j.data
                        .set_local_frame1(Pose::new(point, normal.y.atan2(normal.x)));
                    j.data
                        .set_local_frame2(Pose::from_translation(from64(e.point)));
                }
            }
        }
    }

    /// The springs the field does not apply, as rapier user forces at the step's start (the
    /// bodies' user forces cleared first, also for the drives the field does not apply).
    fn set_rapier_springs(&mut self) {
        let scene = &self.field.scene;
        let drives_in_field = self.field.drive_in_field.iter().all(|&f| f);
        if self.field.in_field.iter().all(|&f| f) && drives_in_field {
            return;
        }
        for copy in 0..self.field.handles.len() {
            let s = self.copy_state(copy);
            let hs = &self.field.handles[copy];
            for h in hs {
                let b = &mut self.bodies[*h];
                if b.is_dynamic() {
                    b.reset_forces(false);
                    b.reset_torques(false);
                }
            }
            let springs = scene.springs().iter().zip(&self.field.in_field);
            for (spring, _) in springs.filter(|(_, f)| !**f) {
                let ends = spring.bodies.map(|i| &s.bodies[i]);
                for side in 0..2 {
                    let load = spring_load(spring, ends, side);
                    let b = &mut self.bodies[hs[spring.bodies[side]]];
                    b.add_force(from64(load.force), false);
                    b.add_torque(real(load.torque), false);
                }
            }
        }
    }

    /// One step of every copy.
    pub fn step(&mut self) -> Result<(), NonholonomicError> {
        let gravity = from64(self.field.scene.gravity());
        self.set_rapier_springs();
        self.set_schedules();
        match self.scheme {
            None => self.sets.step(&mut self.bodies, gravity),
            Some(Scheme::Motor) => {
                self.align_motors();
                self.sets.step(&mut self.bodies, gravity);
            }
            Some(scheme @ (Scheme::Projection | Scheme::Chetayev | Scheme::Geometric)) => {
                let contacts = self.joints_solve_contacts.then(|| {
                    (self.sets).contacts_in_reach(
                        &mut self.bodies,
                        gravity,
                        &self.joints,
                        &mut self.solver,
                    )
                });
                let contacts = contacts.as_ref().map(|c| c as &dyn ContactField);
                if scheme == Scheme::Geometric {
                    self.sets.geometric_step(
                        &mut self.bodies,
                        gravity,
                        &mut self.joints,
                        &mut self.solver,
                        &self.field,
                        contacts,
                    )?
                } else {
                    self.sets.step_then_project(
                        &mut self.bodies,
                        gravity,
                        &mut self.joints,
                        &mut self.solver,
                        contacts,
                    )?
                }
            }
        }
        self.sets.quarantined()?;
        self.unwrap_angles();
        self.stepped = true;
        self.steps += 1;
        Ok(())
    }

    fn unwrap_angles(&mut self) {
        use std::f64::consts::{PI, TAU};
        for (i, h) in self.field.handles[0].iter().enumerate() {
            let now = wide(self.bodies[*h].rotation().angle());
            let turn = (now - self.angles[i] + PI).rem_euclid(TAU) - PI;
            self.angles[i] += turn;
        }
    }

    /// The state of copy `copy` (angles as rapier holds them, in (−π, π]).
    fn copy_state(&self, copy: usize) -> BodiesState {
        let bodies = self.field.handles[copy].iter().map(|h| {
            let b = &self.bodies[*h];
            BodyState {
                position: to64(b.translation()),
                angle: wide(b.rotation().angle()),
                velocity: to64(b.linvel()),
                omega: wide(b.angvel()),
            }
        });
        BodiesState {
            bodies: bodies.collect(),
            time: self.steps as f64 * self.dt,
        }
    }

    /// The first copy's state, its angles unwrapped; fixed bodies at their pose, at rest.
    pub fn state(&self) -> BodiesState {
        let mut s = self.copy_state(0);
        for (b, angle) in s.bodies.iter_mut().zip(&self.angles) {
            b.angle = *angle;
        }
        s
    }

    /// The knife edges (none under the motors).
    pub fn joints(&self) -> &NonholonomicJointSet {
        &self.joints
    }

    /// The first copy's knife edges that skidded in the last step, by knife-edge index
    /// ([`super::joints::NonholonomicJoint::skids`]). Before the first step, the limited
    /// blades whose point slides across them: the start the scene gives, which no step made.
    pub fn skidding(&self) -> Vec<usize> {
        if !self.stepped {
            let s = self.state();
            let w = crate::bodies::knife_edge_residuals(&self.field.scene, &s);
            let edges = self.field.scene.knife_edges().iter().zip(w);
            return (edges.enumerate())
                .filter(|(k, (e, w))| {
                    e.max_lateral_force.is_some() && *w != 0.0 && *k < self.knives.len()
                })
                .map(|(k, _)| k)
                .collect();
        }
        (self.knives.iter().enumerate())
            .filter(|(_, h)| self.joints.get(**h).is_some_and(|j| j.skids()))
            .map(|(k, _)| k)
            .collect()
    }

    /// The impacts that the joints solved in the last step, each with its time after the
    /// step's start in f64 (none under the motors, whose contacts rapier solves). The
    /// projection scheme meets them at the step's end, where it projects.
    pub fn impacts(&self) -> impl Iterator<Item = (f64, Impact)> + '_ {
        let projected = matches!(self.scheme, Some(Scheme::Projection | Scheme::Chetayev));
        let offset = if projected {
            wide(self.sets.params.dt)
        } else {
            0.0
        };
        (self.solver.impacts_in_f64().iter()).map(move |i| (offset + i.time, i.narrowed()))
    }

    /// The bodies.
    pub fn bodies(&self) -> &RigidBodySet {
        &self.bodies
    }

    /// The copies' bodies, per copy by body index.
    pub fn handles(&self) -> &[Vec<RigidBodyHandle>] {
        &self.field.handles
    }

    /// Writes every body's velocity back unchanged (see [`super::world::rewrite_velocities`]).
    pub fn rewrite_velocities(&mut self) {
        let handles = self.field.handles.iter().flatten().copied();
        super::world::rewrite_velocities(&mut self.bodies, handles);
    }
}
