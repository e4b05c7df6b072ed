use super::Method;
use crate::engine::{self, EngineMethod, Precision, Scheme};
use crate::reference;
use crate::scenario::Scenario;

/// A method that scenarios and the CLI can name.
#[derive(Debug)]
pub struct MethodInfo {
    /// The name used in scenario files and on the command line.
    pub name: &'static str,
    /// One line for `--help` and the README.
    pub summary: &'static str,
    /// True for methods that step at the scenario's `dt`.
    pub fixed_step: bool,
    /// True for methods that only apply without forces.
    pub inertial_only: bool,
    /// The scheme and precision of an engine (rapier) method; None for the reference solvers.
    pub engine: Option<EngineMethod>,
    /// Builds the method at the scenario's initial state.
    pub build: fn(&Scenario) -> Box<dyn Method>,
}

/// An engine method's entry: its `build` comes from the same scheme and precision as its
/// `engine` field, so the two cannot disagree.
macro_rules! engine_method {
    ($name:literal, $summary:literal, $scheme:ident, $precision:ident) => {
        MethodInfo {
            name: $name,
            summary: $summary,
            fixed_step: true,
            inertial_only: false,
            engine: Some(EngineMethod {
                scheme: Scheme::$scheme,
                precision: Precision::$precision,
            }),
            build: |s| {
                engine::build(
                    EngineMethod {
                        scheme: Scheme::$scheme,
                        precision: Precision::$precision,
                    },
                    s,
                )
            },
        }
    };
}

static METHODS: &[MethodInfo] = &[
    MethodInfo {
        name: "closed-form",
        summary: "exact inertial solution (no forces)",
        fixed_step: false,
        inertial_only: true,
        engine: None,
        build: |s| Box::new(reference::ClosedForm::new(s)),
    },
    MethodInfo {
        name: "chaplygin",
        summary: "reduced Chaplygin equations, adaptive DOP853 at rtol = atol = 1e-12",
        fixed_step: false,
        inertial_only: false,
        engine: None,
        build: |s| Box::new(reference::Adaptive::new(s, reference::REFERENCE_TOLERANCE)),
    },
    MethodInfo {
        name: "chaplygin-rk4",
        summary: "reduced Chaplygin equations, classical RK4 at the scenario's dt",
        fixed_step: true,
        inertial_only: false,
        engine: None,
        build: |s| Box::new(reference::Rk4::new(s)),
    },
    MethodInfo {
        name: "mclachlan-perlmutter",
        summary: "Cartesian fork, McLachlan & Perlmutter's (4.18) at the scenario's dt, λ by Newton",
        fixed_step: true,
        inertial_only: false,
        engine: None,
        build: |s| Box::new(reference::McLachlan::new(s)),
    },
    MethodInfo {
        name: "vakonomic",
        summary: "vakonomic motion (Euler-Lagrange of L + λ·f, section 4), λ(0) = 0, DOP853 at 1e-12",
        fixed_step: false,
        inertial_only: false,
        engine: None,
        build: |s| Box::new(reference::Vakonomic::new(s)),
    },
    engine_method!(
        "rapier-motor-f64",
        "rapier2d-f64 bodies, hard velocity motors in rapier's solver, re-aligned each step",
        Motor,
        F64
    ),
    engine_method!(
        "rapier-motor-f32",
        "rapier2d (f32) bodies, hard velocity motors in rapier's solver, re-aligned each step",
        Motor,
        F32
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
        F64
    ),
    engine_method!(
        "rapier-projection-f32",
        "rapier2d (f32) bodies, exact velocity projection after each step",
        Projection,
        F32
    ),
    engine_method!(
        "rapier-geometric-f64",
        "rapier2d-f64 bodies, velocities turned onto mid-step blades, half kicks (2nd order)",
        Geometric,
        F64
    ),
    engine_method!(
        "rapier-geometric-f32",
        "rapier2d (f32) bodies, velocities turned onto mid-step blades, half kicks (2nd order)",
        Geometric,
        F32
    ),
];

/// Every method, in the order tables list them.
pub fn all_methods() -> &'static [MethodInfo] {
    METHODS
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
        Self::find(name.trim()).ok_or_else(|| {
            format!(
                "unknown method `{}`; known methods: {}",
                name.trim(),
                Self::list()
            )
        })
    }

    /// All names, comma-separated, for error messages.
    pub fn list() -> String {
        METHODS
            .iter()
            .map(|m| m.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}
