//! The registry: every method by name, with the builders that make it from a scenario.
//!
//! It sits above what it registers, the reference side ([`crate::reference`]) and the engine
//! side ([`crate::engine`]), which implement the interface of [`crate::method`].

use crate::engine::{self, EngineMethod, Precision, Scheme};
use crate::method::Method;
use crate::reference;
use crate::scenario::{KnownMethod, Scenario, SystemKind, SystemScene};

/// Builds a method at a scenario's initial state.
pub type Build = fn(&Scenario) -> Box<dyn Method>;

/// A method that scenarios and the CLI can name.
///
/// Its builders build it on the systems its [`KnownMethod`] runs: [`MethodInfo::fork`] on a
/// fork scenario and [`MethodInfo::sleigh`] on a sleigh scenario, each `None` where the method
/// does not run that system. An engine method for the sleigh is one more builder in
/// `engine_method!`: `sleigh: Some(|s| engine::build_sleigh(e, s))`, and the sleigh among its
/// systems in [`crate::scenario::KNOWN_METHODS`].
#[derive(Debug)]
pub struct MethodInfo {
    /// The name used in scenario files and on the command line.
    pub name: &'static str,
    /// One line for `--help` and the README.
    pub summary: &'static str,
    /// True for methods that step at the scenario's `dt`.
    pub fixed_step: bool,
    /// The scheme and precision of an engine (rapier) method; None for the reference solvers.
    pub engine: Option<EngineMethod>,
    /// Builds the method on a fork scenario; None where it does not run the fork.
    pub fork: Option<Build>,
    /// Builds the method on a sleigh scenario; None where it does not run the sleigh.
    pub sleigh: Option<Build>,
    /// Builds the method on a bodies scenario; None where it does not run planar bodies.
    pub bodies: Option<Build>,
}

impl MethodInfo {
    /// The builder for a system, if the method runs it.
    pub fn builder(&self, kind: SystemKind) -> Option<Build> {
        match kind {
            SystemKind::Fork => self.fork,
            SystemKind::Sleigh => self.sleigh,
            SystemKind::Bodies => self.bodies,
        }
    }

    /// True when the method runs the system.
    pub fn applies_to(&self, kind: SystemKind) -> bool {
        self.builder(kind).is_some()
    }

    /// The systems the method runs.
    pub fn systems(&self) -> Vec<SystemKind> {
        SystemKind::ALL
            .into_iter()
            .filter(|&k| self.applies_to(k))
            .collect()
    }

    /// The scenario layer's facts of the method: its systems, whether it needs a force-free
    /// scene, whether it handles walls; None for a method outside the registry.
    pub fn known(&self) -> Option<&'static KnownMethod> {
        KnownMethod::find(self.name)
    }

    /// True for methods that only apply without forces.
    pub fn inertial_only(&self) -> bool {
        self.known().is_some_and(|k| k.inertial_only)
    }

    /// Whether the method can run a scene of this system with these forces, or why not, as the
    /// loader decides it ([`KnownMethod::check`]).
    pub fn check(&self, system: &SystemScene) -> Result<(), String> {
        KnownMethod::lookup(self.name)?.check(system)
    }

    /// True for the methods that run a fork with walls ([`KnownMethod::handles_walls`]).
    pub fn handles_walls(&self) -> bool {
        self.known().is_some_and(KnownMethod::handles_walls)
    }

    /// The method at the scenario's initial state.
    ///
    /// # Panics
    ///
    /// If the method does not run the scenario's system: the loader, the CLI and
    /// [`MethodInfo::check`] refuse that pairing before anything runs.
    pub fn build(&self, scenario: &Scenario) -> Box<dyn Method> {
        let kind = scenario.kind();
        let build = self.builder(kind).unwrap_or_else(|| {
            panic!(
                "`{}` does not run the {kind} of scenario {}",
                self.name, scenario.name
            )
        });
        build(scenario)
    }
}

/// An engine method's entry: its `build` comes from the same scheme and precision as its
/// `engine` field, so the two cannot disagree.
macro_rules! engine_method {
    ($name:literal, $summary:literal, $scheme:ident, $precision:ident) => {
        engine_method!($name, $summary, $scheme, $precision, sleigh: None, bodies: None)
    };
    ($name:literal, $summary:literal, $scheme:ident, $precision:ident, sleigh) => {
        engine_method!($name, $summary, $scheme, $precision, sleigh: Some(|s| {
            engine::build_sleigh(
                EngineMethod {
                    scheme: Scheme::$scheme,
                    precision: Precision::$precision,
                },
                s,
            )
        }), bodies: Some(|s| {
            engine::build_bodies(
                EngineMethod {
                    scheme: Scheme::$scheme,
                    precision: Precision::$precision,
                },
                s,
            )
        }))
    };
    (
        $name:literal, $summary:literal, $scheme:ident, $precision:ident,
        sleigh: $sleigh:expr, bodies: $bodies:expr
    ) => {
        MethodInfo {
            name: $name,
            summary: $summary,
            fixed_step: true,
            engine: Some(EngineMethod {
                scheme: Scheme::$scheme,
                precision: Precision::$precision,
            }),
            fork: Some(|s| {
                engine::build(
                    EngineMethod {
                        scheme: Scheme::$scheme,
                        precision: Precision::$precision,
                    },
                    s,
                )
            }),
            sleigh: $sleigh,
            bodies: $bodies,
        }
    };
}

static METHODS: &[MethodInfo] = &[
    MethodInfo {
        name: "closed-form",
        summary: "exact inertial solution (no forces); the sleigh's speeds and heading exact, its path by Gauss-Legendre quadrature",
        fixed_step: false,
        engine: None,
        fork: Some(|s| Box::new(reference::ClosedForm::new(s))),
        sleigh: Some(|s| Box::new(reference::sleigh::SleighExact::new(s))),
        bodies: None,
    },
    MethodInfo {
        name: "chaplygin",
        summary: "Chaplygin equations (the fork's six reduced, the sleigh's and the bodies' with λ), adaptive DOP853 at rtol = atol = 1e-12",
        fixed_step: false,
        engine: None,
        fork: Some(|s| Box::new(reference::Adaptive::new(s, reference::REFERENCE_TOLERANCE))),
        sleigh: Some(|s| {
            Box::new(reference::sleigh::SleighChaplygin::new(
                s,
                reference::REFERENCE_TOLERANCE,
            ))
        }),
        bodies: Some(|s| {
            Box::new(reference::bodies::BodiesChaplygin::new(
                s,
                reference::REFERENCE_TOLERANCE,
            ))
        }),
    },
    MethodInfo {
        name: "chaplygin-rk4",
        summary: "reduced Chaplygin equations, classical RK4 at the scenario's dt",
        fixed_step: true,
        engine: None,
        fork: Some(|s| Box::new(reference::Rk4::new(s))),
        sleigh: None,
        bodies: None,
    },
    MethodInfo {
        name: "mclachlan-perlmutter",
        summary: "Cartesian fork, sleigh or bodies (x, y, θ), McLachlan & Perlmutter's (4.18) at the scenario's dt, λ by Newton (the bodies' revolutes as positions, RATTLE)",
        fixed_step: true,
        engine: None,
        fork: Some(|s| Box::new(reference::McLachlan::new(s))),
        sleigh: Some(|s| Box::new(reference::sleigh::SleighMcLachlan::method(s))),
        bodies: Some(|s| Box::new(reference::bodies::BodiesMcLachlanMethod::new(s))),
    },
    MethodInfo {
        name: "vakonomic",
        summary: "vakonomic motion (Euler-Lagrange of L + λ·f, section 4), λ(0) = 0, DOP853 at 1e-12",
        fixed_step: false,
        engine: None,
        fork: Some(|s| Box::new(reference::Vakonomic::new(s))),
        sleigh: None,
        bodies: None,
    },
    engine_method!(
        "rapier-motor-f64",
        "rapier2d-f64 bodies, hard velocity motors at the blade points in rapier's solver, re-aligned each step",
        Motor,
        F64,
        sleigh
    ),
    engine_method!(
        "rapier-motor-f32",
        "rapier2d (f32) bodies, hard velocity motors at the blade points in rapier's solver, re-aligned each step",
        Motor,
        F32,
        sleigh
    ),
    engine_method!(
        "rapier-chetayev-f64",
        "rapier2d-f64 bodies, the paper's (1.1) with the first of (1.2), Chetayev's rule, projected",
        Chetayev,
        F64
    ),
    engine_method!(
        "rapier-chetayev-f32",
        "rapier2d (f32) bodies, the paper's (1.1) with the first of (1.2), Chetayev's rule, projected",
        Chetayev,
        F32
    ),
    engine_method!(
        "rapier-projection-f64",
        "rapier2d-f64 bodies, exact velocity projection after each step",
        Projection,
        F64,
        sleigh
    ),
    engine_method!(
        "rapier-projection-f32",
        "rapier2d (f32) bodies, exact velocity projection after each step",
        Projection,
        F32,
        sleigh
    ),
    engine_method!(
        "rapier-geometric-f64",
        "rapier2d-f64 bodies, the plugin's geometric step: McLachlan & Perlmutter's (4.18), rapier drifting the bodies (2nd order)",
        Geometric,
        F64,
        sleigh
    ),
    engine_method!(
        "rapier-geometric-f32",
        "rapier2d (f32) bodies, the plugin's geometric step: McLachlan & Perlmutter's (4.18), rapier drifting the bodies (2nd order)",
        Geometric,
        F32,
        sleigh
    ),
];

/// Every method, in the order tables list them.
pub fn all_methods() -> &'static [MethodInfo] {
    METHODS
}

/// The registry's entry of a method a scenario names.
///
/// # Panics
///
/// If the registry has no such method: a scenario holds only [`KnownMethod`]s' names, and the
/// registry has an entry for each (`tests/method` checks it).
pub fn registered(name: &str) -> &'static MethodInfo {
    MethodName::find(name).unwrap_or_else(|| panic!("`{name}` is not in the registry"))
}

/// The registry's entries of a scenario's methods, in its order.
pub fn of(scenario: &Scenario) -> Vec<&'static MethodInfo> {
    scenario.methods.iter().map(|m| registered(m)).collect()
}

/// The registry's entry of a scenario's reference.
pub fn reference_of(scenario: &Scenario) -> &'static MethodInfo {
    registered(scenario.reference)
}

/// A short alias so callers can write `MethodName::find("chaplygin")`.
pub struct MethodName;

impl MethodName {
    /// The method of that name, if any.
    pub fn find(name: &str) -> Option<&'static MethodInfo> {
        METHODS.iter().find(|m| m.name == name)
    }

    /// The method of that name, or the message that names the unknown one and lists the rest.
    pub fn lookup(name: &str) -> Result<&'static MethodInfo, String> {
        let known = KnownMethod::lookup(name)?;
        Ok(registered(known.name))
    }

    /// All names, comma-separated, for error messages.
    pub fn list() -> String {
        KnownMethod::list()
    }

    /// The names of the methods that run a fork with walls, each in backquotes,
    /// comma-separated, for error messages.
    pub fn list_walls() -> String {
        KnownMethod::list_walls()
    }

    /// The names of the methods that run a system, comma-separated, for error messages.
    pub fn list_for(kind: SystemKind) -> String {
        KnownMethod::list_for(kind)
    }
}
