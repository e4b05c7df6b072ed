//! The fork's walls in scenario files: `r1`, `r2` in `[bodies]`, `[[walls]]` and `[contacts]`,
//! read with their defaults, and every refusal with its file, line, column and field.

use nalgebra::Vector2;
use nhfork::methods::{MethodName, all_methods};
use nhfork::scenario::{Scenario, ScenarioError, SystemKind};

use crate::common::{WALLS as GOOD, sleigh_text};

/// `text` with its `n`-th (from 0) line starting `key` replaced by `line` (several lines allowed).
fn with_nth(text: &str, key: &str, n: usize, line: &str) -> String {
    let at = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with(key))
        .nth(n)
        .unwrap_or_else(|| panic!("no line {n} starting {key}"))
        .0;
    let mut lines: Vec<&str> = text.lines().collect();
    lines[at] = line;
    lines.join("\n") + "\n"
}

/// GOOD with its first line starting `key` replaced by `line`.
fn with(key: &str, line: &str) -> String {
    with_nth(GOOD, key, 0, line)
}

/// The 1-based line and column of `needle`, in the `n`-th (from 0) line starting `key`.
fn place(text: &str, key: &str, n: usize, needle: &str) -> (usize, usize) {
    let (i, l) = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with(key))
        .nth(n)
        .unwrap_or_else(|| panic!("no line {n} starting {key}"));
    let column = l
        .find(needle)
        .unwrap_or_else(|| panic!("no {needle} in {l}"));
    (i + 1, column + 1)
}

/// Refused at `at` (line, column), naming the file and `field`; the message.
fn refused_at(text: &str, at: (usize, usize), field: &str) -> String {
    let e: ScenarioError = match Scenario::parse(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert_eq!(e.position, Some(at), "{msg}");
    assert!(
        msg.starts_with(&format!("bad.toml:{}:{}: ", at.0, at.1)),
        "{msg}"
    );
    assert_eq!(e.field.as_deref(), Some(field), "{msg}");
    assert!(msg.contains(&format!("field `{field}`")), "{msg}");
    msg
}

fn names(s: &Scenario) -> Vec<&'static str> {
    s.methods.clone()
}

#[test]
fn a_walls_file_loads_with_unit_normals_radii_and_restitution() {
    let s = Scenario::parse(GOOD, "walls.toml").unwrap_or_else(|e| panic!("{e}"));
    let walls = s.fork().walls.as_ref().expect("the file has walls");
    assert_eq!(walls.radii, [0.1, 0.2]);
    assert_eq!(walls.restitution, 0.5);
    assert_eq!(walls.walls.len(), 2);
    assert_eq!(walls.walls[0].point, Vector2::new(0.0, -1.2));
    assert_eq!(walls.walls[1].point, Vector2::new(3.0, 0.0));
    // [0, 2] and [-3, 4] as written, normalised.
    for (wall, unit) in walls.walls.iter().zip([[0.0, 1.0], [-0.6, 0.8]]) {
        assert!(
            (wall.normal - Vector2::from(unit)).norm() < 1e-15,
            "{wall:?}"
        );
    }
    // `chaplygin` is the reference; the default methods are those that handle walls.
    assert_eq!(s.reference, "chaplygin");
    let defaults = names(&s);
    assert_eq!(defaults[0], "chaplygin");
    for m in [
        "rapier-motor-f64",
        "rapier-projection-f32",
        "rapier-geometric-f64",
    ] {
        assert!(defaults.contains(&m), "{defaults:?}");
    }
    for m in ["chaplygin-rk4", "mclachlan-perlmutter", "closed-form"] {
        assert!(!defaults.contains(&m), "{defaults:?}");
    }
}

#[test]
fn restitution_defaults_to_one_without_contacts_or_its_key() {
    for text in [
        GOOD.replace("[contacts]\nrestitution = 0.5\n", ""),
        GOOD.replace("restitution = 0.5\n", ""),
    ] {
        let s = Scenario::parse(&text, "walls.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.fork().walls.as_ref().unwrap().restitution, 1.0, "{text}");
    }
    let s = Scenario::parse(&with("restitution", "restitution = 0.0"), "w.toml").unwrap();
    assert_eq!(s.fork().walls.as_ref().unwrap().restitution, 0.0);
}

#[test]
fn a_disk_touching_a_wall_at_the_start_is_allowed() {
    // M1's disk (radius 0.25 at y = −0.5) rests on the floor y = −0.75: a gap of 0.
    let t = with("point = [0.0, -1.2]", "point = [0.0, -0.75]").replace("r1 = 0.1", "r1 = 0.25");
    let s = Scenario::parse(&t, "touch.toml").unwrap_or_else(|e| panic!("{e}"));
    let walls = s.fork().walls.as_ref().unwrap();
    let r1 = s.fork().initial_state().r1;
    assert_eq!(walls.walls[0].gap(r1, walls.radii[0]), 0.0);
}

#[test]
fn files_without_walls_have_none_even_with_radii_or_contacts() {
    let bare = GOOD.split("[[walls]]").next().unwrap().to_string();
    for text in [
        bare.replace("r1 = 0.1\nr2 = 0.2\n", ""),
        bare.clone(),
        format!("{bare}\n[contacts]\nrestitution = 0.5\n"),
        bare.replace("name = \"walls\"", "name = \"walls\"\nwalls = []"),
    ] {
        let s = Scenario::parse(&text, "bare.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.fork().walls, None, "{text}");
        // Without walls the closed form is the reference again, and every fork method runs.
        assert_eq!(s.reference, "closed-form", "{text}");
        assert!(names(&s).contains(&"rapier-geometric-f64"), "{text}");
    }
    // The radii and the restitution are checked all the same.
    let t = bare.replace("r1 = 0.1", "r1 = -0.1");
    refused_at(&t, place(&t, "r1", 0, "-0.1"), "bodies.r1");
    let t = format!("{bare}\n[contacts]\nrestitution = 2.0\n");
    refused_at(
        &t,
        place(&t, "restitution", 0, "2.0"),
        "contacts.restitution",
    );
}

#[test]
fn radii_must_be_positive_and_finite() {
    for (key, value, field) in [
        ("r1", "0.0", "bodies.r1"),
        ("r1", "-0.1", "bodies.r1"),
        ("r1", "nan", "bodies.r1"),
        ("r2", "inf", "bodies.r2"),
        ("r2", "-inf", "bodies.r2"),
    ] {
        let t = with(key, &format!("{key} = {value}"));
        let msg = refused_at(&t, place(&t, key, 0, value), field);
        assert!(msg.contains("positive") || msg.contains("finite"), "{msg}");
    }
}

#[test]
fn a_missing_radius_is_refused_at_bodies_or_at_the_first_wall() {
    for (key, field) in [("r1", "bodies.r1"), ("r2", "bodies.r2")] {
        let t = GOOD.replace(&format!("{key} = "), &format!("# {key} = "));
        let msg = refused_at(&t, place(&t, "[bodies]", 0, "["), field);
        assert!(msg.contains("[[walls]]") && msg.contains(key), "{msg}");
    }
    // No [bodies] at all: the first [[walls]] is where the radii are missing.
    let t = GOOD.replace("[bodies]\nm1 = 1.0\nm2 = 1.0\nr1 = 0.1\nr2 = 0.2\n", "");
    refused_at(&t, place(&t, "[[walls]]", 0, "["), "bodies.r1");
}

#[test]
fn a_normal_must_be_a_finite_non_zero_direction_and_a_point_finite() {
    for (n, line, value, field) in [
        (1, "normal = [0.0, 0.0]", "[0.0, 0.0]", "walls[1].normal"),
        (0, "normal = [nan, 1.0]", "[nan, 1.0]", "walls[0].normal"),
        (1, "normal = [inf, 1.0]", "[inf, 1.0]", "walls[1].normal"),
        (0, "point = [0.0, inf]", "[0.0, inf]", "walls[0].point"),
        (1, "point = [nan, 0.0]", "[nan, 0.0]", "walls[1].point"),
    ] {
        let key = line.split(' ').next().unwrap();
        let t = with_nth(GOOD, key, n, line);
        refused_at(&t, place(&t, key, n, value), field);
    }
}

#[test]
fn wrong_types_and_unknown_keys_in_a_wall_name_the_wall() {
    for (n, line, value, field) in [
        (0, "point = [0.0]", "[0.0]", "walls[0].point"),
        (1, "normal = \"up\"", "\"up\"", "walls[1].normal"),
    ] {
        let key = line.split(' ').next().unwrap();
        let t = with_nth(GOOD, key, n, line);
        refused_at(&t, place(&t, key, n, value), field);
    }
    let t = with_nth(GOOD, "normal", 1, "normal = [-3.0, 4.0]\ncolour = 1");
    let msg = refused_at(&t, place(&t, "colour", 0, "colour"), "walls[1].colour");
    assert!(msg.contains("unknown field"), "{msg}");
}

#[test]
fn restitution_must_lie_in_zero_to_one() {
    for value in ["1.5", "-0.1", "nan", "inf"] {
        let t = with("restitution", &format!("restitution = {value}"));
        refused_at(
            &t,
            place(&t, "restitution", 0, value),
            "contacts.restitution",
        );
    }
}

#[test]
fn a_disk_that_starts_inside_a_wall_is_refused_at_that_walls_point() {
    // The floor raised to y = −0.55: M1's disk (radius 0.1 at y = −0.5) is 0.05 inside it.
    let t = with("point = [0.0, -1.2]", "point = [0.0, -0.55]");
    let msg = refused_at(&t, place(&t, "point", 0, "[0.0, -0.55]"), "walls[0].point");
    assert!(msg.contains("M1") && msg.contains("walls[0]"), "{msg}");
    // A wall at x = 0.6 facing −x: M1 (x = −0.5) is clear, M2's disk (radius 0.2 at x = 0.5) is
    // 0.1 inside it.
    let t = with_nth(GOOD, "point", 1, "point = [0.6, 0.0]");
    let t = with_nth(&t, "normal", 1, "normal = [-1.0, 0.0]");
    let msg = refused_at(&t, place(&t, "point", 1, "[0.6, 0.0]"), "walls[1].point");
    assert!(
        msg.contains("M2") && !msg.contains("M1") && msg.contains("walls[1]"),
        "{msg}"
    );
}

#[test]
fn the_closed_form_is_refused_with_walls_in_methods_and_as_reference() {
    let t = with(
        "name",
        "name = \"walls\"\nmethods = [\"chaplygin\", \"closed-form\"]",
    );
    let msg = refused_at(&t, place(&t, "methods", 0, "\"closed-form\""), "methods");
    assert!(msg.contains("wall-free"), "{msg}");
    let t = with("name", "name = \"walls\"\nreference = \"closed-form\"");
    let msg = refused_at(
        &t,
        place(&t, "reference", 0, "\"closed-form\""),
        "reference",
    );
    assert!(msg.contains("wall-free"), "{msg}");
}

#[test]
fn every_method_but_those_that_handle_walls_is_refused_with_walls() {
    let t = with(
        "name",
        "name = \"walls\"\nmethods = [\"chaplygin\", \"mclachlan-perlmutter\"]",
    );
    let msg = refused_at(
        &t,
        place(&t, "methods", 0, "\"mclachlan-perlmutter\""),
        "methods",
    );
    assert!(
        msg.contains(
            "`mclachlan-perlmutter` does not handle walls yet (only `chaplygin`, `rapier-"
        ),
        "{msg}"
    );
    // Each method of the registry: accepted in `methods` exactly when it handles walls, and
    // `chaplygin` is among those.
    assert!(MethodName::find("chaplygin").unwrap().handles_walls());
    for m in all_methods()
        .iter()
        .filter(|m| m.applies_to(SystemKind::Fork))
    {
        let t = with(
            "name",
            &format!("name = \"walls\"\nmethods = [\"{}\"]", m.name),
        );
        let loaded = Scenario::parse(&t, "w.toml");
        assert_eq!(loaded.is_ok(), m.handles_walls(), "{}: {loaded:?}", m.name);
        // And as the reference.
        let t = with(
            "name",
            &format!("name = \"walls\"\nreference = \"{}\"", m.name),
        );
        match Scenario::parse(&t, "w.toml") {
            Ok(s) => assert!(m.handles_walls() && s.reference == m.name, "{}", m.name),
            Err(e) => {
                assert!(!m.handles_walls(), "{}: {e}", m.name);
                assert_eq!(e.field.as_deref(), Some("reference"), "{e}");
                assert_eq!(e.position, Some(place(&t, "reference", 0, "\"")), "{e}");
            }
        }
    }
}

#[test]
fn a_sleigh_file_refuses_walls_and_contacts_at_their_headers() {
    let t = sleigh_text("", "[[walls]]\npoint = [0.0, -1.0]\nnormal = [0.0, 1.0]\n");
    let msg = refused_at(&t, place(&t, "[[walls]]", 0, "["), "walls");
    assert!(msg.contains("sleigh"), "{msg}");
    let t = sleigh_text("", "[contacts]\nrestitution = 1.0\n");
    let msg = refused_at(&t, place(&t, "[contacts]", 0, "["), "contacts");
    assert!(msg.contains("sleigh"), "{msg}");
}
