//! The plugin under random worlds: 1–30 bodies of the three kinds (masses from 1e-3 to 1e3),
//! knife edges, rapier's revolute and fixed joints, disks, cuboids and half-spaces, gravity,
//! user forces and a spring `ForceField`, dt from 1e-5 to 0.1, and mid-run removals of bodies,
//! joints and colliders and a NaN or an infinity written into a velocity, a force or a mass.
//! Each world runs 200 steps of `step_world` under each integrator, and every step
//!
//! - does not panic;
//! - succeeds, leaving every enabled body finite, every knife edge of a dynamic body within
//!   1e-9 of its body's speed scale, and every rapier joint the solver takes closed to 1e-8 m
//!   (1e-8 rad for a fixed joint's angle); or fails with an error that names a body or joint
//!   of the world, and leaves every body as it was before the step;
//! - fails, if a NaN or an infinity was written into a body before it, or given to it by the
//!   field, with `NonFinite` of that body, whichever the integrator; a `LostRank` names its
//!   bodies.
//!
//! A run ends at its first failed step (the world is as before it: the next step would meet
//! the same). The speed scale of a body is the largest over the step (before and after) of
//! |v| + |ω| · extent over the bodies the joints link it to (a solve mixes their velocities),
//! extent the farthest of a body's knife points, joint anchors and collider from its centre of
//! mass, plus a floor: 1 mm/s, and 1e-5 m / h for the velocity that a position's round-off
//! of 1e-14 m makes over a step of h (the steps close positions).
//!
//! Kinematic bodies spin: velocity-based ones move with their velocity, position-based ones
//! are given, before each step, the next position their velocity makes.
//!
//! New seeds found faults until 0b8fe95 and 7d9adf1 (see `seed`); 159 seeds since have all
//! passed. Known limits, left undone: see `step_world` for bodies moved and colliders added
//! between steps. Rapier's
//! joints link bodies with colliders too since the geometric end settles them (world 1,732 of
//! seed 1 so drawn, a weld left open by 1.49e-8 m and 1.8e-9 rad at its first step, holds).
//! `NHFORK_WORLDS_SURVEY=1`
//! lists every failing world instead of stopping at the first, and `NHFORK_WORLDS_ONLY=<k>`
//! runs only the k-th (`NHFORK_WORLDS_TRACE=1` prints its steps). Rapier's joints that the solver does not take are soft,
//! rapier's own: their gaps are not checked.
//!
//! The seed is 1 unless set (see `seed`) and printed on failure; `NHFORK_WORLDS_SEED=<seed>` replays a
//! run, and `NHFORK_WORLDS_CASES=<n>` runs more (or fewer) than the 10,000 worlds.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

use nhfork::joints::f64::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

mod events;
pub(crate) mod spec;
mod state;

use spec::{Built, STEPS, WorldSpec};
use state::{Outcome, Tally, WorldState};

/// Worlds per run: the issue asks for at least 2,000; 10,000 of seed 1 take 22 s on the
/// 2-core machine (12,000 took 27 s), within the 40 s the binary's test may take.
const CASES: u32 = 10_000;

/// The seed: `NHFORK_WORLDS_SEED=<u64>`, or `=new` for one from the clock; 1 by default, so
/// that a CI run repeats the last. New seeds are for surveys: of 20 before the fixes of
/// `sleep.rs` and `refine.rs`, 17 passed; of 20 after them, 19 did. The one that failed
/// (seed 1798135421579858127, a knife edge left 3.3e-2 m/s off by the projection: a
/// dependency that masses 2e4 apart hid from the rank test) now fails its step with
/// `LostRank` (`tests/plugin/refine.rs`). Of 20 new seeds after that and the kinematic
/// bodies' fix (`tests/plugin/kinematic.rs`), spinning kinematic bodies of both kinds, 17
/// passed. The projection's faults among them (a knife edge left 0.49 m/s off at a speed
/// scale of 0.57 m/s, seed 1798145672859563675, world 1,079, step 141; 9.0e-2 at 0.12 m/s,
/// seed 1798145741989325012, world 956, step 69) were one: the field's kick left a sleeping
/// body asleep with its velocity, and its group unsolved once rapier put the rest of it to
/// sleep (now woken, `tests/plugin/sleep.rs`). Seed 2's world 1,658 (the geometric step
/// left a knife edge 3.7e-6 m/s off at 1.8 m/s after an impact) passes at main 9b0c98b, why
/// not traced (the fix above is the projection's). The geometric step opened a revolute
/// between two dynamic bodies without colliders by 4.2e-8 m at step 0 (seed
/// 1798145722678880395, world 1,517, 20 bodies): the start's Newton stalled at 1e-6 m/s, and
/// the end now settles rapier's joints (see the world's test). Of 20 new seeds after the sleeping
/// body's fix, 19 passed; left open: seed 1798154769654799590, world 5,940, step 118, the
/// geometric step opened a weld by 3.1e-4 m: a sleeping welded pair that rapier's drift
/// woke (a body of the world removed before the step) was ended with its velocities
/// projected and its poses where the drift left them, one body moved and the other not (now
/// closed by the end's settle of rapier's joints: see the world's test). Of 10 new seeds after
/// that, 9 passed; the one that failed (seed 1798160123620216391, world 8,944, step 158: a
/// knife edge 3.8e-9 m/s off at 3.7 m/s after an impact) was a group pinned to a kinematic
/// body driven into the floor, whose impacts never stopped it: now a lost rank at step 101
/// (`tests/plugin/impact.rs`), and all 10,000 worlds pass. Of 19 new seeds after that, 18
/// passed (largest residual 8.5e-10 of the speed scale, largest gap 1.41e-12 m); the one that
/// failed, the new check's own fault, is world 6,376's test. Of 12 new seeds after that, 11
/// passed; the one that failed (world 513, a joint rapier left open taken into a sleeping
/// group) has its test. Of 38 new seeds after its fix, 36 passed; the two that failed (the
/// projection's second solve passed dependent welds) are worlds 8,598's and 4,843's test,
/// and their seeds now pass whole; of 8 new seeds after that fix, all passed (largest
/// residual 6.5e-10 of the speed scale, largest gap 1.41e-12 m). Of 90 new seeds after that
/// (at bc48135), 88 passed. Both that failed were the projection's: seed
/// 1798185030942218544, world 1,907, step 107, a revolute between a dynamic body and a
/// position-based kinematic one opened by 2.3e-3 m, rapier having put the dynamic body to
/// sleep (now kept awake: `tests/plugin/kinematic.rs`); and seed 1798185771314506681, world
/// 872, step 57, a knife edge left 3.7e-9 m/s at a speed scale of 4.3e-3 m/s after 3 impacts
/// (now a lost rank: see the world's test). Both seeds now pass whole, and so did 159 new
/// seeds after the two fixes (largest residual 8.1e-10 of the speed scale, largest gap
/// 2.2e-12 m).
fn seed() -> u64 {
    match std::env::var("NHFORK_WORLDS_SEED").as_deref() {
        Ok("new") => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64,
        Ok(s) => s
            .trim()
            .parse()
            .expect("NHFORK_WORLDS_SEED must be a u64 or `new`"),
        Err(_) => 1,
    }
}

fn cases() -> u32 {
    std::env::var("NHFORK_WORLDS_CASES").map_or(CASES, |s| s.trim().parse().unwrap())
}

/// A runner whose ChaCha generator is seeded from `seed` alone (the seed replays a failure).
fn runner(seed: u64, cases: u32) -> TestRunner {
    let mut bytes = [0u8; 32];
    for (k, chunk) in bytes.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(
            &(seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)).to_le_bytes(),
        );
    }
    let config = Config {
        cases,
        failure_persistence: None,
        // A world's shrinking replays it: a few hundred replays are enough to read it.
        max_shrink_iters: 400,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// The field: a spring pulling each dynamic body to the origin, `stiffness` per unit mass,
/// and a NaN or an infinity for the body an event gave one to.
fn spring(built: &Built, stiffness: f64) -> impl ForceField + use<> {
    let masses = built.masses.clone();
    let poisoned = built.field_nan.clone();
    move |body: RigidBodyHandle, at: &BodyPoses| {
        if let Some((b, x)) = *poisoned.lock().unwrap()
            && b == body
        {
            return (Vector::new(x, 0.0), 0.0);
        }
        let m = masses.get(&body).copied().unwrap_or(0.0);
        let x = at.center_of_mass(body).unwrap_or(Vector::ZERO);
        (-x * (stiffness * m), 0.0)
    }
}

/// One run of `spec` under `integrator`: how it ended.
fn run(spec: &WorldSpec, integrator: Integrator, tally: &mut Tally) -> Result<(), String> {
    let mut built = spec.build();
    let field = spring(&built, spec.stiffness);
    let mut solver = NonholonomicSolver::with_integrator(integrator);
    tally.runs += 1;
    for step in 0..STEPS {
        let injected = spec
            .events
            .iter()
            .filter(|(at, _)| *at == step)
            .filter_map(|&(_, e)| events::apply(&mut built, e))
            .next();
        built.drive();
        let before = WorldState::of(&built);
        let stepped = catch_unwind(AssertUnwindSafe(|| {
            solver.step_world(&mut built.joints, &mut built.world, &field)
        }))
        .map_err(|p| format!("step {step} panicked: {}", panic_text(&p)))?;
        let after = WorldState::of(&built);
        if std::env::var("NHFORK_WORLDS_TRACE").is_ok() {
            let residuals: Vec<_> = built
                .joints
                .iter()
                .map(|(h, _)| built.joints.residual(&built.world.bodies, h))
                .collect();
            eprintln!(
                "{integrator:?} {step}: {stepped:?} impacts {} residuals {residuals:?}",
                solver.impacts().len()
            );
            for (h, b) in &after.0 {
                eprintln!("  {h:?} {:?} asleep {}", &b.values[..11], b.sleeping);
            }
        }
        let outcome = match stepped {
            Ok(()) => {
                if let Some(body) = injected {
                    return Err(format!(
                        "step {step}: a non-finite input of {body:?} passed"
                    ));
                }
                let impacts = solver.impacts().len();
                state::check_success(&built, &before, &after, impacts, tally)
                    .map_err(|e| format!("step {step} ({integrator:?}): {e}"))?;
                Outcome::Stepped
            }
            Err(e) => {
                state::check_failure(&built, &e, &before, &after).map_err(|why| {
                    format!("step {step} ({integrator:?}) failed with {e:?}: {why}")
                })?;
                // A field's NaN shows only where the field is evaluated: a group solved before
                // its body's may fail first, of its own fault.
                let field_first =
                    field_event(spec, step) && !matches!(e, NonholonomicError::NonFinite { .. });
                if let Some(body) = injected
                    && e != (NonholonomicError::NonFinite { body })
                    && !field_first
                {
                    return Err(format!(
                        "step {step} ({integrator:?}): {body:?} was made non-finite, and the step reported {e:?}"
                    ));
                }
                Outcome::Failed(e)
            }
        };
        let failed = matches!(outcome, Outcome::Failed(_));
        tally.count(outcome);
        if failed {
            break;
        }
    }
    Ok(())
}

/// Whether the event at `step` gives the field a NaN or an infinity.
fn field_event(spec: &WorldSpec, step: usize) -> bool {
    use spec::{Event, Target};
    (spec.events.iter())
        .any(|(at, e)| *at == step && matches!(e, Event::Inject(_, Target::Field, _)))
}

fn panic_text(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(not a string)".to_string())
}

/// Runs `cases` worlds drawn from `seed` (only the `only`-th, if given): the first failure's
/// message and spec, or every failing world's listed if `survey`; and the tally.
fn run_worlds(
    seed: u64,
    cases: u32,
    only: Option<usize>,
    survey: bool,
) -> (Result<(), String>, Tally) {
    let tally = std::cell::RefCell::new(Tally::default());
    let case = std::cell::Cell::new(0usize);
    let result = runner(seed, cases).run(&spec::world(), |spec| {
        case.set(case.get() + 1);
        if only.is_some_and(|k| k != case.get()) {
            return Ok(());
        }
        for integrator in [Integrator::Projection, Integrator::Geometric] {
            let ran = run(&spec, integrator, &mut tally.borrow_mut());
            match ran {
                Err(why) if survey => eprintln!("SURVEY {} {why}\nSPEC {spec:?}", case.get()),
                other => other.map_err(TestCaseError::fail)?,
            }
        }
        Ok(())
    });
    let result = result.map_err(|e| match e {
        TestError::Fail(why, spec) => format!("{why}\n{spec:?}"),
        TestError::Abort(why) => format!("aborted: {why}"),
    });
    (result, tally.into_inner())
}

#[test]
fn every_step_of_a_random_world_succeeds_held_or_fails_named_and_undone() {
    let (seed, cases) = (seed(), cases());
    let start = Instant::now();
    // A survey reports every failing world (its number and spec) and goes on.
    let survey = std::env::var("NHFORK_WORLDS_SURVEY").is_ok();
    let only: Option<usize> = std::env::var("NHFORK_WORLDS_ONLY")
        .ok()
        .map(|s| s.parse().unwrap());
    let (result, tally) = run_worlds(seed, cases, only, survey);
    eprintln!(
        "random worlds: {cases} worlds in {:.2?} (seed {seed}): {tally}",
        start.elapsed()
    );
    if let Err(why) = result {
        panic!("seed {seed} (replay with NHFORK_WORLDS_SEED={seed}): {why}");
    }
    tally.assert_not_vacuous(cases);
}

/// Issue 22's near-rest fault, world 1,876 of seed 1798120442790342250 as the generator drew
/// it before the field's NaN was an event: a 0.015 kg body welded by rapier's fixed joints to
/// 28 and 952 kg ones, three knife edges locking the three, and user forces. The geometric
/// end's projection, its impulses ~6e3 against velocities of 1e-9 m/s, left its round-off on
/// a knife edge: 2.3e-10 m/s at step 1, against a bound of 2.0e-11 m/s (1e-9 of the speed
/// scale and its floor). A second solve of what it leaves holds it.
#[test]
fn a_welded_group_of_unequal_masses_near_rest_holds_its_knife_edges() {
    use spec::{BladeSpec, BodySpec, Event, JointSpec, KnifeSpec, Pick, Shape, Target};
    let body = |mass, gyration, jitter, angle, vel, force| {
        BodySpec::dynamic(mass, gyration, jitter, angle, vel, force, Shape::None)
    };
    let knife = |body, blade, point| KnifeSpec {
        body: Pick::At(body),
        blade,
        point,
    };
    let weld = |a, b, at| JointSpec {
        bodies: [Pick::At(a), Pick::At(b)],
        revolute: false,
        at,
    };
    let spec = WorldSpec {
        bodies: vec![
            body(
                0.01460957819361772,
                0.7535830445634343,
                [0.09114742837795191, 0.1386605119124137],
                1.4184948870449403,
                [0.2623607079607892, 1.1350437205870683, -4.395417181368957],
                [-4.199975982156131, -0.8599117916438423, 1.1704817114510664],
            ),
            body(
                951.9494878040638,
                0.24201120701176665,
                [0.06536228059823156, -0.3071552166703587],
                -2.1369829499034485,
                [-1.4672986062295883, -3.667108375832609, -0.7894538203724243],
                [-0.33974190788674136, -1.7539366333317237, 1.372391410013346],
            ),
            body(
                28.436785845171393,
                0.7839355366116734,
                [-0.19258271608927066, -0.08990356888178337],
                2.957749400603628,
                [4.99384642086771, -3.316123709143623, -1.8564876308968166],
                [-4.921250341992854, 3.0752652871378254, 1.850576353592673],
            ),
        ],
        knives: vec![
            knife(
                0,
                BladeSpec::Fixed(3.014135732786589),
                [0.3553415045453202, 0.2125762744639461],
            ),
            knife(
                2,
                BladeSpec::AlongLineTo(Pick::At(0)),
                [0.10468643390861772, -0.19785368945683732],
            ),
            knife(
                2,
                BladeSpec::Fixed(-0.3405479869849722),
                [-0.11117108102384994, 0.41538838264017336],
            ),
        ],
        joints: vec![
            weld(2, 0, 0.1789765963650387),
            weld(1, 2, 0.33753783597354514),
        ],
        floors: vec![],
        gravity: [0.0, 0.0],
        stiffness: 0.0,
        dt: 0.0005281007665591588,
        events: vec![(67, Event::Inject(Pick::At(1), Target::Torque, 2))],
    };
    let mut tally = Tally::default();
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        run(&spec, integrator, &mut tally).unwrap();
    }
    // Both runs end at step 67, refusing the infinite torque.
    assert_eq!(
        (tally.steps, tally.failures.get("NonFinite")),
        (136, Some(&2)),
        "{tally}"
    );
}

/// Issue 22's stalled start, world 1,517 of seed 1798145722678880395: a revolute between two
/// dynamic bodies without colliders (bodies 19 and 0, 0.027 and 0.088 kg), welded to 0.006
/// and 794 kg bodies. The geometric start's Newton stalled at a residual of 1e-6 m/s after
/// its 12 iterations (it stopped on a small update), and its step 0 left the revolute open by
/// 4.19e-8 m (5.76e-8 m as the world is drawn now, rapier's joints on bodies with colliders
/// too), against the bound of 1e-8 m. The end now settles rapier's joints; the next step's
/// Newton stalls too, and fails the step with `NotConverged` (the group's conditioning is left
/// as it is). Replayed from its seed: the group alone, its eight bodies where they were,
/// stalls at its first step with or without the end's settle.
#[test]
fn world_1517_of_a_badly_conditioned_seed_keeps_its_revolute_closed() {
    let (result, tally) = run_worlds(1_798_145_722_678_880_395, 1517, Some(1517), false);
    result.unwrap();
    // The projection's run ends at step 190, refusing the injected force; the geometric
    // one at step 1, its Newton not converged (it was step 0's open revolute).
    let failed = |k| tally.failures.get(k).copied();
    assert_eq!(
        (failed("NonFinite"), failed("NotConverged")),
        (Some(1), Some(1)),
        "{tally}"
    );
    assert_eq!(tally.steps, 191 + 2, "{tally}");
}

/// Issue 22's woken weld, world 5,940 of seed 1798154769654799590: a welded pair asleep that
/// rapier's drift woke in step 118 (a body of the world removed before it), ended with its
/// velocities projected and its poses where the drift left them, one body moved and the other
/// not: the weld opened by 3.06e-4 m and 1.8e-4 rad. The end's settle closes it (the test
/// fails without it, as measured).
#[test]
fn world_5940_of_a_seed_keeps_its_woken_weld_closed() {
    let (result, tally) = run_worlds(1_798_154_769_654_799_590, 5940, Some(5940), false);
    result.unwrap();
    // Both runs end refusing a non-finite value the world is given (366 steps in all).
    assert_eq!(tally.failures.get("NonFinite"), Some(&2), "{tally}");
    assert_eq!(tally.steps, 2 * 183, "{tally}");
}

/// World 6,376 of seed 1798166474496159845: a 714 kg box that a kinematic body (its knife
/// edge's row answered by no body) squeezes into a floor at step 31, the pair a group without
/// joint rows. The impact law cannot stop both contacts; the check that it stops every
/// closing contact failed the step as a lost rank that named nothing. Such a group is left
/// to close, as before the check (`ImpactLaw::check_met`).
#[test]
fn world_6376_of_a_seed_steps_on_where_a_kinematic_body_squeezes_a_plain_one() {
    let (result, tally) = run_worlds(1_798_166_474_496_159_845, 6376, Some(6376), false);
    result.unwrap();
    // Measured: both runs make their 200 steps.
    assert_eq!((tally.steps, tally.failures.len()), (400, 0), "{tally}");
}

/// World 513 of seed 1798176541615156724: a dynamic disk welded to a fixed body and pinned by
/// a revolute to a kinematic body that moves away, which rapier cannot hold (its revolute open
/// by 32.8 m), came into a sleeping knife-edge body's reach at step 85. The solver took both
/// joints into the sleeping group, which it left unsolved: the revolute it held stayed open by
/// 32.8 m. A joint newly taken now wakes its bodies, and the step fails with the lost rank of
/// the two joints (`Taken::hold`).
#[test]
fn world_513_of_a_seed_fails_where_it_takes_a_joint_rapier_left_open() {
    let (result, tally) = run_worlds(1_798_176_541_615_156_724, 513, Some(513), false);
    result.unwrap();
    // Measured: both runs end with LostRank at the step that takes the joints (172 steps).
    assert_eq!(tally.failures.get("LostRank"), Some(&2), "{tally}");
    assert_eq!(tally.steps, 172, "{tally}");
}

/// Worlds 8,598 of seed 1798179323249009158 and 4,843 of seed 1798179342217067009: dynamic
/// bodies welded and hinged to kinematic ones, knife edges on them, dependent rows whose
/// targets are at odds. The geometric step failed them with `LostRank` at step 0; the
/// projection's second solve halved what its first left, the check of it passed that, and the
/// step succeeded with a blade 1.2 m/s off at 7.5 m/s (and 0.18 at 72). Both integrators now
/// fail the step with the lost rank (`GroupSolver::check_second_solve`).
#[test]
fn worlds_8598_and_4843_of_two_seeds_fail_their_dependent_welds_under_both_integrators() {
    for (seed, world) in [
        (1_798_179_323_249_009_158, 8598),
        (1_798_179_342_217_067_009, 4843),
    ] {
        let (result, tally) = run_worlds(seed, world as u32, Some(world), false);
        result.unwrap();
        // Measured: both runs fail their first step with LostRank.
        assert_eq!(tally.failures.get("LostRank"), Some(&2), "{world}: {tally}");
        assert_eq!(tally.steps, 2, "{world}: {tally}");
    }
}

/// World 872 of seed 1798185771314506681: three dynamic bodies at rest on the floor, their
/// rows near dependent, pressed by a kinematic body. At step 57 the projection's impact law
/// gave 5e11 N·s to contacts closing at 2.8e-6 m/s, whose round-off left a knife edge 3.7e-9
/// m/s off at a speed scale of 4.3e-3 m/s. The projection now solves its rows again after an
/// impact too, where that second solve finds them dependent (`project_with_contacts`).
#[test]
fn world_872_of_a_seed_fails_where_an_impact_through_near_dependent_rows_left_round_off() {
    let (result, tally) = run_worlds(1_798_185_771_314_506_681, 872, Some(872), false);
    result.unwrap();
    // Measured: the projection's run fails at step 58 with LostRank, the geometric step's
    // earlier with NotConverged (60 steps in all); largest residual 1.3e-16 of the scale.
    assert_eq!(tally.failures.get("LostRank"), Some(&1), "{tally}");
    assert_eq!(tally.failures.get("NotConverged"), Some(&1), "{tally}");
    assert!(tally.residual < 1e-12, "{tally}");
}

/// A knife-edge body and a plain body in a world without gravity, the plain one pushed by
/// `force` (its mass 1e-3 kg).
fn pushed_world(
    force: f64,
) -> (
    PhysicsWorld,
    NonholonomicJointSet,
    RigidBodyHandle,
    NonholonomicJointHandle,
) {
    let mut world = crate::world::empty(Vector::ZERO, 60.0);
    let mass = |m: f64| MassProperties::new(Vector::ZERO, m, 0.1 * m);
    let skate = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(mass(1.0))
            .linvel(Vector::new(1.0, 0.5)),
    );
    let plain = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(5.0, 0.0))
            .additional_mass_properties(mass(1e-3)),
    );
    for h in [skate, plain] {
        world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
    }
    world.bodies[plain].add_force(Vector::new(force, 0.0), true);
    let mut joints = NonholonomicJointSet::new();
    let knife = joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
    (world, joints, plain, knife)
}

#[test]
fn a_body_rapier_quarantines_in_its_step_fails_the_step_and_is_put_back() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        // 1e308 N on 1e-3 kg: every input finite, the velocity rapier makes of it infinite.
        let (mut world, mut joints, plain, _) = pushed_world(1e308);
        let before = WorldState::of_world(&world.bodies);
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        let e = solver.step_world(&mut joints, &mut world, &()).unwrap_err();
        assert_eq!(
            e,
            NonholonomicError::Quarantined { body: plain },
            "{integrator:?}"
        );
        assert!(world.bodies[plain].is_enabled());
        state::assert_same(&before, &WorldState::of_world(&world.bodies));
    }
}

#[test]
fn a_nan_velocity_is_refused_alike_by_both_integrators_before_anything_moves() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        let (mut world, mut joints, plain, _) = pushed_world(0.0);
        let skate = joints.iter().next().unwrap().1.kind.bodies()[0].unwrap();
        world.bodies[skate].set_linvel(Vector::new(f64::NAN, 0.0), true);
        let before = WorldState::of_world(&world.bodies);
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        let e = solver.step_world(&mut joints, &mut world, &()).unwrap_err();
        assert_eq!(
            e,
            NonholonomicError::NonFinite { body: skate },
            "{integrator:?}"
        );
        state::assert_same(&before, &WorldState::of_world(&world.bodies));
        assert!(world.bodies[plain].translation().x == 5.0);
    }
}

#[test]
fn a_blade_along_the_line_from_a_body_to_itself_is_a_lost_rank() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        let (mut world, _, _, _) = pushed_world(0.0);
        let skate = world.bodies.iter().next().unwrap().0;
        let mut joints = NonholonomicJointSet::new();
        let knife = joints.insert(KnifeEdge::new(skate, Blade::AlongLineTo(skate)));
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        let e = solver.step_world(&mut joints, &mut world, &()).unwrap_err();
        let NonholonomicError::LostRank { joints: named, .. } = e else {
            panic!("{integrator:?}: {e:?}");
        };
        assert_eq!(named, vec![knife], "{integrator:?}");
    }
}

/// Two knife-edge bodies, the first's blade along the line to the second: one group.
fn linked_pair() -> (PhysicsWorld, NonholonomicJointSet, [RigidBodyHandle; 2]) {
    let mut world = crate::world::empty(Vector::ZERO, 60.0);
    let mass = MassProperties::new(Vector::ZERO, 1.0, 0.1);
    let lead = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(mass)
            .linvel(Vector::new(1.0, 0.5)),
    );
    let trailer = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(2.0, 0.0))
            .additional_mass_properties(mass),
    );
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(lead, Blade::AlongLineTo(trailer)));
    joints.insert(KnifeEdge::new(trailer, Blade::Fixed(Vector::X)));
    (world, joints, [lead, trailer])
}

#[test]
fn a_nan_force_of_the_field_is_named_on_its_body_by_both_integrators() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        // The NaN is the second body's: before, the geometric step named the group's first.
        let (mut world, mut joints, [_, trailer]) = linked_pair();
        let field = move |b: RigidBodyHandle, _: &BodyPoses| {
            let f = if b == trailer { f64::NAN } else { 0.0 };
            (Vector::new(f, 0.0), 0.0)
        };
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        solver.step_world(&mut joints, &mut world, &()).unwrap();
        let before = WorldState::of_world(&world.bodies);
        let e = solver
            .step_world(&mut joints, &mut world, &field)
            .unwrap_err();
        assert_eq!(
            e,
            NonholonomicError::NonFinite { body: trailer },
            "{integrator:?}"
        );
        state::assert_same(&before, &WorldState::of_world(&world.bodies));
    }
}

/// Issue 22's open weld, seed 1798126558235196638 shrunk: a body held still by two knife
/// edges at its centre, welded to one 5.6 m away that swings about it, dt = 0.1. The still
/// body turning at under 0.5 rad/s (rapier's threshold for a body without colliders), rapier
/// put it to sleep after 0.5 s, alone in its island (a joint the solver takes is disabled in
/// rapier's set), and left it where it was in its drift: the weld opened by 2.15e-3 rad at
/// step 5. The end now solves such a group as the projection does (`sleep.rs`): the weld's
/// largest gap over both runs is 9.3e-13.
#[test]
fn a_welded_pair_turning_on_a_pinned_body_at_a_long_step_stays_welded() {
    use spec::{BladeSpec, BodySpec, JointSpec, Kind, KnifeSpec, Pick, Shape};
    let body = |vel, force| BodySpec {
        kind: Kind::Dynamic,
        mass: 1.0,
        gyration: 0.1,
        jitter: [0.0; 2],
        angle: 0.0,
        vel,
        force,
        shape: Shape::None,
    };
    let still = || body([0.0; 3], [0.0; 3]);
    let knife = |blade| KnifeSpec {
        body: Pick::At(2),
        blade: BladeSpec::Fixed(blade),
        point: [0.0; 2],
    };
    let spec = WorldSpec {
        bodies: vec![
            still(),
            still(),
            still(),
            body(
                [0.0, -1.9166698652919207, 0.0],
                [0.0, 3.639123855320473, 0.0],
            ),
            still(),
            still(),
            still(),
        ],
        knives: vec![knife(2.260307105270126), knife(0.0)],
        joints: vec![JointSpec {
            bodies: [Pick::At(2), Pick::At(3)],
            revolute: false,
            at: 0.0,
        }],
        floors: vec![],
        gravity: [0.0, 0.0],
        stiffness: 0.0,
        dt: 0.1,
        events: vec![],
    };
    let mut tally = Tally::default();
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        run(&spec, integrator, &mut tally).unwrap();
    }
    assert_eq!(tally.steps, 400, "{tally}");
}

/// Issue 22's near-rest fault among held contacts, world 1,213 of seed 1798126516146826953
/// (its rapier joint, between two bodies with colliders, left out as the generator then left
/// it): a 0.0088 kg disk on a knife edge, at rest on a slope, beside a 906 kg box that lands
/// on the floor at step 68. At step 69 the geometric end, its friction row sliding (a path
/// without the plain projection's second solve), left the box's round-off on the light
/// disk's blade: 7.8e-12 m/s at a speed scale of 8.0e-12, against a bound of 1.9e-12. The
/// second solve after the projection with contacts (`refine.rs`) holds it.
#[test]
fn a_light_skate_at_rest_beside_a_heavy_box_on_the_floor_holds_its_blade() {
    use spec::{BladeSpec, BodySpec, Event, KnifeSpec, Pick, Shape};
    let body = BodySpec::dynamic;
    let spec = WorldSpec {
        bodies: vec![
            body(
                0.1154499583282281,
                0.15462930002856098,
                [-0.26756997386661896, 0.14550614523477498],
                1.775861405674733,
                [4.027013033968601, 3.0162193714680297, -0.02134275124814117],
                [0.0; 3],
                Shape::Disk(0.5263545296185215),
            ),
            body(
                0.008773673563366002,
                0.10854620127834497,
                [0.12085484382558465, -0.33355718061719203],
                -2.191035125045138,
                [-3.9221401826845934, 4.569652573969761, 3.345537928356316],
                [4.055429773004686, -2.4232438516367045, 3.6406178174559614],
                Shape::Disk(0.25184055244723613),
            ),
            body(
                905.7140064195253,
                0.5757906362960898,
                [-0.1581332859384972, 0.3639879463739971],
                0.05220855808000965,
                [3.6729301069024447, -1.8907639828309686, -1.9158697712372752],
                [0.0; 3],
                Shape::Cuboid(0.5553677042354159, 0.49712030682902164),
            ),
        ],
        knives: vec![KnifeSpec {
            body: Pick::At(1),
            blade: BladeSpec::Fixed(0.5746790475171417),
            point: [0.3141540600177472, 0.28906953794106915],
        }],
        joints: vec![],
        floors: vec![0.056790551019034276, -0.32074766939001886],
        gravity: [-0.42371636802083634, -6.201978686547164],
        stiffness: 0.10624136678033624,
        dt: 0.010620077757483488,
        events: vec![(161, Event::RemoveBody(Pick::At(2)))],
    };
    let mut tally = Tally::default();
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        run(&spec, integrator, &mut tally).unwrap();
    }
    assert!(tally.steps > 200, "{tally}");
}
