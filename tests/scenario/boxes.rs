//! `half_extents` on a `[[body]]`: a box collider, refused beside a disk or when not positive,
//! run by the rapier methods alone (the reference solvers model disks), and clear of the walls
//! and the other colliders at t = 0.

use nhfork::run::run_scenario;
use nhfork::scenario::Scenario;

/// A box (mass 1, 0.4 × 0.2) falling flat at 1 m/s onto a floor y = −0.5 from `y`,
/// restitution 0.5, on the plugin's geometric step in both precisions.
fn crate_at(y: &str) -> String {
    format!(
        r#"system = "bodies"
duration = 0.5
dt = 0.01
sample_every = 0.01
methods = ["rapier-geometric-f64", "rapier-geometric-f32"]
reference = "rapier-geometric-f64"

[[body]]
name = "crate"
mass = 1.0
inertia = 0.0167
position = [0.0, {y}]
angle = 0.0
velocity = [0.0, -1.0]
omega = 0.0
half_extents = [0.2, 0.1]

[[walls]]
point = [0.0, -0.5]
normal = [0.0, 1.0]

[contacts]
restitution = 0.5
"#
    )
}

/// The refusal's message, at `field`, and where `needle` is in the text.
fn refused(text: &str, needle: &str, field: &str) -> String {
    let Err(e) = Scenario::parse(text, "bad.toml") else {
        panic!("accepted:\n{text}");
    };
    let msg = e.to_string();
    let at = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    let lines: Vec<&str> = text[..at].split('\n').collect();
    let column = lines.last().map_or(0, |l| l.chars().count()) + 1;
    assert_eq!(e.position, Some((lines.len(), column)), "{msg}");
    assert_eq!(e.field.as_deref(), Some(field), "{msg}");
    msg
}

#[test]
fn a_box_is_read_and_refused_beside_a_disk_or_when_not_positive() {
    let s = Scenario::parse(&crate_at("0.0"), "crate.toml").unwrap_or_else(|e| panic!("{e}"));
    let e = s.bodies().scene.bodies()[0].half_extents.expect("a box");
    assert_eq!((e.x, e.y), (0.2, 0.1));
    let both = crate_at("0.0").replace("half_extents", "radius = 0.1\nhalf_extents");
    let msg = refused(&both, "[0.2, 0.1]", "body[0].half_extents");
    assert!(msg.contains("not both"), "{msg}");
    for bad in ["[0.0, 0.1]", "[-0.2, 0.1]", "[0.2, nan]"] {
        let t = crate_at("0.0").replace("[0.2, 0.1]", bad);
        let msg = refused(&t, bad, "body[0].half_extents");
        assert!(msg.contains("finite and positive"), "{msg}");
    }
}

#[test]
fn a_box_is_refused_by_the_reference_solvers_and_needs_a_rapier_reference() {
    let t = crate_at("0.0").replace("methods = [\"rapier", "methods = [\"chaplygin\", \"rapier");
    let msg = refused(&t, "\"chaplygin\"", "methods");
    assert!(msg.contains("models disks alone"), "{msg}");
    let t = crate_at("0.0").replace("reference = \"rapier-geometric-f64\"\n", "");
    let Err(e) = Scenario::parse(&t, "bad.toml") else {
        panic!("accepted without a reference");
    };
    assert!(e.to_string().contains("needs `reference`"), "{e}");
}

#[test]
fn a_box_that_starts_in_a_wall_is_refused() {
    // Its lowest side at y = −0.55, below the floor y = −0.5.
    let Err(e) = Scenario::parse(&crate_at("-0.45"), "bad.toml") else {
        panic!("accepted a box in the floor");
    };
    let msg = e.to_string();
    assert!(
        msg.contains("the box of body `crate`") && msg.contains("inside walls[0]"),
        "{msg}"
    );
}

/// The collider is the box: it lands on its side 0.1 below its centre (a disk would be wider or
/// narrower), flat at both corners at once, and bounces at e = 0.5 without turning.
#[test]
fn a_box_lands_flat_on_its_side_and_bounces() {
    let s = Scenario::parse(&crate_at("0.0"), "crate.toml").unwrap_or_else(|e| panic!("{e}"));
    let run = run_scenario(&s);
    for r in &run.runs {
        assert!(r.stop.is_none(), "{}: {:?}", r.method.name, r.stop);
        let lowest = (r.samples.iter())
            .map(|x| x.state.bodies().unwrap().bodies[0].position.y - 0.1)
            .fold(f64::INFINITY, f64::min);
        // Measured: it reaches the floor to 3.3e-16 m (f64) and 2.9e-7 m (f32, its round-off
        // of positions near 0.5), no deeper; it leaves at v_y = 0.5 and ω = 0 exactly.
        assert!(
            (lowest + 0.5).abs() < 1e-5,
            "{}: lowest {lowest}",
            r.method.name
        );
        let last = r.samples.last().unwrap().state.bodies().unwrap().bodies[0];
        assert!(
            last.velocity.y > 0.0,
            "{}: {:?}",
            r.method.name,
            last.velocity
        );
        assert!(
            last.omega.abs() < 1e-9,
            "{}: ω {}",
            r.method.name,
            last.omega
        );
    }
}
