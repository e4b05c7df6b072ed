//! The fork in rapier built from a [`Scenario`], and as a [`Method`] of the run loop.

use nalgebra::Vector2;

use super::super::joints::NonholonomicError;
use super::RapierForks;
use crate::engine::Scheme;
use crate::fork::{
    ForkState, ImpactEvent, MEETING_FRACTION, Masses, Touching, Walls, contact_ahead,
    kinetic_energy, meeting_or_unresolved,
};
use crate::method::{Method, Sample, Stop, StopReason};
use crate::scenario::Scenario;

impl RapierForks {
    /// `count` copies of the scenario's fork, side by side, stepping at `dt`.
    pub fn new(scenario: &Scenario, scheme: Option<Scheme>, dt: f64, count: usize) -> Self {
        let forks = Self::from_model(
            scenario.fork().masses,
            scenario.fork().forces,
            &scenario.fork().initial_state(),
            &scenario.rapier,
            scheme,
            dt,
            count,
        );
        match &scenario.fork().walls {
            Some(walls) => forks.with_walls(walls),
            None => forks,
        }
    }
}

/// The fork in rapier as a [`Method`], advanced by one of the [`Scheme`]s.
pub struct RapierFork {
    forks: RapierForks,
    step: u64,
    xi0: f64,
    xi_meet: f64,
    reactions: Option<(Vector2<f64>, Vector2<f64>)>,
    /// The scene's walls and masses, to find the impacts in the steps' motion.
    walls: Option<(Walls, Masses)>,
    impacts: Vec<ImpactEvent>,
}

impl RapierFork {
    /// The scenario's fork with `scheme`, stepping at the scenario's `dt`.
    pub fn new(scenario: &Scenario, scheme: Scheme) -> Self {
        Self::with_dt(scenario, scheme, scenario.dt)
    }

    /// The scenario's fork with another step.
    pub fn with_dt(scenario: &Scenario, scheme: Scheme, dt: f64) -> Self {
        Self {
            forks: RapierForks::new(scenario, Some(scheme), dt, 1),
            step: 0,
            xi0: scenario.fork().initial.xi,
            xi_meet: scenario.fork().initial.xi * MEETING_FRACTION,
            reactions: None,
            walls: scenario
                .fork()
                .walls
                .clone()
                .map(|w| (w, scenario.fork().masses)),
            impacts: Vec::new(),
        }
    }

    /// The impacts of the step from `before` (at `now`) to `after`: each disk that was closing
    /// on a wall it could reach within the step and leaves it after. Its time is where the
    /// disk, moving as it did at the step's start, touches the wall.
    fn find_impacts(&mut self, now: f64, before: &ForkState, after: &ForkState) {
        let Some((walls, masses)) = &self.walls else {
            return;
        };
        let dt = self.forks.dt();
        let pairs = [
            (Touching::M1, before.r1, before.v1, after.v1),
            (Touching::M2, before.r2, before.v2, after.v2),
        ];
        for (k, (touching, r, v, v_after)) in pairs.into_iter().enumerate() {
            for (i, wall) in walls.walls.iter().enumerate() {
                let (gap, closing) = (wall.gap(r, walls.radii[k]), -wall.normal.dot(&v));
                if closing <= 0.0 || wall.normal.dot(&v_after) <= 0.0 || gap > closing * dt {
                    continue;
                }
                let into = (gap / closing).clamp(0.0, dt);
                self.impacts.push(ImpactEvent {
                    t: now + into,
                    touching,
                    wall: i,
                    point: r + v * into - wall.normal * walls.radii[k],
                    energy_before: kinetic_energy(masses, before),
                    energy_after: kinetic_energy(masses, after),
                });
            }
        }
    }

    /// The impacts the joints solved in the step from `before` (at `now`) to `after`, as they
    /// timed them; the first fork's only.
    fn solved_impacts(&mut self, now: f64, before: &ForkState, after: &ForkState) {
        let Some((_, masses)) = &self.walls else {
            return;
        };
        let (m1, m2) = self.forks.fork_bodies(0);
        for (t, impact) in self.forks.impacts_in_f64() {
            let Some(wall) = self.forks.wall_of(impact.pair) else {
                continue;
            };
            let touching = if impact.body == m1 {
                Touching::M1
            } else if impact.body == m2 {
                Touching::M2
            } else {
                continue;
            };
            self.impacts.push(ImpactEvent {
                t: now + t,
                touching,
                wall,
                point: impact.point,
                energy_before: kinetic_energy(masses, before),
                energy_after: kinetic_energy(masses, after),
            });
        }
    }

    /// The world, for inspection.
    pub fn world(&self) -> &RapierForks {
        &self.forks
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.forks.dt()
    }
}

impl Method for RapierFork {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let dt = self.forks.dt();
        let target = (t / dt).round() as u64;
        while self.step < target {
            let now = self.time();
            let before = self.forks.state(0);
            let closing = (before.v2 - before.v1).norm();
            if let Some(left) =
                contact_ahead(before.xi(), before.xi_dot(), closing, self.xi_meet, dt)
            {
                let reason = meeting_or_unresolved(before.xi(), self.xi0, now + left, closing * dt);
                return Err(Stop {
                    t: now,
                    reason: reason.into(),
                });
            }
            if let Err(e) = self.forks.step() {
                let detail = format!("{e} in the step after t = {now}");
                let reason = match e {
                    NonholonomicError::LostRank { .. } => StopReason::LostRank { detail },
                    NonholonomicError::ImpactsAccumulate { .. } => {
                        StopReason::RestingContact { detail }
                    }
                    _ => StopReason::Diverged { detail },
                };
                return Err(Stop { t: now, reason });
            }
            let s = self.forks.state(0);
            // Rapier zeroes non-finite velocities silently; catch trouble before it does.
            if !s.is_finite() || s.v1.norm() > 1e12 || s.v2.norm() > 1e12 {
                let detail = format!("state blew up in the step after t = {now}");
                return Err(Stop {
                    t: now,
                    reason: StopReason::Diverged { detail },
                });
            }
            let impacts_before = self.impacts.len();
            if self.forks.solves_contacts() {
                self.solved_impacts(now, &before, &s);
            } else {
                self.find_impacts(now, &before, &s);
            }
            // Across an impact the reactions are impulsive: a step's mean force says nothing.
            self.reactions = (self.impacts.len() == impacts_before)
                .then(|| self.forks.reactions_since(&before))
                .flatten();
            self.step += 1;
        }
        Ok(Sample::fork(
            self.time(),
            self.forks.state(0),
            self.reactions,
        ))
    }

    fn steps(&self) -> u64 {
        self.step
    }

    fn impacts(&self) -> Vec<ImpactEvent> {
        self.impacts.clone()
    }
}
