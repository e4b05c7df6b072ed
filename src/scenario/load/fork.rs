//! The fork's tables: `[bodies]`, the fork's `[initial]` and `[forces]` (the walls are
//! `walls.rs`'s).

use super::Checker;
use crate::fork::{Forces, Masses, PaperCoords, Spring};
use crate::scenario::ForkScene;
use crate::scenario::ScenarioError;
use crate::scenario::schema::{RawForces, RawInitial, RawScenario};

impl Checker<'_> {
    /// The fork of a fork file; a `[sleigh]` table is refused.
    pub(super) fn fork_scene(
        &self,
        raw: &RawScenario<RawInitial, RawForces>,
    ) -> Result<ForkScene, ScenarioError> {
        self.no_bodies_tables(raw, crate::scenario::SystemKind::Fork)?;
        self.foreign_table(
            &raw.sleigh,
            "sleigh",
            "a [sleigh] table in a fork scenario: set system = \"sleigh\" to run the sleigh, \
             or remove it",
        )?;
        let mut masses = Masses::default();
        if let Some(b) = &raw.bodies {
            let b = b.get_ref();
            if let Some(m) = &b.m1 {
                masses.m1 = self.positive(m, "bodies.m1")?;
            }
            if let Some(m) = &b.m2 {
                masses.m2 = self.positive(m, "bodies.m2")?;
            }
        }

        let i = &raw.initial;
        let xi = self.positive(&i.xi, "initial.xi")?;
        let phi_dot = self.finite(&i.phi_dot, "initial.phi_dot")?;
        let initial = PaperCoords {
            x1: self.finite(&i.x1, "initial.x1")?,
            y1: self.finite(&i.y1, "initial.y1")?,
            xi,
            phi: self.finite(&i.phi, "initial.phi")?,
            xi_dot: self.finite(&i.xi_dot, "initial.xi_dot")?,
            u: xi * phi_dot,
        };

        let mut forces = Forces::default();
        if let Some(f) = &raw.forces {
            if let Some(g) = &f.gravity {
                forces.gravity = self.pair(g, "forces.gravity")?;
            }
            if let Some(s) = &f.spring {
                forces.spring = Some(Spring {
                    stiffness: self.non_negative(&s.stiffness, "forces.spring.stiffness")?,
                    rest_length: self.non_negative(&s.rest_length, "forces.spring.rest_length")?,
                });
            }
        }
        let walls = self.fork_walls(raw, &initial)?;
        Ok(ForkScene {
            masses,
            initial,
            forces,
            walls,
        })
    }
}
