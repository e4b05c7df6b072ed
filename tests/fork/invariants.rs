use nalgebra::Vector2;
use nhfork::fork::{Forces, Integrals, Masses, PaperCoords, Residuals, Spring, reactions};
use nhfork::reference::Chaplygin;

fn state() -> PaperCoords {
    PaperCoords {
        x1: 0.2,
        y1: 0.1,
        xi: 1.3,
        phi: 0.7,
        xi_dot: 0.6,
        u: -0.8,
    }
}

#[test]
fn states_built_on_the_constraints_satisfy_them_and_the_paper_orthogonality() {
    let r = Residuals::of(&state().to_state());
    // Fails if to_state and Residuals disagree on e_r, e_φ. Measured 5.6e-17; bound 1e-15.
    assert!(
        r.knife1.abs() < 1e-15 && r.knife2.abs() < 1e-15 && r.orthogonality.abs() < 1e-15,
        "{r:?}"
    );
    let mut off = state().to_state();
    off.v1 += Vector2::new(0.1, 0.0);
    assert!(Residuals::of(&off).max_knife() > 1e-3);
}

#[test]
fn first_integrals_read_back_the_paper_velocities() {
    let p = state();
    let i = Integrals::of(&p.to_state());
    // Measured 0; bound 1e-15.
    assert!((i.xi_dot - p.xi_dot).abs() < 1e-15);
    assert!((i.xi_phi_dot - p.u).abs() < 1e-15);
    assert!((i.xi2_phi_dot - p.xi * p.u).abs() < 1e-15);
}

/// m a = F + R along the motion: the accelerations of the Chaplygin equations, mapped to the
/// masses, match the applied forces plus the reactions; and the reactions are perpendicular.
#[test]
fn reactions_close_newtons_law_along_the_chaplygin_motion() {
    let masses = Masses { m1: 1.5, m2: 0.7 };
    let forces = Forces {
        gravity: Vector2::new(0.3, -2.0),
        spring: Some(Spring {
            stiffness: 3.0,
            rest_length: 0.9,
        }),
    };
    let eq = Chaplygin { masses, forces };
    let p = state();
    let h = 1e-5;
    // Central differences of the velocities along the exact flow (one tiny RK step each way).
    let flow = |y: [f64; 6], h: f64| {
        let k1 = eq.rhs(&y);
        let y2: [f64; 6] = std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]);
        let k2 = eq.rhs(&y2);
        let y3: [f64; 6] = std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]);
        let k3 = eq.rhs(&y3);
        let y4: [f64; 6] = std::array::from_fn(|i| y[i] + h * k3[i]);
        let k4 = eq.rhs(&y4);
        PaperCoords::from_array(std::array::from_fn(|i| {
            y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        }))
        .to_state()
    };
    let (plus, minus) = (flow(p.to_array(), h), flow(p.to_array(), -h));
    let a1 = (plus.v1 - minus.v1) / (2.0 * h);
    let a2 = (plus.v2 - minus.v2) / (2.0 * h);
    let s = p.to_state();
    let (f1, f2) = forces.at(&masses, s.r1, s.r2);
    let (r1, r2) = reactions(&masses, &forces, &s);
    // The differences' error, h² and ε / h: measured 2.7e-10 (M1) and 2.2e-10 (M2); bound 9e-10.
    assert!(
        (masses.m1 * a1 - f1 - r1).norm() < 9e-10,
        "M1: {:?}",
        masses.m1 * a1 - f1 - r1
    );
    assert!(
        (masses.m2 * a2 - f2 - r2).norm() < 9e-10,
        "M2: {:?}",
        masses.m2 * a2 - f2 - r2
    );
    // reactions() builds R1 along e_r and R2 along e_φ, so R1 · R2 = 0 by construction; the
    // forces the motion needs, m a − F from the differences, must be perpendicular.
    let (n1, n2) = (masses.m1 * a1 - f1, masses.m2 * a2 - f2);
    // Measured 3.5e-10 (|m a − F| ≈ 1); bound 1.1e-9.
    assert!(n1.dot(&n2).abs() < 1.1e-9, "{:e}", n1.dot(&n2));
    assert!(
        r1.norm() > 0.1 && r2.norm() > 0.1,
        "the test needs non-trivial reactions"
    );
}

#[test]
fn energy_counts_gravity_and_the_spring() {
    let masses = Masses { m1: 2.0, m2: 1.0 };
    let forces = Forces {
        gravity: Vector2::new(0.0, -10.0),
        spring: Some(Spring {
            stiffness: 4.0,
            rest_length: 1.0,
        }),
    };
    let s = PaperCoords {
        x1: 0.0,
        y1: 1.0,
        xi: 2.0,
        phi: 0.0,
        xi_dot: 1.0,
        u: 1.0,
    }
    .to_state();
    // T = (2·1 + 1·1)/2 = 1.5; V = 2·10·1 + 1·10·1 + 4·1/2 = 32.
    assert!((forces.energy(&masses, &s) - 33.5).abs() < 1e-12);
}
