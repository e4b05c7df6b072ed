//! The fork model shared by every method: state, constraints, forces, energy, first integrals
//! and reactions. The reference side and the engine side meet here and at [`crate::method`].

mod forces;
mod invariants;
mod meeting;
mod state;

pub use forces::{Forces, Spring, kinetic_energy};
pub use invariants::{Integrals, Residuals, reactions};
pub use meeting::{
    MEETING_FRACTION, UNRESOLVED_FRACTION, contact_ahead, meeting_ahead, meeting_or_unresolved,
};
pub use state::{ForkState, Masses, PaperCoords, e_phi, e_r, unwrap_angle};
