//! The reference side: solutions of the Chaplygin equations that the engine is checked against.
//!
//! - [`ClosedForm`]: the exact inertial motion;
//! - [`Adaptive`]: DOP853 with dense output, the reference for scenes with forces;
//! - [`Rk4`]: classical RK4 at a fixed step, for comparisons at equal step size;
//! - [`McLachlan`]: McLachlan & Perlmutter's discrete Lagrange–d'Alembert integrator (4.18) at
//!   a fixed step, on the fork in Cartesian coordinates ([`CartesianFork`]), generic over a
//!   [`ConstrainedSystem`];
//! - [`bodies`](mod@bodies): the planar bodies' reference, their equations with multipliers by
//!   DOP853, with impacts;
//! - [`sleigh`](mod@sleigh): the sleigh's reference, closed form and (4.18) as methods;
//! - [`vakonomic`]: the vakonomic motion of the paper's section 4 (Euler–Lagrange equations of
//!   L + λ_ν f^ν), and the nonholonomic equations with multipliers in the same charts.

mod adaptive;
pub mod bodies;
pub mod bounce;
mod cartesian_fork;
mod closed_form;
mod constrained;
pub mod dop853;
mod equations;
mod events;
pub mod mclachlan;
mod rk4;
pub mod sleigh;
pub mod track;
pub mod vakonomic;

pub use adaptive::{Adaptive, REFERENCE_TOLERANCE};
pub use bounce::Bouncing;
pub use cartesian_fork::CartesianFork;
pub use closed_form::ClosedForm;
pub use constrained::ConstrainedSystem;
pub use equations::Chaplygin;
pub use mclachlan::McLachlan;
pub use rk4::Rk4;
pub use vakonomic::{VAKONOMIC_TOLERANCE, Vakonomic};

use crate::fork::{PaperCoords, reactions};
use crate::method::Sample;

/// A sample from paper coordinates, with the reactions of the formula.
fn sample_of(eq: &Chaplygin, t: f64, p: PaperCoords) -> Sample {
    let state = p.to_state();
    Sample::fork(t, state, Some(reactions(&eq.masses, &eq.forces, &state)))
}
