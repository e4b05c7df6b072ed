//! What the benchmark steps: a world of forks in either precision.

use crate::engine::{self, Precision, Scheme};
use crate::methods::{MethodInfo, MethodName};
use crate::scenario::Scenario;

/// The name of a precision's bare world (two bodies per fork, no joints): `bare-f64`.
pub fn bare_name(precision: Precision) -> String {
    format!("bare-{}", precision.suffix())
}

/// The precision and scheme of a rapier method by name, from the registry; `None` for any
/// other name (the reference solvers, unknown names).
pub fn engine_method(name: &str) -> Option<(Precision, Scheme)> {
    MethodName::find(name).and_then(engine_info)
}

/// The precision and scheme of a registry entry, `None` unless it is an engine method.
pub fn engine_info(info: &MethodInfo) -> Option<(Precision, Scheme)> {
    info.engine.map(|e| (e.precision, e.scheme))
}

/// One world of the benchmark: [`engine::f64::fork::RapierForks`] or
/// [`engine::f32::fork::RapierForks`] (or the sleigh's), behind one interface so the timing loop is generic
/// (monomorphised, no dynamic dispatch inside a timed batch).
pub(crate) trait BenchWorld: Sized {
    /// `count` forks (or sleighs) of the scenario at `dt`, with `scheme` (None: bare bodies).
    fn build(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self;
    /// One step of every fork; the error is described for the report.
    fn step(&mut self) -> Result<(), String>;
    /// Every body's velocity written back unchanged, as a plugin would write it.
    fn rewrite_velocities(&mut self);
    /// The motors' frames held where they are from now on (the motor floor).
    fn hold_motor_frames(&mut self);
}

/// The name of a precision's motor floor: the motor world with its frames never re-aligned
/// (`motor-floor-f64`), what rapier's own solve of the motors costs without a rebuild.
pub fn motor_floor_name(precision: Precision) -> String {
    format!("motor-floor-{}", precision.suffix())
}

/// The name of a precision's floor world: the bare world with every body's velocity written
/// back once per step (`floor-f64`), what any plugin that sets velocities pays inside rapier.
pub fn floor_name(precision: Precision) -> String {
    format!("floor-{}", precision.suffix())
}

macro_rules! bench_world {
    ($flavour:ident) => {
        impl BenchWorld for engine::$flavour::fork::RapierForks {
            fn build(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
                Self::new(scenario, scheme, dt, count)
            }

            #[inline]
            fn step(&mut self) -> Result<(), String> {
                engine::$flavour::fork::RapierForks::step(self).map_err(|e| format!("{e:?}"))
            }

            fn rewrite_velocities(&mut self) {
                engine::$flavour::fork::RapierForks::rewrite_velocities(self);
            }

            fn hold_motor_frames(&mut self) {
                engine::$flavour::fork::RapierForks::hold_motor_frames(self);
            }
        }
    };
}

bench_world!(f32);
bench_world!(f64);

/// The sleigh's world: N sleighs side by side, on a sleigh scenario.
macro_rules! bench_sleigh {
    ($flavour:ident) => {
        impl BenchWorld for engine::$flavour::sleigh::RapierSleigh {
            fn build(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
                let scene = scenario.sleigh();
                Self::with_count(
                    &scene.params,
                    &scene.initial_state(),
                    &scene.forces,
                    scheme,
                    dt,
                    &scenario.rapier,
                    count,
                )
            }

            #[inline]
            fn step(&mut self) -> Result<(), String> {
                engine::$flavour::sleigh::RapierSleigh::step(self).map_err(|e| e.to_string())
            }

            fn rewrite_velocities(&mut self) {
                engine::$flavour::sleigh::RapierSleigh::rewrite_velocities(self);
            }

            fn hold_motor_frames(&mut self) {
                engine::$flavour::sleigh::RapierSleigh::hold_motor_frames(self);
            }
        }
    };
}

bench_sleigh!(f32);
bench_sleigh!(f64);

/// The bodies' world: N copies of the scene side by side, on a bodies scenario.
macro_rules! bench_bodies {
    ($flavour:ident) => {
        impl BenchWorld for engine::$flavour::bodies::RapierBodies {
            fn build(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
                Self::of_scenario(scenario, scheme, dt, count)
            }

            #[inline]
            fn step(&mut self) -> Result<(), String> {
                engine::$flavour::bodies::RapierBodies::step(self).map_err(|e| e.to_string())
            }

            fn rewrite_velocities(&mut self) {
                engine::$flavour::bodies::RapierBodies::rewrite_velocities(self);
            }

            fn hold_motor_frames(&mut self) {
                engine::$flavour::bodies::RapierBodies::hold_motor_frames(self);
            }
        }
    };
}

bench_bodies!(f32);
bench_bodies!(f64);
