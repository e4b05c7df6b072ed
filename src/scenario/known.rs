//! The method names a scenario file may give, with what decides which scenes each runs: plain
//! data, so that the loader refuses a bad name before anything runs. The registry
//! (`crate::methods`, above this layer) has one entry, with its builders, for each of them.

use super::{SystemKind, SystemScene};

/// A method as scenario files name it.
#[derive(Debug, PartialEq, Eq)]
pub struct KnownMethod {
    /// The name used in scenario files and on the command line.
    pub name: &'static str,
    /// The systems it runs.
    pub systems: &'static [SystemKind],
    /// True for methods that only apply without forces.
    pub inertial_only: bool,
}

const ALL: &[SystemKind] = &SystemKind::ALL;
const FORK_SLEIGH: &[SystemKind] = &[SystemKind::Fork, SystemKind::Sleigh];
const FORK: &[SystemKind] = &[SystemKind::Fork];

const fn known(name: &'static str, systems: &'static [SystemKind]) -> KnownMethod {
    KnownMethod {
        name,
        systems,
        inertial_only: false,
    }
}

/// Every method a scenario may name, in the order tables list them (the registry's order).
pub static KNOWN_METHODS: &[KnownMethod] = &[
    KnownMethod {
        inertial_only: true,
        ..known("closed-form", FORK_SLEIGH)
    },
    known("chaplygin", ALL),
    known("chaplygin-rk4", FORK),
    known("mclachlan-perlmutter", ALL),
    known("vakonomic", FORK),
    known("rapier-motor-f64", ALL),
    known("rapier-motor-f32", ALL),
    known("rapier-chetayev-f64", FORK),
    known("rapier-chetayev-f32", FORK),
    known("rapier-projection-f64", ALL),
    known("rapier-projection-f32", ALL),
    known("rapier-geometric-f64", ALL),
    known("rapier-geometric-f32", ALL),
];

impl KnownMethod {
    /// The method of that name, if any.
    pub fn find(name: &str) -> Option<&'static KnownMethod> {
        KNOWN_METHODS.iter().find(|m| m.name == name)
    }

    /// The method of that name, or the message that names the unknown one and lists the rest.
    pub fn lookup(name: &str) -> Result<&'static KnownMethod, String> {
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
        let names: Vec<&str> = KNOWN_METHODS.iter().map(|m| m.name).collect();
        names.join(", ")
    }

    /// The names of the methods that run a fork with walls, each in backquotes,
    /// comma-separated, for error messages.
    pub fn list_walls() -> String {
        let names: Vec<String> = KNOWN_METHODS
            .iter()
            .filter(|m| m.handles_walls())
            .map(|m| format!("`{}`", m.name))
            .collect();
        names.join(", ")
    }

    /// The names of the methods that run a system, comma-separated, for error messages.
    pub fn list_for(kind: SystemKind) -> String {
        let names: Vec<&str> = KNOWN_METHODS
            .iter()
            .filter(|m| m.applies_to(kind))
            .map(|m| m.name)
            .collect();
        names.join(", ")
    }

    /// True when the method runs the system.
    pub fn applies_to(&self, kind: SystemKind) -> bool {
        self.systems.contains(&kind)
    }

    /// True for the methods that run a fork with walls: the one list to extend as the engine
    /// and the other references learn the walls (issue 9). [`KnownMethod::check`] refuses the
    /// others on a scene with walls, so that a walls file's default `methods` leave them out.
    pub fn handles_walls(&self) -> bool {
        self.name == "chaplygin" || self.name.starts_with("rapier-")
    }

    /// Whether the method can run a scene of this system with these forces, or why not.
    pub fn check(&self, system: &SystemScene) -> Result<(), String> {
        let kind = system.kind();
        if !self.applies_to(kind) {
            let runs: Vec<&str> = self.systems.iter().map(|k| k.name()).collect();
            return Err(format!(
                "`{}` does not apply to the {kind} (it runs the {}); the methods of the {kind} are: {}",
                self.name,
                runs.join(" and the "),
                Self::list_for(kind)
            ));
        }
        if self.inertial_only && !system.is_inertial() {
            return Err(format!(
                "`{}` is the inertial closed form and cannot run a scene with forces; use \
                 `chaplygin`",
                self.name
            ));
        }
        if system.has_walls() {
            self.check_walls()?;
        }
        if system.has_lateral_limits() && !self.handles_skids() {
            return Err(format!(
                "`{}` cannot run a scene with a `max_lateral_force` (its blades would not \
                 skid as the limit says); the methods whose blades skid are: {}",
                self.name,
                Self::list_skids()
            ));
        }
        if system.has_boxes() && !self.takes_friction() {
            return Err(format!(
                "`{}` models disks alone and cannot run a scene with a box (`half_extents`): \
                 list rapier methods alone ({}), and name one of them as `reference`",
                self.name,
                Self::list_friction()
            ));
        }
        let mu = system.friction();
        if mu > 0.0 && !self.takes_friction() {
            return Err(format!(
                "`{}` is frictionless and cannot run a scene with [contacts] friction = {mu}: \
                 list rapier methods alone ({}), and name one of them as `reference`",
                self.name,
                Self::list_friction()
            ));
        }
        if system.is_timed() && !self.handles_schedules() {
            return Err(format!(
                "`{}` cannot run a scene with a [[drive]] or a revolute's `steer` (its scheme \
                 has no time-dependent forces or rows); the methods that can are: {}",
                self.name,
                Self::list_schedules()
            ));
        }
        Ok(())
    }

    /// True for the methods that take the bodies' drives and steerings: the reference, whose
    /// equations carry the time, and the plugin's geometric step, whose force field and
    /// steered revolutes are set before each step.
    pub fn handles_schedules(&self) -> bool {
        self.name == "chaplygin" || self.name.starts_with("rapier-geometric-")
    }

    /// The names of the methods that take drives and steerings, comma-separated.
    fn list_schedules() -> String {
        let names: Vec<&str> = (KNOWN_METHODS.iter())
            .filter(|m| m.handles_schedules())
            .map(|m| m.name)
            .collect();
        names.join(", ")
    }

    /// True for the methods whose blades skid past a knife edge's `max_lateral_force`: the
    /// reference and the plugin's geometric and projection steps (the projection bounds a
    /// blade's impulse by its limit times the step, `NonholonomicSolver::project_over`). A
    /// rapier motor and (4.18) here hold every blade.
    pub fn handles_skids(&self) -> bool {
        self.name == "chaplygin"
            || self.name.starts_with("rapier-geometric-")
            || self.name.starts_with("rapier-projection-")
    }

    /// The names of the methods whose blades skid, comma-separated, for error messages.
    fn list_skids() -> String {
        let names: Vec<&str> = KNOWN_METHODS
            .iter()
            .filter(|m| m.handles_skids())
            .map(|m| m.name)
            .collect();
        names.join(", ")
    }

    /// True for the methods whose contacts have friction: the rapier methods (the reference
    /// solvers' impact laws are frictionless).
    pub fn takes_friction(&self) -> bool {
        self.name.starts_with("rapier-")
    }

    /// The names of the methods that take friction, each in backquotes, comma-separated, for
    /// error messages.
    fn list_friction() -> String {
        let names: Vec<String> = (KNOWN_METHODS.iter())
            .filter(|m| m.takes_friction())
            .map(|m| format!("`{}`", m.name))
            .collect();
        names.join(", ")
    }

    /// Why the method cannot run a scene with walls, if it cannot.
    fn check_walls(&self) -> Result<(), String> {
        if self.inertial_only {
            return Err(format!(
                "`{}` is the force-free, wall-free motion and cannot run a scene with walls; \
                 use `chaplygin`",
                self.name
            ));
        }
        if !self.handles_walls() {
            let handle = KNOWN_METHODS.iter().filter(|m| m.handles_walls()).count();
            return Err(format!(
                "`{}` does not handle walls yet (only {} {})",
                self.name,
                Self::list_walls(),
                if handle == 1 { "does" } else { "do" }
            ));
        }
        Ok(())
    }
}
