//! The engine side: the fork built from two rapier bodies, the sleigh built from one, and
//! planar bodies with rapier's revolutes ([`f64::bodies`]), on the joints plugin
//! ([`crate::joints`]).
//!
//! One source serves both precisions, the way rapier builds its own flavours: the files in
//! `flavour/` are compiled once against `rapier2d` (module `f32`, feature `f32`) and once
//! against `rapier2d-f64` (module [`f64`](mod@f64)). Clippy's `duplicate_mod` is allowed for
//! exactly that.

// The scenario layer's plain data, which the engine's worlds are built from.
pub use crate::scenario::RapierSettings;

/// The fork and the sleigh on `rapier2d` (single precision).
#[cfg(feature = "f32")]
#[allow(clippy::duplicate_mod)]
#[path = "flavour"]
pub mod f32 {
    pub use rapier2d as rapier;
    /// The engine's scalar.
    pub type Real = f32;
    /// From the science's f64 to the engine's scalar.
    pub fn real(x: f64) -> Real {
        x as Real
    }
    /// From the engine's scalar to f64.
    pub fn wide(x: Real) -> f64 {
        f64::from(x)
    }
    use crate::joints::f32 as joints;
    pub mod bodies;
    pub mod fork;
    pub mod sleigh;
    pub mod world;
}

/// The fork and the sleigh on `rapier2d-f64` (double precision).
#[allow(clippy::duplicate_mod)]
#[path = "flavour"]
pub mod f64 {
    pub use rapier2d_f64 as rapier;
    /// The engine's scalar.
    pub type Real = f64;
    /// From the science's f64 to the engine's scalar.
    pub fn real(x: f64) -> Real {
        x
    }
    /// From the engine's scalar to f64.
    pub fn wide(x: Real) -> f64 {
        x
    }
    use crate::joints::f64 as joints;
    pub mod bodies;
    pub mod fork;
    pub mod sleigh;
    pub mod world;
}

/// How a rapier method enforces the fork's constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheme {
    /// Exact velocity projection after each pipeline step.
    Projection,
    /// Rapier's own solver: each knife edge is a velocity motor (target 0, infinite damping)
    /// on one free linear axis of an impulse joint to the ground, re-aligned every step. The
    /// one that acts together with contacts and rapier's other joints.
    Motor,
    /// The paper's formulation: the knife edge at M1 and v1 · v2 = 0, linearised by
    /// Chetayev's rule (row [v2ᵀ, v1ᵀ]) and projected once per step. It loses rank as
    /// v1 → 0.
    Chetayev,
    /// The plugin's geometric step, McLachlan & Perlmutter's (4.18): a half kick with the
    /// reactions at the predicted mid-step, solved so that the step ends on the knife edges,
    /// rapier's drift, and the half kick again (second order).
    Geometric,
}

/// The precision of a rapier world: which rapier crate it runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Precision {
    /// `rapier2d-f64`.
    F64,
    /// `rapier2d` (single precision).
    F32,
}

impl Precision {
    /// The suffix of the precision's method names: `f64` or `f32`.
    pub fn suffix(self) -> &'static str {
        match self {
            Self::F64 => "f64",
            Self::F32 => "f32",
        }
    }
}

/// What makes a method an engine method: its scheme and its precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EngineMethod {
    /// How the constraints are enforced.
    pub scheme: Scheme,
    /// Which rapier crate.
    pub precision: Precision,
}

/// The sleigh in rapier with `e`'s scheme and precision, as a method of the run loop (on a
/// sleigh scenario).
#[cfg(feature = "reference")]
pub fn build_sleigh(
    e: EngineMethod,
    scenario: &crate::scenario::Scenario,
) -> Box<dyn crate::method::Method> {
    use crate::method::Stepped;
    let scene = scenario.sleigh();
    let (start, dt) = (scene.initial_state(), scenario.dt);
    macro_rules! sleigh {
        ($flavour:ident) => {
            Box::new(Stepped::new(
                $flavour::sleigh::RapierSleigh::new(
                    &scene.params,
                    &start,
                    &scene.forces,
                    e.scheme,
                    dt,
                    &scenario.rapier,
                ),
                dt,
            ))
        };
    }
    match e.precision {
        Precision::F64 => sleigh!(f64),
        Precision::F32 => sleigh!(f32),
    }
}

/// The bodies in rapier with `e`'s scheme and precision, as a method of the run loop (on a
/// bodies scenario).
#[cfg(feature = "reference")]
pub fn build_bodies(
    e: EngineMethod,
    scenario: &crate::scenario::Scenario,
) -> Box<dyn crate::method::Method> {
    match e.precision {
        Precision::F64 => Box::new(f64::bodies::RapierBodies::method(scenario, e.scheme)),
        Precision::F32 => Box::new(f32::bodies::RapierBodies::method(scenario, e.scheme)),
    }
}

/// The fork in rapier with `e`'s scheme and precision, as a method of the run loop.
#[cfg(feature = "reference")]
pub fn build(
    e: EngineMethod,
    scenario: &crate::scenario::Scenario,
) -> Box<dyn crate::method::Method> {
    match e.precision {
        Precision::F64 => Box::new(f64::fork::RapierFork::new(scenario, e.scheme)),
        Precision::F32 => Box::new(f32::fork::RapierFork::new(scenario, e.scheme)),
    }
}
