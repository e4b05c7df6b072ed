use nhfork::fork::{PaperCoords, unwrap_angle};

#[test]
fn paper_coordinates_round_trip_through_the_cartesian_state() {
    let p = PaperCoords {
        x1: 0.3,
        y1: -1.2,
        xi: 1.7,
        phi: 2.5,
        xi_dot: -0.4,
        u: 0.9,
    };
    let q = p.to_state().to_paper();
    // Measured 1.1e-16; bound 1e-14.
    for (a, b) in p.to_array().iter().zip(q.to_array()) {
        assert!((a - b).abs() < 1e-14, "{p:?} -> {q:?}");
    }
    assert_eq!(PaperCoords::from_array(p.to_array()), p);
}

#[test]
fn phi_is_unwrapped_next_to_the_previous_angle() {
    let p = PaperCoords {
        x1: 0.0,
        y1: 0.0,
        xi: 1.0,
        phi: 7.0,
        xi_dot: 0.0,
        u: 1.0,
    };
    let s = p.to_state();
    assert!((s.to_paper().phi - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    assert!((s.to_paper_near(6.9).phi - 7.0).abs() < 1e-12);
    // 100 / 2π = 15.9: the turn of 0.1 nearest 100 is 0.1 + 16 · 2π = 100.63.
    let nearest = 0.1 + 16.0 * std::f64::consts::TAU;
    assert!((unwrap_angle(0.1, 100.0) - nearest).abs() < 1e-12);
}
