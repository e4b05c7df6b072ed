//! The reference `chaplygin` for planar bodies ([`crate::bodies`]): the Lagrange–d'Alembert
//! equations with multipliers at index 1,
//! λ = −(J M⁻¹ Jᵀ)⁻¹ (J M⁻¹ F + J̇ v), v̇ = M⁻¹ (F + Jᵀ λ), by DOP853
//! ([`crate::reference::dop853::Dop853Stepper`] on a [`DVector`], whose length is the scene's)
//! at rtol = atol = `tolerance` ([`crate::reference::REFERENCE_TOLERANCE`] for the reference),
//! sampled by its 7th-order dense output.
//!
//! Impacts are handled as the fork's walls are ([`crate::reference::Bouncing`]): each step is no
//! longer than twice any gap over its closing speed, a gap that turns negative in a step is
//! located by bisection on the dense output to
//! [`IMPACT_TIME_TOLERANCE`](crate::reference::bounce::IMPACT_TIME_TOLERANCE), the impact law
//! of ideal constraints ([`crate::bodies::impact`]) is applied on the clear side, and the
//! integration restarts from the state after. Two touches closer than
//! [`SIMULTANEOUS`](crate::reference::bounce::SIMULTANEOUS) and accumulating impacts (resting
//! contact) are stops with a reason, not guesses.
//!
//! The equations keep the constraints only up to the integration's error: the reference
//! corrects nothing and reports its own revolute drift, the largest anchor gap at any accepted
//! step's end or sample so far ([`BodiesReference::max_revolute_gap`]). A rank loss of the
//! constraint rows is a [`StopReason::LostRank`] naming the rows.

mod impacts;
pub mod mclachlan;
mod method;
mod system;

use nalgebra::DVector;

pub use impacts::BodiesImpact;
pub use mclachlan::{BodiesMcLachlan, BodiesStepFailure};
pub use method::{BodiesChaplygin, BodiesMcLachlanMethod};
pub use system::BodiesSystem;

use crate::bodies::{BodiesScene, BodiesState, Contact, contacts, revolute_gaps};
use crate::method::{Stop, StopReason};
use crate::reference::dop853::Dop853Stepper;
use crate::reference::events::{BetweenImpacts, cover};
use crate::reference::track::integrator_stop;

/// The bodies' motion by DOP853, from impact to impact.
pub struct BodiesReference {
    system: BodiesSystem,
    tolerance: f64,
    solver: Dop853Stepper<DVector<f64>>,
    contacts: Vec<Contact>,
    impacts: Vec<BodiesImpact>,
    /// Steps of the integrations before the current one (each impact restarts it).
    earlier_steps: u64,
    /// A touch found in the current step, resolved once no sample before it is wanted.
    touch: Option<(Contact, f64)>,
    pending: Option<Stop>,
    max_revolute_gap: f64,
}

impl BodiesReference {
    /// From `start` at t = 0 (give it velocities on J v = 0: [`crate::bodies::project_velocities`]).
    pub fn new(scene: BodiesScene, start: &BodiesState, tolerance: f64) -> Self {
        let y0 = start.to_vector(&scene);
        let max_revolute_gap = revolute_gaps(&scene, start).into_iter().fold(0.0, f64::max);
        let contacts = contacts(&scene);
        let system = BodiesSystem::new(scene);
        Self {
            solver: Dop853Stepper::new(&system, 0.0, y0, tolerance, tolerance),
            system,
            tolerance,
            contacts,
            impacts: Vec::new(),
            earlier_steps: 0,
            touch: None,
            pending: None,
            max_revolute_gap,
        }
    }

    /// The scene.
    pub fn scene(&self) -> &BodiesScene {
        self.system.scene()
    }

    /// Accepted steps, over every integration since t = 0.
    pub fn steps(&self) -> u64 {
        self.earlier_steps + self.solver.accepted()
    }

    /// The impacts so far.
    pub fn impacts(&self) -> &[BodiesImpact] {
        &self.impacts
    }

    /// The largest revolute gap (anchor distance) at any accepted step's end or sample so far:
    /// the drift of the joints that the equations impose only at velocity level.
    pub fn max_revolute_gap(&self) -> f64 {
        self.max_revolute_gap
    }

    fn note_gaps(&mut self, s: &BodiesState) {
        let gaps = revolute_gaps(self.scene(), s);
        self.max_revolute_gap = gaps.into_iter().fold(self.max_revolute_gap, f64::max);
    }

    /// The state of the equations' vector `y`.
    fn state_of(&self, y: &DVector<f64>) -> BodiesState {
        BodiesState::from_vector(self.scene(), y)
    }

    /// One accepted step, its gaps noted; a rank loss met on the way is the stop.
    fn step(&mut self) -> Result<(), Stop> {
        let h_max = self.h_max();
        let t = self.solver.t();
        let stepped = self.solver.step(&self.system, h_max);
        if let Some(loss) = self.system.take_rank_loss().filter(|_| stepped.is_err()) {
            return Err(Stop {
                t,
                reason: StopReason::LostRank {
                    detail: loss.to_string(),
                },
            });
        }
        stepped.map_err(|e| integrator_stop(&e))?;
        let end = self.state_of(self.solver.y());
        self.note_gaps(&end);
        self.find_touch()
    }

    /// The state at `t` (never earlier than the last time asked for), or why the motion
    /// stopped before it.
    pub fn advance_to(&mut self, t: f64) -> Result<BodiesState, Stop> {
        if let Some(stop) = self.pending.take_if(|s| t >= s.t) {
            return Err(stop);
        }
        if self.pending.is_none() {
            cover(self, t)?;
        }
        let s = self.state_of(&self.solver.state_at(t));
        self.note_gaps(&s);
        Ok(s)
    }

    /// Restarts the integration at `t` from `s` (after an impact).
    fn restart(&mut self, t: f64, s: &BodiesState) {
        self.earlier_steps += self.solver.accepted();
        let y = s.to_vector(self.scene());
        self.solver = Dop853Stepper::new(&self.system, t, y, self.tolerance, self.tolerance);
    }
}

impl BetweenImpacts for BodiesReference {
    type Contact = Contact;

    fn touch(&mut self) -> &mut Option<(Contact, f64)> {
        &mut self.touch
    }

    fn pending(&mut self) -> &mut Option<Stop> {
        &mut self.pending
    }

    fn time(&self) -> f64 {
        self.solver.t()
    }

    fn bounce(&mut self, contact: Contact, at: f64) -> Result<(), Stop> {
        BodiesReference::bounce(self, contact, at)
    }

    fn step(&mut self) -> Result<(), Stop> {
        BodiesReference::step(self)
    }
}
