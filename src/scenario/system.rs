//! The mechanical system a scenario runs: the fork, the Chaplygin sleigh or planar bodies, with
//! their bodies, initial data and forces.

use std::fmt;

use crate::bodies::{BodiesScene, BodiesState, VelocityMove, total_energy as bodies_energy};
use crate::fork::{Forces, ForkState, Masses, PaperCoords, Walls};
use crate::sleigh::{SleighForces, SleighInitial, SleighParams, SleighState, total_energy};

/// Which system a scenario, a method or a sample is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SystemKind {
    /// The fork of Zeković (2008): two point masses on two knife edges ([`crate::fork`]).
    Fork,
    /// The Chaplygin sleigh: one rigid body on one knife edge ([`crate::sleigh`]).
    Sleigh,
    /// Planar rigid bodies with knife edges, revolutes, springs and walls ([`crate::bodies`]).
    Bodies,
}

impl SystemKind {
    /// Every system, in the order messages list them.
    pub const ALL: [SystemKind; 3] = [SystemKind::Fork, SystemKind::Sleigh, SystemKind::Bodies];

    /// The name a scenario file's `system` key gives: `fork`, `sleigh` or `bodies`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fork => "fork",
            Self::Sleigh => "sleigh",
            Self::Bodies => "bodies",
        }
    }

    /// The system of that name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl fmt::Display for SystemKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The fork of a scenario: `[bodies]`, the fork's `[initial]` and `[forces]`, and its walls.
#[derive(Clone, Debug, PartialEq)]
pub struct ForkScene {
    /// Masses of M1 and M2.
    pub masses: Masses,
    /// Initial state in the paper's coordinates.
    pub initial: PaperCoords,
    /// Applied forces.
    pub forces: Forces,
    /// The walls, with the disks' radii and the restitution; None for a scene without walls
    /// (the masses are points, and nothing collides).
    pub walls: Option<Walls>,
}

impl ForkScene {
    /// The initial Cartesian state.
    pub fn initial_state(&self) -> ForkState {
        self.initial.to_state()
    }

    /// The total energy of a state (kinetic and the forces' potential).
    pub fn energy(&self, s: &ForkState) -> f64 {
        self.forces.energy(&self.masses, s)
    }
}

/// The sleigh of a scenario: `[sleigh]`, the sleigh's `[initial]` and `[forces]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleighScene {
    /// The body and its blade (the blade's direction normalised).
    pub params: SleighParams,
    /// Initial data as the file gives it.
    pub initial: SleighInitial,
    /// Applied force (gravity).
    pub forces: SleighForces,
}

impl SleighScene {
    /// The initial state of the centre of mass (on the constraint by construction).
    pub fn initial_state(&self) -> SleighState {
        self.initial.to_state(&self.params)
    }

    /// The total energy of a state (kinetic and gravity's potential).
    pub fn energy(&self, s: &SleighState) -> f64 {
        total_energy(&self.params, &self.forces, s)
    }
}

/// The bodies of a scenario: the checked scene and its start, whose velocities are the file's
/// projected onto every velocity constraint ([`crate::bodies::project_velocities`]).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarScene {
    /// The bodies, knife edges, revolutes, springs, gravity and walls.
    pub scene: BodiesScene,
    /// The state at t = 0, on J v = 0.
    pub start: BodiesState,
    /// How far the projection moved each body's velocity, by body index.
    pub moved: Vec<VelocityMove>,
}

impl PlanarScene {
    /// The smallest move [`PlanarScene::moves`] reports.
    pub const REPORTED_MOVE: f64 = 1e-12;

    /// The start, on the constraints.
    pub fn initial_state(&self) -> BodiesState {
        self.start.clone()
    }

    /// The total energy of a state (kinetic, gravity's and the springs').
    pub fn energy(&self, s: &BodiesState) -> f64 {
        bodies_energy(&self.scene, s)
    }

    /// One line per body whose velocity the projection moved by more than
    /// [`PlanarScene::REPORTED_MOVE`]: what the run says before it starts.
    pub fn moves(&self) -> Vec<String> {
        let bodies = self.scene.bodies().iter().zip(&self.moved);
        bodies
            .filter(|(_, m)| m.linear.max(m.angular) > Self::REPORTED_MOVE)
            .map(|(b, m)| {
                format!(
                    "body `{}`: its initial velocity was projected onto the constraints, moving \
                     v by {:.3e} and ω by {:.3e}",
                    b.name, m.linear, m.angular
                )
            })
            .collect()
    }
}

/// The system of a scenario, with its data.
#[derive(Clone, Debug, PartialEq)]
pub enum SystemScene {
    /// The fork.
    Fork(ForkScene),
    /// The Chaplygin sleigh.
    Sleigh(SleighScene),
    /// Planar bodies.
    Bodies(PlanarScene),
}

impl SystemScene {
    /// Which system.
    pub fn kind(&self) -> SystemKind {
        match self {
            Self::Fork(_) => SystemKind::Fork,
            Self::Sleigh(_) => SystemKind::Sleigh,
            Self::Bodies(_) => SystemKind::Bodies,
        }
    }

    /// True when no force acts. The walls are not forces here: a fork with walls and no forces
    /// is inertial between impacts, but no closed form applies to it (see [`Self::walls`]).
    pub fn is_inertial(&self) -> bool {
        match self {
            Self::Fork(f) => f.forces.is_inertial(),
            Self::Sleigh(s) => s.forces.is_inertial(),
            Self::Bodies(b) => {
                b.scene.gravity() == nalgebra::Vector2::zeros()
                    && b.scene.springs().is_empty()
                    && b.scene.drives().is_empty()
            }
        }
    }

    /// The fork's walls, if it has any (a sleigh has none; the bodies' are their own, see
    /// [`SystemScene::has_walls`]).
    pub fn walls(&self) -> Option<&Walls> {
        match self {
            Self::Fork(f) => f.walls.as_ref(),
            Self::Sleigh(_) | Self::Bodies(_) => None,
        }
    }

    /// True when some knife edge has a lateral force limit (the bodies' `max_lateral_force`).
    pub fn has_lateral_limits(&self) -> bool {
        match self {
            Self::Bodies(b) => b.scene.has_lateral_limits(),
            _ => false,
        }
    }

    /// Coulomb's coefficient of friction of the scene's contacts (`[contacts] friction`): the
    /// fork's walls' or the bodies'; 0 for the sleigh, which has none.
    pub fn friction(&self) -> f64 {
        match self {
            Self::Fork(f) => f.walls.as_ref().map_or(0.0, |w| w.friction),
            Self::Sleigh(_) => 0.0,
            Self::Bodies(b) => b.scene.friction(),
        }
    }

    /// True when a body's collider is a box (`half_extents`), which the reference solvers do
    /// not model.
    pub fn has_boxes(&self) -> bool {
        match self {
            Self::Bodies(b) => b.scene.bodies().iter().any(|b| b.half_extents.is_some()),
            _ => false,
        }
    }

    /// True when the time drives the scene: the bodies' `[[drive]]` or a revolute's `steer`.
    pub fn is_timed(&self) -> bool {
        match self {
            Self::Bodies(b) => b.scene.is_timed(),
            _ => false,
        }
    }

    /// True when something can collide: the fork's walls, or the bodies' disks with walls or
    /// with each other.
    pub fn has_walls(&self) -> bool {
        match self {
            Self::Bodies(b) => !crate::bodies::contacts(&b.scene).is_empty(),
            _ => self.walls().is_some(),
        }
    }
}
