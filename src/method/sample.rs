use nalgebra::Vector2;

use crate::bodies::BodiesState;
use crate::fork::ForkState;
use crate::scenario::SystemKind;
use crate::sleigh::SleighState;

/// The state of a system at a sample.
#[derive(Clone, Debug, PartialEq)]
pub enum SystemState {
    /// Positions and velocities of the fork's two masses.
    Fork(ForkState),
    /// Pose and velocities of the sleigh's centre of mass.
    Sleigh(SleighState),
    /// Every body's pose and velocity, by body index.
    Bodies(BodiesState),
}

impl SystemState {
    /// Which system.
    pub fn kind(&self) -> SystemKind {
        match self {
            Self::Fork(_) => SystemKind::Fork,
            Self::Sleigh(_) => SystemKind::Sleigh,
            Self::Bodies(_) => SystemKind::Bodies,
        }
    }

    /// The fork's state, if this is one.
    pub fn fork(&self) -> Option<&ForkState> {
        match self {
            Self::Fork(s) => Some(s),
            _ => None,
        }
    }

    /// The sleigh's state, if this is one.
    pub fn sleigh(&self) -> Option<&SleighState> {
        match self {
            Self::Sleigh(s) => Some(s),
            _ => None,
        }
    }

    /// The bodies' state, if this is one.
    pub fn bodies(&self) -> Option<&BodiesState> {
        match self {
            Self::Bodies(s) => Some(s),
            _ => None,
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        match self {
            Self::Fork(s) => s.is_finite(),
            Self::Sleigh(s) => s.is_finite(),
            Self::Bodies(s) => s.is_finite(),
        }
    }
}

/// The constraint reactions a method applied over its last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reactions {
    /// R1 on M1 and R2 on M2, from their knife edges.
    Fork(Vector2<f64>, Vector2<f64>),
    /// The blade's force on the sleigh, at the blade point.
    Sleigh(Vector2<f64>),
}

impl Reactions {
    /// Which system.
    pub fn kind(&self) -> SystemKind {
        match self {
            Self::Fork(..) => SystemKind::Fork,
            Self::Sleigh(_) => SystemKind::Sleigh,
        }
    }

    /// The fork's (R1, R2), if these are the fork's.
    pub fn fork(&self) -> Option<(Vector2<f64>, Vector2<f64>)> {
        match *self {
            Self::Fork(r1, r2) => Some((r1, r2)),
            Self::Sleigh(_) => None,
        }
    }

    /// The sleigh's blade reaction, if this is the sleigh's.
    pub fn sleigh(&self) -> Option<Vector2<f64>> {
        match *self {
            Self::Sleigh(r) => Some(r),
            Self::Fork(..) => None,
        }
    }

    /// The components, in the order of the CSV's reaction columns.
    pub fn components(&self) -> Vec<f64> {
        match self {
            Self::Fork(r1, r2) => vec![r1.x, r1.y, r2.x, r2.y],
            Self::Sleigh(r) => vec![r.x, r.y],
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.components().iter().all(|v| v.is_finite())
    }
}

/// What a method reports at a sample time. Build it with [`Sample::fork`], [`Sample::sleigh`]
/// or [`Sample::bodies`], which keep the state and the reactions of one system.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Simulated time.
    pub t: f64,
    /// The system's state.
    pub state: SystemState,
    /// The constraint reactions the method applied over its last step, where it computes
    /// them.
    pub reactions: Option<Reactions>,
    /// The bodies' knife edges that skid at this sample (their limit reached, so that their
    /// slip is motion, not a violation), by knife-edge index; empty for the other systems.
    pub skidding: Vec<usize>,
}

impl Sample {
    /// A sample of the fork, with its reactions (R1, R2) where known.
    pub fn fork(t: f64, state: ForkState, reactions: Option<(Vector2<f64>, Vector2<f64>)>) -> Self {
        Self {
            t,
            state: SystemState::Fork(state),
            reactions: reactions.map(|(r1, r2)| Reactions::Fork(r1, r2)),
            skidding: Vec::new(),
        }
    }

    /// A sample of the sleigh, with the blade's reaction where known.
    pub fn sleigh(t: f64, state: SleighState, reaction: Option<Vector2<f64>>) -> Self {
        Self {
            t,
            state: SystemState::Sleigh(state),
            reactions: reaction.map(Reactions::Sleigh),
            skidding: Vec::new(),
        }
    }

    /// A sample of the bodies (no reactions are reported for them), every blade holding.
    pub fn bodies(t: f64, state: BodiesState) -> Self {
        Self {
            t,
            state: SystemState::Bodies(state),
            reactions: None,
            skidding: Vec::new(),
        }
    }

    /// This sample with the knife edges `skidding` (by index) skidding.
    #[must_use]
    pub fn with_skidding(mut self, skidding: Vec<usize>) -> Self {
        self.skidding = skidding;
        self
    }

    /// The bodies' state, if this is a sample of the bodies.
    pub fn bodies_state(&self) -> Option<&BodiesState> {
        self.state.bodies()
    }

    /// The fork's state, if this is a sample of the fork.
    pub fn fork_state(&self) -> Option<&ForkState> {
        self.state.fork()
    }

    /// The sleigh's state, if this is a sample of the sleigh.
    pub fn sleigh_state(&self) -> Option<&SleighState> {
        self.state.sleigh()
    }

    /// The fork's reactions (R1, R2), if reported.
    pub fn fork_reactions(&self) -> Option<(Vector2<f64>, Vector2<f64>)> {
        self.reactions.and_then(|r| r.fork())
    }

    /// The sleigh's blade reaction, if reported.
    pub fn sleigh_reaction(&self) -> Option<Vector2<f64>> {
        self.reactions.and_then(|r| r.sleigh())
    }

    /// True when the state and the reactions (if any) are of the same system.
    pub fn is_consistent(&self) -> bool {
        self.reactions.is_none_or(|r| r.kind() == self.state.kind())
    }
}
