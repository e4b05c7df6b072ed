use super::Method;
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
    /// Builds the method at the scenario's initial state.
    pub build: fn(&Scenario) -> Box<dyn Method>,
}

static METHODS: &[MethodInfo] = &[
    MethodInfo {
        name: "closed-form",
        summary: "exact inertial solution (no forces)",
        fixed_step: false,
        inertial_only: true,
        build: |s| Box::new(reference::ClosedForm::new(s)),
    },
    MethodInfo {
        name: "chaplygin",
        summary: "reduced Chaplygin equations, adaptive DOP853 at rtol = atol = 1e-12",
        fixed_step: false,
        inertial_only: false,
        build: |s| Box::new(reference::Adaptive::new(s, reference::REFERENCE_TOLERANCE)),
    },
    MethodInfo {
        name: "chaplygin-rk4",
        summary: "reduced Chaplygin equations, classical RK4 at the scenario's dt",
        fixed_step: true,
        inertial_only: false,
        build: |s| Box::new(reference::Rk4::new(s)),
    },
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

    /// All names, comma-separated, for error messages.
    pub fn list() -> String {
        METHODS
            .iter()
            .map(|m| m.name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}
