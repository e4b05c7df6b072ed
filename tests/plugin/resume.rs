//! Saving a world mid-run and resuming it (feature `serde`): a world resumed from its snapshot
//! in a fresh process steps on as the uninterrupted run, bit for bit, for both integrators;
//! a snapshot of another format is refused by its tag.
//!
//! "A fresh process": the test saves the snapshot to a file and runs this test binary again
//! (`std::env::current_exe`) on its ignored child test, which reads only the file, resumes and
//! steps, and writes the bits of every step's state to another file for the parent to compare.
//! Nothing but the file's bytes passes from the run to the resumed one.
#![cfg(feature = "serde")]

/// The tests of one flavour: `$flavour` names `nhfork::joints::$flavour`, `$rapier` its rapier.
macro_rules! resume_tests {
    ($flavour:ident, $rapier:ident, before: $before:expr, after: $after:expr) => {
        mod $flavour {
            use $rapier::na::Unit;
            use nhfork::joints::$flavour::prelude::*;
            use nhfork::joints::$flavour::{SNAPSHOT_FORMAT, SavedWorld, SolverState, WorldSnapshot};

            /// Steps before the snapshot and after it.
            const BEFORE: usize = $before;
            const AFTER: usize = $after;

            /// The environment variables the parent gives its child: the snapshot's file, the
            /// step it was taken after, and the file for the child's states.
            const SNAPSHOT: &str = "NHFORK_RESUME_SNAPSHOT";
            const FROM: &str = "NHFORK_RESUME_FROM";
            const STATES: &str = "NHFORK_RESUME_STATES";

            /// A walled room seen from above (friction 0.5, e = 0): a tractor on a knife edge
            /// hitched by rapier's revolute to a trailer on another, driven (`drives`) into a
            /// puck that it then pushes, held at rest on its face, and back towards another.
            /// (With 0.5 m boxes for pucks, the geometric step did not converge once the tractor
            /// pushed one face to face: a limit of the solver's contacts, not of the snapshot.)
            fn scene(
                integrator: Integrator,
            ) -> (PhysicsWorld, NonholonomicJointSet, NonholonomicSolver) {
                let mut world = PhysicsWorld {
                    gravity: Vector::ZERO,
                    integration_parameters: IntegrationParameters {
                        dt: 1.0 / 120.0,
                        ..Default::default()
                    },
                    ..Default::default()
                };
                let surface = |c: ColliderBuilder| c.friction(0.5).restitution(0.0);
                let table = world.bodies.insert(RigidBodyBuilder::fixed());
                // Slabs, not half-spaces: rapier keeps an infinite extent for a half-space's
                // pairs, which JSON cannot hold (`a_half_space_is_refused_by_json_not_misread`).
                for (half, at) in [
                    (Vector::new(5.0, 0.5), Vector::new(0.0, -3.5)),
                    (Vector::new(5.0, 0.5), Vector::new(0.0, 3.5)),
                    (Vector::new(0.5, 3.0), Vector::new(-5.0, 0.0)),
                    (Vector::new(0.5, 3.0), Vector::new(5.0, 0.0)),
                ] {
                    let wall = ColliderBuilder::cuboid(half.x, half.y).translation(at);
                    world
                        .colliders
                        .insert_with_parent(surface(wall), table, &mut world.bodies);
                }
                let mut body = |at: Vector, shape: ColliderBuilder| {
                    world
                        .insert(RigidBodyBuilder::dynamic().translation(at), surface(shape))
                        .0
                };
                let tractor = body(
                    Vector::new(0.0, 0.0),
                    ColliderBuilder::cuboid(0.4, 0.2).density(1.0 / 0.32),
                );
                let trailer = body(
                    Vector::new(-1.0, 0.0),
                    ColliderBuilder::cuboid(0.3, 0.2).density(0.6 / 0.24),
                );
                for at in [
                    Vector::new(1.5, 0.1),
                    Vector::new(-3.0, 0.4),
                    Vector::new(2.0, -2.0),
                ] {
                    body(
                        at,
                        ColliderBuilder::ball(0.2)
                            .density(0.5 / (std::f64::consts::PI as Real * 0.04)),
                    );
                }
                let hitch = RevoluteJointBuilder::new()
                    .local_anchor1(Vector::new(-0.55, 0.0))
                    .local_anchor2(Vector::new(0.45, 0.0));
                world.impulse_joints.insert(tractor, trailer, hitch, true);
                let mut joints = NonholonomicJointSet::new();
                joints.insert(
                    KnifeEdge::new(tractor, Blade::Fixed(Vector::X))
                        .local_point(Vector::new(-0.3, 0.0)),
                );
                joints.insert(KnifeEdge::new(trailer, Blade::Fixed(Vector::X)));
                (
                    world,
                    joints,
                    NonholonomicSolver::with_integrator(integrator),
                )
            }

            /// The tractor's drive at `step`: forward and back, steering one way and the other.
            fn drives(world: &PhysicsWorld, step: usize) -> Drives {
                let t = step as Real / 120.0;
                // The tractor is the first dynamic body (the child finds it in the snapshot).
                let tractor = world.bodies.iter().find(|(_, b)| b.is_dynamic()).unwrap().0;
                let drive = Drive::new()
                    .force(Vector::new(0.5 * (t / 1.2).sin().signum(), 0.0))
                    .torque(0.03 * (t / 0.7).sin());
                let mut drives = Drives::new();
                drives.set(tractor, drive);
                drives
            }

            /// Step `step` of the run.
            fn step(
                world: &mut PhysicsWorld,
                joints: &mut NonholonomicJointSet,
                solver: &mut NonholonomicSolver,
                step: usize,
            ) {
                let drives = drives(world, step);
                solver
                    .step_world(joints, world, &drives)
                    .unwrap_or_else(|e| panic!("step {step}: {e}"));
            }

            /// A value's bits (an f32's widened, which keeps them all).
            #[allow(clippy::useless_conversion)]
            fn bits(x: Real) -> u64 {
                f64::from(x).to_bits()
            }

            /// The bits of everything the step left: every body's pose and velocities, every
            /// joint's impulse, and rapier's joints' impulses.
            fn state_bits(world: &PhysicsWorld, joints: &NonholonomicJointSet) -> Vec<u64> {
                let mut out = Vec::new();
                for (_, b) in world.bodies.iter() {
                    let (p, r, v) = (b.translation(), b.rotation(), b.linvel());
                    out.extend([p.x, p.y, r.re, r.im, v.x, v.y, b.angvel()].map(bits));
                }
                for (_, i) in joints.impulses() {
                    out.extend(
                        [
                            i.linear1.x,
                            i.linear1.y,
                            i.angular1,
                            i.linear2.x,
                            i.linear2.y,
                        ]
                        .map(bits),
                    );
                }
                for (_, j) in world.impulse_joints.iter() {
                    out.extend(j.impulses.to_array().map(bits));
                }
                out
            }

            /// `AFTER` steps from step `from`, with the bits of each.
            fn run_on(
                world: &mut PhysicsWorld,
                joints: &mut NonholonomicJointSet,
                solver: &mut NonholonomicSolver,
                from: usize,
            ) -> Vec<Vec<u64>> {
                (from..from + AFTER)
                    .map(|s| {
                        step(world, joints, solver, s);
                        state_bits(world, joints)
                    })
                    .collect()
            }

            /// The first step at which two runs differ, if any.
            fn first_difference(a: &[Vec<u64>], b: &[Vec<u64>]) -> Option<usize> {
                assert_eq!(a.len(), b.len());
                a.iter().zip(b).position(|(x, y)| x != y)
            }

            /// The run to `BEFORE`, its snapshot as JSON, and the states of the uninterrupted run
            /// after it.
            fn uninterrupted(integrator: Integrator) -> (String, Vec<Vec<u64>>) {
                let (mut world, mut joints, mut solver) = scene(integrator);
                for s in 0..BEFORE {
                    step(&mut world, &mut joints, &mut solver, s);
                }
                let snapshot =
                    serde_json::to_string(&WorldSnapshot::new(&world, &joints, &solver)).unwrap();
                let states = run_on(&mut world, &mut joints, &mut solver, BEFORE);
                (snapshot, states)
            }

            /// The states of `AFTER` steps of the world resumed from `snapshot` in a child
            /// process: this binary's child test, given the snapshot's file.
            fn resumed_in_a_child_process(snapshot: &str, tag: &str) -> Vec<Vec<u64>> {
                let dir = std::env::temp_dir();
                let name = format!(
                    "nhfork-resume-{}-{}-{tag}",
                    std::process::id(),
                    stringify!($flavour)
                );
                let (input, output) = (
                    dir.join(format!("{name}.json")),
                    dir.join(format!("{name}-states.json")),
                );
                std::fs::write(&input, snapshot).unwrap();
                // The test's name without the crate's.
                let module = module_path!().split_once("::").unwrap().1;
                let child = format!("{module}::child_resumes_a_snapshot_from_its_file");
                let run = std::process::Command::new(std::env::current_exe().unwrap())
                    .args([child.as_str(), "--exact", "--ignored", "--test-threads=1"])
                    .env(SNAPSHOT, &input)
                    .env(FROM, BEFORE.to_string())
                    .env(STATES, &output)
                    .output()
                    .unwrap();
                let printed = String::from_utf8_lossy(&run.stdout);
                assert!(
                    run.status.success(),
                    "{printed}\n{}",
                    String::from_utf8_lossy(&run.stderr)
                );
                // The child ran its test (a filter that matched none would pass too).
                assert!(printed.contains("1 passed"), "{printed}");
                let states = serde_json::from_slice(&std::fs::read(&output).unwrap()).unwrap();
                std::fs::remove_file(input).unwrap();
                std::fs::remove_file(output).unwrap();
                states
            }

            #[test]
            #[ignore = "the resume tests' child process, run by them with the snapshot's file"]
            fn child_resumes_a_snapshot_from_its_file() {
                let var = |name: &str| {
                    std::env::var(name).unwrap_or_else(|_| {
                        panic!("{name} is not set: the resume tests run this test")
                    })
                };
                let bytes = std::fs::read(var(SNAPSHOT)).unwrap();
                let saved: SavedWorld = serde_json::from_slice(&bytes).unwrap();
                let mut resumed = saved.resume().unwrap();
                let from = var(FROM).parse().unwrap();
                let (world, joints, solver) =
                    (&mut resumed.world, &mut resumed.joints, &mut resumed.solver);
                let states = run_on(world, joints, solver, from);
                std::fs::write(var(STATES), serde_json::to_vec(&states).unwrap()).unwrap();
            }

            /// How much of the solver's state the snapshot carries: the contacts held at rest,
            /// the colliders held out of rapier's solver, the rapier joints held out of its
            /// solve, and the drift velocities carried to the next step.
            fn carried(snapshot: &str) -> [usize; 4] {
                let value: serde_json::Value = serde_json::from_str(snapshot).unwrap();
                let solver = &value["solver"];
                let len = |v: &serde_json::Value| v.as_array().unwrap().len();
                let carried = solver["carried"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|c| !c.is_null())
                    .count();
                [
                    len(&solver["resting"]),
                    len(&solver["held"]),
                    len(&solver["taken"]["held"]),
                    carried,
                ]
            }

            #[test]
            fn a_world_resumed_in_a_fresh_process_steps_on_bit_for_bit() {
                for integrator in [Integrator::Geometric, Integrator::Projection] {
                    let (snapshot, states) = uninterrupted(integrator);
                    // The premise: the snapshot is taken with the puck held at rest on the
                    // tractor, the colliders of both held out of rapier's solver and the
                    // hitch out of rapier's solve, and (the geometric step, in f64 only:
                    // `carry.rs`) drift velocities to hand on.
                    let [resting, colliders, hitch, drifts] = carried(&snapshot);
                    assert_eq!((colliders, hitch), (2, 1), "{integrator:?}");
                    if integrator == Integrator::Geometric {
                        assert_eq!(resting, 1);
                        let carries = size_of::<Real>() == size_of::<f64>();
                        assert_eq!(drifts > 0, carries, "{drifts} drift velocities");
                    }
                    let resumed = resumed_in_a_child_process(&snapshot, &format!("{integrator:?}"));
                    assert_eq!(first_difference(&states, &resumed), None, "{integrator:?}");
                }
            }

            /// The step at which the world resumed from `snapshot`, edited by `edit`, first
            /// differs from the uninterrupted run's `states`.
            fn resumed_differs(
                snapshot: &str,
                states: &[Vec<u64>],
                edit: impl Fn(&mut serde_json::Value),
            ) -> Option<usize> {
                let mut value: serde_json::Value = serde_json::from_str(snapshot).unwrap();
                edit(&mut value);
                let mut r = serde_json::from_value::<SavedWorld>(value)
                    .unwrap()
                    .resume()
                    .unwrap();
                let resumed = run_on(&mut r.world, &mut r.joints, &mut r.solver, BEFORE);
                first_difference(states, &resumed)
            }

            #[test]
            fn each_part_of_the_solvers_state_is_needed() {
                use serde_json::json;
                // Each part put back as a fresh solver has it. Measured: in f64 every one moves
                // the first step after the snapshot, or the next (the held contacts and their
                // flag). In f32, whose geometric step hands on no drift velocity (`carry.rs`)
                // and whose hitch converges to the same round-off from a cold start, the
                // contacts held at rest and what the solver holds out of rapier's solve.
                let wide = size_of::<Real>() == size_of::<f64>();
                let fresh_taken = json!({"held": [], "owning": false, "set_len": 0});
                let mut geometric = vec![
                    ("resting", json!([])),
                    ("held", json!([])),
                    ("taken", fresh_taken.clone()),
                ];
                if wide {
                    geometric.extend([
                        ("carried", json!([])),
                        ("resting_pairs", json!([])),
                        ("newly_held", json!(true)),
                    ]);
                }
                let (snapshot, states) = uninterrupted(Integrator::Geometric);
                for (part, fresh) in &geometric {
                    let differs =
                        resumed_differs(&snapshot, &states, |v| v["solver"][*part] = fresh.clone());
                    assert!(matches!(differs, Some(0 | 1)), "{part}: {differs:?}");
                }
                // In f64, the warm starts of the hitch's and the held contact's rows, and the
                // groups (rebuilt, they would drop both and the drift velocities).
                let zeros = |v: &mut serde_json::Value| {
                    let n = v["solver"]["mus"].as_array().unwrap().len();
                    v["solver"]["mus"] = json!(vec![0.0; n]);
                };
                let regroup =
                    |v: &mut serde_json::Value| v["solver"]["groups"]["current"] = json!(false);
                if wide {
                    assert_eq!(resumed_differs(&snapshot, &states, zeros), Some(0));
                    assert_eq!(resumed_differs(&snapshot, &states, regroup), Some(0));
                }
                // The projection keeps only the colliders and the hitch it holds.
                let (snapshot, states) = uninterrupted(Integrator::Projection);
                for (part, fresh) in [("held", json!([])), ("taken", fresh_taken)] {
                    let differs =
                        resumed_differs(&snapshot, &states, |v| v["solver"][part] = fresh.clone());
                    assert_eq!(differs, Some(0), "{part}");
                }
            }

            #[test]
            fn a_set_changed_before_it_is_resumed_steps_as_if_changed_after_the_snapshot() {
                let integrator = Integrator::Geometric;
                let (mut world, mut joints, mut solver) = scene(integrator);
                for s in 0..BEFORE {
                    step(&mut world, &mut joints, &mut solver, s);
                }
                let saved = serde_json::to_value(solver.save(&joints)).unwrap();
                let world_saved = serde_json::to_string(&world).unwrap();
                let set_saved = serde_json::to_string(&joints).unwrap();
                // The trailer's blade moved 0.1 forward after the snapshot, in the run and in
                // the set read back before it is resumed: the solver must regroup with it.
                let shift = |joints: &mut NonholonomicJointSet| {
                    let trailer = joints.iter().nth(1).unwrap().0;
                    let JointKind::KnifeEdge(blade) = &mut joints.get_mut(trailer).unwrap().kind
                    else {
                        unreachable!("the trailer's joint is a knife edge");
                    };
                    blade.local_point = Vector::new(0.1, 0.0);
                };
                shift(&mut joints);
                let states = run_on(&mut world, &mut joints, &mut solver, BEFORE);
                let mut world: PhysicsWorld = serde_json::from_str(&world_saved).unwrap();
                let mut joints: NonholonomicJointSet = serde_json::from_str(&set_saved).unwrap();
                shift(&mut joints);
                let state: SolverState = serde_json::from_value(saved).unwrap();
                let mut solver = state.resume(&joints).unwrap();
                let resumed = run_on(&mut world, &mut joints, &mut solver, BEFORE);
                assert_eq!(first_difference(&states, &resumed), None);
                // The premise: the moved blade changes the run.
                let (_, unchanged) = uninterrupted(integrator);
                assert_eq!(first_difference(&states, &unchanged), Some(0));
            }

            #[test]
            fn a_snapshot_of_another_format_or_layout_is_refused_with_a_clear_error() {
                let (mut world, mut joints, mut solver) = scene(Integrator::Geometric);
                step(&mut world, &mut joints, &mut solver, 0);
                let snapshot =
                    serde_json::to_string(&WorldSnapshot::new(&world, &joints, &solver)).unwrap();
                let read = |json: &str| {
                    serde_json::from_str::<SavedWorld>(json)
                        .err()
                        .map(|e| e.to_string())
                };
                assert_eq!(read(&snapshot), None);
                // An older format's tag: refused by it, before the rest is read.
                let older =
                    snapshot.replacen(&format!("format {SNAPSHOT_FORMAT},"), "format 0,", 1);
                assert_ne!(older, snapshot);
                let error = read(&older).unwrap();
                assert!(
                    error.contains("format 0,") && error.contains("this build reads"),
                    "{error}"
                );
                // A field missing, or one this layout does not know.
                let mut value: serde_json::Value = serde_json::from_str(&snapshot).unwrap();
                value["solver"].as_object_mut().unwrap().remove("carried");
                let error = read(&value.to_string()).unwrap();
                assert!(error.contains("missing field `carried`"), "{error}");
                let extra = snapshot.replacen("\"solver\":{", "\"solver\":{\"spare\":0,", 1);
                assert_ne!(extra, snapshot);
                let error = read(&extra).unwrap();
                assert!(error.contains("unknown field `spare`"), "{error}");
            }

            #[test]
            fn a_damaged_solver_state_is_refused_not_stepped() {
                use serde_json::json;
                let (snapshot, _) = uninterrupted(Integrator::Geometric);
                let damaged = [("mus", json!([])), ("carried", json!([null]))];
                for (part, bad) in damaged {
                    let mut value: serde_json::Value = serde_json::from_str(&snapshot).unwrap();
                    value["solver"][part] = bad;
                    let saved: SavedWorld = serde_json::from_value(value).unwrap();
                    let error = saved.resume().err().unwrap().to_string();
                    assert!(error.contains("damaged"), "{part}: {error}");
                }
                let mut value: serde_json::Value = serde_json::from_str(&snapshot).unwrap();
                value["solver"]["groups"]["list"][0]["bodies"] = json!({"start": 0, "end": 99});
                let saved: SavedWorld = serde_json::from_value(value).unwrap();
                let error = saved.resume().err().unwrap().to_string();
                assert!(error.contains("a group's bodies lie outside"), "{error}");
            }

            #[test]
            fn a_half_space_is_refused_by_json_not_misread() {
                // JSON has no infinity: serde_json writes the infinite extent rapier keeps for a
                // half-space's pairs as null, and reading it back fails.
                let (mut world, mut joints, mut solver) = scene(Integrator::Geometric);
                let floor = ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y))
                    .translation(Vector::new(0.0, -2.9));
                world.insert(RigidBodyBuilder::fixed(), floor);
                step(&mut world, &mut joints, &mut solver, 0);
                let snapshot =
                    serde_json::to_string(&WorldSnapshot::new(&world, &joints, &solver)).unwrap();
                let error = serde_json::from_str::<SavedWorld>(&snapshot)
                    .err()
                    .unwrap()
                    .to_string();
                assert!(error.contains("invalid type: null, expected"), "{error}");
            }
        }
    };
}

#[cfg(feature = "f64")]
resume_tests!(f64, rapier2d_f64, before: 300, after: 1000);
#[cfg(feature = "f32")]
resume_tests!(f32, rapier2d, before: 300, after: 1000);

/// A snapshot of one flavour is refused by the other's (rapier's numbers would be read in
/// the other precision).
#[cfg(all(feature = "f64", feature = "f32"))]
#[test]
fn a_snapshot_of_the_other_precision_is_refused_by_its_tag() {
    use nhfork::joints::{f32, f64};
    let world = f64::prelude::PhysicsWorld::default();
    let (joints, solver) = (
        f64::NonholonomicJointSet::new(),
        f64::NonholonomicSolver::new(),
    );
    let snapshot =
        serde_json::to_string(&f64::WorldSnapshot::new(&world, &joints, &solver)).unwrap();
    assert!(serde_json::from_str::<f64::SavedWorld>(&snapshot).is_ok());
    let error = serde_json::from_str::<f32::SavedWorld>(&snapshot)
        .err()
        .unwrap()
        .to_string();
    assert!(
        error.contains("says `nhfork snapshot format 1, f64`")
            && error.contains("reads `nhfork snapshot format 1, f32`"),
        "{error}"
    );
}
