//! The mechanical system a scenario runs: the fork or the Chaplygin sleigh, with its bodies,
//! initial data and forces.

use std::fmt;

use crate::fork::{Forces, ForkState, Masses, PaperCoords, Walls};
use crate::sleigh::{SleighForces, SleighInitial, SleighParams, SleighState, total_energy};

/// Which system a scenario, a method or a sample is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SystemKind {
    /// The fork of Zeković (2008): two point masses on two knife edges ([`crate::fork`]).
    Fork,
    /// The Chaplygin sleigh: one rigid body on one knife edge ([`crate::sleigh`]).
    Sleigh,
}

impl SystemKind {
    /// Every system, in the order messages list them.
    pub const ALL: [SystemKind; 2] = [SystemKind::Fork, SystemKind::Sleigh];

    /// The name a scenario file's `system` key gives: `fork` or `sleigh`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fork => "fork",
            Self::Sleigh => "sleigh",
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

/// The system of a scenario, with its data.
#[derive(Clone, Debug, PartialEq)]
pub enum SystemScene {
    /// The fork.
    Fork(ForkScene),
    /// The Chaplygin sleigh.
    Sleigh(SleighScene),
}

impl SystemScene {
    /// Which system.
    pub fn kind(&self) -> SystemKind {
        match self {
            Self::Fork(_) => SystemKind::Fork,
            Self::Sleigh(_) => SystemKind::Sleigh,
        }
    }

    /// True when no force acts. The walls are not forces here: a fork with walls and no forces
    /// is inertial between impacts, but no closed form applies to it (see [`Self::walls`]).
    pub fn is_inertial(&self) -> bool {
        match self {
            Self::Fork(f) => f.forces.is_inertial(),
            Self::Sleigh(s) => s.forces.is_inertial(),
        }
    }

    /// The fork's walls, if it has any (a sleigh has none).
    pub fn walls(&self) -> Option<&Walls> {
        match self {
            Self::Fork(f) => f.walls.as_ref(),
            Self::Sleigh(_) => None,
        }
    }
}
