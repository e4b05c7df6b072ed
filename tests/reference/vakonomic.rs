//! The vakonomic equations of section 4: constraints and energy kept to the integrator's
//! accuracy, the same motion in every chart, the hand-derived form, the nonholonomic motion as a
//! solution where (and only where) it is one, and the method in the run loop.

use nalgebra::Vector2;
use nhfork::fork::{Forces, Masses, PaperCoords, Residuals, Spring, e_phi, e_r};
use nhfork::method::{Method, StopReason};
use nhfork::methods::MethodName;
use nhfork::reference::dop853::System;
use nhfork::reference::vakonomic::{
    Chart, Equations, Multipliers, fit_along_nonholonomic, search_lambda0, track,
    vakonomic_positions,
};
use nhfork::reference::{Adaptive, ClosedForm, Vakonomic};
use nhfork::run::{run_method, run_scenario};
use nhfork::scenario::Scenario;

use crate::common::{PAPER, Rng, scenario, text};

const CHARTS: [Chart; 3] = [Chart::XiPhiR2, Chart::XiPhiR1, Chart::Cartesian];
const CIRCLE: [f64; 6] = [1.0, 0.0, 0.0, 1.0, -0.5, -0.5];
const LINE: [f64; 6] = [1.0, 1.0, 0.5, 0.0, -0.5, -0.5];

fn coords([xi, xi_dot, phi, phi_dot, x1, y1]: [f64; 6]) -> PaperCoords {
    PaperCoords {
        x1,
        y1,
        xi,
        phi,
        xi_dot,
        u: xi * phi_dot,
    }
}

/// Random data whose masses stay apart over [0, 5].
fn random_data(rng: &mut Rng) -> [f64; 6] {
    loop {
        let d = [
            rng.range(0.5, 2.0),
            rng.range(-0.3, 1.2),
            rng.range(-3.0, 3.0),
            rng.range(-1.5, 1.5),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ];
        if d[0] + 5.0 * d[1] > 0.3 * d[0] {
            return d;
        }
    }
}

fn inertial(d: [f64; 6], methods: &str) -> Scenario {
    scenario(&text(
        d,
        &format!("duration = 5.0\ndt = 0.001\nsample_every = 0.01\nmethods = [{methods}]"),
        "",
    ))
}

fn with_forces(rest: &str) -> Scenario {
    scenario(&text(
        PAPER,
        "duration = 5.0\ndt = 0.001\nsample_every = 0.01\nmethods = [\"chaplygin\", \"vakonomic\"]",
        rest,
    ))
}

/// The scenes for the conservation checks: inertial (paper, circle) and with forces.
fn scenes() -> Vec<Scenario> {
    vec![
        inertial(PAPER, "\"vakonomic\""),
        inertial(CIRCLE, "\"vakonomic\""),
        with_forces("[bodies]\nm1 = 1.0\nm2 = 2.5\n[forces]\ngravity = [0.3, -0.5]\n"),
        with_forces("[forces]\nspring = { stiffness = 4.0, rest_length = 1.0 }\n"),
    ]
}

#[test]
fn the_vakonomic_motion_keeps_its_constraints_and_its_energy() {
    for s in scenes() {
        let e0 = s
            .fork()
            .forces
            .energy(&s.fork().masses, &s.fork().initial_state());
        for mult in [
            Multipliers::Zero,
            Multipliers::paper_form(&s.fork().masses, &s.fork().initial),
            Multipliers::Given(Vector2::new(0.7, -1.3)),
        ] {
            let mut m = Vakonomic::with(&s, Chart::XiPhiR2, mult, 1e-12);
            let (mut knife, mut energy) = (0.0f64, 0.0f64);
            let mut moved = 0.0f64;
            for k in 0..=s.sample_intervals() {
                let x = m.advance_to(s.sample_time(k)).expect("no stop");
                knife = knife.max(Residuals::of(x.fork_state().unwrap()).max_knife());
                energy = energy.max(
                    (s.fork()
                        .forces
                        .energy(&s.fork().masses, x.fork_state().unwrap())
                        - e0)
                        .abs()
                        / e0.abs(),
                );
                moved =
                    moved.max((x.fork_state().unwrap().r1 - s.fork().initial_state().r1).norm());
            }
            println!(
                "{} {mult:?}: constraint {knife:.2e}, energy {energy:.2e}",
                s.name
            );
            // Measured at most 2.5e-11 (constraint) and 2.6e-11 (energy); bounds 1e-10.
            assert!(knife <= 1e-10, "{}: {knife:e}", s.name);
            assert!(energy <= 1e-10, "{}: {energy:e}", s.name);
            assert!(moved > 0.1, "the motion is not trivial");
        }
    }
}

/// The constraints f = A q̇ of the state vector itself, in every chart, and the energy.
#[test]
fn every_chart_keeps_f_and_the_energy() {
    let (m, f) = (Masses { m1: 1.3, m2: 0.8 }, Forces::default());
    let p = coords(PAPER);
    for chart in CHARTS {
        let eq = Equations::vakonomic(chart, m, f);
        let mut tr = track(eq, &p, Vector2::new(0.4, 0.2), 1e-12);
        let y0 = eq.initial_state(&p, Vector2::new(0.4, 0.2));
        let e0 = eq.energy(&y0);
        // Fails if initial_state does not put f = A q̇ at zero (measured 0). Along the motion,
        // measured 1.5e-12 (f) and 2.8e-12 (energy); bounds 1e-10.
        assert!(eq.constraints(&y0).norm() < 1e-15);
        for k in 1..=50 {
            let y = tr.advance_to(0.1 * k as f64).unwrap();
            assert!(eq.constraints(&y).norm() <= 1e-10, "{chart:?}");
            assert!((eq.energy(&y) - e0).abs() <= 1e-10 * e0, "{chart:?}");
        }
    }
}

#[test]
fn the_two_charts_of_the_paper_and_the_cartesian_one_give_one_vakonomic_motion() {
    let mut rng = Rng(5);
    let masses = Masses { m1: 0.7, m2: 1.6 };
    let forces = Forces {
        gravity: Vector2::new(0.2, -0.4),
        spring: Some(Spring {
            stiffness: 2.0,
            rest_length: 1.2,
        }),
    };
    let mut cases = vec![(coords(PAPER), Masses::default(), Forces::default())];
    for _ in 0..4 {
        cases.push((
            coords(random_data(&mut rng)),
            Masses::default(),
            Forces::default(),
        ));
    }
    cases.push((coords(PAPER), masses, forces));
    for (p, m, f) in cases {
        // With these forces the vakonomic masses meet at t ≈ 3.7.
        let times = if f.is_inertial() {
            [1.0, 2.0, 5.0]
        } else {
            [0.5, 1.0, 2.0]
        };
        let l0 = Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let runs: Vec<Vec<_>> = CHARTS
            .iter()
            .map(|&c| {
                let eq = Equations::vakonomic(c, m, f);
                let mut tr = track(eq, &p, l0, 1e-12);
                times
                    .iter()
                    .map(|&t| {
                        let y = tr.advance_to(t).expect("no stop");
                        (eq.fork_state(&y), eq.multipliers(&y))
                    })
                    .collect()
            })
            .collect();
        for other in &runs[1..] {
            for ((a, la), (b, lb)) in runs[0].iter().zip(other) {
                let d = (a.r1 - b.r1).norm().max((a.r2 - b.r2).norm());
                // Fails if one chart's equations differ. Measured 7.1e-12 (positions), 5.8e-12
                // (velocities), 8.5e-12 (λ); bounds 1e-9.
                assert!(d <= 1e-9, "{d:e}");
                assert!((a.v1 - b.v1).norm().max((a.v2 - b.v2).norm()) <= 1e-9);
                assert!((la - lb).norm() <= 1e-9, "λ {la} vs {lb}");
            }
        }
        // Not the nonholonomic motion (λ(0) is generic): measured at least 0.13 apart.
        let nh = Equations::nonholonomic(Chart::XiPhiR2, m, f);
        let mut tr = track(nh, &p, Vector2::zeros(), 1e-12);
        let y = tr.advance_to(times[2]).unwrap();
        assert!((nh.fork_state(&y).r1 - runs[0][2].0.r1).norm() > 1e-3);
    }
}

/// The generic 6×6 system in the paper's first chart against the equations written out in the
/// module documentation, at random states on the constraints with random λ and forces.
#[test]
fn the_generic_equations_are_the_hand_derived_ones() {
    let mut rng = Rng(11);
    for _ in 0..50 {
        let masses = Masses {
            m1: rng.range(0.5, 2.0),
            m2: rng.range(0.5, 2.0),
        };
        let forces = Forces {
            gravity: Vector2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)),
            spring: Some(Spring {
                stiffness: rng.range(0.0, 5.0),
                rest_length: rng.range(0.5, 1.5),
            }),
        };
        let p = coords(random_data(&mut rng));
        let lam = Vector2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let (er, ep) = (e_r(p.phi), e_phi(p.phi));
        let s = p.to_state();
        let (f1, f2) = forces.at(&masses, s.r1, s.r2);
        let (m1, m2) = (masses.m1, masses.m2);
        let (xi, xd, u) = (p.xi, p.xi_dot, p.u);
        let pd = u / xi;
        let (lr, lp) = (lam.dot(&er), lam.dot(&ep));
        let for_principle = |vak: bool| {
            let k = if vak { 1.0 } else { 0.0 };
            let xi_dd = (f2.dot(&er) + k * pd * lp) / m2;
            let u_d = (-f1.dot(&ep) - k * xd / xi * lp) / m1;
            let phi_dd = (u_d - xd * pd) / xi;
            (xi_dd, phi_dd, u_d)
        };
        for vak in [false, true] {
            let eq = if vak {
                Equations::vakonomic(Chart::XiPhiR2, masses, forces)
            } else {
                Equations::nonholonomic(Chart::XiPhiR2, masses, forces)
            };
            let y = eq.initial_state(&p, lam);
            let d = eq.rhs(&y);
            let (xi_dd, phi_dd, _) = for_principle(vak);
            // v2 = ξ̇ e_r, so a2 = ξ̈ e_r + ξ̇ φ̇ e_φ.
            let a2 = xi_dd * er + xd * pd * ep;
            // Measured 6.2e-16 relative; bound 1e-12.
            let tol = 1e-12 * (1.0 + d.iter().map(|v| v.abs()).fold(0.0, f64::max));
            assert!((d[4] - xi_dd).abs() <= tol, "ξ̈ {} vs {xi_dd}", d[4]);
            assert!((d[5] - phi_dd).abs() <= tol, "φ̈ {} vs {phi_dd}", d[5]);
            assert!((Vector2::new(d[6], d[7]) - a2).norm() <= tol);
            if vak {
                // λ̇_r = F1·e_r − m1 u φ̇ and λ̇_φ = F2·e_φ − m2 ξ̇ φ̇ − φ̇ λ_r − (ξ̇/ξ) λ_φ, rotated.
                let dlr = f1.dot(&er) - m1 * u * pd;
                let dlp = f2.dot(&ep) - m2 * xd * pd - pd * lr - xd / xi * lp;
                let ldot = (dlr - pd * lp) * er + (dlp + pd * lr) * ep;
                assert!((Vector2::new(d[8], d[9]) - ldot).norm() <= tol, "λ̇");
                // The x2, y2 equations: d/dt (λ + m1 v1 + m2 v2) = F1 + F2.
                let (_, _, u_d) = for_principle(true);
                let a1 = -u_d * ep + u * pd * er;
                let momentum_rate = m1 * a1 + m2 * a2;
                assert!((ldot + momentum_rate - f1 - f2).norm() <= tol);
            } else {
                // Fails if the nonholonomic equations let λ evolve.
                assert_eq!([d[8], d[9]], [0.0, 0.0]);
            }
        }
    }
}

#[test]
fn the_nonholonomic_equations_in_every_chart_are_the_actual_motion() {
    let mut rng = Rng(3);
    let mut data = vec![PAPER, CIRCLE, LINE];
    data.extend((0..3).map(|_| random_data(&mut rng)));
    for d in data {
        let s = inertial(d, "\"closed-form\"");
        let exact = ClosedForm::new(&s);
        for chart in CHARTS {
            let eq = Equations::nonholonomic(chart, s.fork().masses, s.fork().forces);
            let mut tr = track(eq, &s.fork().initial, Vector2::zeros(), 1e-12);
            for k in 1..=50 {
                let t = 0.1 * k as f64;
                let x = eq.fork_state(&tr.advance_to(t).unwrap());
                let e = exact.state_at(t);
                let err = (x.r1 - e.r1).norm().max((x.r2 - e.r2).norm());
                // Measured 3.3e-11; bound 1e-9.
                assert!(err <= 1e-9, "{chart:?} {d:?} t = {t}: {err:e}");
            }
        }
    }
    // With forces: against the reduced equations.
    let s = with_forces(
        "[bodies]\nm2 = 1.5\n[forces]\ngravity = [0.0, -0.5]\nspring = { stiffness = 4.0, rest_length = 1.0 }\n",
    );
    let mut reduced = Adaptive::new(&s, 1e-12);
    for chart in CHARTS {
        let eq = Equations::nonholonomic(chart, s.fork().masses, s.fork().forces);
        let mut tr = track(eq, &s.fork().initial, Vector2::zeros(), 1e-12);
        let y = tr.advance_to(5.0).unwrap();
        let x = eq.fork_state(&y);
        let r = reduced
            .advance_to(5.0)
            .unwrap()
            .fork_state()
            .copied()
            .unwrap();
        // Fails if a chart applies the forces differently. Measured 1.8e-10; bound 1e-9.
        assert!((x.r1 - r.r1).norm().max((x.r2 - r.r2).norm()) <= 1e-9);
    }
}

/// Where the claims say the actual motion is vakonomic (φ = const, ξ̇ = 0) and where they say
/// it is not: it solves the vakonomic equations on the line, and not on the circle (the
/// paper's claim fails there) nor on general data; the residual is the same in every chart.
#[test]
fn the_actual_motion_solves_the_vakonomic_equations_on_the_line_only() {
    let times: Vec<f64> = (0..=100).map(|k| 0.05 * k as f64).collect();
    let (m, f) = (Masses::default(), Forces::default());
    let mut rng = Rng(9);
    let mut lines = vec![LINE];
    let mut circles = vec![CIRCLE];
    let mut general = vec![PAPER];
    for _ in 0..3 {
        let mut d = random_data(&mut rng);
        d[3] = 0.0;
        lines.push(d);
        d = random_data(&mut rng);
        d[1] = 0.0;
        circles.push(d);
        general.push(random_data(&mut rng));
    }
    let fit = |d: [f64; 6], chart| {
        fit_along_nonholonomic(chart, m, f, &coords(d), &times, 1e-12).expect("no stop")
    };
    for d in lines {
        for chart in CHARTS {
            let r = fit(d, chart);
            // Measured 1e-32 (the fit is exact on the line); bound 1e-10.
            assert!(
                r.rms <= 1e-10 && r.max <= 1e-10,
                "line {d:?} {chart:?}: {r:?}"
            );
        }
    }
    for d in circles.into_iter().chain(general) {
        let rs: Vec<f64> = CHARTS.iter().map(|&c| fit(d, c).rms).collect();
        println!("{d:?}: residual {rs:?}");
        // Measured: residual at least 6.6e-3, charts agreeing to 1.7e-11 relative.
        assert!(rs[0] > 1e-3, "{d:?}: {rs:?}");
        for r in &rs[1..] {
            assert!(
                (r - rs[0]).abs() <= 1e-8 * rs[0],
                "chart-independent: {rs:?}"
            );
        }
    }
}

/// On the line, any λ(0) along the rod keeps the vakonomic motion on the actual one; a λ(0)
/// across the rod does not.
#[test]
fn on_the_line_lambda_along_the_rod_gives_the_actual_motion() {
    let s = inertial(LINE, "\"closed-form\"");
    let exact = ClosedForm::new(&s);
    let times = [1.0, 2.0, 5.0];
    let (m, f, p) = (s.fork().masses, s.fork().forces, s.fork().initial);
    for (l0, parts) in [
        (0.0 * e_r(p.phi), false),
        (-2.0 * e_r(p.phi), false),
        (1.5 * e_r(p.phi), false),
        (0.3 * e_phi(p.phi), true),
    ] {
        let v = vakonomic_positions(Chart::XiPhiR2, m, f, &p, l0, &times, 1e-12).unwrap();
        let d = v
            .iter()
            .zip(times)
            .map(|((r1, r2), t)| {
                let e = exact.state_at(t);
                (r1 - e.r1).norm().max((r2 - e.r2).norm())
            })
            .fold(0.0, f64::max);
        // Measured 1.1e-14 along the rod, 1.25 across it; threshold 1e-6.
        assert_eq!(d > 1e-6, parts, "λ(0) = {l0}: {d:e}");
    }
}

/// The circle is not a stationary point of the action among the curves that satisfy the
/// constraints with the same ends (the paper says it is): ξ = ξ0 + ε a(t), φ and everything else
/// as on the circle, M2 moved by ṙ2 = ξ̇ e_r, with a(0) = a(T) = 0 and ∫ ȧ e_r dt = 0 so that
/// M2 ends where it started. Every such curve satisfies both knife edges, and
/// dS/dε = m1 ω² ξ0 ∫ a dt ≠ 0.
#[test]
fn the_circle_is_not_a_stationary_point_of_the_action() {
    let (xi0, omega, phi0, t_end) = (1.0, 1.0, 0.0, 5.0);
    let (m1, m2) = (1.0, 1.0);
    let n = 4000;
    let h = t_end / n as f64;
    let simpson = |g: &dyn Fn(f64) -> f64| {
        (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * g(i as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    let pi = std::f64::consts::PI;
    let basis = |k: f64, t: f64| {
        (
            (k * pi * t / t_end).sin(),
            k * pi / t_end * (k * pi * t / t_end).cos(),
        )
    };
    // The 2×3 conditions ∫ ȧ_k e_r dt = 0 and a combination c that meets them.
    let rows: Vec<Vector2<f64>> = (1..=3)
        .map(|k| {
            let k = k as f64;
            Vector2::new(
                simpson(&|t| basis(k, t).1 * (phi0 + omega * t).cos()),
                simpson(&|t| basis(k, t).1 * (phi0 + omega * t).sin()),
            )
        })
        .collect();
    let c = nalgebra::Vector3::new(rows[0].x, rows[1].x, rows[2].x)
        .cross(&nalgebra::Vector3::new(rows[0].y, rows[1].y, rows[2].y));
    let a = |t: f64| {
        (0..3)
            .map(|k| c[k] * basis(k as f64 + 1.0, t).0)
            .sum::<f64>()
    };
    let a_dot = |t: f64| {
        (0..3)
            .map(|k| c[k] * basis(k as f64 + 1.0, t).1)
            .sum::<f64>()
    };
    // M2's displacement at the end, per unit ε: zero. Fails if a, ȧ do not use the basis the
    // conditions were built on. Measured 5.4e-15 |c|; bound 1e-10 |c|.
    let end = Vector2::new(
        simpson(&|t| a_dot(t) * (phi0 + omega * t).cos()),
        simpson(&|t| a_dot(t) * (phi0 + omega * t).sin()),
    );
    assert!(end.norm() <= 1e-10 * c.norm(), "{end}");
    // The varied curve satisfies both knife edges by its construction (v2 = ξ̇ e_r,
    // v1 = −ξ φ̇ e_φ), so they are not checked.
    let eps = 1e-3;
    let action = |eps: f64| {
        simpson(&|t| {
            let (xi, xi_dot) = (xi0 + eps * a(t), eps * a_dot(t));
            0.5 * m1 * (xi * omega).powi(2) + 0.5 * m2 * xi_dot * xi_dot
        })
    };
    let ds = (action(eps) - action(-eps)) / (2.0 * eps);
    let predicted = m1 * omega * omega * xi0 * simpson(&a);
    println!(
        "dS/dε = {ds:e} (predicted {predicted:e}), |c| = {:e}",
        c.norm()
    );
    // Fails if the derivation of dS/dε dropped a term. Measured 3.5e-13 relative; bound 1e-8.
    assert!((ds - predicted).abs() <= 1e-8 * predicted.abs());
    assert!(ds.abs() > 1e-2 * c.norm(), "{ds:e}");
}

#[test]
fn the_search_finds_the_line_and_no_lambda_for_the_paper() {
    let times: Vec<f64> = (1..=50).map(|k| 0.1 * k as f64).collect();
    for (d, coincide) in [(LINE, true), (PAPER, false)] {
        let s = inertial(d, "\"closed-form\"");
        let exact = ClosedForm::new(&s);
        let reference: Vec<_> = times
            .iter()
            .map(|&t| {
                let e = exact.state_at(t);
                (e.r1, e.r2)
            })
            .collect();
        let r = search_lambda0(
            s.fork().masses,
            s.fork().forces,
            &s.fork().initial,
            &times,
            &reference,
            (-3.0, 3.0),
            7,
            1e-12,
        );
        println!("{d:?}: {r:?}");
        // (λ(0) inside the box is not checked: the search clamps to it.) Measured residual
        // 3.8e-15 on the line, 0.036 on the paper's data.
        if coincide {
            assert!(r.residual <= 1e-12, "{r:?}");
        } else {
            assert!(r.residual > 1e-3, "{r:?}");
            // No worse than λ(0) = 0, which is on the grid.
            let zero = vakonomic_positions(
                Chart::XiPhiR2,
                s.fork().masses,
                s.fork().forces,
                &s.fork().initial,
                Vector2::zeros(),
                &times,
                1e-12,
            )
            .unwrap();
            let rms0 = (zero
                .iter()
                .zip(&reference)
                .map(|((a1, a2), (b1, b2))| (a1 - b1).norm_squared() + (a2 - b2).norm_squared())
                .sum::<f64>()
                / times.len() as f64)
                .sqrt();
            assert!(r.residual < rms0, "{} vs {rms0}", r.residual);
        }
    }
}

#[test]
fn the_method_runs_in_the_loop_and_stops_where_its_masses_meet() {
    // On a line with ξ̇0 < 0 the vakonomic motion is the actual one, and its masses meet at 2.
    let s = scenario(&text(
        [1.0, -0.5, 0.3, 0.0, 0.0, 0.0],
        "duration = 3.0\ndt = 0.001\nsample_every = 0.01\nmethods = [\"closed-form\", \"vakonomic\"]",
        "",
    ));
    let run = run_method(&s, MethodName::find("vakonomic").unwrap());
    let stop = run.stop.expect("stops");
    let StopReason::MassesMeet { t_meet, .. } = stop.reason else {
        panic!("{stop}")
    };
    // Measured 2e-6 off; bound 1e-5.
    assert!((t_meet - 2.0).abs() <= 1e-5, "{t_meet}");
    assert!(run.samples.iter().all(|x| x.state.is_finite()));
    // Through run_scenario, with the same table and metrics as every method.
    let s = inertial(LINE, "\"closed-form\", \"vakonomic\"");
    let run = run_scenario(&s);
    let m = &run.metrics()[1];
    // Measured 1.1e-14; bound 1e-12.
    assert!(m.max_position_error.unwrap() <= 1e-12);
    let s = inertial(PAPER, "\"closed-form\", \"vakonomic\"");
    let run = run_scenario(&s);
    let m = &run.metrics()[1];
    // Measured 1.24 apart and orthogonality 0.93.
    assert!(
        m.max_position_error.unwrap() > 0.5,
        "the motions part on the paper's data"
    );
    // It reports the forces its motion needs: not perpendicular to the knife edges.
    assert!(m.max_reaction_orthogonality.unwrap() > 0.1);
}
