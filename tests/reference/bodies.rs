//! The planar bodies' reference: one body is the sleigh, a body on a pivot is the compound
//! pendulum, disks colliding at e = 1 keep the energy, and the joints' drift is measured.

use nalgebra::Vector2;
use nhfork::bodies::{
    BodiesScene, BodiesSpec, BodiesState, Body, Contact, Wall, knife_edge_residuals,
    project_velocities, total_energy,
};
use nhfork::method::{Stop, StopReason};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;
use nhfork::reference::dop853::System;
use nhfork::reference::track::Track;
use nhfork::sleigh::{SleighForces, SleighInitial, SleighParams, SleighState};

use crate::bodies::{body, joined_train, knife, moving, revolute};
use crate::common::Rng;
use crate::sleigh::{
    SCHEMA_INITIAL, differences, random_sleigh, reference_run, schema_params, times,
};

/// The sleigh as a scene of one body.
fn sleigh_scene(params: &SleighParams, forces: &SleighForces, start: &SleighState) -> BodiesScene {
    let b = Body {
        velocity: start.velocity(),
        omega: start.omega,
        ..body(
            "sleigh",
            params.mass,
            params.inertia,
            [start.x, start.y],
            start.theta,
        )
    };
    BodiesScene::new(BodiesSpec {
        bodies: vec![b],
        knife_edges: vec![knife(0, params.blade_point.into(), params.blade.into())],
        gravity: forces.gravity,
        ..BodiesSpec::default()
    })
    .unwrap()
}

/// The largest differences in position, heading and velocity between the sleigh's reference
/// and the one-body scene's over the samples of [0, 8].
fn against_sleigh(params: SleighParams, forces: SleighForces, initial: &SleighInitial) -> [f64; 3] {
    let start = initial.to_state(&params);
    let scene = sleigh_scene(&params, &forces, &start);
    let mut bodies =
        BodiesReference::new(scene.clone(), &scene.initial_state(), REFERENCE_TOLERANCE);
    let mut worst = [0.0f64; 3];
    for (t, sleigh) in reference_run(params, forces, start, 8.0) {
        let b = bodies.advance_to(t).unwrap().bodies[0];
        let as_sleigh = SleighState {
            x: b.position.x,
            y: b.position.y,
            theta: b.angle,
            vx: b.velocity.x,
            vy: b.velocity.y,
            omega: b.omega,
        };
        for (w, d) in worst.iter_mut().zip(differences(&sleigh, &as_sleigh)) {
            *w = w.max(d);
        }
    }
    worst
}

#[test]
fn one_body_on_a_knife_edge_is_the_sleigh_reference() {
    let none = SleighForces::default();
    let [position, heading, velocity] = against_sleigh(schema_params(), none, &SCHEMA_INITIAL);
    // Measured on the schema sleigh over 8 s: 5.0e-15 in position, 7.2e-16 in heading, 8.3e-16
    // in velocity (the two right-hand sides round differently); bound twice that.
    assert!(
        position < 1e-14 && heading < 1.5e-15 && velocity < 1.7e-15,
        "{position:e} {heading:e} {velocity:e}"
    );
    let mut rng = Rng(0xB0D1_E500);
    let mut worst = 0.0f64;
    for k in 0..12 {
        let (params, initial) = random_sleigh(&mut rng, k % 2 == 0);
        for gravity in [Vector2::zeros(), Vector2::new(0.3, -0.7)] {
            let d = against_sleigh(params, SleighForces { gravity }, &initial);
            worst = worst.max(d.into_iter().fold(0.0, f64::max));
        }
    }
    // Measured over 12 seeded sleighs, with and without an incline: 1.2e-13 (set 10 on the
    // incline, where C slides 20 m: 6e-15 of the distance); bound twice that.
    assert!(worst < 2.4e-13, "{worst:e}");
}

/// θ̈ = −m g l cos θ / J, J = I + m l²: the compound pendulum, state (θ, θ̇).
#[derive(Clone, Copy)]
struct CompoundPendulum {
    mass: f64,
    inertia: f64,
    arm: f64,
    g: f64,
}

impl System<2> for CompoundPendulum {
    fn rhs(&self, y: &[f64; 2]) -> [f64; 2] {
        let j = self.inertia + self.mass * self.arm * self.arm;
        [y[1], -self.mass * self.g * self.arm * y[0].cos() / j]
    }
}

/// A body on a revolute to a fixed pivot at the origin: its anchor the body point (−l, 0), its
/// centre at l (cos θ, sin θ), under gravity (0, −g).
fn pendulum_scene(p: &CompoundPendulum, theta: f64, omega: f64) -> BodiesScene {
    let centre = p.arm * Vector2::new(theta.cos(), theta.sin());
    let bob = moving(
        body("bob", p.mass, p.inertia, centre.into(), theta),
        (omega * p.arm * Vector2::new(-theta.sin(), theta.cos())).into(),
        omega,
    );
    let pivot = Body {
        fixed: true,
        ..body("pivot", 1.0, 1.0, [0.0, 0.0], 0.0)
    };
    BodiesScene::new(BodiesSpec {
        bodies: vec![pivot, bob],
        revolutes: vec![revolute([0, 1], [[0.0, 0.0], [-p.arm, 0.0]])],
        gravity: Vector2::new(0.0, -p.g),
        ..BodiesSpec::default()
    })
    .unwrap()
}

#[test]
fn a_body_on_a_pivot_is_the_compound_pendulum() {
    let p = CompoundPendulum {
        mass: 1.3,
        inertia: 0.05,
        arm: 0.5,
        g: 9.81,
    };
    let (theta0, omega0) = (0.3, 0.8);
    let scene = pendulum_scene(&p, theta0, omega0);
    let mut bodies =
        BodiesReference::new(scene.clone(), &scene.initial_state(), REFERENCE_TOLERANCE);
    // The 1-dof equation far more tightly: its own error is negligible here.
    let mut exact = Track::unstopped(p, [theta0, omega0], 1e-15);
    let mut worst = [0.0f64; 3];
    for t in times(10.0) {
        let b = bodies.advance_to(t).unwrap().bodies[1];
        let [theta, omega] = exact.advance_to(t).unwrap();
        let centre = p.arm * Vector2::new(theta.cos(), theta.sin());
        let errors = [
            (b.angle - theta).abs(),
            (b.omega - omega).abs(),
            (b.position - centre).norm(),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            *w = w.max(e);
        }
    }
    // Measured over 10 s (430 steps): θ 1.07e-12, ω 3.13e-12, and the centre 7.7e-12 off the
    // exact circle point, as far as the joint itself drifts (7.7e-12); bounds twice those.
    let [theta, omega, centre] = worst;
    assert!(
        theta < 2.2e-12 && omega < 6.3e-12 && centre < 1.55e-11,
        "{worst:?}"
    );
}

/// The largest revolute gap over 10 s, the steps, and the largest |knife-edge residual| at
/// the samples.
fn drift_over_10_s(scene: &BodiesScene) -> (f64, u64, f64) {
    let start = project_velocities(scene, &scene.initial_state())
        .unwrap()
        .state;
    let mut reference = BodiesReference::new(scene.clone(), &start, REFERENCE_TOLERANCE);
    let mut residual = 0.0f64;
    for t in times(10.0) {
        let s = reference.advance_to(t).unwrap();
        residual = knife_edge_residuals(scene, &s)
            .into_iter()
            .fold(residual, |m, r| m.max(r.abs()));
    }
    (reference.max_revolute_gap(), reference.steps(), residual)
}

#[test]
fn the_joints_drift_at_the_integrations_tolerance_and_it_is_reported() {
    let p = CompoundPendulum {
        mass: 1.0,
        inertia: 0.08,
        arm: 0.5,
        g: 1.0,
    };
    let mut chain = pendulum_scene(&p, -0.4, 1.5).bodies().to_vec();
    // A second link hung from the first's far end (body point (0.5, 0)) by its own end.
    let link = |theta: f64| 0.5 * Vector2::new(theta.cos(), theta.sin());
    let tip = chain[1].position + link(-0.4);
    chain.push(moving(
        body("link", 0.6, 0.03, (tip + link(0.2)).into(), 0.2),
        [0.3, -0.2],
        -1.0,
    ));
    let double = BodiesScene::new(BodiesSpec {
        bodies: chain,
        revolutes: vec![
            revolute([0, 1], [[0.0, 0.0], [-0.5, 0.0]]),
            revolute([1, 2], [[0.5, 0.0], [-0.5, 0.0]]),
        ],
        gravity: Vector2::new(0.0, -1.0),
        ..BodiesSpec::default()
    })
    .unwrap();
    let (gap, steps, _) = drift_over_10_s(&double);
    let (train_gap, train_steps, residual) = drift_over_10_s(&joined_train());
    // Measured over 10 s at 1e-12: the double pendulum's joints open to 1.0e-11 (312 steps),
    // the train's hitch to 8.2e-12 (133 steps), its blades to 4.9e-12; bounds twice those.
    // The reference corrects nothing, so the drift is there to be reported (well above 0).
    assert!(gap < 2e-11 && train_gap < 1.65e-11, "{gap:e} {train_gap:e}");
    assert!(gap > 1e-13 && train_gap > 1e-13, "{gap:e} {train_gap:e}");
    assert!(residual < 1e-11, "{residual:e}");
    assert!(steps > 100 && train_steps > 50, "{steps} {train_steps}");
}

/// Two sleighs with disks heading at each other in a box of four walls, at e = 1.
fn colliding_sleighs() -> BodiesScene {
    let sleigh = |name: &str, m: f64, at: [f64; 2], angle: f64, omega: f64, radius: f64| Body {
        radius: Some(radius),
        ..moving(
            body(name, m, 0.05 * m, at, angle),
            [angle.cos(), angle.sin()],
            omega,
        )
    };
    let wall = |p: [f64; 2], n: [f64; 2]| Wall::new(p.into(), n.into()).unwrap();
    BodiesScene::new(BodiesSpec {
        bodies: vec![
            sleigh("left", 1.0, [-1.0, 0.03], 0.0, 0.2, 0.2),
            sleigh("right", 0.8, [1.0, -0.03], std::f64::consts::PI, -0.1, 0.25),
        ],
        knife_edges: vec![
            knife(0, [-0.3, 0.0], [1.0, 0.0]),
            knife(1, [-0.3, 0.0], [1.0, 0.0]),
        ],
        walls: vec![
            wall([-2.5, 0.0], [1.0, 0.0]),
            wall([2.5, 0.0], [-1.0, 0.0]),
            wall([0.0, -1.5], [0.0, 1.0]),
            wall([0.0, 1.5], [0.0, -1.0]),
        ],
        restitution: 1.0,
        ..BodiesSpec::default()
    })
    .unwrap()
}

#[test]
fn disks_colliding_at_e_1_keep_the_energy_and_the_blades() {
    let scene = colliding_sleighs();
    let start = project_velocities(&scene, &scene.initial_state())
        .unwrap()
        .state;
    let e0 = total_energy(&scene, &start);
    let mut reference = BodiesReference::new(scene.clone(), &start, REFERENCE_TOLERANCE);
    let mut drift = 0.0f64;
    for t in times(10.0) {
        let s: BodiesState = reference.advance_to(t).unwrap();
        drift = drift.max((total_energy(&scene, &s) - e0).abs());
    }
    let impacts = reference.impacts();
    let disks = impacts
        .iter()
        .filter(|i| matches!(i.contact, Contact::Pair { .. }))
        .count();
    let law = impacts
        .iter()
        .map(|i| (i.energy_after - i.energy_before).abs())
        .fold(0.0, f64::max);
    let changed = (impacts.iter())
        .flat_map(|i| {
            i.residuals_before
                .iter()
                .zip(&i.residuals_after)
                .map(|(b, a)| (a - b).abs())
        })
        .fold(0.0, f64::max);
    let residual =
        (impacts.iter().flat_map(|i| &i.residuals_after)).fold(0.0f64, |m, r| m.max(r.abs()));
    // Measured over 10 s, 7 impacts (3 disk–disk, 4 on walls): |E − E0| 1.85e-12 of
    // E0 = 0.90; a law's |ΔT| at most 3.5e-13 (it keeps T exactly on J u = 0, and u⁻ is off it
    // by the drift, 1.5e-12); the law changes no residual by more than 1.7e-16 (round-off).
    // Bounds twice those.
    assert!(disks >= 3 && impacts.len() >= 7, "{impacts:?}");
    assert!(drift < 3.7e-12 && law < 7e-13, "{drift:e} {law:e}");
    assert!(
        changed < 3.4e-16 && residual < 3e-12,
        "{changed:e} {residual:e}"
    );
}

/// A free disk of radius 0.2 at `at`, moving at `velocity`, with `walls`, gravity `g`, `e`.
fn disk_scene(
    at: [f64; 2],
    velocity: [f64; 2],
    walls: &[([f64; 2], [f64; 2])],
    g: f64,
    e: f64,
) -> BodiesScene {
    let ball = Body {
        radius: Some(0.2),
        ..moving(body("ball", 1.0, 0.02, at, 0.0), velocity, 0.0)
    };
    BodiesScene::new(BodiesSpec {
        bodies: vec![ball],
        walls: walls
            .iter()
            .map(|&(p, n)| Wall::new(p.into(), n.into()).unwrap())
            .collect(),
        gravity: Vector2::new(0.0, -g),
        restitution: e,
        ..BodiesSpec::default()
    })
    .unwrap()
}

/// The first stop before `end`, at samples every 0.01.
fn first_stop(scene: &BodiesScene, end: f64) -> Option<Stop> {
    let mut reference =
        BodiesReference::new(scene.clone(), &scene.initial_state(), REFERENCE_TOLERANCE);
    times(end).find_map(|t| reference.advance_to(t).err())
}

#[test]
fn a_disk_into_a_corner_is_two_impacts_at_once_and_stops() {
    let corner = [([1.0, 0.0], [-1.0, 0.0]), ([0.0, 1.0], [0.0, -1.0])];
    let stop = first_stop(&disk_scene([0.0, 0.0], [1.0, 1.0], &corner, 0.0, 1.0), 2.0).unwrap();
    assert!(
        matches!(stop.reason, StopReason::SimultaneousImpacts { .. }),
        "{stop:?}"
    );
    // Both walls are met when the centre is 0.2 from each: t = 0.8.
    assert!((stop.t - 0.8).abs() < 1e-12, "{}", stop.t);
}
