//! # nhfork
//!
//! Nonholonomic velocity joints for the rapier2d physics engine, cross-checked against a
//! reference solver of the Chaplygin equations. The first system is the "fork" of Zeković
//! (2008): two point masses whose velocities stay perpendicular, because a weightless fork
//! carries two knife edges.
//!
//! ## How the crate is laid out
//!
//! Data flows one way:
//!
//! 1. [`scenario`]: a TOML file is loaded and validated into a [`scenario::Scenario`];
//! 2. [`method`]: every solver implements one [`method::Method`] interface;
//!    - [`reference`](mod@reference): the closed form, adaptive DOP853 and RK4 on the Chaplygin equations, and
//!      McLachlan & Perlmutter's discrete Lagrange–d'Alembert step on the Cartesian fork;
//!    - [`engine`]: the fork as two rapier bodies with nonholonomic joints, in f32 and f64;
//! 3. [`run`]: the run loop advances each method through the sample times and collects
//!    [`method::Sample`]s, from which [`run::Metrics`] are measured;
//! 4. [`record`]: the table, the CSV and the Rerun recording are made from those samples.
//!
//! - [`bench`](mod@bench), beside that flow: the cost per step of each rapier method against a bare
//!   rapier step, with 1 to 10000 forks per world (`nhfork bench`).
//! - [`claims`], beside that flow: each claim of the paper measured on its data, the special
//!   cases and random data, with verdicts computed from values against thresholds; section 4's
//!   vakonomic motion is [`reference::vakonomic`] (`nhfork claims`).
//! - [`stability`], beside that flow: every fixed-step method at every dt of a list, in f32
//!   and f64, each run classified from its numbers as passed, diverged, lost rank, met the
//!   masses or exceeded the scene's stability limits (`nhfork stability`).
//! - [`sleigh`], the second system: the Chaplygin sleigh's model, its equations, its DOP853
//!   reference and its closed form, with the physics in the module docs. A scenario with
//!   `system = "sleigh"` runs it through the same flow ([`scenario::SystemScene`],
//!   [`method::SystemState`]; its methods in [`reference::sleigh`]).
//! - [`sweep`], beside that flow: work against precision, every fixed-step method at every dt
//!   and `chaplygin` at every tolerance, with fitted orders (`nhfork sweep`);
//!   - [`chart`]: its work-precision, dt-convergence and energy-drift charts, as SVG.
//!
//! The reference side and the engine side share only the method interface and the fork model,
//! [`fork`]: state, constraints, forces, energy, first integrals and reactions. Its docs derive
//! the physics and list the paper's claims and misprints.
//!
//! ## Example
//!
//! ```
//! use nhfork::scenario::Scenario;
//! use nhfork::run::run_scenario;
//!
//! let scenario = Scenario::embedded_default();
//! let run = run_scenario(&scenario);
//! for (r, m) in run.runs.iter().zip(run.metrics()) {
//!     assert!(m.verdict.ok(), "{}: {:?}", r.method.name, m.verdict);
//! }
//! ```

pub mod bench;
pub mod chart;
pub mod claims;
pub mod cli;
pub mod engine;
pub mod fork;
pub mod method;
pub mod record;
pub mod reference;
pub mod run;
pub mod scenario;
pub mod sleigh;
pub mod stability;
pub mod sweep;
