//! Scenario files: loaded, validated, and turned into the one [`Scenario`] every method starts
//! from. Nothing runs until a file has passed every check here.
//!
//! # The schema
//!
//! The files are TOML (`comparisons/*.toml`, one scene each). Unknown keys, wrong types and
//! impossible values are refused with the file, line, column and field, and so are the keys of
//! the other systems. Every number must be finite and at most 1e50 in magnitude, so that the
//! energies stay finite. Each example below is a complete file, loaded by [`Scenario::parse`] as a
//! doc test, so it cannot go stale.
//!
//! ## A fork
//!
//! Every key a fork file may have; `system`, `name`, `description`, `methods`, `reference`,
//! `[bodies]`, `[forces]`, `[[walls]]`, `[contacts]`, `[tolerances]` and `[rapier]` are optional.
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! # let text = r##"
//! system = "fork"            # the default
//! name = "paper-walled"      # defaults to the file's stem
//! description = "the paper's data over a floor, in gravity, with a spring"
//! duration = 5.0             # simulated seconds, a whole multiple of sample_every
//! dt = 0.001                 # step of the fixed-step methods
//! sample_every = 0.01        # sampling of output and metrics, a whole multiple of dt
//! methods = ["chaplygin", "rapier-geometric-f64"]  # default: every method that runs the file
//! reference = "chaplygin"    # default: closed-form without forces or walls, else chaplygin
//!
//! [bodies]                   # each mass defaults to 1.0
//! m1 = 1.0
//! m2 = 1.0
//! r1 = 0.1                   # radius of M1's disk: required (> 0) with [[walls]], unused without
//! r2 = 0.1                   # radius of M2's disk
//!
//! [initial]                  # all required
//! xi = 1.0
//! xi_dot = 1.0
//! phi = 0.0
//! phi_dot = 1.0
//! x1 = -0.5
//! y1 = -0.5
//!
//! [forces]
//! gravity = [0.0, -1.0]
//! spring = { stiffness = 4.0, rest_length = 1.0 }
//!
//! [[walls]]                  # any number: a half-plane through point
//! point = [0.0, -1.2]
//! normal = [0.0, 1.0]        # into the free side; normalised on load; no disk may start inside
//!
//! [contacts]
//! restitution = 1.0          # Newton's coefficient e in [0, 1]; default 1.0
//! friction = 0.0             # Coulomb's μ ≥ 0 at the walls; default 0.0 (see below)
//!
//! [tolerances.rapier-geometric-f64]  # one table per method; each key optional
//! max_position_error = 1e-3
//! position_error_until = 4.0  # optional: max_position_error over t <= 4 s only, in (0, duration]
//! max_constraint_violation = 1e-12
//! max_energy_drift = 1e-3
//!
//! [rapier]                   # rapier's IntegrationParameters, with rapier's defaults
//! substeps = 4               # num_solver_iterations (solver substeps per step)
//! pgs_iterations = 1         # num_internal_pgs_iterations
//! warmstart = 1.0            # warmstart_coefficient, in [0, 1]
//! max_linear_velocity = 400.0  # normalized_max_linear_velocity; no speed cap unless set
//! length_unit = 1.0
//! # "##;
//! # use nhfork::scenario::{Scenario, SystemKind};
//! # let scenario = Scenario::parse(text, "paper-walled.toml").unwrap();
//! # assert_eq!(scenario.kind(), SystemKind::Fork);
//! # let walls = scenario.fork().walls.as_ref().unwrap();
//! # assert_eq!((walls.walls.len(), walls.radii, walls.restitution), (1, [0.1, 0.1], 1.0));
//! # assert_eq!(walls.friction, 0.0);
//! # assert_eq!(scenario.reference, "chaplygin");
//! # let horizon = scenario.tolerances_for("rapier-geometric-f64").position_error_until;
//! # assert_eq!(horizon, Some(4.0));
//! # }
//! ```
//!
//! With `[[walls]]`, `chaplygin` is exact: DOP853 from impact to impact, each impact located
//! to 1e-13 s and resolved by the impact law of ideal constraints ([`crate::fork::impact`]);
//! simultaneous impacts and resting contact stop with a report. Each mass gets a ball collider
//! and each wall a fixed body with a half-space collider. `rapier-motor-*` leave the contacts
//! to rapier's own solve beside the motors; the other rapier methods solve them with the knife
//! edges (the plugin's `step_with_contacts` and `project_with_contacts`). A walls file's
//! default `methods` are `chaplygin` and the rapier methods: `chaplygin-rk4`,
//! `mclachlan-perlmutter` and `vakonomic` are refused there, and `closed-form` is the
//! wall-free motion. Without `[[walls]]` the radii and `[contacts]` are checked and have no
//! effect, and no body has a collider.
//!
//! `friction` gives every collider Coulomb's coefficient μ (finite, ≥ 0; rapier combines two
//! equal ones to the same). The rapier methods take it: `rapier-motor-*` in rapier's own
//! contact solve, the others in the plugin's impact law with friction (Poisson's restitution,
//! each phase a Coulomb problem; contacts held at rest stick and slide by Coulomb). The reference
//! solvers' impact laws are frictionless, so a file with `friction` > 0 that lists one of
//! them in `methods` or as `reference` is refused; it must name a rapier method as
//! `reference`, and its default `methods` are the rapier methods alone.
//!
//! ## A sleigh
//!
//! `system = "sleigh"`, with the same timing, `methods`, `reference`, `[tolerances]` and
//! `[rapier]` as a fork file and its own `[sleigh]`, `[initial]` and `[forces]`; the fork's
//! `[bodies]`, `xi`, …, `spring`, `[[walls]]` and `[contacts]` are refused in it.
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! # let text = r##"
//! system = "sleigh"
//! description = "a sleigh on an inclined plane"
//! duration = 8.0
//! dt = 0.001
//! sample_every = 0.01
//! methods = ["chaplygin", "mclachlan-perlmutter", "rapier-geometric-f64"]
//!
//! [sleigh]                   # all required
//! mass = 1.0
//! inertia = 0.2              # about the centre of mass
//! blade_point = [-0.5, 0.0]  # where the blade touches, body frame, from the centre of mass
//! blade = [1.0, 0.0]         # the blade's direction, body frame (normalised on load)
//!
//! [initial]                  # all required
//! x = 0.0                    # the centre of mass
//! y = 0.0
//! theta = 0.0
//! speed = 1.0                # of the blade point, along the blade
//! omega = 0.5
//!
//! [forces]
//! gravity = [0.0, -1.0]      # the sleigh on an inclined plane
//!
//! [tolerances.mclachlan-perlmutter]
//! max_position_error = 3e-6
//! # "##;
//! # use nhfork::scenario::{Scenario, SystemKind};
//! # let scenario = Scenario::parse(text, "incline.toml").unwrap();
//! # assert_eq!(scenario.kind(), SystemKind::Sleigh);
//! # assert_eq!((scenario.name.as_str(), scenario.methods.len()), ("incline", 3));
//! # assert_eq!(scenario.sleigh().params.inertia, 0.2);
//! # }
//! ```
//!
//! ## Bodies
//!
//! `system = "bodies"`: planar rigid bodies ([`crate::bodies`]), with the same timing,
//! `methods`, `reference`, `[tolerances]` and `[rapier]` as a fork file. Each body is a
//! `[[body]]` and gives its own start, so there is no `[initial]`; the fork's `[bodies]` and
//! spring and the sleigh's `[sleigh]` are refused, and so are the bodies' tables in a fork or
//! sleigh file. Knife edges, revolutes and springs name their bodies; `[forces]` holds gravity
//! alone. `[[body]]` needs at least one entry; the other tables are optional.
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! # let text = r##"
//! system = "bodies"
//! name = "cart-and-arm"      # defaults to the file's stem
//! description = "a cart on a knife edge, an arm on a revolute and a spring to a post"
//! duration = 2.0
//! dt = 0.001
//! sample_every = 0.01
//! methods = ["chaplygin", "rapier-geometric-f64"]  # default: every method that runs the file
//! reference = "chaplygin"    # the default
//!
//! [[body]]
//! name = "post"              # unique; the other tables name the bodies by it
//! mass = 1.0                 # > 0
//! inertia = 1.0              # > 0, about the centre of mass
//! position = [0.0, 0.0]      # of the centre of mass at t = 0
//! angle = 0.0                # of the body frame (rad)
//! velocity = [0.0, 0.0]      # of the centre of mass
//! omega = 0.0
//! radius = 0.1               # optional: a disk about the centre of mass, which collides
//! ## half_extents = [0.2, 0.1] # optional instead: a box about it, its sides along the body's
//! ##                           # axes (rapier methods only: the reference solvers model disks)
//! fixed = true               # optional, default false: the body keeps its pose
//!
//! [[body]]
//! name = "cart"
//! mass = 2.0
//! inertia = 0.5
//! position = [1.0, 0.5]
//! angle = 0.0
//! velocity = [1.0, 0.0]
//! omega = 0.0
//! radius = 0.2
//!
//! [[body]]
//! name = "arm"
//! mass = 1.0
//! inertia = 0.1
//! position = [1.5, 0.5]
//! angle = 0.0
//! velocity = [1.0, 0.3]      # off the revolute: the start is projected (see below)
//! omega = 0.0
//!
//! [[knife_edge]]             # on a body that is not fixed
//! body = "cart"
//! point = [0.0, 0.0]         # where the blade touches, body frame, from the centre of mass
//! blade = [2.0, 0.0]         # the blade's direction, body frame (normalised on load)
//!
//! [[revolute]]
//! bodies = ["cart", "arm"]
//! anchors = [[0.25, 0.0], [-0.25, 0.0]]  # each in its body's frame; at most 1e-9 apart at t = 0
//!
//! [[spring]]
//! bodies = ["post", "arm"]
//! anchors = [[0.0, 0.0], [0.0, 0.0]]    # each in its body's frame
//! stiffness = 1.0            # > 0
//! rest_length = 1.0          # >= 0
//!
//! [forces]
//! gravity = [0.0, -1.0]
//!
//! [[walls]]                  # as the fork's; no collider may start inside or touching one
//! point = [0.0, -1.0]
//! normal = [0.0, 1.0]
//!
//! [contacts]
//! restitution = 0.5          # for the walls and between colliders; default 1.0
//! friction = 0.0             # Coulomb's μ ≥ 0, likewise; default 0.0 (see the fork's)
//!
//! [tolerances.rapier-geometric-f64]
//! max_position_error = 1e-3
//!
//! [rapier]
//! substeps = 4
//! # "##;
//! # use nhfork::scenario::{Scenario, SystemKind};
//! # let scenario = Scenario::parse(text, "cart-and-arm.toml").unwrap();
//! # assert_eq!(scenario.kind(), SystemKind::Bodies);
//! # assert_eq!((scenario.methods.len(), scenario.reference), (2, "chaplygin"));
//! # let bodies = scenario.bodies();
//! # let scene = &bodies.scene;
//! # assert_eq!((scene.bodies().len(), scene.dynamic_bodies()), (3, &[1, 2][..]));
//! # assert_eq!(scene.knife_edges()[0].blade.as_slice(), [1.0, 0.0]);
//! # assert_eq!((scene.walls().len(), scene.restitution(), scene.friction()), (1, 0.5, 0.0));
//! # // The arm's velocity (and so the cart's) was projected onto J v = 0, and reported.
//! # let j = nhfork::bodies::jacobian(scene, &bodies.start);
//! # assert!((j * bodies.start.velocities(scene)).amax() < 1e-15);
//! # let moves = bodies.moves();
//! # assert!(moves.iter().any(|l| l.starts_with("body `arm`")), "{moves:?}");
//! # assert!(!moves.iter().any(|l| l.starts_with("body `post`")), "{moves:?}");
//! # }
//! ```
//!
//! `chaplygin` (the reference), `mclachlan-perlmutter` and the rapier methods `rapier-motor-*`,
//! `rapier-projection-*` and `rapier-geometric-*` run the bodies; `closed-form`,
//! `chaplygin-rk4`, `vakonomic` and `rapier-chetayev-*` are refused. A fixed body keeps its
//! pose and never moves (no knife edge may sit on it, and the CSV has no rows for it); its
//! disk is an obstacle. The file's velocities need not satisfy the knife edges and revolutes:
//! they are projected onto them in the kinetic metric, the change Δv of least kinetic energy
//! ½ Δvᵀ M Δv (Gauss; [`crate::bodies::project_velocities`]), and the run says how far each
//! body's velocity moved wherever that is more than 1e-12 ([`PlanarScene::moves`]). With contacts (a moving disk and
//! a wall, or two disks), `mclachlan-perlmutter` is refused; the plugin's methods solve every
//! contact, the disks of two moving bodies too. A box (`half_extents`) is the rapier methods'
//! alone: the reference solvers' contacts are disks', so a file with a box must list rapier
//! methods and name one as `reference` (`comparisons/robot.toml`).
//!
//! ### Blades that skid
//!
//! A `[[knife_edge]]` may give `max_lateral_force = F`, the largest force (N) the blade holds
//! across itself, a skate's or a tyre's grip (positive and finite; without the key the blade
//! holds whatever the force). Within it the blade holds; beyond it the blade point slides
//! across the blade, the force F opposing the slip ([`crate::bodies#blades-that-skid`]). A
//! limited blade's slip at t = 0 is not projected away: no finite force stops it at once, so
//! the blade starts skidding. Only `chaplygin`, `rapier-geometric-*` and
//! `rapier-projection-*` skid; the other methods are refused on such a scene (the default
//! `methods` leave them out). The table's `constraint` counts the blades that hold, and a note gives the largest slip of those that
//! skid; the energy drift is taken from the reference's energy at the same time, since
//! friction takes energy.
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! # let text = r##"
//! system = "bodies"
//! description = "a skate launched across its blade: it slides, slows at F/m, then holds"
//! duration = 4.0
//! dt = 0.01
//! sample_every = 0.1
//!
//! [[body]]
//! name = "skate"
//! mass = 2.0
//! inertia = 0.3
//! position = [0.0, 0.0]
//! angle = 0.0
//! velocity = [1.0, 0.81]     # across its blade: kept, not projected
//! omega = 0.0
//!
//! [[knife_edge]]
//! body = "skate"
//! point = [0.0, 0.0]
//! blade = [1.0, 0.0]
//! max_lateral_force = 0.5    # optional, > 0: it stops sliding at t = m v / F = 3.24 s
//! # "##;
//! # use nhfork::scenario::Scenario;
//! # let scenario = Scenario::parse(text, "skate.toml").unwrap();
//! # assert_eq!(scenario.bodies().scene.knife_edges()[0].max_lateral_force, Some(0.5));
//! # assert_eq!(scenario.bodies().start.bodies[0].velocity.y, 0.81);
//! # let skid = ["chaplygin", "rapier-projection-f64", "rapier-projection-f32"];
//! # assert_eq!(scenario.methods, [&skid[..], &["rapier-geometric-f64", "rapier-geometric-f32"]].concat());
//! # }
//! ```
//!
//! ### Drives and steering
//!
//! A `[[drive]]` pushes a body: `body` names it, `point` is where the force acts (body frame,
//! from the centre of mass, as the other tables' points are; default `[0, 0]`), and
//! `schedule` is a list of rows `[t, fx, fy, torque]`: the force in the body frame (it turns
//! with the body) and a torque, linear in t between rows and held after the last. A
//! `[[revolute]]` may give `steer = [[t, angle], ...]`: its relative angle θ₁ − θ₀ (the second
//! body's angle minus the first's, radians) is then held at δ(t), a smooth step between rows
//! (δ = δ₀ + (δ₁ − δ₀)(3s² − 2s³), s the fraction of the interval: zero rate at each row, so
//! δ̇ never jumps), held after the last. The bodies' angles at t = 0 must satisfy the first row
//! (to 1e-9 rad). In either schedule the times start at 0 and increase; every entry is finite.
//! Only `chaplygin` and `rapier-geometric-*` take them; the other methods are refused. The
//! drives and the steering do work, so the energy drift is taken from the reference's energy
//! at the same time, relative to the larger of the start's and the reference's energy.
//!
//! ```
//! # #[cfg(feature = "reference")] {
//! # let text = r##"
//! system = "bodies"
//! description = "a car: a chassis on a rear blade, a steered front wheel on its own blade"
//! duration = 2.0
//! dt = 0.01
//! sample_every = 0.1
//!
//! [[body]]
//! name = "chassis"
//! mass = 2.0
//! inertia = 0.5
//! position = [0.0, 0.0]
//! angle = 0.0
//! velocity = [1.0, 0.0]
//! omega = 0.0
//!
//! [[body]]
//! name = "wheel"
//! mass = 0.1
//! inertia = 0.01
//! position = [0.5, 0.0]
//! angle = 0.0                # the chassis's plus the steering's first angle
//! velocity = [1.0, 0.0]
//! omega = 0.0
//!
//! [[knife_edge]]
//! body = "chassis"
//! point = [-0.5, 0.0]
//! blade = [1.0, 0.0]
//!
//! [[knife_edge]]
//! body = "wheel"
//! point = [0.0, 0.0]
//! blade = [1.0, 0.0]
//!
//! [[revolute]]
//! bodies = ["chassis", "wheel"]
//! anchors = [[0.5, 0.0], [0.0, 0.0]]
//! steer = [[0.0, 0.0], [1.0, 0.3]]     # [t, wheel angle − chassis angle]
//!
//! [[drive]]
//! body = "chassis"
//! point = [0.0, 0.0]         # optional, default [0, 0]
//! schedule = [[0.0, 0.0, 0.0, 0.0], [1.0, 2.0, 0.0, 0.0]]  # [t, fx, fy, torque]
//! # "##;
//! # use nhfork::scenario::Scenario;
//! # let scenario = Scenario::parse(text, "car.toml").unwrap();
//! # let scene = &scenario.bodies().scene;
//! # assert_eq!((scene.drives().len(), scene.steerings().len()), (1, 1));
//! # assert_eq!(scene.steerings()[0].at(0.5).angle, 0.15);
//! # assert_eq!(scenario.methods, ["chaplygin", "rapier-geometric-f64", "rapier-geometric-f32"]);
//! # }
//! ```
//!
//! # Tolerances
//!
//! Every tolerance in `comparisons/` is a measured figure times 3, rounded up, and never below
//! the round-off of the quantity's own scale: 1e-14 for O(1) values, 1e-22 for the constraint
//! violations of `near-rest.toml`, whose speeds are 1e-8. Each file keeps the measured value in
//! a comment. A tolerance must also bind: below the scene's extent of motion for a position
//! error, below its top speed for a constraint violation, below 1 for an energy drift
//! (`tests/scenario/comparisons.rs` checks every file). Where 3 × the measured figure would not
//! bind, the file checks nothing there and says why.
//!
//! In a chaotic scene (disks scattering disks, `pileup.toml`) every method's trajectories part
//! from the reference's, and the position error soon reaches the scene's size whatever the
//! method. There `position_error_until` bounds the check in time: `max_position_error` is
//! checked over the samples with t ≤ the horizon, set before the method parts from the
//! reference, and the table shows that figure, marked `(t≤…s)`. It needs `max_position_error`
//! beside it, and must lie in (0, duration].
//!
//! The masses are taken to meet when ξ ≤ 1e-6 ξ0. The energy drift is relative to |E0|,
//! absolute where E0 = 0.

// With `f64` alone the module holds the `[rapier]` settings only, which the engine builds its
// worlds from; the rest needs `reference`.
#[cfg(feature = "reference")]
mod error;
#[cfg(feature = "reference")]
mod known;
#[cfg(feature = "reference")]
mod load;
mod rapier;
#[cfg(feature = "reference")]
mod schema;
#[cfg(feature = "reference")]
mod system;

#[cfg(feature = "reference")]
use std::collections::BTreeMap;

pub use rapier::RapierSettings;
#[cfg(feature = "reference")]
pub use {
    error::ScenarioError,
    known::{KNOWN_METHODS, KnownMethod},
    system::{ForkScene, PlanarScene, SleighScene, SystemKind, SystemScene},
};

/// The default scenario, compiled into the binary.
#[cfg(feature = "reference")]
pub const EMBEDDED_PAPER: &str = include_str!("../../comparisons/paper.toml");

/// Where the embedded scenario says it comes from in messages.
#[cfg(feature = "reference")]
pub const EMBEDDED_ORIGIN: &str = "<embedded paper.toml>";

/// Per-method limits from `[tolerances.<method>]`; an absent key is not checked.
#[cfg(feature = "reference")]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tolerances {
    /// Max over samples of the position error ([`crate::run::SampleMetrics::position_error`]).
    pub max_position_error: Option<f64>,
    /// The horizon (s) of `max_position_error`: only the samples with t ≤ it are checked.
    /// None checks the whole run.
    pub position_error_until: Option<f64>,
    /// Max over samples of the constraint violation
    /// ([`crate::run::SampleMetrics::constraint_violation`]).
    pub max_constraint_violation: Option<f64>,
    /// Max over samples of |E − E0| / |E0|.
    pub max_energy_drift: Option<f64>,
}

/// A validated scenario.
#[cfg(feature = "reference")]
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Name (the file's stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The file it came from, for messages.
    pub origin: String,
    /// Simulated seconds.
    pub duration: f64,
    /// Step of the fixed-step methods.
    pub dt: f64,
    /// Sampling interval, a whole multiple of `dt`.
    pub sample_every: f64,
    /// The names of the methods to run, in the file's order, each a [`KnownMethod`] that runs
    /// the system (the registry, `crate::methods`, builds them).
    pub methods: Vec<&'static str>,
    /// The name of the method every other is compared with.
    pub reference: &'static str,
    /// The system (`system = "fork"`, `"sleigh"` or `"bodies"`) with its bodies, initial data
    /// and forces.
    pub system: SystemScene,
    /// Tolerances by method name.
    pub tolerances: BTreeMap<String, Tolerances>,
    /// Engine settings for the rapier methods.
    pub rapier: RapierSettings,
}

#[cfg(feature = "reference")]
impl Scenario {
    /// Loads and validates a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        load::from_file(path)
    }

    /// Validates scenario text; `origin` names it in messages, and its stem is the default name.
    pub fn parse(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        load::parse(text, origin)
    }

    /// The embedded paper scenario.
    pub fn embedded_default() -> Self {
        Self::parse(EMBEDDED_PAPER, EMBEDDED_ORIGIN).expect("the embedded paper.toml is valid")
    }

    /// Number of sampling intervals; samples are at k · sample_every for k = 0..=count.
    pub fn sample_intervals(&self) -> usize {
        (self.duration / self.sample_every).round() as usize
    }

    /// Time of sample k.
    pub fn sample_time(&self, k: usize) -> f64 {
        k as f64 * self.sample_every
    }

    /// Fixed steps per sampling interval.
    pub fn steps_per_sample(&self) -> usize {
        (self.sample_every / self.dt).round() as usize
    }

    /// Which system the scenario runs.
    pub fn kind(&self) -> SystemKind {
        self.system.kind()
    }

    /// True when no force acts, so that a closed form applies.
    pub fn is_inertial(&self) -> bool {
        self.system.is_inertial()
    }

    /// The fork of a fork scenario.
    ///
    /// # Panics
    ///
    /// On a sleigh or bodies scenario: a fork method built on one is a bug of its caller, since the
    /// registry and the loader only pair methods with the systems they apply to.
    pub fn fork(&self) -> &ForkScene {
        match &self.system {
            SystemScene::Fork(f) => f,
            other => panic!("{} is a {} scenario, not a fork", self.name, other.kind()),
        }
    }

    /// The fork of a fork scenario, to change.
    ///
    /// # Panics
    ///
    /// On a sleigh or bodies scenario, as [`Scenario::fork`].
    pub fn fork_mut(&mut self) -> &mut ForkScene {
        match &mut self.system {
            SystemScene::Fork(f) => f,
            other => panic!("{} is a {} scenario, not a fork", self.name, other.kind()),
        }
    }

    /// The sleigh of a sleigh scenario.
    ///
    /// # Panics
    ///
    /// On a fork or bodies scenario, as [`Scenario::fork`] on a sleigh.
    pub fn sleigh(&self) -> &SleighScene {
        match &self.system {
            SystemScene::Sleigh(s) => s,
            other => panic!("{} is a {} scenario, not a sleigh", self.name, other.kind()),
        }
    }

    /// The bodies of a bodies scenario.
    ///
    /// # Panics
    ///
    /// On a fork or sleigh scenario, as [`Scenario::fork`] on a sleigh.
    pub fn bodies(&self) -> &PlanarScene {
        match &self.system {
            SystemScene::Bodies(b) => b,
            other => panic!("{} is a {} scenario, not bodies", self.name, other.kind()),
        }
    }

    /// The same scenario running other methods, by name.
    pub fn with_methods(&self, methods: Vec<&'static str>) -> Self {
        Self {
            methods,
            ..self.clone()
        }
    }

    /// The same scenario with another step and sampling interval (for sweeps and stability
    /// maps); refused unless `sample_every` is a whole multiple of `dt` and the duration of
    /// `sample_every`, as a scenario file must be.
    pub fn with_timing(&self, dt: f64, sample_every: f64) -> Result<Self, String> {
        if !(dt > 0.0 && dt.is_finite() && sample_every.is_finite()) {
            return Err(format!("dt = {dt} must be positive and finite"));
        }
        if load::whole_multiple(sample_every, dt).is_none() {
            return Err(format!(
                "sample_every = {sample_every} is not a whole multiple of dt = {dt}"
            ));
        }
        if load::whole_multiple(self.duration, sample_every).is_none() {
            return Err(format!(
                "duration {} is not a whole multiple of sample_every = {sample_every}",
                self.duration
            ));
        }
        Ok(Self {
            dt,
            sample_every,
            ..self.clone()
        })
    }

    /// Tolerances for a method (all unchecked if the file gives none).
    pub fn tolerances_for(&self, method: &str) -> Tolerances {
        self.tolerances.get(method).copied().unwrap_or_default()
    }
}
