//! # nhfork
//!
//! Nonholonomic velocity joints for the rapier2d physics engine, cross-checked against a
//! reference solver of the Chaplygin equations. The first system is the "fork" of Zeković
//! (2008): two point masses whose velocities stay perpendicular, because a weightless fork
//! carries two knife edges. The second is the Chaplygin sleigh; the third, any planar bodies
//! on knife edges with revolutes, springs, walls and disks (`system = "bodies"`: trailers,
//! trains, pendulums), in rapier with rapier's own joints.
//!
//! ## Features
//!
//! | feature | what it adds | dependencies it brings |
//! |---|---|---|
//! | (none) | the joints plugin [`joints::f64`] and [`joints::f32`], the fork in rapier ([`engine::f64::fork::RapierForks`], built from the model's types), the sleigh in rapier ([`engine::f64::sleigh::RapierSleigh`]), the fork's model [`fork`] and the sleigh's model [`sleigh`] (parameters, state, constraint, energy, reaction) | `rapier2d`, `rapier2d-f64`, `nalgebra` |
//! | `serde` | `Serialize`/`Deserialize` on the plugin's joints, handles, impulses, kinds and integrator, on the joint set (without its caches, rebuilt at the next solve) and on [`engine::RapierSettings`] | `serde`, rapier's `serde-serialize` |
//! | `reference` | the science the engine is checked against, with no output: TOML scenarios, the method interface, the reference solvers, the run loop and metrics, the fork in rapier as a method, the sleigh's equations, reference and closed form | `serde`, `toml`, `differential-equations`, `gauss-quad` |
//! | `cli` (implies `reference`) | the `nhfork` binary and all it writes: the table, CSV and Rerun recordings, the charts, sweeps, stability maps, the paper's claims and the benchmarks | `rerun`, `plotters`, `clap`, `indicatif`, `ryu`, `rayon` |
//! | `parallel` | the joints' groups solved on rayon's current pool (from 256 groups; the same results bit for bit), rapier's own `parallel`, and the bench's speedup table | `rayon`, rapier's `parallel` |
//!
//! The default is `cli` and `serde`: everything but `parallel`. A rapier project that wants the joints alone
//! depends on nhfork with `default-features = false`.
//!
//! ## The joints alone
//!
//! A Chaplygin sleigh: one rapier body with a knife edge behind its centre of mass, its joint
//! in a [`NonholonomicJointSet`](joints::f64::NonholonomicJointSet) and stepped by
//! [`NonholonomicSolver::step`](joints::f64::NonholonomicSolver::step) together
//! with rapier's pipeline. This needs no feature beyond `f64`.
//!
//! ```
//! use nhfork::joints::f64::prelude::*;
//!
//! // Mass 1, inertia 0.2 about the centre of mass, the blade 0.5 behind it along the body's
//! // x axis; C moves at (1, 0.25) and turns at 0.5, so the blade point moves along x only.
//! let mut bodies = RigidBodySet::new();
//! let mut colliders = ColliderSet::new();
//! let sleigh = bodies.insert(
//!     RigidBodyBuilder::dynamic()
//!         .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
//!         .linvel(Vector::new(1.0, 0.25))
//!         .angvel(0.5),
//! );
//! // Rapier applies additional mass in its first step; the joints need it before.
//! bodies[sleigh].recompute_mass_properties_from_colliders(&colliders);
//!
//! let mut joints = NonholonomicJointSet::new();
//! let knife = joints.insert(
//!     KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)).local_point(Vector::new(-0.5, 0.0)),
//! );
//! let mut solver = NonholonomicSolver::new();
//!
//! let params = IntegrationParameters { dt: 1.0 / 60.0, ..Default::default() };
//! let mut pipeline = PhysicsPipeline::new();
//! let mut islands = IslandManager::new();
//! let mut broad_phase = BroadPhaseBvh::new();
//! let mut narrow_phase = NarrowPhase::new();
//! let mut impulse_joints = ImpulseJointSet::new();
//! let mut multibody_joints = MultibodyJointSet::new();
//! let mut soft_bodies = SoftBodySet::new();
//! let mut ccd = CCDSolver::new();
//! let energy = |b: &RigidBody| 0.5 * b.linvel().length_squared() + 0.1 * b.angvel().powi(2);
//! let e0 = energy(&bodies[sleigh]);
//! for _ in 0..600 {
//!     // Rapier's step inside the joints' step: McLachlan & Perlmutter's (4.18), second order.
//!     let ij = &mut impulse_joints;
//!     solver.step(&mut joints, &mut bodies, ij, &params, Vector::ZERO, &(), |bodies, ij, g| {
//!         pipeline.step(
//!             g, &params, &mut islands, &mut broad_phase, &mut narrow_phase, bodies,
//!             &mut colliders, ij, &mut multibody_joints, &mut soft_bodies,
//!             &mut ccd, &(), &(),
//!         );
//!     })?;
//! }
//! // Measured: residual 1.2e-16; energy drift 4.0e-6 of E0 = 0.556 (the step imposes none).
//! assert!(joints.residual(&bodies, knife).unwrap().abs() < 6e-16);
//! assert!((energy(&bodies[sleigh]) - e0).abs() < 1.2e-5);
//! # Ok::<(), nhfork::joints::f64::NonholonomicError>(())
//! ```
//!
//! ## How the crate is laid out
//!
//! The modules in layers, lowest first. A module imports from its own tree and from the
//! modules of lower layers only: never from a higher layer, nor from another module of its
//! own layer, and no files import each other round a circle. The binary (`src/main.rs`) sits
//! above them all. `tests/house/layers.rs` reads this table and checks every path of `src/`
//! against it.
//!
//! | layer | module | what it holds | may import |
//! |---|---|---|---|
//! | 1 | [`joints`] | the plugin: knife edges and the geometric step on rapier bodies, in f64 and f32 | nothing of the crate |
//! | 2 | [`fork`] | the fork's model: state, constraints, forces, energy, first integrals, reactions, walls; its docs derive the physics | layer 1 |
//! | 2 | [`bodies`] | planar rigid bodies with knife edges, revolutes, springs, walls and disks: the scene, state, constraint rows, forces, energy, projection and impact law; its docs derive the physics | layer 1 |
//! | 2 | [`sleigh`] | the sleigh's model, its equations and closed form, with its physics in the docs | layer 1 |
//! | 3 | [`scenario`] | a TOML file loaded and validated into a [`scenario::Scenario`], holding its methods by name, and the rapier worlds' settings | layers 1–2 |
//! | 4 | [`method`] | the one interface of every solver: [`method::Method`], its [`method::Sample`]s and [`method::Stop`]s | layers 1–3 |
//! | 5 | [`reference`](mod@reference) | the reference side: closed forms, DOP853, RK4, McLachlan & Perlmutter, the vakonomic motion | layers 1–4 |
//! | 5 | [`engine`] | the engine side: the fork, the sleigh and planar bodies in rapier on the plugin, with their settings | layers 1–4 |
//! | 6 | [`methods`] | the registry: every method by name, with the builders that make it from a scenario | layers 1–5 |
//! | 7 | [`run`] | the run loop through the sample times, and the [`run::Metrics`] of each run | layers 1–6 |
//! | 8 | [`record`] | the table, the CSV and the Rerun recording of a run, and the output files the studies write through | layers 1–7 |
//! | 9 | [`sweep`] | work against precision, with fitted orders (`nhfork sweep`) | layers 1–8 |
//! | 9 | [`stability`] | every fixed-step method at every dt, each run classified (`nhfork stability`) | layers 1–8 |
//! | 9 | [`claims`] | each claim of the paper measured, with its verdict (`nhfork claims`) | layers 1–8 |
//! | 9 | [`bench`](mod@bench) | the cost per step of each rapier method against a bare rapier step (`nhfork bench`), and a game-sized world of vehicles and boxes (`nhfork bench --yard`) | layers 1–8 |
//! | 10 | [`chart`] | the sweep's charts as SVG | layers 1–9 |
//! | 11 | [`cli`] | the command line | layers 1–10 |
//!
//! The record sits under the studies, not above them: it reads no study, and the sweep and
//! the stability map write their files through it. The chart draws a sweep, so it sits above.
//!
//! Features: [`joints`], [`fork`], [`bodies`], [`sleigh`]'s model, [`engine`] and the
//! scenario's [`scenario::RapierSettings`] need `f64` alone (the rest of the sleigh and the
//! engine's methods need `reference`); `reference` adds the rest of [`scenario`], [`method`],
//! [`reference`](mod@reference), [`methods`] and [`run`]; `cli` the rest.
//!
//! ## Example
//!
//! A scenario run (feature `reference`):
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! use nhfork::scenario::Scenario;
//! use nhfork::run::run_scenario;
//!
//! let scenario = Scenario::embedded_default();
//! let run = run_scenario(&scenario);
//! for (r, m) in run.runs.iter().zip(run.metrics()) {
//!     assert!(m.verdict.ok(), "{}: {:?}", r.method.name, m.verdict);
//! }
//! # }
//! ```

// The guide and the models' docs link to modules of the default features; without them those
// links have no target.
#![cfg_attr(not(feature = "cli"), allow(rustdoc::broken_intra_doc_links))]

// The README's Rust blocks, compiled and run as doc tests (they need the f64 plugin).
#[cfg(all(doctest, feature = "f64"))]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

#[cfg(feature = "cli")]
pub mod bench;
#[cfg(feature = "f64")]
pub mod bodies;
#[cfg(feature = "cli")]
pub mod chart;
#[cfg(feature = "cli")]
pub mod claims;
#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "f64")]
pub mod engine;
#[cfg(feature = "f64")]
pub mod fork;
pub mod joints;
#[cfg(feature = "reference")]
pub mod method;
#[cfg(feature = "reference")]
pub mod methods;
#[cfg(feature = "cli")]
pub mod record;
#[cfg(feature = "reference")]
pub mod reference;
#[cfg(feature = "reference")]
pub mod run;
#[cfg(feature = "f64")]
pub mod scenario;
#[cfg(feature = "f64")]
pub mod sleigh;
#[cfg(feature = "cli")]
pub mod stability;
#[cfg(feature = "cli")]
pub mod sweep;
