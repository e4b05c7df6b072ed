//! The bodies in rapier against the bodies' reference (`chaplygin`): the order per halving of
//! dt from 1/60 on every bodies scene, the joints' gaps after every step, and the pendulum
//! against its closed form.

use nhfork::methods::MethodName;
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;

use crate::common::comparison;

/// The bodies' scenes of comparisons/.
const SCENES: [&str; 4] = [
    "train.toml",
    "trailer.toml",
    "roller-racer.toml",
    "pendulum.toml",
];

/// The first step of the order ratios, and how many halvings.
const DT: f64 = 1.0 / 60.0;

/// The scene at step `dt` over [0, 2], sampled every 1/2 s.
fn at_dt(file: &str, dt: f64) -> Scenario {
    let mut s = comparison(file);
    s.dt = dt;
    s.sample_every = 0.5;
    s.duration = 2.0;
    s
}

/// The largest position error of `method` in `s` against its reference, over the samples.
fn error_in(s: &Scenario, method: &str) -> f64 {
    let (m, r) = (
        MethodName::find(method).unwrap(),
        nhfork::methods::reference_of(s),
    );
    let (run, reference) = (run_method(s, m), run_method(s, r));
    assert!(
        run.stop.is_none(),
        "{method} {} dt {}: {:?}",
        s.name,
        s.dt,
        run.stop
    );
    Metrics::of(s, &run, &reference).max_position_error.unwrap()
}

/// The largest position error of `method` in `file` at step `dt`, over [0, 2].
fn error(file: &str, method: &str, dt: f64) -> f64 {
    error_in(&at_dt(file, dt), method)
}

/// The error's ratios per halving from 1/60: e(1/60)/e(1/120), e(1/120)/e(1/240), e(1/240)/e(1/480).
fn ratios(file: &str, method: &str) -> [f64; 3] {
    let e: Vec<f64> = (0..4)
        .map(|k| error(file, method, DT / f64::powi(2.0, k)))
        .collect();
    [e[0] / e[1], e[1] / e[2], e[2] / e[3]]
}

#[test]
fn the_geometric_step_is_second_order_on_every_bodies_scene() {
    // Measured: train 4.000, 4.000, 4.000; trailer 4.000, 4.000, 4.000; roller racer 4.000,
    // 4.000, 4.000; pendulum 4.058, 4.015, 4.004 (e(1/60) = 5.1e-5, 9.2e-5, 8.8e-5, 1.6e-4 m).
    // The pendulum's were 5.34, 3.79, 3.43 when the next step drifted from the projected
    // velocity (src/joints/flavour/carry.rs).
    for file in SCENES {
        let r = ratios(file, "rapier-geometric-f64");
        assert!(r.iter().all(|&x| x >= 3.5), "{file}: {r:?}");
    }
}

#[test]
fn the_geometric_step_stays_second_order_across_impacts_between_movers() {
    // Two knife-edge bodies' disks meeting off-centre, found in the world, the step split
    // at the time of impact. Measured 4.017, 4.008, 4.003 (e(1/60) = 4.0e-5 m).
    let r = ratios("two-sleighs.toml", "rapier-geometric-f64");
    assert!(r.iter().all(|&x| x >= 3.5), "two-sleighs: {r:?}");
}

/// The largest position error of `method` on all of `file` at step `dt`, sampled every 1/10 s.
fn whole_run_error(file: &str, method: &str, dt: f64) -> f64 {
    let mut s = comparison(file);
    (s.dt, s.sample_every) = (dt, 0.1);
    error_in(&s, method)
}

#[test]
fn the_geometric_step_is_second_order_sliding_on_a_floor_and_leaving_it() {
    // slide.toml: dropped at e = 0, held on the floor from the landing, released when the
    // blade's reaction would lift it (t = 4.4272), landing again (4.80); all 6 s. Measured
    // 5.42, 4.12, 4.21 (e = 2.2e-5, 4.1e-6, 1.0e-6, 2.4e-7 m from 1/240).
    let e: Vec<f64> = (0..4)
        .map(|k| {
            whole_run_error(
                "slide.toml",
                "rapier-geometric-f64",
                1.0 / (240.0 * f64::powi(2.0, k)),
            )
        })
        .collect();
    let r = [e[0] / e[1], e[1] / e[2], e[2] / e[3]];
    assert!(r.iter().all(|&x| x >= 3.5), "slide: {e:?} {r:?}");
}

#[test]
fn the_geometric_step_stays_second_order_when_a_plain_body_it_pushed_hits_a_wall() {
    // The puck's wall hit (t = 1.252, 0.72 m from the sleigh) is out of the sleigh's reach:
    // the engine has the joints solve every contact (`set_every_contact`), so that it is found
    // at its time. Measured 4.000, 3.999, 3.999; when rapier bounced it at a step's end they
    // were 3.63, 1.88, 33.1 (the puck's error stuck at 9.7e-5 m from 1/480).
    let r = ratios("push.toml", "rapier-geometric-f64");
    assert!(r.iter().all(|&x| x >= 3.5), "push: {r:?}");
}

#[test]
fn the_projection_and_the_motors_are_first_order() {
    // Measured from 1/60: projection 1.996 to 2.031, motors 1.999 to 2.042 on the knife-edge
    // scenes; 1.925, 1.961, 1.980 (both) on the pendulum.
    for file in SCENES {
        for method in ["rapier-projection-f64", "rapier-motor-f64"] {
            let r = ratios(file, method);
            assert!(
                r.iter().all(|x| (1.8..=2.2).contains(x)),
                "{file} {method}: {r:?}"
            );
        }
    }
}

#[test]
fn the_plugin_and_the_independent_mclachlan_perlmutter_agree() {
    // Two implementations of (4.18) with the revolutes' positions at the step's end and every
    // row's velocity after: the plugin inside rapier and src/reference/bodies/mclachlan apart.
    // Measured at 1/60, their errors differ by 6.2 % (train), 0.3 % (trailer), 13 % (roller
    // racer) and 1e-9 of themselves (pendulum, the revolute alone).
    for file in SCENES {
        let (a, b) = (
            error(file, "rapier-geometric-f64", DT),
            error(file, "mclachlan-perlmutter", DT),
        );
        assert!((a - b).abs() <= 0.2 * a.max(b), "{file}: {a:e} {b:e}");
    }
}

#[test]
fn every_joint_is_closed_to_1e_9_after_every_step() {
    use nhfork::bodies::revolute_gaps;
    use nhfork::engine::Scheme;
    use nhfork::engine::f64::bodies::RapierBodies;
    // Measured, largest over 120 steps of 1/60: geometric 3.6e-14 m (pendulum), projection
    // 1.0e-12 m (roller racer).
    for file in SCENES {
        let s = at_dt(file, DT);
        let scene = &s.bodies().scene;
        for scheme in [Scheme::Geometric, Scheme::Projection] {
            let mut world = RapierBodies::of_scenario(&s, Some(scheme), DT, 1);
            let mut worst = 0.0_f64;
            for _ in 0..120 {
                world.step().unwrap();
                let gaps = revolute_gaps(scene, &world.state());
                worst = gaps.into_iter().fold(worst, f64::max);
            }
            assert!(worst <= 1e-9, "{file} {scheme:?}: {worst:e}");
        }
    }
}

/// K(k), the complete elliptic integral of the first kind, by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    while (a - b).abs() > 1e-16 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

#[test]
fn the_reference_swings_the_pendulum_as_its_closed_form() {
    // The compound pendulum: J θ̈ = −m g l cos θ with J = I + m l², at rest at θ0, swings about
    // θ = −π/2 with amplitude α = π/2 + θ0 and period T = 4 √(J / (m g l)) K(sin(α/2)). At T/2
    // it is at rest at −π − θ0; at T back at θ0. Measured: at most 4.4e-14 rad and
    // 6.3e-14 rad/s.
    let mut s = comparison("pendulum.toml");
    let bob = s.bodies().scene.body_index("bob").unwrap();
    let b = &s.bodies().scene.bodies()[bob];
    let (m, l, theta0) = (b.mass, 0.5, b.angle);
    let j = b.inertia + m * l * l;
    let g = -s.bodies().scene.gravity().y;
    let alpha = std::f64::consts::FRAC_PI_2 + theta0;
    let period = 4.0 * (j / (m * g * l)).sqrt() * elliptic_k((alpha / 2.0).sin());
    s.sample_every = period / 2.0;
    s.duration = period;
    s.dt = period / 2.0;
    let run = run_method(&s, nhfork::methods::registered("chaplygin"));
    let at = |k: usize| run.samples[k].bodies_state().unwrap().bodies[bob];
    let (half, whole) = (at(1), at(2));
    let expected = -std::f64::consts::PI - theta0;
    for (state, angle) in [(half, expected), (whole, theta0)] {
        assert!(
            (state.angle - angle).abs() < 2e-13,
            "{} vs {angle}",
            state.angle
        );
        assert!(state.omega.abs() < 2e-13, "{}", state.omega);
    }
}

#[test]
fn a_train_far_from_the_origin_projects_onto_its_hitches() {
    use nhfork::engine::Scheme;
    use nhfork::engine::f64::bodies::RapierBodies;
    // 30 km out, Φ is known to 8 ε · 3e4 = 5.3e-11 m only: an absolute 1e-12 failed there
    // (the bench's copies, 25 km out, did not converge).
    let s = at_dt("train.toml", DT);
    let b = s.bodies();
    let mut start = b.start.clone();
    for body in &mut start.bodies {
        body.position.x += 3e4;
    }
    for scheme in [Scheme::Projection, Scheme::Geometric] {
        let mut world = RapierBodies::new(&b.scene, &start, &s.rapier, Some(scheme), DT, 1);
        for step in 0..60 {
            world
                .step()
                .unwrap_or_else(|e| panic!("{scheme:?} step {step}: {e}"));
        }
        let gaps = nhfork::bodies::revolute_gaps(&b.scene, &world.state());
        assert!(gaps.iter().all(|g| *g <= 1e-9), "{scheme:?}: {gaps:?}");
    }
}

/// A sleigh with a disk that runs into a wall (e = 1) at t = 1.0 s.
const PUCK: &str = r#"
system = "bodies"
name = "puck"
description = "a sleigh with a disk runs into a wall"
duration = 3.0
dt = 0.001
sample_every = 0.01

[[body]]
name = "sleigh"
mass = 1.0
inertia = 0.05
position = [0.0, 0.0]
angle = 0.3
velocity = [0.9553364891256060, 0.2955202066613396]
omega = 0.5
radius = 0.2

[[knife_edge]]
body = "sleigh"
point = [-0.2, 0.0]
blade = [1.0, 0.0]

[[walls]]
point = [1.2, 0.0]
normal = [-1.0, 0.0]

[contacts]
restitution = 1.0
"#;

#[test]
fn a_bodies_disk_bounces_off_a_wall_in_the_plugins_contact_solve() {
    // Measured at dt = 1e-3 over 3 s: geometric 2.5e-7 m, projection 1.5e-3 m from the
    // reference, which locates the impact to 1e-13 s.
    let s = Scenario::parse(PUCK, "puck.toml").unwrap();
    let reference = run_method(&s, nhfork::methods::reference_of(&s));
    let vx = |r: &nhfork::run::MethodRun| {
        r.samples.last().unwrap().bodies_state().unwrap().bodies[0]
            .velocity
            .x
    };
    assert!(
        vx(&reference) < 0.0,
        "the reference bounced: {}",
        vx(&reference)
    );
    for (method, limit) in [
        ("rapier-geometric-f64", 8e-7),
        ("rapier-projection-f64", 5e-3),
    ] {
        let run = run_method(&s, MethodName::find(method).unwrap());
        assert!(run.stop.is_none(), "{method}: {:?}", run.stop);
        let m = Metrics::of(&s, &run, &reference);
        let error = m.max_position_error.unwrap();
        assert!(error <= limit, "{method}: {error:e}");
        assert!(vx(&run) < 0.0, "{method} bounced");
    }
}
