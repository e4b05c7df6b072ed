//! A random world as data (what proptest draws, shrinks and prints), and the rapier world and
//! joint set it builds.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use nhfork::joints::f64::prelude::*;
use proptest::prelude::*;
use proptest::sample::Index;
use rapier2d_f64::na::Unit;

/// The steps each integrator runs.
pub const STEPS: usize = 200;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Dynamic,
    /// Velocity-based: it moves and turns with its velocity.
    Kinematic,
    /// Position-based: each step the run sets its next position, its velocity's move.
    KinematicPosition,
    Fixed,
}

#[derive(Clone, Copy, Debug)]
pub enum Shape {
    None,
    Disk(f64),
    Cuboid(f64, f64),
}

#[derive(Clone, Debug)]
pub struct BodySpec {
    pub kind: Kind,
    pub mass: f64,
    /// The radius of gyration: the inertia is mass × radius².
    pub gyration: f64,
    /// Offset from the body's grid cell, and its angle.
    pub jitter: [f64; 2],
    pub angle: f64,
    pub vel: [f64; 3],
    /// User force and torque, per unit mass (and unit inertia).
    pub force: [f64; 3],
    pub shape: Shape,
}

impl BodySpec {
    /// A dynamic body (the generator's, before it draws the kind; the shrunk worlds' of the
    /// regression tests).
    pub fn dynamic(
        mass: f64,
        gyration: f64,
        jitter: [f64; 2],
        angle: f64,
        vel: [f64; 3],
        force: [f64; 3],
        shape: Shape,
    ) -> Self {
        Self {
            kind: Kind::Dynamic,
            mass,
            gyration,
            jitter,
            angle,
            vel,
            force,
            shape,
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub enum BladeSpec {
    Fixed(f64),
    AlongLineTo(Pick),
    AcrossLineTo(Pick),
}

#[derive(Clone, Debug)]
pub struct KnifeSpec {
    pub body: Pick,
    pub blade: BladeSpec,
    pub point: [f64; 2],
}

#[derive(Clone, Debug)]
pub struct JointSpec {
    pub bodies: [Pick; 2],
    pub revolute: bool,
    /// Where the shared anchor lies between the two centres (0: on the first).
    pub at: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    LinVel,
    AngVel,
    Force,
    Torque,
    Mass,
    /// What the `ForceField` returns for the body, from then on.
    Field,
}

#[derive(Clone, Copy, Debug)]
pub enum Event {
    RemoveBody(Pick),
    RemoveKnife(Pick),
    RemoveJoint(Pick),
    RemoveCollider(Pick),
    /// NaN, +∞ or −∞ (0, 1, 2) into a body's velocity, force or mass.
    Inject(Pick, Target, u8),
}

#[derive(Clone, Debug)]
pub struct WorldSpec {
    pub bodies: Vec<BodySpec>,
    pub knives: Vec<KnifeSpec>,
    pub joints: Vec<JointSpec>,
    /// Half-spaces below the bodies: their normals' tilt from +y.
    pub floors: Vec<f64>,
    pub gravity: [f64; 2],
    /// A spring to the origin, per unit mass (zero: no field).
    pub stiffness: f64,
    pub dt: f64,
    /// At most one event per step: (step, event).
    pub events: Vec<(usize, Event)>,
}

/// An element of a list: drawn (proptest's `Index`, which has no constructor), or at a fixed
/// place (a world written out by hand, replaying a drawn one).
#[derive(Clone, Copy, Debug)]
pub enum Pick {
    Drawn(Index),
    At(usize),
}

impl Pick {
    /// Its place in a list of `n` (n > 0).
    pub fn index(&self, n: usize) -> usize {
        match self {
            Pick::Drawn(i) => i.index(n),
            Pick::At(k) => k % n,
        }
    }

    pub fn get<'a, T>(&self, list: &'a [T]) -> &'a T {
        &list[self.index(list.len())]
    }
}

fn pick() -> impl Strategy<Value = Pick> {
    any::<Index>().prop_map(Pick::Drawn)
}

/// 10^e for e uniform in `lo..hi`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| 10f64.powf(e))
}

fn body() -> impl Strategy<Value = BodySpec> {
    let kind = prop_oneof![
        16 => Just(Kind::Dynamic),
        1 => Just(Kind::Kinematic),
        1 => Just(Kind::KinematicPosition),
        2 => Just(Kind::Fixed),
    ];
    let shape = prop_oneof![
        1 => Just(Shape::None),
        2 => (0.05..0.6f64).prop_map(Shape::Disk),
        2 => (0.05..0.6f64, 0.05..0.6f64).prop_map(|(a, b)| Shape::Cuboid(a, b)),
    ];
    let pushed = prop_oneof![Just([0.0; 3]), [-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64]];
    (
        kind,
        log_uniform(-3.0, 3.0),
        0.1..1.0f64,
        [-0.4..0.4f64, -0.4..0.4f64],
        -3.2..3.2f64,
        [-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64],
        pushed,
        shape,
    )
        .prop_map(
            |(kind, mass, gyration, jitter, angle, vel, force, shape)| BodySpec {
                kind,
                ..BodySpec::dynamic(mass, gyration, jitter, angle, vel, force, shape)
            },
        )
}

fn knife() -> impl Strategy<Value = KnifeSpec> {
    let blade = prop_oneof![
        6 => (-3.2..3.2f64).prop_map(BladeSpec::Fixed),
        1 => pick().prop_map(BladeSpec::AlongLineTo),
        1 => pick().prop_map(BladeSpec::AcrossLineTo),
    ];
    (pick(), blade, [-0.5..0.5f64, -0.5..0.5f64]).prop_map(|(body, blade, point)| KnifeSpec {
        body,
        blade,
        point,
    })
}

fn joint() -> impl Strategy<Value = JointSpec> {
    ([pick(), pick()], any::<bool>(), 0.0..1.0f64).prop_map(|(bodies, revolute, at)| JointSpec {
        bodies,
        revolute,
        at,
    })
}

fn event() -> impl Strategy<Value = Event> {
    let target = prop_oneof![
        Just(Target::LinVel),
        Just(Target::AngVel),
        Just(Target::Force),
        Just(Target::Torque),
        Just(Target::Mass),
        Just(Target::Field),
    ];
    prop_oneof![
        1 => pick().prop_map(Event::RemoveBody),
        1 => pick().prop_map(Event::RemoveKnife),
        1 => pick().prop_map(Event::RemoveJoint),
        1 => pick().prop_map(Event::RemoveCollider),
        3 => (pick(), target, 0u8..3).prop_map(|(b, t, v)| Event::Inject(b, t, v)),
    ]
}

/// A world: 1 to 30 bodies, most of them few (the time budget is in the worlds' count).
pub fn world() -> impl Strategy<Value = WorldSpec> {
    let count = prop_oneof![6 => 1usize..=3, 3 => 4usize..=8, 1 => 9usize..=30];
    let gravity = prop_oneof![Just([0.0, 0.0]), [-3.0..3.0f64, -10.0..0.0f64]];
    let stiffness = prop_oneof![Just(0.0), 0.0..4.0f64];
    count.prop_flat_map(move |n| {
        (
            prop::collection::vec(body(), n),
            prop::collection::vec(knife(), 0..=n + 1),
            prop::collection::vec(joint(), 0..=n / 2 + 1),
            prop::collection::vec(-0.5..0.5f64, 0..=2),
            gravity.clone(),
            stiffness.clone(),
            log_uniform(-5.0, -1.0),
            prop::collection::btree_map(0..STEPS, event(), 0..=4),
        )
            .prop_map(
                |(bodies, knives, joints, floors, gravity, stiffness, dt, events)| WorldSpec {
                    bodies,
                    knives,
                    joints,
                    floors,
                    gravity,
                    stiffness,
                    dt,
                    events: events.into_iter().collect(),
                },
            )
    })
}

/// A spec's world as rapier and the joints hold it, with the handles in the spec's order.
pub struct Built {
    pub world: PhysicsWorld,
    pub joints: NonholonomicJointSet,
    pub bodies: Vec<RigidBodyHandle>,
    pub knives: Vec<NonholonomicJointHandle>,
    pub rapier_joints: Vec<ImpulseJointHandle>,
    pub colliders: Vec<ColliderHandle>,
    /// Per body: the farthest of its knife points, joint anchors and collider from its centre
    /// of mass.
    pub extent: HashMap<RigidBodyHandle, f64>,
    /// Per dynamic body: its mass, for the field's spring.
    pub masses: HashMap<RigidBodyHandle, f64>,
    /// The body the field gives a non-finite force to, and that force's value.
    pub field_nan: Arc<Mutex<Option<(RigidBodyHandle, f64)>>>,
    /// The position-based kinematic bodies, with the velocity each step moves them by.
    pub driven: Vec<(RigidBodyHandle, [f64; 3])>,
}

/// Where body `i` of `n` sits: a grid 2.5 m apart, so that shapes start apart.
fn cell(i: usize, n: usize) -> [f64; 2] {
    let side = (n as f64).sqrt().ceil() as usize;
    [2.5 * (i % side) as f64, 2.5 * (i / side) as f64]
}

impl WorldSpec {
    pub fn build(&self) -> Built {
        let mut world = PhysicsWorld {
            gravity: Vector::new(self.gravity[0], self.gravity[1]),
            integration_parameters: IntegrationParameters {
                dt: self.dt,
                ..Default::default()
            },
            ..Default::default()
        };
        let n = self.bodies.len();
        let mut built = Built {
            world: PhysicsWorld::default(),
            joints: NonholonomicJointSet::new(),
            bodies: Vec::new(),
            knives: Vec::new(),
            rapier_joints: Vec::new(),
            colliders: Vec::new(),
            extent: HashMap::new(),
            masses: HashMap::new(),
            field_nan: Arc::default(),
            driven: Vec::new(),
        };
        for (i, b) in self.bodies.iter().enumerate() {
            let (h, c) = insert_body(&mut world, b, cell(i, n));
            built.bodies.push(h);
            built.colliders.extend(c);
            let reach = match b.shape {
                Shape::None => 0.0,
                Shape::Disk(r) => r,
                Shape::Cuboid(a, c) => a.hypot(c),
            };
            built.extent.insert(h, reach);
            if b.kind == Kind::Dynamic {
                built.masses.insert(h, b.mass);
            }
            if b.kind == Kind::KinematicPosition {
                built.driven.push((h, b.vel));
            }
        }
        self.insert_floors(&mut world, &mut built);
        self.insert_knives(&mut built);
        self.insert_joints(&mut world, &mut built);
        built.world = world;
        built
    }

    fn insert_floors(&self, world: &mut PhysicsWorld, built: &mut Built) {
        for &tilt in &self.floors {
            let ground = world
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, -2.0)));
            let normal = Unit::new_unchecked(Vector::new(tilt.sin(), tilt.cos()));
            let c = world.colliders.insert_with_parent(
                ColliderBuilder::halfspace(normal).density(0.0),
                ground,
                &mut world.bodies,
            );
            built.colliders.push(c);
        }
    }

    fn insert_knives(&self, built: &mut Built) {
        let n = built.bodies.len();
        for k in &self.knives {
            let body = built.bodies[k.body.index(n)];
            let blade = match k.blade {
                BladeSpec::Fixed(a) => Blade::Fixed(Vector::new(a.cos(), a.sin())),
                BladeSpec::AlongLineTo(o) => Blade::AlongLineTo(built.bodies[o.index(n)]),
                BladeSpec::AcrossLineTo(o) => Blade::AcrossLineTo(built.bodies[o.index(n)]),
            };
            let point = Vector::new(k.point[0], k.point[1]);
            let h = built
                .joints
                .insert(KnifeEdge::new(body, blade).local_point(point));
            built.knives.push(h);
            let e = built.extent.entry(body).or_default();
            *e = e.max(point.length());
        }
    }

    /// Rapier's revolute and fixed joints, each anchor where both bodies' frames meet.
    fn insert_joints(&self, world: &mut PhysicsWorld, built: &mut Built) {
        let n = built.bodies.len();
        for j in &self.joints {
            let [a, b] = j.bodies.map(|i| built.bodies[i.index(n)]);
            if a == b {
                continue;
            }
            let (pa, pb) = (*world.bodies[a].position(), *world.bodies[b].position());
            let (handle, anchor) = insert_rapier_joint(world, [a, b], j.at, j.revolute);
            for (h, p) in [(a, pa), (b, pb)] {
                let e = built.extent.entry(h).or_default();
                *e = e.max((anchor - p.translation).length());
            }
            built.rapier_joints.push(handle);
        }
    }
}

/// Rapier's revolute or fixed joint between `a` and `b` as they stand, its anchor `at` of the
/// way from `a`'s origin to `b`'s, where both bodies' frames meet: its handle and the anchor.
pub(crate) fn insert_rapier_joint(
    world: &mut PhysicsWorld,
    [a, b]: [RigidBodyHandle; 2],
    at: f64,
    revolute: bool,
) -> (ImpulseJointHandle, Vector) {
    let (pa, pb) = (*world.bodies[a].position(), *world.bodies[b].position());
    let anchor = pa.translation + (pb.translation - pa.translation) * at;
    let frame = |p: Pose| p.inverse() * Pose::from_translation(anchor);
    let data: GenericJoint = if revolute {
        RevoluteJointBuilder::new()
            .local_anchor1(frame(pa).translation)
            .local_anchor2(frame(pb).translation)
            .build()
            .into()
    } else {
        FixedJointBuilder::new()
            .local_frame1(frame(pa))
            .local_frame2(frame(pb))
            .build()
            .into()
    };
    (world.impulse_joints.insert(a, b, data, true), anchor)
}

fn insert_body(
    world: &mut PhysicsWorld,
    b: &BodySpec,
    cell: [f64; 2],
) -> (RigidBodyHandle, Option<ColliderHandle>) {
    let builder = match b.kind {
        Kind::Dynamic => RigidBodyBuilder::dynamic(),
        Kind::Kinematic => RigidBodyBuilder::kinematic_velocity_based(),
        Kind::KinematicPosition => RigidBodyBuilder::kinematic_position_based(),
        Kind::Fixed => RigidBodyBuilder::fixed(),
    };
    let inertia = b.mass * b.gyration * b.gyration;
    let builder = builder
        .translation(Vector::new(cell[0] + b.jitter[0], cell[1] + b.jitter[1]))
        .rotation(b.angle)
        .linvel(Vector::new(b.vel[0], b.vel[1]))
        .angvel(b.vel[2])
        .additional_mass_properties(MassProperties::new(Vector::ZERO, b.mass, inertia));
    let h = world.bodies.insert(builder);
    let shape = match b.shape {
        Shape::None => None,
        Shape::Disk(r) => Some(ColliderBuilder::ball(r)),
        Shape::Cuboid(x, y) => Some(ColliderBuilder::cuboid(x, y)),
    };
    let c = shape.map(|s| {
        world
            .colliders
            .insert_with_parent(s.density(0.0), h, &mut world.bodies)
    });
    let rb = &mut world.bodies[h];
    rb.recompute_mass_properties_from_colliders(&world.colliders);
    if b.kind == Kind::Dynamic {
        rb.add_force(Vector::new(b.force[0], b.force[1]) * b.mass, false);
        rb.add_torque(b.force[2] * inertia, false);
    }
    (h, c)
}

impl Built {
    /// Sets each position-based kinematic body's next position: its velocity's move over the
    /// step (a turn of ω h about its centre, which is its origin).
    pub fn drive(&mut self) {
        let h = self.world.integration_parameters.dt;
        for &(body, [vx, vy, w]) in &self.driven {
            let Some(rb) = self.world.bodies.get_mut(body) else {
                continue;
            };
            let p = *rb.position();
            let angle = p.rotation.sin().atan2(p.rotation.cos()) + w * h;
            let turned = Rotation::from_cos_sin_unchecked(angle.cos(), angle.sin());
            let moved = p.translation + Vector::new(vx, vy) * h;
            rb.set_next_kinematic_position(Pose::from_parts(moved, turned));
        }
    }
}
