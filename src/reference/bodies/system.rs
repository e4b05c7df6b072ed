//! The bodies' equations as the integrator's system, with the contacts it holds active and
//! the blades' modes, keeping a rank loss for the caller.

use std::cell::RefCell;

use nalgebra::DVector;

use crate::bodies::{
    BladeMode, BodiesScene, Contact, RankLoss, holding, rhs, rhs_in_contact, rhs_skidding,
};
use crate::reference::dop853::Dynamics;

/// [`crate::bodies::rhs`] as a [`Dynamics`]: on a rank loss the derivative is NaN (the stepper
/// retries smaller steps, then gives up) and the loss is kept, so that the reference reports it
/// instead of the integrator's failure.
pub struct BodiesSystem {
    scene: BodiesScene,
    /// The contacts held as rows ([`crate::bodies::rhs_in_contact`]); none: [`rhs`].
    active: Vec<Contact>,
    /// Each knife edge's mode ([`crate::bodies::rhs_skidding`] while one skids).
    modes: Vec<BladeMode>,
    rank_loss: RefCell<Option<RankLoss>>,
}

impl BodiesSystem {
    /// The equations of `scene`.
    pub fn new(scene: BodiesScene) -> Self {
        Self {
            modes: holding(&scene),
            scene,
            active: Vec::new(),
            rank_loss: RefCell::new(None),
        }
    }

    /// The scene.
    pub fn scene(&self) -> &BodiesScene {
        &self.scene
    }

    /// The contacts held active.
    pub fn active(&self) -> &[Contact] {
        &self.active
    }

    /// Holds `c` active from now on.
    pub fn activate(&mut self, c: Contact) {
        self.active.push(c);
    }

    /// Lets `c` go.
    pub fn release(&mut self, c: Contact) {
        self.active.retain(|&o| o != c);
    }

    /// Each knife edge's mode.
    pub fn modes(&self) -> &[BladeMode] {
        &self.modes
    }

    /// The knife edges' modes from now on (one per knife edge).
    pub fn set_modes(&mut self, modes: Vec<BladeMode>) {
        debug_assert_eq!(modes.len(), self.scene.knife_edges().len());
        self.modes = modes;
    }

    /// The rank loss met since the last call, if any.
    pub fn take_rank_loss(&self) -> Option<RankLoss> {
        self.rank_loss.borrow_mut().take()
    }
}

impl Dynamics<DVector<f64>> for BodiesSystem {
    fn derivative(&self, y: &DVector<f64>) -> DVector<f64> {
        let rate = if self.modes.iter().any(|m| m.skids()) {
            rhs_skidding(&self.scene, &self.active, &self.modes, y)
        } else if self.active.is_empty() {
            rhs(&self.scene, y)
        } else {
            rhs_in_contact(&self.scene, &self.active, y)
        };
        rate.unwrap_or_else(|loss| {
            self.rank_loss.borrow_mut().get_or_insert(loss);
            DVector::from_element(y.len(), f64::NAN)
        })
    }
}
