//! The bodies' (4.18) with revolutes held at position level: second order against the DOP853
//! reference on the compound pendulum and a tractor–trailer, the joints closed and the blades
//! held after every step, and the scenes and steps it refuses.

use nalgebra::{Rotation2, Vector2};
use nhfork::bodies::{
    BodiesScene, BodiesSpec, BodiesState, Body, knife_edge_residuals, project_velocities,
    revolute_gaps,
};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::{BodiesMcLachlan, BodiesReference, BodiesStepFailure};

use crate::bodies::{body, moving, revolute, train};

/// The steps of the convergence study: 1/60 halved three times.
const STEPS: [f64; 4] = [1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0, 1.0 / 480.0];

/// Where the errors are compared.
const END: f64 = 2.0;

/// A body (m 1.3, I 0.05) on a revolute to a fixed pivot at the origin by its body point
/// (−0.5, 0), at `theta` (from the x axis; it hangs at −π/2) turning at `omega`, under
/// gravity (0, −9.81): the compound pendulum.
fn pendulum_at(theta: f64, omega: f64) -> BodiesScene {
    let arm = 0.5;
    let radial = Vector2::new(f64::cos(theta), f64::sin(theta));
    let tangential = omega * arm * Vector2::new(-radial.y, radial.x);
    let bob = moving(
        body("bob", 1.3, 0.05, (arm * radial).into(), theta),
        tangential.into(),
        omega,
    );
    let pivot = Body {
        fixed: true,
        ..body("pivot", 1.0, 1.0, [0.0, 0.0], 0.0)
    };
    BodiesScene::new(BodiesSpec {
        bodies: vec![pivot, bob],
        revolutes: vec![revolute([0, 1], [[0.0, 0.0], [-arm, 0.0]])],
        gravity: Vector2::new(0.0, -9.81),
        ..BodiesSpec::default()
    })
    .unwrap()
}

/// The test model's tractor and trailer, each on its knife edge, the trailer's front (0.5, 0)
/// placed on the tractor's back (−0.4, 0) by a revolute, under gravity (0.3, −0.5); no spring,
/// no wall.
fn tractor_trailer() -> BodiesScene {
    let mut spec = train();
    spec.springs.clear();
    spec.walls.clear();
    spec.gravity = Vector2::new(0.3, -0.5);
    let (front, back) = (Vector2::new(0.5, 0.0), Vector2::new(-0.4, 0.0));
    let tractor = &spec.bodies[0];
    let hitch = tractor.position + Rotation2::new(tractor.angle) * back;
    let trailer = &mut spec.bodies[1];
    trailer.position = hitch - Rotation2::new(trailer.angle) * front;
    spec.revolutes
        .push(revolute([0, 1], [back.into(), front.into()]));
    BodiesScene::new(spec).unwrap()
}

/// The scene's initial state with its velocities projected onto J v = 0.
fn start_of(scene: &BodiesScene) -> BodiesState {
    project_velocities(scene, &scene.initial_state())
        .unwrap()
        .state
}

/// A (4.18) run to `END`: the state there, and after every step the largest revolute gap and
/// |knife-edge residual|.
struct Run {
    end: BodiesState,
    max_gap: f64,
    max_residual: f64,
}

fn run(scene: &BodiesScene, dt: f64) -> Run {
    let mut stepper = BodiesMcLachlan::new(scene.clone(), &start_of(scene), dt).unwrap();
    let (mut max_gap, mut max_residual) = (0.0f64, 0.0f64);
    while stepper.time() < END - 0.5 * dt {
        stepper.step().unwrap();
        let s = stepper.state();
        max_gap = revolute_gaps(scene, &s).into_iter().fold(max_gap, f64::max);
        max_residual =
            (knife_edge_residuals(scene, &s).into_iter()).fold(max_residual, |m, r| m.max(r.abs()));
    }
    assert!((stepper.time() - END).abs() < 1e-12, "{}", stepper.time());
    Run {
        end: stepper.state(),
        max_gap,
        max_residual,
    }
}

/// The largest difference of (q, v) at `END` from the reference, at each step of [`STEPS`].
fn errors(scene: &BodiesScene) -> Vec<f64> {
    let mut reference = BodiesReference::new(scene.clone(), &start_of(scene), REFERENCE_TOLERANCE);
    let exact = reference.advance_to(END).unwrap().to_vector(scene);
    (STEPS.iter())
        .map(|&dt| (run(scene, dt).end.to_vector(scene) - &exact).amax())
        .collect()
}

/// Each error over the next (the step halved).
fn ratios(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| w[0] / w[1]).collect()
}

/// The pendulum 0.57 rad from hanging, turning at 0.8: a swing of about 0.6 rad.
fn swinging_pendulum() -> BodiesScene {
    pendulum_at(-1.0, 0.8)
}

#[test]
fn the_compound_pendulum_converges_at_second_order() {
    let e = errors(&swinging_pendulum());
    let r = ratios(&e);
    // Measured: errors 1.76e-3, 4.51e-4, 1.14e-4, 2.87e-5 (all in ω); ratios 3.90, 3.95, 3.97.
    assert!(r.iter().all(|&x| x >= 3.5), "{e:?} {r:?}");
}

#[test]
fn a_wide_swing_is_second_order_from_1_60() {
    // 1.87 rad from hanging, through the bottom at 6.7 rad/s (h ω = 0.11 at 1/60).
    let e = errors(&pendulum_at(0.3, 0.8));
    let r = ratios(&e);
    // Measured: errors 6.82e-3, 1.70e-3, 4.25e-4, 1.06e-4 (in ω); ratios 4.01, 4.00, 4.00.
    // Drifting from the projected velocity (before SHAKE's carried one) they were 2.09, 3.23,
    // 3.65, an odd term of the unsymmetric step.
    assert!(r.iter().all(|&x| x >= 3.5), "{e:?} {r:?}");
}

#[test]
fn the_tractor_trailer_converges_at_second_order() {
    let e = errors(&tractor_trailer());
    let r = ratios(&e);
    // Measured: errors 3.38e-5, 8.48e-6, 2.13e-6, 5.32e-7; ratios 3.978, 3.989, 3.995.
    assert!(r.iter().all(|&x| x >= 3.5), "{e:?} {r:?}");
}

#[test]
fn the_joints_stay_closed_and_the_blades_held_after_every_step() {
    let (mut gap, mut residual) = (0.0f64, 0.0f64);
    for scene in [swinging_pendulum(), tractor_trailer()] {
        for dt in STEPS {
            let r = run(&scene, dt);
            gap = gap.max(r.max_gap);
            residual = residual.max(r.max_residual);
        }
    }
    // Measured over both scenes at each dt of STEPS, after every step to t = 2: gap 9.2e-16 m,
    // knife-edge residual 2.5e-16 m/s (round-off of velocities of order 1). Bounds twice those;
    // the gap's is far inside the 1e-9 m asked of the joints.
    assert!(gap < 1.9e-15, "{gap:e}");
    assert!(residual < 5e-16, "{residual:e}");
}

#[test]
fn steps_and_scenes_it_cannot_take_are_refused() {
    let scene = tractor_trailer();
    let start = start_of(&scene);
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let refused = BodiesMcLachlan::new(scene.clone(), &start, dt).err();
        assert!(
            matches!(refused, Some(BodiesStepFailure::Step { .. })),
            "{dt}: {refused:?}"
        );
    }
    // A disk on the tractor above the model's floor: one possible impact, and no impact law.
    let mut spec = train();
    spec.bodies[0].radius = Some(0.1);
    let with_disk = BodiesScene::new(spec).unwrap();
    let start = start_of(&with_disk);
    let refused = BodiesMcLachlan::new(with_disk, &start, 0.01).err();
    assert_eq!(refused, Some(BodiesStepFailure::Contacts { count: 1 }));
    // A blade that may skid: the step holds every blade, so it refuses.
    let mut spec = train();
    spec.knife_edges[1].max_lateral_force = Some(0.5);
    let limited = BodiesScene::new(spec).unwrap();
    let start = start_of(&limited);
    let refused = BodiesMcLachlan::new(limited, &start, 0.01).err();
    assert_eq!(refused, Some(BodiesStepFailure::LateralLimits { count: 1 }));
    let message = refused.unwrap().to_string();
    assert!(message.contains("max_lateral_force"), "{message}");
}
