//! The sleigh's tables: `[sleigh]`, the sleigh's `[initial]` and `[forces]`.

use super::Checker;
use crate::scenario::schema::{RawScenario, RawSleighForces, RawSleighInitial};
use crate::scenario::{ScenarioError, SleighScene};
use crate::sleigh::{SleighForces, SleighInitial, SleighParams};

impl Checker<'_> {
    /// The sleigh of a sleigh file; the fork's `[bodies]`, `[[walls]]` and `[contacts]` are
    /// refused, and `[sleigh]` required.
    pub(super) fn sleigh_scene(
        &self,
        raw: &RawScenario<RawSleighInitial, RawSleighForces>,
    ) -> Result<SleighScene, ScenarioError> {
        self.no_bodies_tables(raw, crate::scenario::SystemKind::Sleigh)?;
        self.foreign_table(
            &raw.bodies,
            "bodies",
            "the fork's [bodies] in a sleigh scenario: the sleigh's body is its [sleigh] table \
             (mass, inertia, blade_point, blade)",
        )?;
        self.foreign_table(
            &raw.walls,
            "walls",
            "[[walls]] in a sleigh scenario: walls are the fork's (its masses' disks bounce off \
             them); the sleigh has none",
        )?;
        self.foreign_table(
            &raw.contacts,
            "contacts",
            "[contacts] in a sleigh scenario: it is the restitution and friction of the fork's \
             [[walls]]; the sleigh has none",
        )?;
        let Some(body) = &raw.sleigh else {
            let span = raw.system.as_ref().map(|s| s.span()).unwrap_or(0..0);
            return Err(self.error(
                span,
                "sleigh",
                "a sleigh scenario needs a [sleigh] table with mass, inertia, blade_point and \
                 blade",
            ));
        };
        let b = body.get_ref();
        let mass = self.positive(&b.mass, "sleigh.mass")?;
        let inertia = self.positive(&b.inertia, "sleigh.inertia")?;
        let blade_point = self.pair(&b.blade_point, "sleigh.blade_point")?;
        let blade = self.pair(&b.blade, "sleigh.blade")?;
        if blade.norm() == 0.0 {
            return Err(self.error(
                b.blade.span(),
                "sleigh.blade",
                format!(
                    "must be a non-zero direction (the blade's, in the body frame), got [{}, {}]",
                    blade.x, blade.y
                ),
            ));
        }
        let params = SleighParams::new(mass, inertia, blade_point, blade)
            .map_err(|e| self.error(body.span(), "sleigh", e.to_string()))?;

        let i = &raw.initial;
        let initial = SleighInitial {
            x: self.finite(&i.x, "initial.x")?,
            y: self.finite(&i.y, "initial.y")?,
            theta: self.finite(&i.theta, "initial.theta")?,
            speed: self.finite(&i.speed, "initial.speed")?,
            omega: self.finite(&i.omega, "initial.omega")?,
        };

        let mut forces = SleighForces::default();
        if let Some(g) = raw.forces.as_ref().and_then(|f| f.gravity.as_ref()) {
            forces.gravity = self.pair(g, "forces.gravity")?;
        }
        Ok(SleighScene {
            params,
            initial,
            forces,
        })
    }
}
