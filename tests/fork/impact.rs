//! The impact law of ideal constraints: its matrix form against the fork's hand-derived
//! reversal, the constraints and the energy after, and the cases with no impact.

use nalgebra::Vector2;
use nalgebra::{Matrix4, Vector4};
use nhfork::fork::{
    ForkState, Masses, NoImpact, PaperCoords, Touching, constrained_inverse_mass, e_phi, e_r,
    impact, kinetic_energy, knife_rows,
};

/// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG), so that failures reproduce.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A random state on the knife edges, random masses, a random unit normal and e.
fn case(rng: &mut Lcg) -> (Masses, PaperCoords, Vector2<f64>, f64) {
    let masses = Masses {
        m1: rng.range(0.2, 5.0),
        m2: rng.range(0.2, 5.0),
    };
    let coords = PaperCoords {
        x1: rng.range(-2.0, 2.0),
        y1: rng.range(-2.0, 2.0),
        xi: rng.range(0.3, 3.0),
        phi: rng.range(-3.0, 3.0),
        xi_dot: rng.range(-2.0, 2.0),
        u: rng.range(-2.0, 2.0),
    };
    let a = rng.range(0.0, std::f64::consts::TAU);
    (
        masses,
        coords,
        Vector2::new(a.cos(), a.sin()),
        rng.range(0.0, 1.0),
    )
}

/// The wall's normal turned, if need be, so that the touching mass closes on it, and moved at
/// least 0.1 rad away from grazing (the impulse grows as 1/(n · blade line): near grazing the
/// round-off of the state's own directions, 1e-16, is amplified by that).
fn closing(normal: Vector2<f64>, v: Vector2<f64>) -> Vector2<f64> {
    let line = v.normalize();
    let mut n = if normal.dot(&v) < 0.0 {
        normal
    } else {
        -normal
    };
    if n.dot(&line).abs() < 0.1 {
        n = (n - 0.2 * line).normalize();
    }
    n
}

#[test]
fn the_matrix_law_reverses_the_touching_mass_along_its_blade_as_derived() {
    // Hand-derived (module docs): v_k⁺ = −e v_k⁻ for the touching mass, the other unchanged,
    // whatever the wall's direction. Measured worst relative difference over 1000 random
    // cases (walls at least 0.1 rad from grazing): 1.23e-14 (M1), 5.8e-15 (M2); bound 3x
    // the worse, 4e-14.
    let mut rng = Lcg(7);
    let mut worst = [0.0f64; 2];
    for _ in 0..1000 {
        let (masses, coords, n, e) = case(&mut rng);
        let s = coords.to_state();
        for (k, touching) in [Touching::M1, Touching::M2].into_iter().enumerate() {
            let (v, other) = if k == 0 { (s.v1, s.v2) } else { (s.v2, s.v1) };
            let n = closing(n, v);
            let after = impact(&masses, &s, touching, n, e).unwrap();
            let (v_after, other_after) = if k == 0 {
                (after.v1, after.v2)
            } else {
                (after.v2, after.v1)
            };
            let scale = v.norm().max(other.norm());
            let off = (v_after + e * v).norm().max((other_after - other).norm()) / scale;
            worst[k] = worst[k].max(off);
        }
    }
    assert!(worst[0] < 4e-14 && worst[1] < 4e-14, "{worst:?}");
}

#[test]
fn after_the_impact_the_knife_edges_hold_and_the_energy_is_as_e_says() {
    // A u⁺ = 0, T⁺ = T at e = 1 and T⁺ = T − (1 − e²) m_k |v_k|²/2 otherwise. Measured
    // worst over 1000 cases: residual 1.9e-15, energy 1.4e-14 (relative to T); bounds 3x,
    // 6e-15 and 5e-14.
    let mut rng = Lcg(11);
    let (mut residual, mut energy) = (0.0f64, 0.0f64);
    for i in 0..1000 {
        let (masses, coords, n, e) = case(&mut rng);
        let e = if i % 2 == 0 { 1.0 } else { e };
        let s = coords.to_state();
        let n = closing(n, s.v1);
        let after = impact(&masses, &s, Touching::M1, n, e).unwrap();
        let s1 = ForkState {
            v1: after.v1,
            v2: after.v2,
            ..s
        };
        let er = e_r(coords.phi);
        residual = residual.max(
            s1.v1
                .dot(&er)
                .abs()
                .max(s1.v2.dot(&e_phi(coords.phi)).abs()),
        );
        let t0 = kinetic_energy(&masses, &s);
        let lost = (1.0 - e * e) * 0.5 * masses.m1 * s.v1.norm_squared();
        energy = energy.max((kinetic_energy(&masses, &s1) - (t0 - lost)).abs() / t0);
        assert!(after.impulse > 0.0);
    }
    assert!(residual < 6e-15, "{residual:e}");
    assert!(energy < 5e-14, "{energy:e}");
}

#[test]
fn the_law_is_not_a_projection_of_the_free_bounce_except_head_on() {
    // M1 moving along e_φ at speed 1 hits a wall at 60° to e_φ: the law gives w⁺ = −e w⁻;
    // a free bounce projected back onto the blade gives w⁻(1 − (1 + e) cos²60°) = 0.5 at
    // e = 1. Head-on (n = −e_φ) the two agree.
    let masses = Masses { m1: 1.0, m2: 1.0 };
    let coords = PaperCoords {
        x1: 0.0,
        y1: 0.0,
        xi: 1.0,
        phi: 0.3,
        xi_dot: 0.0,
        u: -1.0,
    };
    let s = coords.to_state();
    let (ep, er) = (e_phi(coords.phi), e_r(coords.phi));
    assert!((s.v1 - ep).norm() < 1e-15);
    let oblique = -(0.5 * ep + 0.75f64.sqrt() * er);
    let after = impact(&masses, &s, Touching::M1, oblique, 1.0).unwrap();
    // Measured 5.0e-16; bound 1e-15.
    assert!((after.v1 + ep).norm() < 1e-15, "{:?}", after.v1);
    // The projection's 0.5 is this test's arithmetic, not checked; the law is 1.5 from it.
    let projected = 1.0 - 2.0 * oblique.dot(&ep).powi(2);
    assert!((after.v1.dot(&ep) - projected).abs() > 1.0);
    let head_on = impact(&masses, &s, Touching::M1, -ep, 1.0).unwrap();
    assert!((head_on.v1.dot(&ep) - (1.0 - 2.0)).abs() < 1e-15);
}

#[test]
fn a_separating_or_grazing_disk_has_no_impact() {
    let masses = Masses { m1: 1.0, m2: 2.0 };
    let coords = PaperCoords {
        x1: 0.0,
        y1: 0.0,
        xi: 1.0,
        phi: 0.0,
        xi_dot: 1.0,
        u: 1.0,
    };
    let s = coords.to_state();
    // A wall whose free side lies ahead of M1: it moves away from it.
    let away = s.v1.normalize();
    assert_eq!(
        impact(&masses, &s, Touching::M1, away, 1.0),
        Err(NoImpact::Separating)
    );
    // A wall whose normal lies along the rod cannot be reached by M1's motion across it.
    assert_eq!(
        impact(&masses, &s, Touching::M1, e_r(0.0), 1.0),
        Err(NoImpact::Grazing)
    );
    // M2 moves along the rod: a wall across the rod's normal e_φ is grazed.
    assert_eq!(
        impact(&masses, &s, Touching::M2, e_phi(0.0), 0.5),
        Err(NoImpact::Grazing)
    );
}

#[test]
fn w_is_the_issues_formula_computed_without_its_subtraction() {
    // W = M⁻¹ − M⁻¹Aᵀ(A M⁻¹Aᵀ)⁻¹A M⁻¹ against the null-space form the law uses. Measured
    // worst entry difference over 200 random states: 2.2e-16 (of entries up to 1/m ≤ 5);
    // bound 3e-15.
    let mut rng = Lcg(3);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let (masses, coords, _, _) = case(&mut rng);
        let s = coords.to_state();
        let inv = Vector4::new(
            1.0 / masses.m1,
            1.0 / masses.m1,
            1.0 / masses.m2,
            1.0 / masses.m2,
        );
        let m_inv = Matrix4::from_diagonal(&inv);
        let a = knife_rows(&s);
        let g = (a * m_inv * a.transpose()).try_inverse().unwrap();
        let issue = m_inv - m_inv * a.transpose() * g * a * m_inv;
        let ours = constrained_inverse_mass(&masses, &s);
        worst = worst.max((issue - ours).abs().max());
        // And W keeps to the knife edges: A W = 0 (measured 2.2e-16; bound 1e-15).
        assert!((a * ours).abs().max() < 1e-15);
    }
    assert!(worst < 3e-15, "{worst:e}");
}
