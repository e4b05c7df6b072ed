//! Nonholonomic velocity joints for rapier: a [`NonholonomicJointSet`] that a user keeps
//! beside rapier's own sets, as `ImpulseJointSet` is kept, and a [`NonholonomicSolver`] that
//! applies it, as rapier's solver applies its joints. One line brings rapier and the joints:
//! `use nhfork::joints::f64::prelude::*;` for rapier2d-f64 (feature `f64`), or
//! `use nhfork::joints::f32::prelude::*;` for rapier2d (feature `f32`). Each flavour speaks
//! its rapier's math types (`Vector`, `Real`, `Pose`); the solve itself runs in f64.
//!
//! # The joints
//!
//! - [`KnifeEdge`]: the point `local_point` of a body may move only along its blade,
//!   n · (v + ω × (p − c)) = 0, with n the blade's unit normal and c the centre of mass. The
//!   blade is fixed in the body ([`Blade::Fixed`]: a skate, a sleigh's runner, a wheel that
//!   cannot slip sideways), or lies along or across the line to another body's centre of mass
//!   ([`Blade::AlongLineTo`], [`Blade::AcrossLineTo`]: the two knife edges of Zeković's fork).
//! - [`Orthogonality`]: v1 · v2 = 0 between two bodies' centres, the paper's form of the fork,
//!   linearised by Chetayev's rule (its row is [v2ᵀ, v1ᵀ] at the velocities of the moment).
//!
//! Fixed and kinematic bodies act as infinite masses: a joint may name one (a blade along the
//! line to a fixed pivot), and it moves as rapier moves it, taking no impulse. Joints that
//! share no dynamic body are solved independently, each group on its own.
//!
//! # Two ways to apply them
//!
//! - [`NonholonomicSolver::step`] advances rapier's world and the joints in the order the
//!   solver's [`Integrator`] needs: give it a closure that makes one `PhysicsPipeline::step`.
//! - [`NonholonomicSolver::project`] projects the velocities onto the joints, for users who
//!   call `PhysicsPipeline::step` themselves: call it after each step.
//!
//! The set holds the joints, their handles, and what belongs to each joint between steps: its
//! impulse and the geometric step's multiplier (its warm start, kept in the joint as rapier
//! keeps its joints' warm-start impulses, so that a set saved with `serde` and read back
//! steps as the original). The solver holds the rest: the integrator, the joints' groups
//! (rebuilt when the set changes), the scratch buffers, the forces it sets aside during
//! rapier's drift, and the impacts of its last step.
//!
//! # The integrators
//!
//! With M the bodies' mass matrix, A(q) the joints' rows (A(q) v = 0) and
//! P_q v = v − M⁻¹A(q)ᵀ(A M⁻¹Aᵀ)⁻¹A(q) v the projection onto the joints at q:
//!
//! - [`Integrator::Projection`]: rapier's step, then v ← P_q v. It is Gauss's least change of
//!   the kinetic energy that satisfies the joints, first order, and each step's turn of the
//!   blades costs kinetic energy (the cosine of the turn).
//! - [`Integrator::Geometric`] (the default): McLachlan & Perlmutter's discrete
//!   Lagrange–d'Alembert step, their (4.18) ("Integrators for nonholonomic mechanical
//!   systems", 2006), second order. With h the step and F the forces (rapier's gravity with
//!   each body's scale, the bodies' user forces and torques, and a [`ForceField`]):
//!   1. q½ = q₀ + h/2 v₀ and the half kick K = h/2 M⁻¹(F(q½) + A(q½)ᵀλ), where λ solves
//!      A(q₁)(v₀ + 2K) = 0 at q₁ = q₀ + h(v₀ + K), by Newton's method (warm-started from the
//!      last step's λ; one or two iterations);
//!   2. rapier's step drifts the bodies with v₀ + K, to q₁ (their gravity scale and user
//!      forces are set aside for it and restored after; rapier's own joints and contacts act
//!      as usual);
//!   3. the end: v₁ = P_q₁(v_r + K), with v_r the velocity rapier left. Without rapier's
//!      joints and contacts v_r + K = v₀ + 2K already satisfies the joints at q₁, and the
//!      projection only removes the Newton tolerance.
//!
//!   It imposes nothing: neither the energy (on the force-free sleigh it drifts by 4e-6 of
//!   0.556 in 10 s at dt = 1/60) nor any first integral. Being a discrete Lagrange–d'Alembert
//!   step, its energy error stays bounded over long runs (at most 7.4e-5 over 10⁵ steps of the
//!   spring fork in `comparisons/long.toml`). The plugin's trajectories match the reference
//!   side's independent implementation of (4.18) to 2e-12 on the fork's and the sleigh's
//!   scenes (`tests/engine/accuracy.rs`).
//!
//!   Rapier 0.36 turns a body by atan(ω h/k) in each of its k substeps, short of ω h by
//!   (ω h)³/(3k²); the step gives rapier the angular velocity that turns the body by exactly
//!   ω h, and takes the difference off again after the drift.
//!
//! # Blades that skid
//!
//! [`KnifeEdge::max_lateral_force`] gives a blade a grip: the largest lateral force it holds
//! (a tyre's or a skate's μ times its load). Within it the blade holds exactly, and the step is
//! the plain knife edge's bit for bit (so second order). Beyond it the blade skids: its point
//! slides across the blade and the limit force opposes the slip, Coulomb's law on the blade.
//!
//! - The geometric step decides per blade, after its Newton solve: a holding blade whose
//!   force λ passes the limit skids, its λ held at ±limit (the sign of the force it needed),
//!   and a skidding one whose limit force would reverse its slip at the step's end holds
//!   again; then it solves once more (an active set, warm-started from the last step). The
//!   step's end leaves a skidding blade's slip alone. While a blade skids the energy lost is
//!   the friction work, at second order (`tests/plugin/skid.rs`).
//! - The projection integrator bounds the blade's impulse by the limit times the step.
//! - [`NonholonomicJoint::skids`] tells whether a blade skidded in the last step, and
//!   [`NonholonomicJointSet::residual`] gives its slip; [`NonholonomicJointSet::max_residual`]
//!   leaves skidding blades out.
//! - A negative or NaN limit is refused ([`NonholonomicError::BadLimit`]).
//! - An impact's impulse still takes every blade as rigid.
//!
//! # Drive
//!
//! [`Drives`] is a [`ForceField`] of a [`Drive`] per body: a force along the body's own axes
//! at a point of it, and a torque (a car's engine and brakes). The geometric step evaluates it
//! with the body where the scheme needs the forces, so it turns with the body inside the step:
//! a skate driven forward while it turns follows its closed form at second order
//! (`tests/plugin/drive.rs`).
//!
//! # Rapier's joints, solved with the knife edges
//!
//! A trailer hitched with rapier's `RevoluteJointBuilder`, a slider with its
//! `PrismaticJointBuilder`, a part welded with its `FixedJointBuilder`: the solver takes such a
//! joint of rapier's `ImpulseJointSet` into its own solve ([`RapierJoints`]: by default the
//! joints that link a knife edge's body to another body, directly or through other joints).
//! Each locked axis of the joint's frames is a holonomic row Φ(q) = 0: the second frame's
//! origin along the first frame's x or y axis, or the frames' relative angle.
//!
//! - The geometric step imposes Φ(q₁) = 0 at the step's end in its Newton solve (the
//!   reactions along the rows at q½, as the knife edges'), then the end projects the
//!   velocities onto the knife edges and Φ's rows at q₁ together, as nonholonomic RATTLE
//!   does (Ferraro, Iglesias & Martín de Diego 2009). The bodies show the projected
//!   velocities; in f64 the next step drifts from the end's velocity before the projection
//!   (on the knife edges alone), which holds the locked axes as SHAKE does and keeps the step
//!   symmetric: drifting from the projected ones, a pendulum's error carries an odd term and
//!   falls only 5.34, 3.79, 3.43× per halving from 1/60, against 4.06, 4.01, 4.00×. A body
//!   whose velocity was set between steps starts from it. It stays second order, and the
//!   anchors meet to Newton's tolerance after every step: on a tractor towing a trailer up an
//!   incline, errors fall 4.01, 4.05, 4.20× per halving of dt from 1/60 (against dt = 1/1920),
//!   with the anchors at most 1e-14 m apart (`tests/plugin/hitch.rs`); on a train of four
//!   bodies 4.00× against the reference (`tests/engine/bodies.rs`).
//! - The projection integrator, and [`NonholonomicSolver::project`], move the poses onto
//!   Φ = 0 (Newton's method in the kinetic metric, to [`POSITION_TOLERANCE`]) and then the
//!   velocities onto all the rows: first order.
//! - While [`NonholonomicSolver::step`] solves a joint it keeps it disabled in the
//!   `ImpulseJointSet`, so that rapier does not solve it too; remove the joint from the set to
//!   let it go, or give them all back with [`RapierJoints::None`]. Its `contacts_enabled`
//!   flag keeps working (rapier reads it from disabled joints too). [`NonholonomicSolver::project`]
//!   leaves rapier solving its joints and projects onto them after rapier's step.
//! - The solve is exact: the joint's softness is not used. A joint whose anchors start apart
//!   is closed in the first step.
//! - **A steered wheel**: a revolute (`RevoluteJointBuilder`) whose angle a position motor
//!   drives, and nothing else (no limit), is solved as the rheonomic constraint angle = δ:
//!   δ the motor's `target_pos`, which the user sets each frame, held exactly at the step's
//!   end (the motor's stiffness, damping and force limit are not used). Give the motor's
//!   `target_vel` the steering rate δ̇ for the velocities the bodies show (G v = δ̇); the
//!   trajectory does not depend on it. A car on two knife edges with a steered front wheel
//!   follows the bicycle model's circle of radius L / tan δ at second order, and a steering
//!   schedule δ(t) set each frame converges at second order (`tests/plugin/steering.rs`).
//!   A target that jumps is reached within the step, as the wheel turning at that rate, and
//!   the steering does work on the car, as a roller racer's does: a 0.35 rad turn in one
//!   frame at 1/60 adds 8.9 % to a coasting car's kinetic energy, ramped over 0.25 s 0.13 %.
//!   Ramp sharp turns, as a real steering rack does.
//! - Any other joint with a motor, a limit or coupled axes stays rapier's, and works as in
//!   plain rapier: inside rapier's step, its impulses carried through the end's projection,
//!   at first order. So do rapier's contacts (see below).
//! - A multibody joint on a body of the joints is refused: rapier steps a multibody in its
//!   reduced coordinates, out of the joints' sight. [`NonholonomicSolver::step_world`], one
//!   call a frame on rapier's `PhysicsWorld`, checks it before anything moves
//!   ([`NonholonomicError::MultibodyLink`]); the closure forms, which do not see rapier's
//!   `MultibodyJointSet`, can call [`NonholonomicSolver::check_multibody_joints`].
//!
//! # Contacts solved with the joints
//!
//! A contact that rapier solves on its own is then re-projected onto the joints, which is not
//! how a body on a knife edge bounces: for a skate hitting a wall obliquely it gives
//! w⁺ = w⁻(1 − (1 + e)(n·t)²) along the blade t, where the blade should turn the wall's push
//! into w⁺ = −e w⁻. [`NonholonomicSolver::step_with_contacts`] and
//! [`NonholonomicSolver::project_with_contacts`] take the contacts of a [`ContactField`]
//! (for rapier colliders, [`ColliderContacts`], with parry's contact query) into the joints'
//! solve instead: the impact law of ideal constraints (Simbody's impulse model; Cortés, de
//! León, Martín de Diego & Martínez 2001). With W = M⁻¹ − M⁻¹Aᵀ(A M⁻¹Aᵀ)⁻¹A M⁻¹ the inverse
//! mass seen through the joints and G a touching, closing contact's row,
//! u⁺ = u⁻ − (1 + e)(G u⁻)/(G W Gᵀ) W Gᵀ: the joints hold after it, and at e = 1 the kinetic
//! energy is kept. Several contacts are solved together, each impulse ≥ 0 (a contact that
//! would pull is released).
//!
//! With friction: a contact's Coulomb coefficient μ combines its colliders' `friction()` as
//! rapier combines them (its `CoefficientCombineRule`; rapier's colliders default to 0.5, so
//! say `friction(0.0)` for a frictionless contact). Where a touching contact has μ > 0 the
//! impact law is Poisson's in two phases, each a Coulomb friction problem through the joints
//! (Anitescu & Potra, "Formulating dynamic multi-rigid-body contact problems with friction as
//! solvable linear complementarity problems", Nonlinear Dynamics 14, 1997; Stronge, "Impact
//! Mechanics", 2000). With G every touching contact's normal and tangential rows (t = perp(n),
//! the relative velocity of the two contact points), D = G W Gᵀ and v = G u:
//!
//! 1. compression: impulses P_c with v_c = v⁻ + D P_c and, at each contact, v_n ≥ 0 ⊥ P_n ≥ 0
//!    and Coulomb's law, |P_t| ≤ μ P_n, sticking (v_t = 0) or slipping
//!    (P_t = −μ P_n sign v_t);
//! 2. restitution: the normal impulses e P_c,n fixed (e per contact), the tangential ones by
//!    Coulomb's law again, from the velocities they leave.
//!
//! It never adds kinetic energy. With impulses P on velocities on the joints, the kinetic
//! energy changes by v·P + ½PᵀDP (W M W = W). Compression: ΔT₁ = v_c·P_c − ½P_cᵀDP_c, and
//! v_c·P_c ≤ 0 (complementarity, and friction opposes the slip). Restitution: with the
//! normal impulses fixed, Coulomb's law is the KKT condition of the least kinetic energy over
//! |P_t| ≤ μ e P_c,n, and e P_c,t lies in that box, so T₂ ≤ T_c + e v_c·P_c + ½e²P_cᵀDP_c.
//! Hence ΔT ≤ (1 + e) v_c·P_c − ½(1 − e²)P_cᵀDP_c ≤ 0. The proof needs one e for all the
//! contacts: where those that took an impulse have different e and Poisson's rounds would add
//! energy (a light plank dropped on two posts of e 1 and 0.5 would leave with 2.3× its
//! kinetic energy), the impact is taken at their smallest e. With μ large a contact sticks through both phases and ends without slip,
//! whatever e (Newton's law with friction can add energy instead: Kane's example). Where the
//! restitution pushes another contact in, the law runs again from there (each round
//! dissipates; at most nine rounds, the last plastic). Each phase is solved by
//! projected Gauss–Seidel over the contacts, exact per contact (stick, or slip in the
//! consistent direction); where the sweeps do not settle (a disk wedged into a corner by
//! friction, where the problem has several solutions) every contact's mode is tried, and where nothing obeys the step fails with
//! [`NonholonomicError::FrictionUnsolved`]. The knife edges and rapier's joints hold after
//! each impact (W is taken through them). [`Impact`] reports the tangential impulse and the
//! kinetic energy the law changed. Contacts held at rest (below) stick and slide by Coulomb too.
//!
//! - The geometric integrator finds the time of impact within the step, by a root search on
//!   its own motion (each trial a step of the trial's length), and splits the step there: it
//!   stays second order across impacts, and a body never enters an obstacle, whatever its
//!   speed. Rapier's drift is still one step: it is given the velocity that lands each body
//!   where the pieces end, and the end velocity is restored after it.
//! - The projection integrator meets an impact after rapier's step, where the body has gone
//!   into the obstacle: the projection, then the impact law there (first order).
//! - Resting and sliding contact (the geometric integrator): a contact that an impact leaves
//!   closed (e = 0, or bounces that would land within a step), or that the forces press
//!   closed from rest, is held as a holonomic row of its group at the step's order, and let
//!   go when its impulse would pull or its point leaves the face it is held on (a box sliding
//!   off a table's end). What presses a contact is the pair's relative acceleration under the
//!   forces (rapier's, and the field's: a drive) through the group's rows as they hold: a
//!   robot pushes a row of boxes, each box pressed through the one behind it
//!   (`tests/plugin/pushing.rs`). A pair touches at up to two points, parry's contact
//!   manifold (a box lying on a floor, at both corners; a box tilted on a box, a corner of
//!   each on the other's face), each held where one side touches with a face and the other
//!   with a point fixed in its body, or both with points, one rounded (a disk on a disk, held
//!   by their distance) ([`ContactFace`]): the rows are exact. A contact whose row the others
//!   already hold (a box's side flat on a wall, along its knife edge), or a third of a pair
//!   held at two, is left to them; a disk held on a box's corner that reaches its face (or
//!   the other way) is the same point, held as it is until the step ends. Within a step:
//!   - contacts that would close within 1e-6 of the step of each other meet in one impact
//!     (a box squeezed between a pusher and a wall);
//!   - a contact that touches without closing at a piece's start stops the search for the
//!     next impact only once the motion takes it in beyond the touch tolerance, and is then
//!     held (pressed by whatever presses it); one that opens never stops it;
//!   - the search's trials take back only their share of a locked axis' error at their start
//!     (the rest of the step takes the rest), each from the multipliers of the piece's start,
//!     and a trial shorter than 1e-3 of what is left of the step takes the rows' motion at
//!     first order, where the difference of two Φ would be round-off.
//! - Friction at a held contact (the pair's μ, combined as rapier combines it): a velocity
//!   row of the slip of the two bodies' material points at the contact, after its normal
//!   row, bounded by μ times the normal force (one row for the points of a face, bounded by
//!   their normal forces together: their slips are the same). It sticks within the bound and
//!   slides beyond, the force μ N opposing the slip, by the active set of a skidding blade
//!   (see "Blades that skid"), its sliding equation λ_t = ±μ λ_n in Newton's solve. A box
//!   slides on a floor slowing at μ g to 1e-13 m/s, sticks on an incline of 20° with μ = 0.5 and
//!   slides down it with μ = 0.2 at g (sin θ − μ cos θ), and a disk rolls down
//!   without slipping at 2/3 g sin θ to the last bit (`tests/plugin/sliding.rs`). The first
//!   step a contact is held takes back what the landing step went in by a normal force,
//!   which friction follows: a landing brakes more than Coulomb's law would.
//! - A lasting contact of two sharp corners is still a sequence of impacts: a step that meets
//!   more than [`MAX_IMPACTS_PER_STEP`] fails with [`NonholonomicError::ImpactsAccumulate`].
//!
//! [`NonholonomicSolver::step_pipeline`] and [`NonholonomicSolver::step_world`] find the
//! contacts in rapier's world themselves (every collider in reach of the joints' bodies, and
//! the plain bodies they may push), and keep rapier's solver off them. With the closure forms
//! and a field of your own such as [`ColliderContacts`], give the colliders of the joints'
//! bodies `solver_groups(InteractionGroups::none())`, so that rapier finds their contacts but
//! leaves them to the joints.
//!
//! ```
//! use nhfork::joints::f64::prelude::*;
//! use nhfork::joints::f64::rapier::na::Unit;
//!
//! // A skate (a disk on a blade along x) heading at 2 m/s for a wall at 45°.
//! let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
//! let skate = bodies.insert(
//!     RigidBodyBuilder::dynamic().linvel(Vector::new(2.0, 0.0)).can_sleep(false),
//! );
//! let disk = ColliderBuilder::ball(0.1)
//!     .restitution(0.5)
//!     .friction(0.0)
//!     .solver_groups(InteractionGroups::none());
//! let disk = colliders.insert_with_parent(disk, skate, &mut bodies);
//! bodies[skate].recompute_mass_properties_from_colliders(&colliders);
//! let post = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(1.0, 0.0)));
//! let facing = Unit::new_unchecked(Vector::new(-1.0, 1.0).normalize());
//! let wall = ColliderBuilder::halfspace(facing).restitution(0.5).friction(0.0);
//! let wall = colliders.insert_with_parent(wall, post, &mut bodies);
//!
//! let mut joints = NonholonomicJointSet::new();
//! joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
//! let contacts = ColliderContacts::new(&colliders, [disk], [wall]);
//! let mut solver = NonholonomicSolver::new();
//!
//! let params = IntegrationParameters { dt: 1.0 / 60.0, ..Default::default() };
//! let (mut islands, mut broad, mut narrow) = (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! let (mut ij, mut mj) = (ImpulseJointSet::new(), MultibodyJointSet::new());
//! let (mut soft, mut ccd, mut pipeline) = (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
//! let mut impacts = Vec::new();
//! for _ in 0..60 {
//!     let rapier_step = |bodies: &mut RigidBodySet, ij: &mut ImpulseJointSet, g| {
//!         pipeline.step(g, &params, &mut islands, &mut broad, &mut narrow, bodies,
//!             &mut colliders, ij, &mut mj, &mut soft, &mut ccd, &(), &());
//!     };
//!     solver
//!         .step_with_contacts(&mut joints, &mut bodies, &mut ij, &params, Vector::ZERO, &(), &contacts, rapier_step)
//!         .unwrap();
//!     impacts.extend(solver.impacts());
//! }
//! // One impact, at 0.607 m / 1.414 m/s = 0.429 s; the skate goes back along its blade at
//! // e = 0.5 of its speed, where a bounce off the wall would have sent it along y.
//! assert_eq!(impacts.len(), 1);
//! let v = bodies[skate].linvel();
//! assert!((v.x + 1.0).abs() < 1e-9 && v.y.abs() < 1e-9, "{v:?}");
//! ```
//!
//! # What a step costs
//!
//! A step gathers the joints' bodies from rapier's set, solves each group of joints that
//! share bodies on its own, and writes the velocities back through `RigidBodySet::get_mut`,
//! which rapier handles as a user change of each body in its next step (about 1.3 bare
//! steps for any plugin that sets velocities: the `floor` of `nhfork bench`). The commonest
//! groups, one or two bodies held by one or two knife edges without a force limit (or
//! Chetayev's rule, in the projection) and no rapier joint or contact, take a fast path on
//! fixed-size arrays with the general path's arithmetic, to the same bits. When every group
//! is such a group and none of their bodies is in a contact's reach, a stage skips the
//! gather too: each group's bodies are read from rapier's set and solved at once. One rapier
//! joint or contact in reach anywhere sends every group down the general path.
//!
//! # Saving and resuming a world
//!
//! With the `serde` feature, [`WorldSnapshot`] saves a world between two steps: rapier's
//! `PhysicsWorld` as rapier serializes it (its sets, islands, broad and narrow phases; its
//! pipeline and CCD solver are workspace), the joint set, and the solver's [`SolverState`]:
//! its groups and the rapier joints it holds out of rapier's solve, the warm starts of rapier's
//! locked axes and of the contacts held at rest, those contacts, the drift velocities the
//! geometric step hands on, and the colliders it holds out of rapier's solver with their own
//! groups. Read back as a [`SavedWorld`] and resumed, the world steps on as the one saved, bit
//! for bit (the impacts of the last step are not kept: the resumed solver reports none until
//! it steps). Without the solver's state it would not: each of those parts moves the steps
//! that follow (`tests/plugin/resume.rs` measures it). With rapier's pipeline apart, save its
//! parts and the set, and the solver's state with [`NonholonomicSolver::save`]; resume it with
//! [`SolverState::resume`], given the set read back.
//!
//! A snapshot opens with a tag of its layout ([`SNAPSHOT_FORMAT`]) and precision, read first:
//! another is refused ([`SnapshotError::Format`]), as is a field missing or unknown, or a
//! solver state whose parts do not fit together ([`SnapshotError::Inconsistent`]). Any serde
//! format serves; two things to know of JSON: `serde_json` reads every float back as written
//! only with its `float_roundtrip` feature, and it writes an infinity as `null`, which it then
//! fails to read: rapier keeps an infinite extent for the pairs of a half-space, so a world
//! with one needs a binary format.
//!
//! ```
//! # #[cfg(feature = "serde")]
//! # fn main() -> Result<(), nhfork::joints::f64::NonholonomicError> {
//! use nhfork::joints::f64::prelude::*;
//! use nhfork::joints::f64::SolverState;
//!
//! let mut world = PhysicsWorld { gravity: Vector::ZERO, ..Default::default() };
//! let (sleigh, _) = world.insert(
//!     RigidBodyBuilder::dynamic().linvel(Vector::new(1.0, 0.5)).angvel(0.3),
//!     ColliderBuilder::cuboid(0.4, 0.2),
//! );
//! let mut joints = NonholonomicJointSet::new();
//! joints.insert(KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.3, 0.0)));
//! let mut solver = NonholonomicSolver::new();
//! for _ in 0..30 {
//!     solver.step_world(&mut joints, &mut world, &())?;
//! }
//! // The parts one by one (`WorldSnapshot` bundles them behind the format's tag).
//! let saved = serde_json::to_string(&(&world, &joints, solver.save(&joints))).unwrap();
//! let (mut world2, mut joints2, state): (PhysicsWorld, NonholonomicJointSet, SolverState) =
//!     serde_json::from_str(&saved).unwrap();
//! let mut solver2 = state.resume(&joints2).unwrap();
//! for _ in 0..30 {
//!     solver.step_world(&mut joints, &mut world, &())?;
//!     solver2.step_world(&mut joints2, &mut world2, &())?;
//! }
//! assert_eq!(world.bodies[sleigh].position(), world2.bodies[sleigh].position());
//! # Ok(())
//! # }
//! # #[cfg(not(feature = "serde"))]
//! # fn main() {}
//! ```
//!
//! # Example: a Chaplygin sleigh
//!
//! A body with a knife edge 0.5 behind its centre of mass, blade along its x axis, pushed
//! forward and spun; gravity tilts the plane.
//!
//! ```
//! use nhfork::joints::f64::prelude::*;
//!
//! let mut bodies = RigidBodySet::new();
//! let sleigh = bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
//!         .linvel(Vector::new(1.0, -0.25))
//!         .angvel(0.5)
//!         .can_sleep(false),
//! );
//! let colliders = ColliderSet::new();
//! // Rapier applies additional mass in its first step; the joints need it now.
//! bodies[sleigh].recompute_mass_properties_from_colliders(&colliders);
//!
//! let mut joints = NonholonomicJointSet::new();
//! let blade = joints.insert(
//!     KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0)),
//! );
//! let mut solver = NonholonomicSolver::new();
//!
//! let params = IntegrationParameters { dt: 1.0 / 60.0, ..Default::default() };
//! let gravity = Vector::new(0.0, -1.0);
//! let (mut islands, mut broad, mut narrow) = (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! let (mut colliders, mut ij, mut mj) = (colliders, ImpulseJointSet::new(), MultibodyJointSet::new());
//! let (mut soft, mut ccd, mut pipeline) = (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
//! for _ in 0..120 {
//!     solver
//!         .step(&mut joints, &mut bodies, &mut ij, &params, gravity, &(), |bodies, ij, gravity| {
//!             pipeline.step(gravity, &params, &mut islands, &mut broad, &mut narrow, bodies,
//!                 &mut colliders, ij, &mut mj, &mut soft, &mut ccd, &(), &());
//!         })
//!         .unwrap();
//! }
//! // The blade point never slips sideways, and the lever arm makes the body turn.
//! assert!(joints.residual(&bodies, blade).unwrap().abs() < 1e-12);
//! assert!(bodies[sleigh].rotation().angle().abs() > 0.1);
//! ```
//!
//! # Example: rapier's joints and ours in one world
//!
//! The same sleigh towed by a revolute joint from rapier's own set: a kinematic tractor moves
//! at constant speed and pulls the sleigh's front through the joint, which the solver takes
//! into its solve.
//!
//! ```
//! use nhfork::joints::f64::prelude::*;
//!
//! let mut bodies = RigidBodySet::new();
//! let colliders = ColliderSet::new();
//! let sleigh = bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
//!         .can_sleep(false),
//! );
//! bodies[sleigh].recompute_mass_properties_from_colliders(&colliders);
//! let tractor = bodies.insert(
//!     RigidBodyBuilder::kinematic_velocity_based()
//!         .translation(Vector::new(1.0, 0.0))
//!         .linvel(Vector::new(0.6, 0.8)),
//! );
//! let mut ij = ImpulseJointSet::new();
//! let rope = RevoluteJointBuilder::new()
//!     .local_anchor1(Vector::new(0.5, 0.0))
//!     .local_anchor2(Vector::new(-0.5, 0.0));
//! ij.insert(sleigh, tractor, rope, true);
//!
//! let mut joints = NonholonomicJointSet::new();
//! let blade = joints.insert(
//!     KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0)),
//! );
//! let mut solver = NonholonomicSolver::new();
//! let params = IntegrationParameters { dt: 1.0 / 60.0, ..Default::default() };
//! let (mut islands, mut broad, mut narrow) = (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! let (mut colliders, mut mj) = (colliders, MultibodyJointSet::new());
//! let (mut soft, mut ccd, mut pipeline) = (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
//! for _ in 0..300 {
//!     solver
//!         .step(&mut joints, &mut bodies, &mut ij, &params, Vector::ZERO, &(), |bodies, ij, gravity| {
//!             pipeline.step(gravity, &params, &mut islands, &mut broad, &mut narrow, bodies,
//!                 &mut colliders, ij, &mut mj, &mut soft, &mut ccd, &(), &());
//!         })
//!         .unwrap();
//! }
//! // The sleigh has swung round behind the tractor, its blade along the pull.
//! assert!(joints.residual(&bodies, blade).unwrap().abs() < 1e-12);
//! let heading = bodies[sleigh].rotation().angle();
//! assert!((heading - 0.8f64.atan2(0.6)).abs() < 0.05, "{heading}");
//! ```
//!
//! # Example: driving the pipeline yourself
//!
//! A point mass whose velocity must stay across the line to a fixed pivot: it runs round the
//! pivot. The pivot is a fixed body, so it is an infinite mass and takes no impulse.
//!
//! ```
//! use nhfork::joints::f64::prelude::*;
//!
//! let mut bodies = RigidBodySet::new();
//! let colliders = ColliderSet::new();
//! let pivot = bodies.insert(RigidBodyBuilder::fixed());
//! let mass = bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .translation(Vector::new(1.0, 0.0))
//!         .linvel(Vector::new(0.0, 1.0))
//!         .additional_mass(1.0)
//!         .can_sleep(false),
//! );
//! bodies[mass].recompute_mass_properties_from_colliders(&colliders);
//! let mut joints = NonholonomicJointSet::new();
//! joints.insert(KnifeEdge::new(mass, Blade::AcrossLineTo(pivot)));
//! let mut solver = NonholonomicSolver::new();
//!
//! let params = IntegrationParameters { dt: 1.0 / 240.0, ..Default::default() };
//! let (mut islands, mut broad, mut narrow) = (IslandManager::new(), BroadPhaseBvh::new(), NarrowPhase::new());
//! let (mut colliders, mut ij, mut mj) = (colliders, ImpulseJointSet::new(), MultibodyJointSet::new());
//! let (mut soft, mut ccd, mut pipeline) = (SoftBodySet::new(), CCDSolver::new(), PhysicsPipeline::new());
//! for _ in 0..240 {
//!     pipeline.step(Vector::ZERO, &params, &mut islands, &mut broad, &mut narrow, &mut bodies,
//!         &mut colliders, &mut ij, &mut mj, &mut soft, &mut ccd, &(), &());
//!     solver.project(&mut joints, &mut bodies, &mut ij).unwrap();
//! }
//! // The projection keeps the mass on the joint but bleeds its speed a little each step.
//! assert!(joints.max_residual(&bodies) < 1e-12);
//! assert!(bodies[mass].linvel().length() < 1.0);
//! ```
//!
//! <!-- The guide names the f64 flavour's items; the f32 flavour has the same. -->
//! [`NonholonomicJointSet`]: f64::NonholonomicJointSet
//! [`NonholonomicSolver`]: f64::NonholonomicSolver
//! [`KnifeEdge`]: f64::KnifeEdge
//! [`Blade::Fixed`]: f64::Blade::Fixed
//! [`Blade::AlongLineTo`]: f64::Blade::AlongLineTo
//! [`Blade::AcrossLineTo`]: f64::Blade::AcrossLineTo
//! [`Orthogonality`]: f64::Orthogonality
//! [`NonholonomicSolver::step`]: f64::NonholonomicSolver::step
//! [`Integrator`]: f64::Integrator
//! [`NonholonomicSolver::project`]: f64::NonholonomicSolver::project
//! [`Integrator::Projection`]: f64::Integrator::Projection
//! [`Integrator::Geometric`]: f64::Integrator::Geometric
//! [`ForceField`]: f64::ForceField
//! [`NonholonomicSolver::step_with_contacts`]: f64::NonholonomicSolver::step_with_contacts
//! [`NonholonomicSolver::project_with_contacts`]: f64::NonholonomicSolver::project_with_contacts
//! [`ContactField`]: f64::ContactField
//! [`ContactFace`]: f64::ContactFace
//! [`ColliderContacts`]: f64::ColliderContacts
//! [`MAX_IMPACTS_PER_STEP`]: f64::MAX_IMPACTS_PER_STEP
//! [`RapierJoints`]: f64::RapierJoints
//! [`RapierJoints::None`]: f64::RapierJoints::None
//! [`POSITION_TOLERANCE`]: f64::POSITION_TOLERANCE
//! [`NonholonomicError::ImpactsAccumulate`]: f64::NonholonomicError::ImpactsAccumulate
//! [`NonholonomicError::FrictionUnsolved`]: f64::NonholonomicError::FrictionUnsolved
//! [`Impact`]: f64::Impact
//! [`KnifeEdge::max_lateral_force`]: method@f64::KnifeEdge::max_lateral_force
//! [`NonholonomicJoint::skids`]: f64::NonholonomicJoint::skids
//! [`NonholonomicJointSet::residual`]: f64::NonholonomicJointSet::residual
//! [`NonholonomicJointSet::max_residual`]: f64::NonholonomicJointSet::max_residual
//! [`NonholonomicError::BadLimit`]: f64::NonholonomicError::BadLimit
//! [`Drives`]: f64::Drives
//! [`Drive`]: f64::Drive
//! [`NonholonomicSolver::step_world`]: f64::NonholonomicSolver::step_world
//! [`NonholonomicError::MultibodyLink`]: f64::NonholonomicError::MultibodyLink
//! [`NonholonomicSolver::check_multibody_joints`]: f64::NonholonomicSolver::check_multibody_joints
//! [`NonholonomicSolver::step_pipeline`]: f64::NonholonomicSolver::step_pipeline
//! [`WorldSnapshot`]: f64::WorldSnapshot
//! [`SavedWorld`]: f64::SavedWorld
//! [`SolverState`]: f64::SolverState
//! [`SolverState::resume`]: f64::SolverState::resume
//! [`NonholonomicSolver::save`]: f64::NonholonomicSolver::save
//! [`SNAPSHOT_FORMAT`]: f64::SNAPSHOT_FORMAT
//! [`SnapshotError::Format`]: f64::SnapshotError::Format
//! [`SnapshotError::Inconsistent`]: f64::SnapshotError::Inconsistent

#[cfg(any(feature = "f64", feature = "f32"))]
mod dense;

/// One flavour of the plugin: the sources in `flavour/` compiled against one rapier crate, the
/// way rapier builds its own flavours from one source.
macro_rules! flavour {
    ($(#[$attr:meta])* $name:ident, $rapier:ident) => {
        $(#[$attr])*
        #[allow(clippy::duplicate_mod)]
        #[path = "flavour"]
        pub mod $name {
            pub use $rapier as rapier;

            /// The flavour's scalar: rapier's own `Real`.
            pub use $rapier::math::Real;

            /// From the solver's f64 to the flavour's scalar.
            #[allow(clippy::unnecessary_cast)]
            fn real(x: f64) -> Real {
                x as Real
            }

            /// From the flavour's scalar to the solver's f64.
            #[allow(clippy::useless_conversion)]
            fn wide(x: Real) -> f64 {
                f64::from(x)
            }

            mod apply;
            mod carry;
            mod contacts;
            mod coulomb_lcp;
            mod coulomb_modes;
            mod delassus;
            mod drive;
            mod error;
            mod forces;
            mod friction;
            mod fused;
            mod group;
            mod groups;
            mod held_colliders;
            mod hold;
            mod holonomic;
            mod impact;
            mod joint;
            mod kinematic;
            #[cfg(feature = "parallel")]
            mod parallel;
            mod plain;
            mod rapier_joints;
            mod refine;
            mod release;
            mod resting;
            #[cfg(feature = "serde")]
            mod resume;
            mod set;
            mod settle;
            mod skid;
            mod sleep;
            mod snapshot;
            mod world;
            mod touch;
            mod transaction;
            mod world_contacts;
            mod solver;

            pub use contacts::{ColliderContacts, ContactField, Impact, ObstacleContact};
            pub use touch::ContactFace;
            // The engine's fork and sleigh (feature `f64`) step in the science's f64.
            #[cfg(feature = "f64")]
            pub(crate) use apply::StepInputs;
            #[cfg(feature = "f64")]
            pub(crate) use contacts::ImpactInF64;
            #[cfg(feature = "f64")]
            pub(crate) use world::WorldMut;
            pub use drive::{Drive, Drives};
            pub use error::NonholonomicError;
            pub use forces::{BodyPoses, ForceField};
            pub use hold::HeldForces;
            #[cfg(feature = "f64")]
            pub(crate) use forces::ForceFieldInF64;
            pub use impact::MAX_IMPACTS_PER_STEP;
            pub use joint::{
                Blade, JointImpulse, JointKind, KnifeEdge, NonholonomicJoint, Orthogonality,
            };
            pub use rapier_joints::RapierJoints;
            #[cfg(feature = "serde")]
            pub use resume::{
                ResumedWorld, SNAPSHOT_FORMAT, SavedWorld, SnapshotError, SolverState, WorldSnapshot,
            };
            pub use set::{NonholonomicJointHandle, NonholonomicJointSet};
            pub use settle::POSITION_TOLERANCE;
            pub use solver::{Integrator, NonholonomicSolver, RANK_TOLERANCE};

            /// Everything a user of this flavour names, with rapier's own prelude: one
            /// `use nhfork::joints::f64::prelude::*;` (or `f32`) brings rapier and the joints.
            pub mod prelude {
                pub use $rapier::prelude::*;
                pub use super::{
                    BodyPoses, Blade, ColliderContacts, ContactFace, ContactField, Drive, Drives, ForceField, Impact,
                    Integrator, JointImpulse, JointKind, KnifeEdge, MAX_IMPACTS_PER_STEP,
                    NonholonomicError, NonholonomicJoint, NonholonomicJointHandle,
                    NonholonomicJointSet, NonholonomicSolver, ObstacleContact, Orthogonality,
                    POSITION_TOLERANCE, RANK_TOLERANCE, RapierJoints, Real,
                };
            }
        }
    };
}

flavour!(
    /// The plugin on `rapier2d-f64` (feature `f64`).
    #[cfg(feature = "f64")]
    f64,
    rapier2d_f64
);

flavour!(
    /// The plugin on `rapier2d`, single precision (feature `f32`).
    #[cfg(feature = "f32")]
    f32,
    rapier2d
);
