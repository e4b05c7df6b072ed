//! The sleigh's methods for the run loop: its DOP853 reference ([`SleighReference`]) and its
//! closed form ([`crate::sleigh`]) as [`Method`]s, and McLachlan & Perlmutter's (4.18) on the sleigh in
//! q = (x, y, θ) ([`ConstrainedSleigh`], [`SleighMcLachlan`]).

mod adaptive;
mod constrained;
mod mclachlan;

pub use adaptive::SleighReference;
pub use constrained::ConstrainedSleigh;
pub use mclachlan::SleighMcLachlan;

use crate::method::{Method, Sample, Stop};
use crate::scenario::{Scenario, SleighScene};
use crate::sleigh::{SleighClosedForm, SleighForces, SleighState, reaction};

/// A sample of `scene`'s sleigh at `state`, with the reaction of the formula
/// ([`crate::sleigh::reaction`]) under `forces`.
fn formula_sample(
    scene: &SleighScene,
    forces: &SleighForces,
    t: f64,
    state: SleighState,
) -> Sample {
    Sample::sleigh(t, state, Some(reaction(&scene.params, forces, &state)))
}

/// [`SleighReference`] (the six Lagrange–d'Alembert equations by DOP853, sampled by dense
/// output) as a method; each sample carries the formula's reaction at its state.
pub struct SleighChaplygin {
    scene: SleighScene,
    reference: SleighReference,
}

impl SleighChaplygin {
    /// At the scenario's initial state, at rtol = atol = `tolerance`
    /// ([`crate::reference::REFERENCE_TOLERANCE`] for the `chaplygin` method).
    ///
    /// # Panics
    ///
    /// On a fork scenario.
    pub fn new(scenario: &Scenario, tolerance: f64) -> Self {
        let scene = *scenario.sleigh();
        Self {
            reference: SleighReference::new(
                scene.params,
                scene.forces,
                scene.initial_state(),
                tolerance,
            ),
            scene,
        }
    }
}

impl Method for SleighChaplygin {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let state = self.reference.advance_to(t)?;
        Ok(formula_sample(&self.scene, &self.scene.forces, t, state))
    }

    fn steps(&self) -> u64 {
        self.reference.steps()
    }
}

/// [`SleighClosedForm`] (the exact force-free motion) as a method; each sample carries the
/// formula's reaction at its state.
pub struct SleighExact {
    scene: SleighScene,
    exact: SleighClosedForm,
}

impl SleighExact {
    /// At the scenario's initial state.
    ///
    /// # Panics
    ///
    /// On a fork scenario, and on a sleigh with forces (the loader refuses `closed-form` there,
    /// with [`crate::sleigh::ClosedFormRefusal`]'s reason).
    pub fn new(scenario: &Scenario) -> Self {
        let scene = *scenario.sleigh();
        let exact = SleighClosedForm::new(scene.params, scene.forces, &scene.initial)
            .unwrap_or_else(|refusal| panic!("{}: {refusal}", scenario.name));
        Self { scene, exact }
    }
}

impl Method for SleighExact {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let state = self.exact.advance_to(t);
        Ok(formula_sample(
            &self.scene,
            &SleighForces::default(),
            t,
            state,
        ))
    }

    fn steps(&self) -> u64 {
        0
    }
}
