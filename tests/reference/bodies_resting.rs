//! Resting and sliding contact in the bodies' reference: the sleigh of slide.toml held on its
//! floor while it pushes and released where it would pull, its sliding phase against the
//! sleigh on the floor's line, and bounces that accumulate into rest instead of a stop.

use nalgebra::Vector2;
use nhfork::bodies::{BodiesScene, BodiesState, Contact, contact_gap, contacts, normal_forces};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;
use nhfork::reference::bounce::IMPACT_TIME_TOLERANCE;
use nhfork::reference::dop853::System;
use nhfork::reference::track::Track;

use crate::common::{comparison, scenario};
use crate::sleigh::times;

/// Each sample of a run of the reference: the time, the state, the contacts held then.
struct Run {
    scene: BodiesScene,
    samples: Vec<(f64, BodiesState, Vec<Contact>)>,
    reference: BodiesReference,
}

/// The reference over the file's duration, at samples every 0.01 s.
fn run(s: &nhfork::scenario::Scenario) -> Run {
    let b = s.bodies();
    let mut reference = BodiesReference::new(b.scene.clone(), &b.start, REFERENCE_TOLERANCE);
    let samples = times(s.duration)
        .map(|t| {
            let state = reference.advance_to(t).unwrap_or_else(|e| panic!("{e:?}"));
            (t, state, reference.active_contacts().to_vec())
        })
        .collect();
    Run {
        scene: b.scene.clone(),
        samples,
        reference,
    }
}

#[test]
fn the_slide_is_held_while_it_pushes_and_released_where_it_would_pull() {
    let r = run(&comparison("slide.toml"));
    let floor = contacts(&r.scene)[0];
    let (mut worst_gap, mut least_force, mut held) = (0.0f64, f64::INFINITY, 0);
    for (_, s, active) in r.samples.iter().filter(|(_, _, a)| !a.is_empty()) {
        held += 1;
        worst_gap = worst_gap.max(contact_gap(&r.scene, s, floor).abs());
        least_force = least_force.min(normal_forces(&r.scene, s, active).unwrap()[0]);
    }
    // Measured: held at 543 of the 601 samples, its gap at most 4.52e-15 m (4.55e-15 at the
    // steps' ends), its normal force at least 0.018 (just before the release). The gap's
    // bound is the one asked of an active contact, 1e-9 m: what the integration resolves.
    assert!(held > 400, "{held}");
    assert!(
        worst_gap < 1e-9 && r.reference.max_contact_gap() < 1e-9,
        "{worst_gap:e}"
    );
    assert!(least_force >= 0.0, "{least_force}");
    // Held from the e = 0 landing (t = 0.19), released at t = 4.427, held again at the next
    // landing (t = 4.80).
    let activations = r.reference.activations();
    assert_eq!(activations.len(), 2, "{activations:?}");
    let impacts: Vec<f64> = r.reference.impacts().iter().map(|i| i.t).collect();
    assert!(activations.iter().zip(&impacts).all(|(a, t)| a.1 == *t));
    let [release] = r.reference.releases() else {
        panic!("{:?}", r.reference.releases());
    };
    let [lo, hi] = release.bracket;
    assert!(hi - lo <= IMPACT_TIME_TOLERANCE && hi > lo, "{lo} {hi}");
    assert!(lo > activations[0].1 && hi < activations[1].1, "{lo}");
    // The normal force, recomputed at the bracket's ends: pushing, then not.
    let [before, after] = release
        .states
        .clone()
        .map(|s| normal_forces(&r.scene, &s, &release.active).unwrap()[0]);
    assert!(before > 0.0 && after <= 0.0, "{before:e} {after:e}");
    the_gap_opens_after(&r, floor, hi, activations[1].1);
}

/// Between the release at `from` and the landing at `to`, the gap grows from 0 over the
/// first samples and stays open.
fn the_gap_opens_after(r: &Run, floor: Contact, from: f64, to: f64) {
    let flight: Vec<f64> = (r.samples.iter())
        .filter(|(t, _, _)| *t > from && *t < to)
        .map(|(_, s, _)| contact_gap(&r.scene, s, floor))
        .collect();
    // Measured: 38 samples in flight, the gap rising to 9.1e-4 m.
    assert!(flight.len() > 30, "{flight:?}");
    assert!(flight.iter().all(|g| *g > 0.0), "{flight:?}");
    assert!(
        flight.windows(2).take(10).all(|w| w[1] > w[0]),
        "{flight:?}"
    );
}

/// The sleigh on the floor's line y = ρ (vy = 0): x, θ and vx, with ω = −vx sin θ / a from its
/// blade (a knife edge at (−a, 0), blade (1, 0): −sin θ vx + cos θ vy − a ω = 0). Its
/// multiplier λ, from the constraint's rate −cos θ ω vx − sin θ ẍ − a θ̈ = 0 with
/// m ẍ = m g_x − λ sin θ and I θ̈ = −a λ, is (g_x sin θ + ω vx cos θ)/(sin²θ/m + a²/I); the
/// floor holds m g_y + λ cos θ + μ = 0.
#[derive(Clone, Copy)]
struct SleighOnLine {
    mass: f64,
    inertia: f64,
    arm: f64,
    gravity: Vector2<f64>,
}

impl SleighOnLine {
    /// (ω, λ) at (θ, vx).
    fn omega_lambda(&self, theta: f64, vx: f64) -> (f64, f64) {
        let (sin, cos) = theta.sin_cos();
        let omega = -vx * sin / self.arm;
        let stiffness = sin * sin / self.mass + self.arm * self.arm / self.inertia;
        (omega, (self.gravity.x * sin + omega * vx * cos) / stiffness)
    }

    /// The floor's normal force μ = −m g_y − λ cos θ.
    fn normal_force(&self, theta: f64, vx: f64) -> f64 {
        -self.mass * self.gravity.y - self.omega_lambda(theta, vx).1 * theta.cos()
    }
}

impl System<3> for SleighOnLine {
    fn rhs(&self, y: &[f64; 3]) -> [f64; 3] {
        let [_, theta, vx] = *y;
        let (omega, lambda) = self.omega_lambda(theta, vx);
        [vx, omega, self.gravity.x - lambda * theta.sin() / self.mass]
    }
}

#[test]
fn the_slide_on_the_floor_is_the_sleigh_on_its_line() {
    let file = comparison("slide.toml");
    let r = run(&file);
    let body = &r.scene.bodies()[0];
    let line = SleighOnLine {
        mass: body.mass,
        inertia: body.inertia,
        arm: -r.scene.knife_edges()[0].point.x,
        gravity: r.scene.gravity(),
    };
    let sliding: Vec<_> = (r.samples.iter())
        .skip_while(|(_, _, a)| a.is_empty())
        .take_while(|(_, _, a)| !a.is_empty())
        .collect();
    let (t0, s0, _) = sliding[0];
    let b0 = s0.bodies[0];
    let mut exact = Track::unstopped(line, [b0.position.x, b0.angle, b0.velocity.x], 1e-14);
    let mut worst = [0.0f64; 3];
    for (t, s, active) in &sliding {
        let b = s.bodies[0];
        let [x, theta, vx] = exact.advance_to(t - t0).unwrap();
        let force = normal_forces(&r.scene, s, active).unwrap()[0];
        let errors = [
            (b.position.x - x).abs().max((b.angle - theta).abs()),
            (b.velocity.x - vx).abs().max(b.velocity.y.abs()),
            (force - line.normal_force(b.angle, b.velocity.x)).abs(),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    // Measured over the 423 samples of the first slide (t = 0.20 to 4.42): x and θ within
    // 1.87e-11 of the line's (integrated at 1e-14), velocities 3.53e-12, the normal force
    // 3.93e-12 from the line's at the reference's own states (off the blade by its drift);
    // bounds 3× those.
    let [position, velocity, force] = worst;
    assert!(sliding.len() > 400, "{}", sliding.len());
    assert!(
        position < 5.6e-11 && velocity < 1.1e-11 && force < 1.2e-11,
        "{worst:?}"
    );
}

/// A disk of radius 0.2 dropped from 0.8 above a floor at e = 0.5, under g = (0, −1).
const DROPPED_DISK: &str = r#"
system = "bodies"
name = "dropped-disk"
duration = 6.0
dt = 0.001
sample_every = 0.01
methods = ["chaplygin"]

[[body]]
name = "disk"
mass = 1.0
inertia = 0.02
position = [0.0, 1.0]
angle = 0.0
velocity = [0.3, 0.0]
omega = 0.0
radius = 0.2

[forces]
gravity = [0.0, -1.0]

[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]

[contacts]
restitution = 0.5

[tolerances.chaplygin]
max_constraint_violation = 1e-14
"#;

#[test]
fn bounces_that_accumulate_come_to_rest_and_stay() {
    let r = run(&scenario(DROPPED_DISK));
    let floor = contacts(&r.scene)[0];
    // A fall of 0.8 at g = 1 takes √1.6; the bounces after, 2 √1.6 e / (1 − e) more: they end by
    // 3√1.6 = 3.7947. The contact is held once a bounce would rise less than 1e-9 m.
    let end = 3.0 * 1.6f64.sqrt();
    let [(_, at)] = r.reference.activations() else {
        panic!("{:?}", r.reference.activations());
    };
    assert!(*at < end && *at > end - 1e-3, "{at} against {end}");
    let rest: Vec<_> = r.samples.iter().filter(|(t, _, _)| *t > *at).collect();
    let (mut gap, mut normal_speed) = (0.0f64, 0.0f64);
    for (_, s, active) in &rest {
        assert_eq!(active, &[floor]);
        gap = gap.max(contact_gap(&r.scene, s, floor).abs());
        normal_speed = normal_speed.max(s.bodies[0].velocity.y.abs());
    }
    // Measured: held at t = 3.79458, the 15th impact; over the 221 samples of rest the gap at
    // most 2.8e-17 m, the normal speed 0, and the disk slides on at vx = 0.3 exactly (no
    // friction). The gap's bound is the one asked of an active contact.
    assert!(rest.len() > 200, "{}", rest.len());
    assert!(
        gap < 1e-9 && normal_speed < 1e-15,
        "{gap:e} {normal_speed:e}"
    );
    assert!(
        rest.iter()
            .all(|(_, s, _)| (s.bodies[0].velocity.x - 0.3).abs() < 1e-15)
    );
    assert!(r.reference.releases().is_empty());
}

#[test]
fn scenes_without_resting_contact_hold_nothing() {
    for file in [
        "train.toml",
        "trailer.toml",
        "roller-racer.toml",
        "pendulum.toml",
    ] {
        let r = run(&comparison(file));
        let reference = &r.reference;
        assert!(reference.activations().is_empty(), "{file}");
        assert!(reference.releases().is_empty(), "{file}");
        assert_eq!(reference.max_contact_gap(), 0.0, "{file}");
    }
}
