//! `[contacts] friction`: read for the fork's walls and for the bodies, refused where it is not
//! a coefficient, and run by the rapier methods alone (the reference solvers are frictionless).

use nhfork::run::run_scenario;
use nhfork::scenario::Scenario;

use crate::common::WALLS;

/// A puck (mass 1, inertia 0.02: a uniform disk of radius 0.2) moving at (1, −1) without spin
/// onto a floor y = −0.5, restitution 0.5, friction `mu`, on the plugin's two integrators.
fn puck(mu: &str) -> String {
    format!(
        r#"system = "bodies"
duration = 1.0
dt = 0.01
sample_every = 0.01
methods = ["rapier-geometric-f64", "rapier-projection-f64"]
reference = "rapier-geometric-f64"

[[body]]
name = "puck"
mass = 1.0
inertia = 0.02
position = [0.0, 0.0]
angle = 0.0
velocity = [1.0, -1.0]
omega = 0.0
radius = 0.2

[[walls]]
point = [0.0, -0.5]
normal = [0.0, 1.0]

[contacts]
restitution = 0.5
friction = {mu}
"#
    )
}

/// The 1-based line and column of the first `needle` after the first `after` in `text`.
fn place(text: &str, after: &str, needle: &str) -> (usize, usize) {
    let from = text.find(after).unwrap_or_else(|| panic!("no {after:?}"));
    let at = from
        + text[from..]
            .find(needle)
            .unwrap_or_else(|| panic!("no {needle:?}"));
    let lines: Vec<&str> = text[..at].split('\n').collect();
    (
        lines.len(),
        lines.last().map_or(0, |l| l.chars().count()) + 1,
    )
}

/// Refused at the place of `needle` (after `after`), naming the file and `field`; the message.
fn refused_at(text: &str, (after, needle): (&str, &str), field: &str) -> String {
    let Err(e) = Scenario::parse(text, "bad.toml") else {
        panic!("accepted:\n{text}");
    };
    let msg = e.to_string();
    let (line, column) = place(text, after, needle);
    assert_eq!(e.position, Some((line, column)), "{msg}");
    assert_eq!(e.field.as_deref(), Some(field), "{msg}");
    assert!(
        msg.starts_with(&format!("bad.toml:{line}:{column}: field `{field}`: ")),
        "{msg}"
    );
    msg
}

#[test]
fn friction_is_read_for_the_walls_and_the_bodies_and_is_zero_by_default() {
    let s = Scenario::parse(WALLS, "walls.toml").unwrap();
    assert_eq!(s.fork().walls.as_ref().unwrap().friction, 0.0);
    let reference = "name = \"walls\"\nreference = \"rapier-geometric-f64\"";
    let walls = (WALLS.replacen("name = \"walls\"", reference, 1))
        .replace("restitution = 0.5", "restitution = 0.5\nfriction = 0.3");
    let s = Scenario::parse(&walls, "walls.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.fork().walls.as_ref().unwrap().friction, 0.3);
    // Without `methods`, a scene with friction runs the rapier methods alone.
    assert!(
        s.methods.iter().all(|m| m.starts_with("rapier-")),
        "{:?}",
        s.methods
    );
    let s = Scenario::parse(&puck("0.25"), "puck.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.bodies().scene.friction(), 0.25);
}

#[test]
fn a_friction_negative_or_not_finite_is_refused_at_its_value() {
    for value in ["-0.1", "nan", "inf"] {
        let t = puck(value);
        refused_at(&t, ("friction", value), "contacts.friction");
        let t = WALLS.replace(
            "restitution = 0.5",
            &format!("restitution = 0.5\nfriction = {value}"),
        );
        refused_at(&t, ("friction", value), "contacts.friction");
    }
}

#[test]
fn with_friction_the_frictionless_methods_are_refused_and_a_rapier_reference_is_needed() {
    // A reference solver among the methods, or as the reference.
    let t = puck("0.5").replace("methods = [\"rapier", "methods = [\"chaplygin\", \"rapier");
    let msg = refused_at(&t, ("methods", "\"chaplygin\""), "methods");
    assert!(
        msg.contains("`chaplygin` is frictionless") && msg.contains("friction = 0.5"),
        "{msg}"
    );
    let t = puck("0.5").replace(
        "reference = \"rapier-geometric-f64\"",
        "reference = \"chaplygin\"",
    );
    refused_at(&t, ("reference", "\"chaplygin\""), "reference");
    // No reference named: the default one is frictionless.
    let t = puck("0.5").replace("reference = \"rapier-geometric-f64\"\n", "");
    let msg = refused_at(&t, ("friction", "0.5"), "contacts.friction");
    assert!(msg.contains("needs `reference`"), "{msg}");
    // At friction 0 the reference solvers run as before.
    let t = puck("0.0").replace("reference = \"rapier-geometric-f64\"\n", "");
    assert_eq!(
        Scenario::parse(&t, "puck.toml").unwrap().reference,
        "chaplygin"
    );
}

#[test]
fn the_rapier_methods_run_a_puck_that_friction_sets_rolling() {
    // At the floor the slip s = v_x + ω R = 1 ends within the impact, as μ (1 + e) v_n = 0.75
    // exceeds |s| / 3 (a uniform disk): the friction impulse is −s m / 3, leaving v_x = 2/3 and
    // ω = −10/3, rolling, and v_y = e = 0.5. Frictionless, it keeps v_x = 1 and no spin.
    for (mu, expected) in [
        ("0.5", [2.0 / 3.0, 0.5, -10.0 / 3.0]),
        ("0.0", [1.0, 0.5, 0.0]),
    ] {
        let s = Scenario::parse(&puck(mu), "puck.toml").unwrap_or_else(|e| panic!("{e}"));
        let run = run_scenario(&s);
        for r in &run.runs {
            let end = r.samples.last().unwrap().state.bodies().unwrap().bodies[0];
            let got = [end.velocity.x, end.velocity.y, end.omega];
            let error = got
                .iter()
                .zip(&expected)
                .fold(0.0f64, |a, (g, x)| a.max((g - x).abs()));
            // Measured: 0 (μ = 0) and 1.1e-16 (μ = 0.5) on both integrators; bound round-off.
            assert!(error < 1e-14, "μ {mu}, {}: {got:?}", r.method.name);
        }
    }
}
