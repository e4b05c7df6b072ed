//! The impact law of ideal constraints for the fork: what a frictionless wall does to the two
//! masses when one of their disks touches it, with the knife edges taking their share of the
//! impulse (Simbody's impulse model; Cortés, de León, Martín de Diego & Martínez 2001).
//!
//! With u = (v1, v2) ∈ R⁴, M = diag(m1, m1, m2, m2), A the two knife-edge rows
//! (v1 · e_r = 0, v2 · e_φ = 0) and G the contact row (n on the touching mass),
//!
//! - W = M⁻¹ − M⁻¹Aᵀ(A M⁻¹Aᵀ)⁻¹A M⁻¹, the inverse mass seen through the knife edges;
//! - u⁺ = u⁻ − (1 + e) (G u⁻)/(G W Gᵀ) · W Gᵀ.
//!
//! It keeps A u⁺ = 0 and, at e = 1, the kinetic energy. For the fork W is block diagonal,
//! (1/m1) e_φ e_φᵀ for M1 and (1/m2) e_r e_rᵀ for M2, each mass free along one line only. So
//! when M1 touches (G = [nᵀ, 0]), with v1⁻ = w e_φ: G W Gᵀ = (n·e_φ)²/m1 and
//! W Gᵀ = ((n·e_φ)/m1) e_φ, hence v1⁺ = v1⁻ − (1 + e) w e_φ = −e v1⁻ and v2⁺ = v2⁻,
//! whatever the wall's direction: the knife edge turns the wall's push into a reversal along
//! the blade. Likewise M2 touching reverses v2 alone: v2⁺ = −e v2⁻. The kinetic energy after
//! is T − (1 − e²) m_k |v_k⁻|²/2. A projection of an unconstrained bounce onto the knife
//! edges would instead give w⁺ = w⁻(1 − (1 + e)(n·e_φ)²), equal only head-on.
//!
//! When n is perpendicular to the touching mass's line (G W Gᵀ = 0) the allowed motion cannot
//! change the gap, so G u⁻ = 0 too: the disk grazes the wall and nothing happens.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Matrix4x2, RowVector4, Vector2, Vector4};

use super::{ForkState, Masses};

/// Which mass touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Touching {
    /// M1, the mass whose blade lies across the rod.
    M1,
    /// M2, the mass whose blade lies along the rod.
    M2,
}

/// Why there is no impact to apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoImpact {
    /// The disk is not closing on the wall (G u⁻ ≥ 0).
    Separating,
    /// The wall's normal is perpendicular to the line the mass may move along: the knife
    /// edges keep the gap's rate at zero (G W Gᵀ below round-off).
    Grazing,
}

/// One impact in a method's run: when, which disk on which wall, and the kinetic energy
/// around it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactEvent {
    /// When.
    pub t: f64,
    /// Which mass.
    pub touching: Touching,
    /// Which wall (its index in the scene's list).
    pub wall: usize,
    /// Where the disk touches the wall.
    pub point: Vector2<f64>,
    /// Kinetic energy just before and just after.
    pub energy_before: f64,
    /// See `energy_before`.
    pub energy_after: f64,
}

/// The velocities just after an impact, and the impulse the wall gave.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    /// M1's velocity after.
    pub v1: Vector2<f64>,
    /// M2's velocity after.
    pub v2: Vector2<f64>,
    /// The wall's impulse along its normal (≥ 0).
    pub impulse: f64,
}

/// The knife-edge rows A (2 × 4) of the fork at `state`: v1 · e_r = 0, v2 · e_φ = 0.
pub fn knife_rows(state: &ForkState) -> Matrix2x4<f64> {
    let er = (state.r2 - state.r1).normalize();
    let ep = Vector2::new(-er.y, er.x);
    Matrix2x4::new(er.x, er.y, 0.0, 0.0, 0.0, 0.0, ep.x, ep.y)
}

/// W = M⁻¹ − M⁻¹Aᵀ(A M⁻¹Aᵀ)⁻¹A M⁻¹ at `state`, computed as N (Nᵀ M N)⁻¹ Nᵀ with N the
/// allowed directions (e_φ for M1, e_r for M2): the same matrix without the subtraction, whose
/// round-off (1e-16 of M⁻¹) would otherwise dominate G W Gᵀ for walls nearly along a blade's
/// normal.
pub fn constrained_inverse_mass(masses: &Masses, state: &ForkState) -> Matrix4<f64> {
    let er = (state.r2 - state.r1).normalize();
    let ep = Vector2::new(-er.y, er.x);
    let n = Matrix4x2::new(ep.x, 0.0, ep.y, 0.0, 0.0, er.x, 0.0, er.y);
    let reduced = Matrix2::new(masses.m1, 0.0, 0.0, masses.m2);
    n * reduced.try_inverse().expect("positive masses") * n.transpose()
}

/// The impact of `touching`'s disk on a wall of unit normal `normal` (into the free side), with
/// restitution `e`, at `state`.
pub fn impact(
    masses: &Masses,
    state: &ForkState,
    touching: Touching,
    normal: Vector2<f64>,
    e: f64,
) -> Result<Impact, NoImpact> {
    let g = match touching {
        Touching::M1 => RowVector4::new(normal.x, normal.y, 0.0, 0.0),
        Touching::M2 => RowVector4::new(0.0, 0.0, normal.x, normal.y),
    };
    let u = Vector4::new(state.v1.x, state.v1.y, state.v2.x, state.v2.y);
    let closing = (g * u)[0];
    let w = constrained_inverse_mass(masses, state);
    let wg = w * g.transpose();
    let gwg = (g * wg)[0];
    let scale = match touching {
        Touching::M1 => 1.0 / masses.m1,
        Touching::M2 => 1.0 / masses.m2,
    };
    if gwg <= 1e-14 * scale {
        return Err(NoImpact::Grazing);
    }
    if closing >= 0.0 {
        return Err(NoImpact::Separating);
    }
    let impulse = -(1.0 + e) * closing / gwg;
    let after = u + wg * impulse;
    Ok(Impact {
        v1: Vector2::new(after[0], after[1]),
        v2: Vector2::new(after[2], after[3]),
        impulse,
    })
}
