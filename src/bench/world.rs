//! What the benchmark steps: a world of forks in either precision, and the map from a rapier
//! method's name to its precision and [`Scheme`].

use crate::engine::{self, Scheme};
use crate::method::MethodInfo;
use crate::scenario::Scenario;

/// The precision of a rapier world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Flavour {
    /// `rapier2d-f64`.
    F64,
    /// `rapier2d` (single precision).
    F32,
}

impl Flavour {
    /// The suffix of the flavour's method names: `f64` or `f32`.
    pub fn suffix(self) -> &'static str {
        match self {
            Self::F64 => engine::f64::SUFFIX,
            Self::F32 => engine::f32::SUFFIX,
        }
    }

    /// The name of the flavour's bare world (two bodies per fork, no joints): `bare-f64`.
    pub fn bare_name(self) -> String {
        format!("bare-{}", self.suffix())
    }
}

/// A scheme's word in the method names `rapier-<scheme>-<flavour>`.
pub fn scheme_word(scheme: Scheme) -> &'static str {
    match scheme {
        Scheme::Projection => "projection",
        Scheme::Motor => "motor",
        Scheme::Chetayev => "chetayev",
        Scheme::Geometric => "geometric",
    }
}

/// The precision and scheme of a rapier method, read from its name `rapier-<scheme>-<f32|f64>`;
/// `None` for any other name (the reference solvers). The method registry builds each method
/// behind a `Box<dyn Method>` and does not expose the scheme, so this is the one place that
/// knows the naming rule; a test checks it against every engine method of the registry.
pub fn engine_method(name: &str) -> Option<(Flavour, Scheme)> {
    let rest = name.strip_prefix("rapier-")?;
    let (word, suffix) = rest.rsplit_once('-')?;
    let flavour = [Flavour::F64, Flavour::F32]
        .into_iter()
        .find(|f| f.suffix() == suffix)?;
    let scheme = [
        Scheme::Projection,
        Scheme::Motor,
        Scheme::Chetayev,
        Scheme::Geometric,
    ]
    .into_iter()
    .find(|s| scheme_word(*s) == word)?;
    Some((flavour, scheme))
}

/// [`engine_method`] for a registry entry, `None` unless it is an engine method.
pub fn engine_info(info: &MethodInfo) -> Option<(Flavour, Scheme)> {
    if info.engine {
        engine_method(info.name)
    } else {
        None
    }
}

/// One world of the benchmark: [`engine::f64::fork::RapierForks`] or
/// [`engine::f32::fork::RapierForks`], behind one interface so the timing loop is generic
/// (monomorphised, no dynamic dispatch inside a timed batch).
pub(crate) trait BenchWorld: Sized {
    /// `count` forks of the scenario at `dt`, with `scheme` (None: bare bodies).
    fn build(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self;
    /// One step of every fork; the error is described for the report.
    fn step(&mut self) -> Result<(), String>;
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
        }
    };
}

bench_world!(f32);
bench_world!(f64);
