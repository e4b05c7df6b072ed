//! The Chaplygin equations with walls: DOP853 between impacts; each impact located on the dense
//! output, resolved by the [impact law](crate::fork::impact) and the integration restarted from
//! the state after it.

use nalgebra::Vector2;

use super::dop853::Dop853;
use super::equations::Chaplygin;
use super::events::{BetweenImpacts, cover, last_clear};
use super::track::integrator_stop;
use crate::fork::{
    ForkState, ImpactEvent, MEETING_FRACTION, NoImpact, PaperCoords, Touching, Walls, e_phi, e_r,
    impact, kinetic_energy,
};
use crate::method::{Stop, StopReason};

pub use super::events::IMPACT_TIME_TOLERANCE;

/// Two impacts closer in time than this are simultaneous: the law of one wall at a time does
/// not decide them, so they are reported rather than guessed.
pub const SIMULTANEOUS: f64 = 1e-10;

/// After an impact the disk leaves the wall slower than this (relative to the speed before),
/// or comes back within [`SIMULTANEOUS`]: the impacts accumulate (resting contact).
pub const RESTING_SPEED: f64 = 1e-9;

/// A bounce lower than this (m) is below what the integration resolves (its tolerance of
/// 1e-12 per step, accumulated): with a force pressing the disk on the wall, the bounces that
/// follow accumulate at t + τ/(1 − e), τ the flight time of this one.
pub const RESTING_HEIGHT: f64 = 1e-9;

/// The fork's motion between walls.
pub struct Bouncing {
    eq: Chaplygin,
    walls: Walls,
    tolerance: f64,
    solver: Dop853<6>,
    xi_meet: f64,
    impacts: Vec<ImpactEvent>,
    /// Steps of the integrations before the current one (each impact restarts it).
    earlier_steps: u64,
    /// A touch found in the current step, resolved once no sample before it is wanted: the
    /// step's dense output serves those.
    touch: Option<((usize, usize), f64)>,
    pending: Option<Stop>,
}

/// The Cartesian state of `y` = [x1, y1, ξ, φ, ξ̇, u].
fn state_of(y: &[f64; 6]) -> ForkState {
    PaperCoords::from_array(*y).to_state()
}

/// Each mass's position and velocity.
fn bodies(s: &ForkState) -> [(Vector2<f64>, Vector2<f64>); 2] {
    [(s.r1, s.v1), (s.r2, s.v2)]
}

const MASSES: [Touching; 2] = [Touching::M1, Touching::M2];

impl Bouncing {
    /// From `y0` at t = 0.
    pub fn new(eq: Chaplygin, walls: Walls, y0: [f64; 6], tolerance: f64) -> Self {
        Self {
            solver: Dop853::new(&eq, 0.0, y0, tolerance, tolerance),
            xi_meet: y0[2] * MEETING_FRACTION,
            eq,
            walls,
            tolerance,
            impacts: Vec::new(),
            earlier_steps: 0,
            touch: None,
            pending: None,
        }
    }

    /// The impacts so far.
    pub fn impacts(&self) -> &[ImpactEvent] {
        &self.impacts
    }

    /// The chaplygin equations.
    pub fn system(&self) -> &Chaplygin {
        &self.eq
    }

    /// Accepted steps, over every integration since t = 0.
    pub fn steps(&self) -> u64 {
        self.earlier_steps + self.solver.accepted()
    }

    /// Each (mass, wall) gap at `y`.
    fn gaps(&self, y: &[f64; 6]) -> impl Iterator<Item = ((usize, usize), f64)> + '_ {
        let s = state_of(y);
        let b = bodies(&s);
        (0..2).flat_map(move |k| {
            self.walls
                .walls
                .iter()
                .enumerate()
                .map(move |(i, w)| ((k, i), w.gap(b[k].0, self.walls.radii[k])))
        })
    }

    /// A step no longer than twice any gap over its closing speed (and than half of ξ over
    /// its rate, as the meeting needs): long enough to cross a touch, so that the step ends
    /// inside the wall and the touch is found, and too short to pass through and out again.
    fn h_max(&self) -> f64 {
        let y = self.solver.y();
        let s = state_of(y);
        let b = bodies(&s);
        let mut h = if y[4] < 0.0 {
            (0.5 * y[2] / -y[4]).max(1e-300)
        } else {
            f64::INFINITY
        };
        for ((k, i), gap) in self.gaps(y) {
            let closing = -self.walls.walls[i].normal.dot(&b[k].1);
            if closing > 0.0 && gap > 0.0 {
                h = h.min(2.0 * gap / closing);
            }
        }
        h
    }

    /// The time in [lo, hi) where `gap` of pair `p` turns negative, by bisection on the dense
    /// output to [`IMPACT_TIME_TOLERANCE`], on its clear side; `lo` must be clear.
    fn touch_time(&self, p: (usize, usize), lo: f64, hi: f64) -> f64 {
        // The clear end: the integration restarts with the disk (just) out of the wall.
        last_clear(lo, hi, |t: f64| {
            let s = state_of(&self.solver.interpolate(t));
            self.walls.walls[p.1].gap(bodies(&s)[p.0].0, self.walls.radii[p.0])
        })
    }

    /// The touches inside the last step: each pair whose gap went from clear to negative, with
    /// its time.
    fn touches_in_last_step(&self) -> Vec<((usize, usize), f64)> {
        let (t0, t1) = (self.solver.t_prev(), self.solver.t());
        let before: Vec<_> = self.gaps(&self.solver.interpolate(t0)).collect();
        self.gaps(self.solver.y())
            .zip(before)
            .filter(|((_, after), (_, before))| *after < 0.0 && *before >= 0.0)
            .map(|((p, _), _)| (p, self.touch_time(p, t0, t1)))
            .collect()
    }

    /// Resolves the touch of pair `p` at `t`: the law, a check for resting contact, and the
    /// restart from the state after.
    fn bounce(&mut self, p: (usize, usize), t: f64) -> Result<(), Stop> {
        let y = self.solver.interpolate(t);
        let s = state_of(&y);
        let (touching, wall) = (MASSES[p.0], &self.walls.walls[p.1]);
        let stop = |detail: String| Stop {
            t,
            reason: StopReason::RestingContact { detail },
        };
        let after = match impact(
            &self.eq.masses,
            &s,
            touching,
            wall.normal,
            self.walls.restitution,
        ) {
            Ok(a) => a,
            Err(NoImpact::Separating | NoImpact::Grazing) => return Ok(()),
        };
        let (v_before, v_after) = match touching {
            Touching::M1 => (s.v1, after.v1),
            Touching::M2 => (s.v2, after.v2),
        };
        let s_after = ForkState {
            v1: after.v1,
            v2: after.v2,
            ..s
        };
        let mut y_after = y;
        y_after[4] = after.v2.dot(&e_r(y[3]));
        y_after[5] = -after.v1.dot(&e_phi(y[3]));
        let leaving = wall.normal.dot(&v_after);
        let pressing = -wall.normal.dot(&self.acceleration(&y_after)[p.0]);
        let returning = self.impacts.last().is_some_and(|last| {
            (last.touching, last.wall) == (touching, p.1) && t - last.t < SIMULTANEOUS
        });
        let low = pressing > 0.0 && leaving * leaving / (2.0 * pressing) < RESTING_HEIGHT;
        if leaving < RESTING_SPEED * v_before.norm() || returning || low {
            let flight = if pressing > 0.0 {
                2.0 * leaving / pressing
            } else {
                0.0
            };
            let e = self.walls.restitution;
            let end = if e < 1.0 {
                t + flight / (1.0 - e)
            } else {
                f64::INFINITY
            };
            return Err(stop(format!(
                "resting contact at t = {t:.10}: {touching:?} on wall {} leaves at \
                 {leaving:.3e} m/s, pressed at {pressing:.3e} m/s²; its bounces end by \
                 t = {end:.10}",
                p.1
            )));
        }
        let centre = bodies(&s)[p.0].0;
        self.impacts.push(ImpactEvent {
            t,
            touching,
            wall: p.1,
            point: centre - wall.normal * self.walls.radii[p.0],
            energy_before: kinetic_energy(&self.eq.masses, &s),
            energy_after: kinetic_energy(&self.eq.masses, &s_after),
        });
        self.earlier_steps += self.solver.accepted();
        self.solver = Dop853::new(&self.eq, t, y_after, self.tolerance, self.tolerance);
        Ok(())
    }

    /// Each mass's acceleration at `y`, from the equations: a1 = −u̇ e_φ + u φ̇ e_r and
    /// a2 = ξ̈ e_r + ξ̇ φ̇ e_φ, with φ̇ = u/ξ.
    fn acceleration(&self, y: &[f64; 6]) -> [Vector2<f64>; 2] {
        let d = self.eq.rhs(y);
        let (er, ep) = (e_r(y[3]), e_phi(y[3]));
        let phi_dot = y[5] / y[2];
        [
            -d[5] * ep + y[5] * phi_dot * er,
            d[4] * er + y[4] * phi_dot * ep,
        ]
    }

    /// One step; a touch inside it is kept in `touch` (and two at once are a stop).
    fn step(&mut self) -> Result<(), Stop> {
        let h_max = self.h_max();
        self.solver
            .step(&self.eq, h_max)
            .map_err(|e| integrator_stop(&e))?;
        let mut touches = self.touches_in_last_step();
        if touches.is_empty() {
            return self.meeting();
        }
        touches.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (first, t) = touches[0];
        if let Some(&(other, t2)) = touches.get(1).filter(|(_, t2)| t2 - t < SIMULTANEOUS) {
            return Err(Stop {
                t,
                reason: StopReason::SimultaneousImpacts {
                    detail: format!(
                        "{:?} on wall {} at t = {t:.12} and {:?} on wall {} at t = {t2:.12}",
                        MASSES[first.0], first.1, MASSES[other.0], other.1
                    ),
                },
            });
        }
        self.touch = Some((first, t));
        Ok(())
    }

    /// A stop where ξ fell to the meeting distance in the last step (located by bisection).
    fn meeting(&self) -> Result<(), Stop> {
        if self.solver.y()[2] > self.xi_meet {
            return Ok(());
        }
        let (mut lo, mut hi) = (self.solver.t_prev(), self.solver.t());
        while hi - lo > 4.0 * f64::EPSILON * hi.abs().max(1.0) {
            let mid = 0.5 * (lo + hi);
            if self.solver.interpolate(mid)[2] > self.xi_meet {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let xi = self.solver.interpolate(lo)[2];
        Err(Stop {
            t: lo,
            reason: StopReason::MassesMeet { xi, t_meet: lo },
        })
    }

    /// The state at `t` (never earlier than the last time asked for).
    pub fn advance_to(&mut self, t: f64) -> Result<[f64; 6], Stop> {
        if let Some(stop) = self.pending.take_if(|s| t >= s.t) {
            return Err(stop);
        }
        if self.pending.is_none() {
            cover(self, t)?;
        }
        Ok(self.solver.state_at(t))
    }
}

impl BetweenImpacts for Bouncing {
    type Contact = (usize, usize);

    fn touch(&mut self) -> &mut Option<((usize, usize), f64)> {
        &mut self.touch
    }

    fn pending(&mut self) -> &mut Option<Stop> {
        &mut self.pending
    }

    fn time(&self) -> f64 {
        self.solver.t()
    }

    fn bounce(&mut self, contact: (usize, usize), at: f64) -> Result<(), Stop> {
        Bouncing::bounce(self, contact, at)
    }

    fn step(&mut self) -> Result<(), Stop> {
        Bouncing::step(self)
    }
}
