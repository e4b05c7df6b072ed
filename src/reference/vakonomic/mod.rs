//! The vakonomic motion of section 4: the Euler–Lagrange equations of Λ = L + λ_ν f^ν with the
//! multipliers λ as unknowns, integrated by DOP853 from the nonholonomic motion's initial
//! positions and velocities; and, on the same machinery, the Lagrange–d'Alembert (nonholonomic)
//! equations with multipliers, so that the two principles differ only in the terms that λ brings.
//!
//! # Derivation
//!
//! A chart q ∈ R⁴ gives the positions r1(q), r2(q), their Jacobian J = ∂(r1, r2)/∂q (4×4) and
//! the constraints f = A(q) q̇ ∈ R². With W = diag(m1, m1, m2, m2), F = (F1, F2) and
//! L = ½ q̇ᵀ M q̇ − V, M = Jᵀ W J, Lagrange's identity gives
//! d/dt ∂T/∂q̇ − ∂T/∂q = Jᵀ W (J q̈ + J̇ q̇), so that, with Λ = L + λᵀ A q̇,
//!
//! ```text
//! M q̈ + Aᵀ λ̇ = Jᵀ (F − W J̇ q̇) + (Gᵀ − Ȧᵀ) λ,     G = ∂(A q̇)/∂q,  Ȧ = Σ_k q̇_k ∂A/∂q_k
//! A q̈        = −Ȧ q̇                               (f = 0 kept by its derivative)
//! ```
//!
//! a 6×6 linear system for (q̈, λ̇), solved at every evaluation; every derivative is analytic.
//! The nonholonomic equations are the same system with (Gᵀ − Ȧᵀ)λ dropped and −λ̇ read as the
//! multiplier μ of the ideal reactions Aᵀμ.
//!
//! Charts ([`Chart`]):
//!
//! - `XiPhiR2`, the paper's first choice q = (ξ, φ, x2, y2): r1 = r2 − ξ e_r and
//!   f = (ẋ2 − ξ̇ cos φ, ẏ2 − ξ̇ sin φ) = v2 − ξ̇ e_r;
//! - `XiPhiR1`, the paper's alternative (4.7), q = (ξ, φ, x1, y1): r2 = r1 + ξ e_r and
//!   f = (ẋ1 − ξφ̇ sin φ, ẏ1 + ξφ̇ cos φ) = v1 + ξφ̇ e_φ. Since v1 = v2 − ξ̇ e_r − ξφ̇ e_φ this is
//!   the same function on the velocity space as the first choice's f, so the two charts have the
//!   same multipliers λ and must give the same motion;
//! - `Cartesian`, q = (x1, y1, x2, y2) with the knife edges f = (v1·e_r, v2·e_φ) (the same
//!   constraints, f_first = f_r e_r + f_φ e_φ, so its multipliers are (λ·e_r, λ·e_φ)).
//!
//! Written out in the fork's variables (λ_r = λ·e_r, λ_φ = λ·e_φ, u = ξφ̇), on the constraints
//! v1 = −u e_φ, v2 = ξ̇ e_r, the vakonomic equations are
//!
//! ```text
//! m2 ξ̈ = F2·e_r + φ̇ λ_φ                       (nonholonomic: m2 ξ̈ = F2·e_r)
//! m1 u̇ = −F1·e_φ − (ξ̇/ξ) λ_φ                  (nonholonomic: m1 u̇ = −F1·e_φ)
//! d/dt (λ + m1 v1 + m2 v2) = F1 + F2              (the x2, y2 equations: the paper's (4.3))
//!   i.e. λ̇_r = F1·e_r − m1 u φ̇,   λ̇_φ = F2·e_φ − m2 ξ̇ φ̇ − φ̇ λ_r − (ξ̇/ξ) λ_φ
//! ```
//!
//! The λ terms are the paper's λ_ν γ^ν_α of (4.5): λ3 sin φ − λ4 cos φ = −λ_φ. Without forces
//! (4.3) integrates to λ = C − p, p = ∂L/∂(ẋ2, ẏ2) = m1 v1 + m2 v2, the total momentum (the
//! paper prints λ = C − v2, dropping m1 v1; in the alternative chart it prints C − v1, dropping
//! m2 v2, which happens to give the right λ_φ since v2·e_φ = 0). Along a nonholonomic motion
//! λ_φ = C·e_φ + m1 u, and the motions coincide iff λ_φ φ̇ = λ_φ ξ̇ = 0: with φ̇ ≠ 0 that needs
//! C·e_φ(t) = −m1 u for all t, impossible while φ turns. So φ = const (M1 at rest) is a
//! vakonomic motion, and the circle ξ̇ = 0, φ̇ ≠ 0 is not, for any multipliers.
//!
//! Energy: λ·f is linear in the velocities, so the energy function q̇·∂Λ/∂q̇ − Λ is T + V, and
//! it is conserved (Λ does not depend on t).
//!
//! Initial multipliers ([`Multipliers`]): λ(0) = 0 (the `vakonomic` method), or λ(0) = C − p(0)
//! with a stated C; [`Multipliers::paper_form`] takes C = m1 v1(0), so λ(0) = −m2 v2(0): the
//! paper's printed λ3 = C1 − ẋ2, λ4 = C2 − ẏ2 with C1 = C2 = 0, the choice that makes the
//! paper's condition (4.6), λ_φ = 0, hold at t = 0 on any data.

mod chart;
mod equations;
mod fit;
mod search;

use nalgebra::Vector2;

pub use chart::Chart;
pub use equations::{Equations, Principle};
pub use fit::{
    AlongNonholonomic, EquationFit, Positions, fit_along_nonholonomic, vakonomic_positions,
};
pub use search::{Search, search_lambda0};

use super::track::Track;
use crate::fork::{Masses, PaperCoords};
use crate::method::{Method, Sample, Stop};
use crate::scenario::Scenario;

/// rtol = atol of the `vakonomic` method.
pub const VAKONOMIC_TOLERANCE: f64 = 1e-12;

/// The choice of the initial multipliers λ(0), in the convention of the paper's first chart
/// (f = v2 − ξ̇ e_r; the alternative chart has the same λ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Multipliers {
    /// λ(0) = 0.
    Zero,
    /// λ(0) = C − p(0), p = m1 v1 + m2 v2 = ∂L/∂(ẋ2, ẏ2): the form (4.3) integrates to.
    Integral {
        /// The constant C.
        c: Vector2<f64>,
    },
    /// λ(0) given.
    Given(Vector2<f64>),
}

impl Multipliers {
    /// λ(0) = C − p(0) with C = m1 v1(0), i.e. λ(0) = −m2 v2(0): the paper's printed
    /// λ = C − v2 with C = 0, which satisfies (4.6) at t = 0.
    pub fn paper_form(masses: &Masses, initial: &PaperCoords) -> Self {
        Self::Integral {
            c: masses.m1 * initial.to_state().v1,
        }
    }

    /// λ(0) for a start at `initial`.
    pub fn initial(&self, masses: &Masses, initial: &PaperCoords) -> Vector2<f64> {
        match *self {
            Self::Zero => Vector2::zeros(),
            Self::Integral { c } => {
                let s = initial.to_state();
                c - (masses.m1 * s.v1 + masses.m2 * s.v2)
            }
            Self::Given(l) => l,
        }
    }
}

fn equations_xi(eq: &Equations, y: &[f64; 10]) -> (f64, f64) {
    eq.xi_and_rate(y)
}

/// A motion by either principle in any chart, from `initial` with multipliers `lambda0` (first
/// chart's convention), at rtol = atol = `tolerance`.
pub fn track(
    eq: Equations,
    initial: &PaperCoords,
    lambda0: Vector2<f64>,
    tolerance: f64,
) -> Track<10, Equations> {
    Track::new(
        eq,
        eq.initial_state(initial, lambda0),
        tolerance,
        equations_xi,
    )
}

/// The `vakonomic` method: the vakonomic equations by DOP853 with dense output.
pub struct Vakonomic {
    track: Track<10, Equations>,
}

impl Vakonomic {
    /// At the scenario's initial state, in the paper's first chart, λ(0) = 0, at
    /// [`VAKONOMIC_TOLERANCE`].
    pub fn new(scenario: &Scenario) -> Self {
        Self::with(
            scenario,
            Chart::XiPhiR2,
            Multipliers::Zero,
            VAKONOMIC_TOLERANCE,
        )
    }

    /// With another chart, initial multipliers or tolerance.
    pub fn with(
        scenario: &Scenario,
        chart: Chart,
        multipliers: Multipliers,
        tolerance: f64,
    ) -> Self {
        let eq = Equations::vakonomic(chart, scenario.fork().masses, scenario.fork().forces);
        let lambda0 = multipliers.initial(&scenario.fork().masses, &scenario.fork().initial);
        Self {
            track: track(eq, &scenario.fork().initial, lambda0, tolerance),
        }
    }
}

impl Method for Vakonomic {
    fn advance_to(&mut self, t: f64) -> Result<Sample, Stop> {
        let y = self.track.advance_to(t)?;
        let eq = self.track.system();
        Ok(Sample::fork(t, eq.fork_state(&y), eq.constraint_forces(&y)))
    }

    fn steps(&self) -> u64 {
        self.track.steps()
    }
}
