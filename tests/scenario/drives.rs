//! The bodies' `[[drive]]` and a `[[revolute]]`'s `steer`: read into the scene, and each bad
//! value refused at its place before anything runs.

use nhfork::scenario::Scenario;

use super::bodies::{edit, nth, refused_at, value_of};
use crate::reference::bodies_drive::Car;

/// The reference test's car, steered by `steer` (δ₀ = 0) and driven by `drive`, with `methods`.
fn car(methods: &str, steer: &str, drive: &str) -> String {
    Car {
        methods,
        steer,
        delta0: 0.0,
        drive,
        speed: 1.0,
        duration: 1.0,
        dt: 0.01,
        rest: "",
    }
    .text()
}

const STEER: &str = "[[0.0, 0.0], [1.0, 0.3]]";
const DRIVE: &str = "[[0.0, 1.0, 0.0, 0.5]]";

#[test]
fn a_drive_and_a_steering_are_read_into_the_scene() {
    let s = Scenario::parse(&car("", STEER, DRIVE), "ok.toml").unwrap();
    let scene = &s.bodies().scene;
    let (drive, steer) = (&scene.drives()[0], &scene.steerings()[0]);
    assert_eq!((drive.body, drive.point.as_slice()), (0, &[0.0, 0.0][..]));
    assert_eq!(drive.schedule, [[0.0, 1.0, 0.0, 0.5]]);
    assert_eq!((steer.revolute, steer.schedule.len()), (0, 2));
    // A smooth step: half way at the interval's middle, at rest at both rows.
    assert_eq!(steer.at(0.5).angle, 0.15);
    assert_eq!((steer.at(0.0).rate, steer.at(1.0).rate), (0.0, 0.0));
    assert_eq!(steer.at(2.0).angle, 0.3);
}

#[test]
fn a_schedules_rows_out_of_order_or_not_from_zero_are_refused_at_the_row() {
    let cases = [
        (
            "[[0.0, 0.0], [1.0, 0.3], [1.0, 0.1]]",
            2,
            "does not follow 1",
        ),
        ("[[0.5, 0.0]]", 0, "the first row's time must be 0"),
        ("[[0.0, 0.0], [nan, 0.1]]", 1, "every entry must be finite"),
    ];
    for (steer, row, says) in cases {
        let t = car("", steer, "");
        let start = value_of(&t, "steer =");
        let at = start + 1 + nth(&t[start + 1..], "[", row);
        let msg = refused_at(&t, at, &format!("revolute[0].steer[{row}]"));
        assert!(msg.contains(says), "{msg}");
    }
    let t = car("", STEER, "[[0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]]");
    let start = value_of(&t, "schedule =");
    let at = start + 1 + nth(&t[start + 1..], "[", 1);
    let msg = refused_at(&t, at, "drive[0].schedule[1]");
    assert!(msg.contains("times must increase"), "{msg}");
    let t = car("", STEER, "[]");
    let msg = refused_at(&t, value_of(&t, "schedule ="), "drive[0].schedule");
    assert!(msg.contains("at least one row"), "{msg}");
}

#[test]
fn a_steering_that_the_start_does_not_satisfy_is_refused_at_its_schedule() {
    let t = car("", "[[0.0, 0.2]]", "");
    let msg = refused_at(&t, value_of(&t, "steer ="), "revolute[0].steer");
    assert!(msg.contains("relative angle at t = 0 is 0"), "{msg}");
    assert!(msg.contains("starts at 0.2"), "{msg}");
}

#[test]
fn a_drive_on_an_unknown_or_a_fixed_body_is_refused_at_the_name() {
    let t = edit(
        &car("", STEER, DRIVE),
        "body = \"chassis\"\nschedule",
        "body = \"cab\"\nschedule",
    );
    let at = value_of(&t, "body = \"cab\"");
    let msg = refused_at(&t, at, "drive[0].body");
    assert!(msg.contains("no [[body]] is named `cab`"), "{msg}");
    let t = edit(
        &car("", STEER, DRIVE),
        "[[drive]]",
        "[[body]]\nname = \"post\"\nmass = 1.0\n\
         inertia = 1.0\nposition = [5.0, 5.0]\nangle = 0.0\nvelocity = [0.0, 0.0]\nomega = 0.0\n\
         fixed = true\n\n[[drive]]",
    );
    let t = edit(
        &t,
        "body = \"chassis\"\nschedule",
        "body = \"post\"\nschedule",
    );
    let msg = refused_at(&t, value_of(&t, "body = \"post\""), "drive[0].body");
    assert!(msg.contains("`post` is fixed"), "{msg}");
}

#[test]
fn the_methods_that_cannot_take_a_schedule_are_refused_at_their_name() {
    for name in [
        "mclachlan-perlmutter",
        "rapier-motor-f64",
        "rapier-projection-f32",
    ] {
        let t = car(&format!("methods = [\"chaplygin\", \"{name}\"]"), STEER, "");
        let msg = refused_at(&t, nth(&t, &format!("\"{name}\""), 0), "methods");
        assert!(msg.contains("cannot run a scene with a [[drive]]"), "{msg}");
        assert!(
            msg.contains("chaplygin, rapier-geometric-f64, rapier-geometric-f32"),
            "{msg}"
        );
    }
    let s = Scenario::parse(&car("", STEER, DRIVE), "ok.toml").unwrap();
    assert_eq!(
        s.methods,
        ["chaplygin", "rapier-geometric-f64", "rapier-geometric-f32"]
    );
}
