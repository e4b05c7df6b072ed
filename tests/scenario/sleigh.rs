//! The sleigh's scenario files: the schema, its defaults, and every refusal with its file, line
//! and field.

use nalgebra::Vector2;
use nhfork::scenario::{Scenario, SystemKind, SystemScene};

use crate::common::sleigh_text;

/// The sleigh of the schema, with the default methods.
fn good() -> String {
    sleigh_text("", "")
}

/// `text` with the first line starting `key` replaced by `line`.
fn with(text: &str, key: &str, line: &str) -> String {
    let at = text
        .lines()
        .position(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no line {key}"));
    let mut lines: Vec<&str> = text.lines().collect();
    lines[at] = line;
    lines.join("\n") + "\n"
}

fn line_of(text: &str, key: &str) -> usize {
    text.lines().position(|l| l.starts_with(key)).unwrap() + 1
}

/// Refused, naming the file, the line and the field; the message.
fn refused_at(text: &str, line: usize, field: &str) -> String {
    let e = match Scenario::parse(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    };
    let msg = e.to_string();
    assert_eq!(e.position.map(|p| p.0), Some(line), "{msg}");
    assert!(msg.starts_with(&format!("bad.toml:{line}:")), "{msg}");
    assert!(msg.contains(field), "{msg} should name {field}");
    msg
}

#[test]
fn the_schemas_sleigh_is_read_with_its_defaults() {
    let s = Scenario::parse(&good(), "good.toml").unwrap();
    assert_eq!(s.kind(), SystemKind::Sleigh);
    let SystemScene::Sleigh(sleigh) = s.system else {
        panic!("not a sleigh");
    };
    assert_eq!(sleigh.params.mass, 1.0);
    assert_eq!(sleigh.params.inertia, 0.2);
    assert_eq!(sleigh.params.blade_point, Vector2::new(-0.5, 0.0));
    assert_eq!(sleigh.initial.speed, 1.0);
    assert_eq!(sleigh.initial.omega, 0.5);
    assert!(sleigh.forces.is_inertial());
    // Without forces the closed form is the reference, and every method for the sleigh runs.
    assert_eq!(s.reference, "closed-form");
    let names: Vec<&str> = s.methods.clone();
    assert!(
        names.contains(&"closed-form") && names.contains(&"chaplygin"),
        "{names:?}"
    );
    assert!(names.contains(&"mclachlan-perlmutter"), "{names:?}");
    assert!(
        nhfork::methods::of(&s)
            .iter()
            .all(|m| m.applies_to(SystemKind::Sleigh))
    );
    assert!(!names.contains(&"vakonomic") && !names.contains(&"chaplygin-rk4"));
}

#[test]
fn the_blade_is_normalised_and_gravity_makes_chaplygin_the_reference() {
    let t = with(&good(), "blade =", "blade = [0.0, 2.0]");
    let t = format!("{t}\n[forces]\ngravity = [0.0, -1.0]\n");
    let s = Scenario::parse(&t, "good.toml").unwrap();
    let sleigh = s.sleigh();
    assert_eq!(sleigh.params.blade, Vector2::new(0.0, 1.0));
    assert_eq!(sleigh.forces.gravity, Vector2::new(0.0, -1.0));
    assert_eq!(s.reference, "chaplygin");
    assert!(s.methods.iter().all(|m| *m != "closed-form"));
}

#[test]
fn a_file_without_system_is_a_fork_and_system_fork_says_so() {
    let fork = crate::common::text(
        crate::common::PAPER,
        "duration = 1.0\ndt = 0.001\nsample_every = 0.01",
        "",
    );
    assert_eq!(crate::common::scenario(&fork).kind(), SystemKind::Fork);
    let explicit = format!("system = \"fork\"\n{fork}");
    assert_eq!(crate::common::scenario(&explicit).kind(), SystemKind::Fork);
}

#[test]
fn an_unknown_system_is_refused() {
    let t = with(&good(), "system", "system = \"boat\"");
    let msg = refused_at(&t, 1, "system");
    assert!(
        msg.contains("boat") && msg.contains("fork, sleigh"),
        "{msg}"
    );
    let t = with(&good(), "system", "system = 3");
    refused_at(&t, 1, "system");
}

#[test]
fn fork_keys_in_a_sleigh_file_are_refused() {
    // A fork key in [initial], with the note that it is the fork's.
    let t = with(&good(), "speed", "speed = 1.0\nxi = 1.0");
    let msg = refused_at(&t, line_of(&t, "xi"), "initial.xi");
    assert!(
        msg.contains("unknown field") && msg.contains("of the fork"),
        "{msg}"
    );
    // The fork's spring.
    let t = format!(
        "{}\n[forces]\nspring = {{ stiffness = 1.0, rest_length = 1.0 }}\n",
        good()
    );
    let msg = refused_at(&t, line_of(&t, "spring"), "forces.spring");
    assert!(msg.contains("of the fork"), "{msg}");
    // The fork's [bodies].
    let t = format!("{}\n[bodies]\nm1 = 1.0\n", good());
    let msg = refused_at(&t, line_of(&t, "[bodies]"), "bodies");
    assert!(msg.contains("[sleigh]"), "{msg}");
}

#[test]
fn sleigh_keys_in_a_fork_file_are_refused() {
    let fork = crate::common::text(
        crate::common::PAPER,
        "duration = 1.0\ndt = 0.001\nsample_every = 0.01",
        "",
    );
    let t = format!(
        "{fork}\n[sleigh]\nmass = 1.0\ninertia = 0.2\nblade_point = [-0.5, 0.0]\nblade = [1.0, 0.0]\n"
    );
    let msg = refused_at(&t, line_of(&t, "[sleigh]"), "sleigh");
    assert!(msg.contains("system = \"sleigh\""), "{msg}");
    let t = fork.replace("[initial]\n", "[initial]\nomega = 0.5\n");
    let msg = refused_at(&t, line_of(&t, "omega"), "initial.omega");
    assert!(
        msg.contains("of the sleigh") && msg.contains("fork scenario"),
        "{msg}"
    );
}

#[test]
fn a_zero_blade_and_a_non_finite_blade_point_are_refused() {
    for line in [
        "blade = [0.0, 0.0]",
        "blade = [0.0, nan]",
        "blade = [inf, 1.0]",
    ] {
        let t = with(&good(), "blade =", line);
        refused_at(&t, line_of(&t, "blade ="), "sleigh.blade");
    }
    let t = with(&good(), "blade =", "blade = [0.0, 0.0]");
    let msg = refused_at(&t, line_of(&t, "blade ="), "sleigh.blade");
    assert!(msg.contains("non-zero"), "{msg}");
    let t = with(&good(), "blade_point", "blade_point = [nan, 0.0]");
    refused_at(&t, line_of(&t, "blade_point"), "sleigh.blade_point");
    let t = with(&good(), "blade =", "blade = [1.0]");
    refused_at(&t, line_of(&t, "blade ="), "sleigh.blade");
}

#[test]
fn a_non_positive_mass_or_inertia_is_refused() {
    for (key, line, field) in [
        ("mass", "mass = 0.0", "sleigh.mass"),
        ("mass", "mass = -1.0", "sleigh.mass"),
        ("mass", "mass = nan", "sleigh.mass"),
        ("inertia", "inertia = 0.0", "sleigh.inertia"),
        ("inertia", "inertia = -0.2", "sleigh.inertia"),
        ("inertia", "inertia = inf", "sleigh.inertia"),
    ] {
        let t = with(&good(), key, line);
        refused_at(&t, line_of(&t, key), field);
    }
}

#[test]
fn impossible_initial_data_and_gravity_are_refused() {
    for key in ["x", "y", "theta", "speed", "omega"] {
        let t = with(&good(), &format!("{key} ="), &format!("{key} = nan"));
        refused_at(
            &t,
            line_of(&t, &format!("{key} =")),
            &format!("initial.{key}"),
        );
    }
    let t = format!("{}\n[forces]\ngravity = [0.0, inf]\n", good());
    refused_at(&t, line_of(&t, "gravity"), "forces.gravity");
}

#[test]
fn a_missing_sleigh_table_or_key_is_refused() {
    let text = good();
    let start = text.find("[sleigh]").unwrap();
    let end = text.find("[initial]").unwrap();
    let t = format!("{}{}", &text[..start], &text[end..]);
    let msg = refused_at(&t, 1, "sleigh");
    assert!(msg.contains("[sleigh] table"), "{msg}");
    let t = text.replace("omega = 0.5\n", "");
    let msg = Scenario::parse(&t, "bad.toml").unwrap_err().to_string();
    assert!(
        msg.starts_with("bad.toml:") && msg.contains("omega"),
        "{msg}"
    );
    let t = text.replace("inertia = 0.2\n", "");
    let msg = Scenario::parse(&t, "bad.toml").unwrap_err().to_string();
    assert!(
        msg.starts_with("bad.toml:") && msg.contains("inertia"),
        "{msg}"
    );
}

#[test]
fn methods_that_do_not_apply_to_the_sleigh_are_refused() {
    for name in ["vakonomic", "chaplygin-rk4", "rapier-chetayev-f64"] {
        let t = sleigh_text(&format!("methods = [\"chaplygin\", \"{name}\"]"), "");
        let msg = refused_at(&t, line_of(&t, "methods"), "methods");
        assert!(
            msg.contains(name) && msg.contains("does not apply to the sleigh"),
            "{msg}"
        );
        assert!(
            msg.contains("mclachlan-perlmutter"),
            "{msg} should list the sleigh's methods"
        );
    }
    let t = sleigh_text("methods = [\"chaplygin\"]\nreference = \"vakonomic\"", "");
    refused_at(&t, line_of(&t, "reference"), "reference");
    // A tolerance for a method that cannot be among the sleigh's.
    let t = sleigh_text(
        "methods = [\"chaplygin\"]",
        "\n[tolerances.chaplygin-rk4]\nmax_position_error = 1e-9\n",
    );
    refused_at(
        &t,
        line_of(&t, "[tolerances.chaplygin-rk4]"),
        "tolerances.chaplygin-rk4",
    );
}

#[test]
fn the_closed_form_is_refused_on_an_incline() {
    let t = sleigh_text(
        "methods = [\"closed-form\", \"chaplygin\"]",
        "\n[forces]\ngravity = [0.0, -1.0]\n",
    );
    let msg = refused_at(&t, line_of(&t, "methods"), "methods");
    assert!(msg.contains("closed form"), "{msg}");
    let t = sleigh_text(
        "methods = [\"chaplygin\"]\nreference = \"closed-form\"",
        "\n[forces]\ngravity = [0.0, -1.0]\n",
    );
    refused_at(&t, line_of(&t, "reference"), "reference");
}
