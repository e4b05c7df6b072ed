//! Where the masses meet, every method stops within one step of the predicted time and says so.

use nhfork::fork::MEETING_FRACTION;
use nhfork::method::StopReason;
use nhfork::methods::all_methods;
use nhfork::run::run_method;

#[test]
fn every_reference_method_stops_within_one_step_of_the_meeting() {
    let s = crate::common::comparison("collapse.toml");
    assert!(s.fork().initial.xi_dot < 0.0);
    let t_star = s.fork().initial.xi / -s.fork().initial.xi_dot;
    assert!(t_star < s.duration, "the meeting must fall inside the run");
    // `vakonomic` solves other equations (section 4's), whose masses do not meet here.
    for m in all_methods()
        .iter()
        .filter(|m| m.engine.is_none() && m.name != "vakonomic")
    {
        let run = run_method(&s, m);
        let stop = run
            .stop
            .as_ref()
            .unwrap_or_else(|| panic!("{} did not stop", m.name));
        let StopReason::MassesMeet { xi, t_meet } = stop.reason else {
            panic!("{}: {stop}", m.name)
        };
        // The meeting distance is ξ0 · MEETING_FRACTION, reached just before t*.
        let t_meet_exact = t_star * (1.0 - MEETING_FRACTION);
        assert!(
            stop.t <= t_star && stop.t >= t_meet_exact - s.dt - 1e-12,
            "{}: stopped at {} for t* = {t_star}",
            m.name,
            stop.t
        );
        assert!(
            (t_meet - t_star).abs() <= s.dt,
            "{}: predicted {t_meet} for t* = {t_star}",
            m.name
        );
        // Stopped near the meeting, not early: measured ξ 1e-6 (chaplygin, closed form) and 5e-4
        // (rk4, mclachlan-perlmutter); bound 2e-3.
        assert!(xi > 0.0 && xi < 2e-3, "{}: ξ = {xi}", m.name);
        assert!(
            run.samples
                .iter()
                .all(|smp| smp.state.is_finite() && smp.t <= stop.t)
        );
        let last = run.samples.last().unwrap().t;
        assert!(
            last >= t_star - s.sample_every - s.dt,
            "{}: last sample at {last}",
            m.name
        );
        assert!(stop.to_string().contains("masses meet"), "{stop}");
    }
}

#[test]
fn every_engine_method_stops_with_a_report_before_the_masses_meet() {
    let s = crate::common::comparison("collapse.toml");
    let engines: Vec<_> = all_methods()
        .iter()
        .filter(|m| m.engine.is_some())
        .collect();
    assert!(engines.len() >= 4);
    for m in engines {
        let run = run_method(&s, m);
        let stop = run
            .stop
            .as_ref()
            .unwrap_or_else(|| panic!("{} did not stop", m.name));
        // The meeting itself, or (Chetayev's formulation) the rank loss that the unresolved
        // spin of M1 about M2 causes in the last steps before it.
        match &stop.reason {
            StopReason::MassesMeet { xi, .. } => assert!(*xi > 0.0, "{}: ξ = {xi}", m.name),
            StopReason::LostRank { .. } => {
                assert!(m.name.contains("chetayev"), "{}: {stop}", m.name)
            }
            _ => panic!("{}: {stop}", m.name),
        }
        // Fails on a spurious early stop or one long after t* = 2: measured 1.998 to 2.085.
        assert!(stop.t > 1.9 && stop.t < 2.3, "{}: {stop}", m.name);
        assert!(run.samples.iter().all(|smp| smp.state.is_finite()
            && smp.fork_state().unwrap().xi() > 0.0
            && smp.t <= stop.t));
    }
}
