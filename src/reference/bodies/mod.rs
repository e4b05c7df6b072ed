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
//! [`SIMULTANEOUS`](crate::reference::bounce::SIMULTANEOUS) are a stop with a reason, not a
//! guess.
//!
//! # Resting and sliding contact
//!
//! A contact becomes *active* ([`BodiesReference::active_contacts`]) when an impact leaves its
//! normal speed at 0 and, held, it pushes (its normal force μ > 0,
//! [`crate::bodies::normal_forces`]): every impact at e = 0, and at e > 0 the impact where the
//! bounces accumulate, which is then made plastic. "Accumulate" is the rule the fork's
//! reference stops at ([`crate::reference::Bouncing`]): the contact leaves slower than
//! [`RESTING_SPEED`](crate::reference::bounce::RESTING_SPEED) of its arriving speed, comes back
//! within `SIMULTANEOUS`, or its next bounce would rise less than
//! [`RESTING_HEIGHT`](crate::reference::bounce::RESTING_HEIGHT) = 1e-9 m. The speed alone
//! would ask the integration to follow bounces of 1e-18 m, far below its own error; a bounce
//! under 1e-9 m is below what it resolves, and the active contact's gap is held to the same
//! 1e-9 m. Merging the remaining bounces into one plastic impact moves no position by more
//! than that height, and drops a normal speed of at most √(2 a · 1e-9) (a the pressing
//! acceleration) a little before the bounces would have ended. A disk that starts on a wall at
//! zero normal speed is held from its first touch if it pushes.
//!
//! While active, the contact's row is one of the equations' ([`crate::bodies::accelerations_in_contact`])
//! and its gap is not watched for touches. After each step its normal force is evaluated on the
//! dense output: where it goes from positive to not, its zero is bracketed by bisection to
//! [`IMPACT_TIME_TOLERANCE`](crate::reference::bounce::IMPACT_TIME_TOLERANCE) (as a touch is)
//! and the integration restarts at the bracket's second end without the row
//! ([`BodiesReference::releases`]). The gap is held at velocity level only, so it drifts with
//! the integration's error; [`BodiesReference::max_contact_gap`] reports the largest.
//!
//! # Blades that skid
//!
//! Each knife edge has a mode ([`crate::bodies::BladeMode`], [`BodiesReference::blade_modes`]):
//! a holding blade's row is one of the equations', a skidding one's leaves them and its force
//! −F sign(w) joins the applied ones ([`crate::bodies::accelerations_skidding`]). At the start
//! a limited blade whose point slides skids that way ([`crate::bodies::start_modes`]). After
//! each step each limited blade is watched on the dense output: a holding blade's F − |λ| and a
//! skidding one's slip times its sign. Where one turns from positive to not, its zero is
//! bracketed by bisection to `IMPACT_TIME_TOLERANCE` (as a release is) and the integration
//! restarts at the bracket's second end in the new mode ([`BodiesReference::blade_changes`]): a
//! holding blade skids with the slip −sign λ; a skidding one whose slip reached 0 holds, unless
//! the force that would hold it passes F, and then it skids the other way. At every restart
//! (a change, an impact, a release) the modes are settled ([`crate::bodies::settle_modes`]):
//! a holding blade that needs more than its limit skids. A change within one step and back
//! within the same step is not seen, as a release is not. The friction's work
//! ∫ Σ F |w| dt is accrued by Gauss–Legendre on each step's dense output
//! ([`BodiesReference::friction_work`]), so that the energy's balance can be checked.
//!
//! # Drives and steerings
//!
//! A timed scene ([`BodiesScene::is_timed`]) carries its time last in the integrated vector
//! (ṫ = 1, exact in every Runge–Kutta stage), so the stepper stays autonomous. Each step ends
//! at the next schedule row ([`BodiesScene::schedule_kinks`]), where a drive's force has a
//! kink and a steering's δ̈ a jump, and the integration restarts there, so that no step
//! straddles one and DOP853 keeps its order.
//!
//! The equations keep the constraints only up to the integration's error: the reference
//! corrects nothing and reports its own revolute drift, the largest anchor gap at any accepted
//! step's end or sample so far ([`BodiesReference::max_revolute_gap`]). A rank loss of the
//! constraint rows is a [`StopReason::LostRank`] naming the rows.

mod impacts;
mod kinks;
pub mod mclachlan;
mod method;
mod resting;
mod skids;
mod system;

use nalgebra::DVector;

pub use impacts::BodiesImpact;
pub use mclachlan::{BodiesMcLachlan, BodiesStepFailure};
pub use method::{BodiesChaplygin, BodiesMcLachlanMethod};
pub use resting::{BodiesEvent, BodiesRelease};
pub use skids::BladeChange;
pub use system::BodiesSystem;

use crate::bodies::{
    BladeMode, BodiesScene, BodiesState, Contact, contacts, revolute_gaps, start_modes,
};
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
    /// Each contact made active, with the time.
    activations: Vec<(Contact, f64)>,
    releases: Vec<BodiesRelease>,
    blade_changes: Vec<BladeChange>,
    work: skids::FrictionWork,
    /// Steps of the integrations before the current one (each impact restarts it).
    earlier_steps: u64,
    /// An event found in the current step, resolved once no sample before it is wanted.
    touch: Option<(BodiesEvent, f64)>,
    pending: Option<Stop>,
    max_revolute_gap: f64,
    max_contact_gap: f64,
    /// The schedules' rows after t = 0 ([`BodiesScene::schedule_kinks`]).
    kinks: Vec<f64>,
}

impl BodiesReference {
    /// From `start` at t = 0 (give it velocities on J v = 0: [`crate::bodies::project_velocities`]).
    pub fn new(scene: BodiesScene, start: &BodiesState, tolerance: f64) -> Self {
        let y0 = start.to_vector(&scene);
        let max_revolute_gap = revolute_gaps(&scene, start).into_iter().fold(0.0, f64::max);
        let contacts = contacts(&scene);
        let kinks = scene.schedule_kinks();
        let mut system = BodiesSystem::new(scene);
        if system.scene().has_lateral_limits() {
            // A rank loss here is met again, and reported, by the first step.
            if let Ok(modes) = start_modes(system.scene(), start, &[]) {
                system.set_modes(modes);
            }
        }
        Self {
            solver: Dop853Stepper::new(&system, 0.0, y0, tolerance, tolerance),
            system,
            tolerance,
            contacts,
            impacts: Vec::new(),
            activations: Vec::new(),
            releases: Vec::new(),
            blade_changes: Vec::new(),
            work: skids::FrictionWork::new(),
            earlier_steps: 0,
            touch: None,
            pending: None,
            max_revolute_gap,
            max_contact_gap: 0.0,
            kinks,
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

    /// Each contact made active so far, with the time.
    pub fn activations(&self) -> &[(Contact, f64)] {
        &self.activations
    }

    /// The releases of active contacts so far.
    pub fn releases(&self) -> &[BodiesRelease] {
        &self.releases
    }

    /// The contacts held active now.
    pub fn active_contacts(&self) -> &[Contact] {
        self.system.active()
    }

    /// Each knife edge's mode now (every blade holds in a scene without limits).
    pub fn blade_modes(&self) -> &[BladeMode] {
        self.system.modes()
    }

    /// The knife edges that skid now, by index.
    pub fn skidding(&self) -> Vec<usize> {
        (self.system.modes().iter().enumerate())
            .filter(|(_, m)| m.skids())
            .map(|(k, _)| k)
            .collect()
    }

    /// The changes of the blades' modes so far.
    pub fn blade_changes(&self) -> &[BladeChange] {
        &self.blade_changes
    }

    /// The friction's work ∫ Σ F_k |w_k| dt over the skidding blades, from t = 0 to the last
    /// time asked for ([`BodiesReference::advance_to`]): by Gauss–Legendre on each step's
    /// dense output, so to the integration's tolerance.
    pub fn friction_work(&self) -> f64 {
        self.work.work
    }

    /// The largest |gap| of an active contact at any accepted step's end or sample so far:
    /// held at velocity level, it drifts with the integration's error, as the revolutes do.
    pub fn max_contact_gap(&self) -> f64 {
        self.max_contact_gap
    }

    fn note_gaps(&mut self, s: &BodiesState) {
        let gaps = revolute_gaps(self.scene(), s);
        self.max_revolute_gap = gaps.into_iter().fold(self.max_revolute_gap, f64::max);
        self.note_contact_gaps(s);
    }

    /// The state of the equations' vector `y`.
    fn state_of(&self, y: &DVector<f64>) -> BodiesState {
        BodiesState::from_vector(self.scene(), y)
    }

    /// One accepted step, its gaps noted; a rank loss met on the way is the stop.
    fn step(&mut self) -> Result<(), Stop> {
        // The last step was not cut by an event (which restarts): its work is whole.
        self.accrue_work(self.solver.t());
        let t = self.solver.t();
        let kink = self.next_kink(t);
        let h_max = kink.map_or(self.h_max(), |k| self.h_max().min(k - t));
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
        self.find_event()?;
        self.note_kink(kink);
        Ok(())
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
        self.accrue_work(t);
        let s = self.state_of(&self.solver.state_at(t));
        self.note_gaps(&s);
        Ok(s)
    }

    /// Restarts the integration at `t` from `s` (after an impact, a release or a blade's
    /// change), the blades' modes settled there.
    fn restart(&mut self, t: f64, s: &BodiesState) {
        self.accrue_work(t);
        self.settle_blades(s);
        self.earlier_steps += self.solver.accepted();
        let mut y = s.to_vector(self.scene());
        if self.scene().is_timed() {
            // The time rides last in y: the restart's, not the interpolant's round-off of it.
            y[2 * self.scene().dof_count()] = t;
        }
        self.solver = Dop853Stepper::new(&self.system, t, y, self.tolerance, self.tolerance);
    }
}

impl BetweenImpacts for BodiesReference {
    type Contact = BodiesEvent;

    fn touch(&mut self) -> &mut Option<(BodiesEvent, f64)> {
        &mut self.touch
    }

    fn pending(&mut self) -> &mut Option<Stop> {
        &mut self.pending
    }

    fn time(&self) -> f64 {
        self.solver.t()
    }

    fn bounce(&mut self, event: BodiesEvent, at: f64) -> Result<(), Stop> {
        match event {
            BodiesEvent::Touch(contact) => BodiesReference::bounce(self, contact, at),
            BodiesEvent::Release {
                contact,
                pushing_until,
            } => {
                self.release(contact, pushing_until, at);
                Ok(())
            }
            BodiesEvent::Blade {
                knife_edge,
                consistent_until,
            } => {
                self.change_blade(knife_edge, consistent_until, at);
                Ok(())
            }
            BodiesEvent::Kink => {
                self.restart_at_kink(at);
                Ok(())
            }
        }
    }

    fn step(&mut self) -> Result<(), Stop> {
        BodiesReference::step(self)
    }
}
