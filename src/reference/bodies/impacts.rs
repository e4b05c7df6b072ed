//! Impacts in the bodies' reference: the step bound, touches located on the dense output, and
//! the law applied, plastic where the contact comes to rest on it.

use crate::bodies::{
    BodiesState, Contact, NoImpact, accelerations_skidding, contact_gap, contact_row,
    impact_in_contact, kinetic_energy, knife_edge_residuals,
};
use crate::method::{Stop, StopReason};
use crate::reference::bounce::{RESTING_HEIGHT, RESTING_SPEED, SIMULTANEOUS};
use crate::reference::events::last_clear;

use super::{BodiesEvent, BodiesReference};

/// One impact the reference resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct BodiesImpact {
    /// Its time (the clear side of the located touch).
    pub t: f64,
    /// The pair.
    pub contact: Contact,
    /// Kinetic energy before.
    pub energy_before: f64,
    /// Kinetic energy after.
    pub energy_after: f64,
    /// Each knife edge's residual n · v_P before it (the integration's drift).
    pub residuals_before: Vec<f64>,
    /// Each knife edge's residual after it: the law keeps J u, so the same up to round-off.
    pub residuals_after: Vec<f64>,
}

impl BodiesReference {
    /// A step no longer than twice any gap over its closing speed: long enough to cross a
    /// touch, so that the step ends inside and the touch is found, too short to pass through.
    pub(super) fn h_max(&self) -> f64 {
        let s = self.state_of(self.solver.y());
        let v = s.velocities(self.scene());
        let mut h = f64::INFINITY;
        for &c in self
            .contacts
            .iter()
            .filter(|c| !self.system.active().contains(c))
        {
            let gap = contact_gap(self.scene(), &s, c);
            let closing = -contact_row(self.scene(), &s, c).dot(&v);
            if closing > 0.0 && gap > 0.0 {
                h = h.min(2.0 * gap / closing);
            }
        }
        h
    }

    /// The time in [lo, hi) where contact `c`'s gap turns negative, by bisection on the dense
    /// output to [`IMPACT_TIME_TOLERANCE`](crate::reference::bounce::IMPACT_TIME_TOLERANCE), on
    /// its clear side; `lo` must be clear.
    fn touch_time(&self, c: Contact, lo: f64, hi: f64) -> f64 {
        last_clear(lo, hi, |t: f64| {
            contact_gap(self.scene(), &self.state_of(&self.solver.interpolate(t)), c)
        })
    }

    /// The first event in the last step, kept in `touch`: a touch of a contact not held, or
    /// a release of one held; two touches at once are a stop.
    pub(super) fn find_event(&mut self) -> Result<(), Stop> {
        let (t0, t1) = (self.solver.t_prev(), self.solver.t());
        let (before, after) = (
            self.state_of(&self.solver.interpolate(t0)),
            self.state_of(self.solver.y()),
        );
        let (scene, held) = (self.scene(), self.system.active());
        let mut touches: Vec<(Contact, f64)> = (self.contacts.iter())
            .filter(|&&c| {
                !held.contains(&c)
                    && contact_gap(scene, &after, c) < 0.0
                    && contact_gap(scene, &before, c) >= 0.0
            })
            .map(|&c| (c, self.touch_time(c, t0, t1)))
            .collect();
        touches.sort_by(|a, b| a.1.total_cmp(&b.1));
        let release = match (self.find_release(), self.find_blade_change()) {
            (Some(r), Some(b)) => Some(if b.1 < r.1 { b } else { r }),
            (r, b) => r.or(b),
        };
        let Some(&(first, t)) = touches.first() else {
            self.touch = release;
            return Ok(());
        };
        if let Some(&(other, t2)) = touches.get(1).filter(|(_, t2)| t2 - t < SIMULTANEOUS) {
            return Err(Stop {
                t,
                reason: StopReason::SimultaneousImpacts {
                    detail: format!("{first:?} at t = {t:.12} and {other:?} at t = {t2:.12}"),
                },
            });
        }
        self.touch = match release {
            Some((event, at)) if at < t => Some((event, at)),
            _ => Some((BodiesEvent::Touch(first), t)),
        };
        Ok(())
    }

    /// Resolves the touch of `c` at `t`: the law (plastic, and the contact held while it
    /// pushes, at e = 0 or once the bounces accumulate), the restart.
    pub(super) fn bounce(&mut self, c: Contact, t: f64) -> Result<(), Stop> {
        let s = self.state_of(&self.solver.interpolate(t));
        let stop = |reason| Stop { t, reason };
        let e = self.scene().restitution();
        let after = match self.law(c, &s, e) {
            Ok(after) => after,
            Err(NoImpact::Separating) => {
                self.graze(c, t, &s);
                return Ok(());
            }
            Err(NoImpact::Blocked) => {
                return Err(stop(StopReason::RestingContact {
                    detail: format!(
                        "{c:?} at t = {t:.10} approaches where the constraints allow no normal motion"
                    ),
                }));
            }
            Err(NoImpact::RankLoss(loss)) => {
                return Err(stop(StopReason::LostRank {
                    detail: loss.to_string(),
                }));
            }
        };
        let plastic = e == 0.0 || self.accumulates(c, t, &s, &after);
        let after = if plastic && e > 0.0 {
            self.law(c, &s, 0.0).unwrap_or(after)
        } else {
            after
        };
        let scene = self.scene();
        self.impacts.push(BodiesImpact {
            t,
            contact: c,
            energy_before: kinetic_energy(scene, &s),
            energy_after: kinetic_energy(scene, &after),
            residuals_before: knife_edge_residuals(scene, &s),
            residuals_after: knife_edge_residuals(scene, &after),
        });
        if plastic {
            self.hold_if_pushing(c, t, &after);
        }
        self.restart(t, &after);
        Ok(())
    }

    /// The impact law of `c` at `s` and restitution `e`, through the contacts held.
    fn law(&self, c: Contact, s: &BodiesState, e: f64) -> Result<BodiesState, NoImpact> {
        impact_in_contact(self.scene(), s, c, self.system.active(), e)
    }

    /// A touch at zero normal speed (a disk starting on a wall): held from `t` if it pushes.
    fn graze(&mut self, c: Contact, t: f64, s: &BodiesState) {
        let normal_speed = contact_row(self.scene(), s, c).dot(&s.velocities(self.scene()));
        if normal_speed == 0.0 && self.hold_if_pushing(c, t, s) {
            self.restart(t, s);
        }
    }

    /// True when the pair leaves too slowly, comes back at once, or bounces lower than the
    /// integration resolves: the impacts accumulate (resting contact).
    fn accumulates(&self, c: Contact, t: f64, s: &BodiesState, after: &BodiesState) -> bool {
        let scene = self.scene();
        let g = contact_row(scene, s, c);
        let (arriving, leaving) = (
            -g.dot(&s.velocities(scene)),
            g.dot(&after.velocities(scene)),
        );
        // The normal acceleration after, from the equations (a rank loss was met by the law).
        let (active, modes) = (self.system.active(), self.system.modes());
        let pressing =
            accelerations_skidding(scene, after, active, modes).map_or(0.0, |a| -g.dot(&a.dv));
        let returning = (self.impacts.last())
            .is_some_and(|last| last.contact == c && t - last.t < SIMULTANEOUS);
        let low = pressing > 0.0 && leaving * leaving / (2.0 * pressing) < RESTING_HEIGHT;
        leaving < RESTING_SPEED * arriving || returning || low
    }
}
