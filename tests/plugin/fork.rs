//! The fork in rapier built from the model's types, without a scenario.

use nalgebra::Vector2;
use nhfork::engine::f64::fork::RapierForks;
use nhfork::engine::{RapierSettings, Scheme};
use nhfork::fork::{Forces, Integrals, Masses, PaperCoords, Residuals, Spring};

#[test]
fn a_fork_from_the_model_keeps_its_knife_edges_and_xi_phi_dot_under_a_spring() {
    // The paper's data with spring.toml's spring (k = 4, L = 1): the spring is along the rod,
    // so it changes ξ̇ and leaves u = ξφ̇ a first integral.
    let initial = PaperCoords {
        x1: -0.5,
        y1: -0.5,
        xi: 1.0,
        phi: 0.0,
        xi_dot: 1.0,
        u: 1.0,
    }
    .to_state();
    let forces = Forces {
        gravity: Vector2::zeros(),
        spring: Some(Spring {
            stiffness: 4.0,
            rest_length: 1.0,
        }),
    };
    let masses = Masses { m1: 1.0, m2: 1.0 };
    let settings = RapierSettings::default();
    let scheme = Some(Scheme::Geometric);
    let mut world = RapierForks::from_model(masses, forces, &initial, &settings, scheme, 0.001, 1);
    let (mut worst_knife, mut worst_u, mut lowest_xi_dot) = (0.0f64, 0.0f64, f64::INFINITY);
    for _ in 0..2000 {
        world.step().unwrap();
        let s = world.state(0);
        worst_knife = worst_knife.max(Residuals::of(&s).max_knife());
        worst_u = worst_u.max((Integrals::of(&s).xi_phi_dot - 1.0).abs());
        lowest_xi_dot = lowest_xi_dot.min(s.xi_dot());
    }
    // Measured over t ∈ [0, 2] at dt = 0.001: knife edges 2.8e-16, u drift 2.0e-8, lowest ξ̇
    // −0.99999992 (the spring reverses the radial motion).
    assert!(worst_knife < 9e-16, "{worst_knife:e}");
    assert!(worst_u < 7e-8, "{worst_u:e}");
    assert!(lowest_xi_dot < 0.0, "{lowest_xi_dot}");
}
