use nhfork::fork::Integrals;
use nhfork::method::Method;
use nhfork::reference::{Adaptive, REFERENCE_TOLERANCE};

use crate::common::{PAPER, scenario, text};

fn run(forces: &str) -> (nhfork::scenario::Scenario, Vec<nhfork::method::Sample>) {
    let s = scenario(&text(
        PAPER,
        "duration = 5.0\ndt = 0.01\nsample_every = 0.01",
        forces,
    ));
    let mut m = Adaptive::new(&s, REFERENCE_TOLERANCE);
    let samples = (0..=s.sample_intervals())
        .map(|k| m.advance_to(s.sample_time(k)).unwrap())
        .collect();
    (s, samples)
}

#[test]
fn chaplygin_holds_the_first_integrals_without_forces() {
    let (s, samples) = run("");
    let i0 = Integrals::of(&s.fork().initial_state());
    // Fails if the right-hand side lets ξ̇ or ξφ̇ change without forces. Measured 2.2e-16 for
    // both; bound 1e-10. (The knife edges are not checked: the sample is built on them.)
    for smp in &samples {
        let i = Integrals::of(smp.fork_state().unwrap());
        assert!((i.xi_dot - i0.xi_dot).abs() < 1e-10, "t = {}", smp.t);
        assert!(
            (i.xi_phi_dot - i0.xi_phi_dot).abs() < 1e-10,
            "t = {}",
            smp.t
        );
    }
}

#[test]
fn chaplygin_conserves_energy_with_gravity_and_with_the_spring() {
    for forces in [
        "[forces]\ngravity = [0.3, -0.7]",
        "[forces]\nspring = { stiffness = 4.0, rest_length = 1.0 }",
    ] {
        let (s, samples) = run(forces);
        let e0 = s
            .fork()
            .forces
            .energy(&s.fork().masses, &s.fork().initial_state());
        for smp in &samples {
            let e = s
                .fork()
                .forces
                .energy(&s.fork().masses, smp.fork_state().unwrap());
            // Fails if the equations' forces are not the energy's. Measured 2.2e-11 (gravity),
            // 1.5e-11 (spring); bound 7e-11.
            assert!(
                ((e - e0) / e0).abs() < 7e-11,
                "{forces}: t = {}: {e} vs {e0}",
                smp.t
            );
        }
        let moved = samples
            .iter()
            .map(|m| (m.fork_state().unwrap().r1 - samples[0].fork_state().unwrap().r1).norm())
            .fold(0.0, f64::max);
        assert!(moved > 0.5, "{forces}: the scene must move");
    }
}

#[test]
fn spring_keeps_xi_phi_dot_and_makes_xi_harmonic() {
    let (s, samples) = run("[forces]\nspring = { stiffness = 4.0, rest_length = 1.0 }");
    for smp in &samples {
        let i = Integrals::of(smp.fork_state().unwrap());
        // Fails if the spring acts across the rod (on u) or with the wrong stiffness (on ξ).
        // Measured 6.7e-16 and 7.4e-12; bounds 1e-10 and 3e-11.
        assert!((i.xi_phi_dot - s.fork().initial.u).abs() < 1e-10);
        // ξ = L + (ξ̇0 / ω) sin ωt with ω = 2.
        let xi = 1.0 + 0.5 * (2.0 * smp.t).sin();
        assert!(
            (smp.fork_state().unwrap().xi() - xi).abs() < 3e-11,
            "t = {}",
            smp.t
        );
    }
}

#[test]
fn gravity_with_the_paper_data_makes_the_masses_meet_near_0_90() {
    let s = scenario(&text(
        PAPER,
        "duration = 2.0\ndt = 0.001\nsample_every = 0.001",
        "[forces]\ngravity = [0.0, -9.81]",
    ));
    let run = nhfork::run::run_method(&s, nhfork::methods::reference_of(&s));
    let stop = run.stop.expect("the masses meet");
    assert!(
        matches!(stop.reason, nhfork::method::StopReason::MassesMeet { .. }),
        "{stop}"
    );
    // The paper's 0.90, to its two decimals; measured 0.90166.
    assert!((stop.t - 0.90).abs() < 0.01, "{stop}");
}
