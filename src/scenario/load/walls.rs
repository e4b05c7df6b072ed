//! The fork's walls: `[[walls]]`, the disks' radii `r1`, `r2` of `[bodies]`, and `[contacts]`
//! (its restitution and friction, which the bodies' scenes read too).

use std::ops::Range;

use nalgebra::Vector2;

use super::Checker;
use crate::fork::{PaperCoords, Wall, Walls};
use crate::scenario::ScenarioError;
use crate::scenario::schema::{At, RawContacts, RawForces, RawInitial, RawScenario, RawWall};

/// Newton's coefficient of restitution when `[contacts]` does not give one: elastic walls.
pub(super) const DEFAULT_RESTITUTION: f64 = 1.0;

/// Coulomb's coefficient of friction when `[contacts]` does not give one: frictionless.
pub(super) const DEFAULT_FRICTION: f64 = 0.0;

impl Checker<'_> {
    /// The walls of a fork file, None when it has none. The radii and `[contacts]` are checked
    /// in every fork file, but without a wall they describe nothing that happens: they are kept
    /// out of the scene, whose masses stay points.
    pub(super) fn fork_walls(
        &self,
        raw: &RawScenario<RawInitial, RawForces>,
        initial: &PaperCoords,
    ) -> Result<Option<Walls>, ScenarioError> {
        let bodies = raw.bodies.as_ref().map(|b| b.get_ref());
        let r1 = bodies.and_then(|b| b.r1.as_ref());
        let r2 = bodies.and_then(|b| b.r2.as_ref());
        let r1 = r1.map(|r| self.positive(r, "bodies.r1")).transpose()?;
        let r2 = r2.map(|r| self.positive(r, "bodies.r2")).transpose()?;
        let restitution = self.restitution(raw.contacts.as_ref())?;
        let friction = self.friction(raw.contacts.as_ref())?;
        let Some(list) = raw.walls.as_ref().filter(|l| !l.get_ref().is_empty()) else {
            return Ok(None);
        };
        // Where a missing radius belongs: the [bodies] table, or the first [[walls]] without one.
        let place = raw
            .bodies
            .as_ref()
            .map_or(list.get_ref()[0].span(), |b| b.span());
        let radii = [
            self.required_radius(r1, "bodies.r1", "M1", place.clone())?,
            self.required_radius(r2, "bodies.r2", "M2", place)?,
        ];
        let walls = list
            .get_ref()
            .iter()
            .enumerate()
            .map(|(k, w)| self.wall(w.get_ref(), k))
            .collect::<Result<Vec<_>, _>>()?;
        let walls = Walls {
            radii,
            walls,
            restitution,
            friction,
        };
        self.disks_clear_of_walls(&walls, list.get_ref(), initial)?;
        Ok(Some(walls))
    }

    /// A radius the walls need.
    fn required_radius(
        &self,
        radius: Option<f64>,
        field: &str,
        mass: &str,
        place: Range<usize>,
    ) -> Result<f64, ScenarioError> {
        radius.ok_or_else(|| {
            self.error(
                place,
                field,
                format!(
                    "a scenario with [[walls]] needs the radius of {mass}'s disk: set `{}` in \
                     [bodies]",
                    &field["bodies.".len()..]
                ),
            )
        })
    }

    /// `[contacts] restitution`, in [0, 1]; 1 when absent.
    pub(super) fn restitution(
        &self,
        contacts: Option<&At<RawContacts>>,
    ) -> Result<f64, ScenarioError> {
        let Some(e) = contacts.and_then(|c| c.get_ref().restitution.as_ref()) else {
            return Ok(DEFAULT_RESTITUTION);
        };
        let field = "contacts.restitution";
        let x = self.finite(e, field)?;
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(self.error(
                e.span(),
                field,
                format!("Newton's coefficient of restitution must lie in [0, 1], got {x}"),
            ))
        }
    }

    /// `[contacts] friction`, finite and at least 0; 0 when absent.
    pub(super) fn friction(
        &self,
        contacts: Option<&At<RawContacts>>,
    ) -> Result<f64, ScenarioError> {
        let Some(mu) = contacts.and_then(|c| c.get_ref().friction.as_ref()) else {
            return Ok(DEFAULT_FRICTION);
        };
        let field = "contacts.friction";
        let x = self.finite(mu, field)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.error(
                mu.span(),
                field,
                format!("Coulomb's coefficient of friction must be at least 0, got {x}"),
            ))
        }
    }

    /// The `k`-th (from 0) of `[[walls]]`, its normal normalised.
    pub(super) fn wall(&self, w: &RawWall, k: usize) -> Result<Wall, ScenarioError> {
        let point = self.pair(&w.point, &format!("walls[{k}].point"))?;
        let field = format!("walls[{k}].normal");
        let normal = self.pair(&w.normal, &field)?;
        Wall::new(point, normal).ok_or_else(|| {
            self.error(
                w.normal.span(),
                &field,
                format!(
                    "must be a non-zero direction (into the wall's free side), got [{}, {}]",
                    normal.x, normal.y
                ),
            )
        })
    }

    /// Each disk starts on the free side of each wall (touching is allowed); refused at the
    /// `point` of the first wall a disk starts inside.
    fn disks_clear_of_walls(
        &self,
        walls: &Walls,
        raw: &[At<RawWall>],
        initial: &PaperCoords,
    ) -> Result<(), ScenarioError> {
        let start = initial.to_state();
        let centres: [(&str, Vector2<f64>); 2] = [("M1", start.r1), ("M2", start.r2)];
        for (k, wall) in walls.walls.iter().enumerate() {
            for (mass, (name, centre)) in centres.iter().enumerate() {
                let radius = walls.radii[mass];
                let gap = wall.gap(*centre, radius);
                if gap < 0.0 {
                    return Err(self.error(
                        raw[k].get_ref().point.span(),
                        &format!("walls[{k}].point"),
                        format!(
                            "{name}'s disk (radius {radius} at ({}, {})) starts {:.3e} inside \
                             walls[{k}]: every disk must start on the free side of every wall",
                            centre.x, centre.y, -gap
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}
