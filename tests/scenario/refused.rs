//! Bad input is refused before anything runs, naming the file, the line and the field.

use nhfork::scenario::{Scenario, ScenarioError};

const GOOD: &str = r#"name = "ok"
duration = 1.0
dt = 0.001
sample_every = 0.01
methods = ["closed-form", "chaplygin"]

[bodies]
m1 = 1.0
m2 = 1.0

[initial]
xi = 1.0
xi_dot = 1.0
phi = 0.0
phi_dot = 1.0
x1 = -0.5
y1 = -0.5
"#;

/// GOOD with the first line starting `key` replaced by `line` (or `line` appended if absent).
fn with(key: &str, line: &str) -> String {
    let mut found = false;
    let mut out: Vec<String> = GOOD
        .lines()
        .map(|l| {
            if !found && l.starts_with(key) {
                found = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    if !found {
        out.push(line.to_string());
    }
    out.join("\n") + "\n"
}

fn refused(text: &str) -> ScenarioError {
    match Scenario::parse(text, "bad.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

/// Refused, with a message naming the file, the given line and the field.
fn refused_at(text: &str, line: usize, field: &str) -> String {
    let e = refused(text);
    let msg = e.to_string();
    assert_eq!(e.file, "bad.toml", "{msg}");
    assert_eq!(e.position.map(|p| p.0), Some(line), "{msg}");
    assert!(msg.starts_with(&format!("bad.toml:{line}:")), "{msg}");
    assert!(msg.contains(field), "{msg} should name {field}");
    msg
}

fn line_of(text: &str, key: &str) -> usize {
    text.lines().position(|l| l.starts_with(key)).unwrap() + 1
}

#[test]
fn the_good_file_is_accepted() {
    let s = Scenario::parse(GOOD, "good.toml").unwrap();
    assert_eq!(s.name, "ok");
    assert_eq!(s.sample_intervals(), 100);
    assert_eq!(s.steps_per_sample(), 10);
}

#[test]
fn syntax_error() {
    let t = with("dt", "dt = = 0.001");
    refused_at(&t, line_of(&t, "dt"), "dt");
}

#[test]
fn unknown_key() {
    let t = with("[initial]", "[initial]\nspeed = 3.0");
    let msg = refused_at(&t, line_of(&t, "speed"), "speed");
    assert!(msg.contains("unknown field"), "{msg}");
    let t = with("name", "name = \"ok\"\ncolour = \"red\"");
    refused_at(&t, line_of(&t, "colour"), "colour");
}

#[test]
fn wrong_type() {
    let t = with("duration", "duration = \"long\"");
    refused_at(&t, line_of(&t, "duration"), "duration");
    let t = with("m1", "m1 = [1.0]");
    refused_at(&t, line_of(&t, "m1"), "bodies.m1");
}

#[test]
fn missing_field() {
    let t = GOOD.replace("phi_dot = 1.0\n", "");
    let msg = refused(&t).to_string();
    assert!(msg.starts_with("bad.toml:"), "{msg}");
    assert!(msg.contains("phi_dot"), "{msg}");
}

#[test]
fn non_finite_or_non_positive_duration_dt_and_mass() {
    for (key, line, field) in [
        ("duration", "duration = 0.0", "duration"),
        ("duration", "duration = -1.0", "duration"),
        ("duration", "duration = inf", "duration"),
        ("duration", "duration = nan", "duration"),
        ("dt", "dt = 0.0", "dt"),
        ("dt", "dt = -0.001", "dt"),
        ("dt", "dt = nan", "dt"),
        ("m1", "m1 = 0.0", "bodies.m1"),
        ("m2", "m2 = -2.0", "bodies.m2"),
        ("m2", "m2 = inf", "bodies.m2"),
        ("x1", "x1 = nan", "initial.x1"),
    ] {
        let t = with(key, line);
        refused_at(&t, line_of(&t, key), field);
    }
}

#[test]
fn sample_every_not_a_whole_multiple_of_dt() {
    let t = with("sample_every", "sample_every = 0.0125");
    let msg = refused_at(&t, line_of(&t, "sample_every"), "sample_every");
    assert!(msg.contains("whole multiple"), "{msg}");
}

#[test]
fn xi_not_positive() {
    for v in ["0.0", "-1.0"] {
        let t = with("xi =", &format!("xi = {v}"));
        refused_at(&t, line_of(&t, "xi ="), "initial.xi");
    }
}

#[test]
fn unknown_method() {
    let t = with("methods", "methods = [\"closed-form\", \"verlet\"]");
    let msg = refused_at(&t, line_of(&t, "methods"), "methods");
    assert!(
        msg.contains("verlet") && msg.contains("chaplygin-rk4"),
        "{msg}"
    );
    let t = with("methods", "methods = [\"chaplygin\"]\nreference = \"nope\"");
    refused_at(&t, line_of(&t, "reference"), "reference");
}

#[test]
fn closed_form_with_forces() {
    let t = format!("{GOOD}\n[forces]\ngravity = [0.0, -1.0]\n");
    let msg = refused_at(&t, line_of(&t, "methods"), "methods");
    assert!(msg.contains("closed form"), "{msg}");
    let t = format!(
        "{}\n[forces]\nspring = {{ stiffness = 1.0, rest_length = 1.0 }}\n",
        with(
            "methods",
            "methods = [\"chaplygin\"]\nreference = \"closed-form\""
        )
    );
    refused_at(&t, line_of(&t, "reference"), "reference");
}

#[test]
fn impossible_forces_and_tolerances() {
    let t = format!(
        "{}\n[forces]\nspring = {{ stiffness = -1.0, rest_length = 1.0 }}\n",
        with("methods", "methods = [\"chaplygin\"]")
    );
    refused_at(&t, line_of(&t, "spring"), "forces.spring.stiffness");
    let t = format!("{GOOD}\n[tolerances.chaplygin]\nmax_position_error = -1e-9\n");
    refused_at(
        &t,
        line_of(&t, "max_position_error"),
        "tolerances.chaplygin.max_position_error",
    );
    let t = format!("{GOOD}\n[tolerances.chaplygin-rk4]\nmax_position_error = 1e-9\n");
    refused_at(
        &t,
        line_of(&t, "[tolerances.chaplygin-rk4]"),
        "tolerances.chaplygin-rk4",
    );
}

#[test]
fn a_position_error_horizon_outside_the_run_or_without_its_tolerance() {
    // GOOD runs 1 s; the horizon must lie in (0, 1] and bound a max_position_error.
    let field = "tolerances.chaplygin.position_error_until";
    for (until, why) in [
        ("0.0", "must be positive"),
        ("-1.0", "must be positive"),
        ("nan", "must be a finite number"),
        ("inf", "must be a finite number"),
        ("1.5", "must not exceed the duration 1 s"),
    ] {
        let t = format!(
            "{GOOD}\n[tolerances.chaplygin]\nmax_position_error = 1e-9\nposition_error_until = {until}\n"
        );
        let msg = refused_at(&t, line_of(&t, "position_error_until"), field);
        assert!(msg.contains(why), "{until}: {msg}");
    }
    let t = format!("{GOOD}\n[tolerances.chaplygin]\nposition_error_until = 0.5\n");
    let msg = refused_at(&t, line_of(&t, "position_error_until"), field);
    assert!(msg.contains("max_position_error"), "{msg}");
    // At the duration itself it is accepted.
    let t = format!(
        "{GOOD}\n[tolerances.chaplygin]\nmax_position_error = 1e-9\nposition_error_until = 1.0\n"
    );
    let s = Scenario::parse(&t, "good.toml").unwrap();
    assert_eq!(
        s.tolerances_for("chaplygin").position_error_until,
        Some(1.0)
    );
}

#[test]
fn a_file_that_cannot_be_read_is_named() {
    let e = Scenario::from_file(std::path::Path::new("/nonexistent/scene.toml")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("/nonexistent/scene.toml: cannot read"),
        "{e}"
    );
}

#[test]
fn impossible_rapier_settings() {
    for (line, field) in [
        ("substeps = 0", "rapier.substeps"),
        ("substeps = 1.5", "rapier.substeps"),
        ("pgs_iterations = -1", "rapier.pgs_iterations"),
        ("warmstart = 1.5", "rapier.warmstart"),
        ("max_linear_velocity = 0.0", "rapier.max_linear_velocity"),
        ("length_unit = nan", "rapier.length_unit"),
        ("substep = 2", "rapier.substep"),
    ] {
        let t = format!("{GOOD}\n[rapier]\n{line}\n");
        let key = line.split(' ').next().unwrap();
        refused_at(&t, line_of(&t, key), field);
    }
    let s = Scenario::parse(
        &format!("{GOOD}\n[rapier]\nsubsteps = 2\nmax_linear_velocity = 50.0\n"),
        "ok.toml",
    )
    .unwrap();
    assert_eq!(s.rapier.substeps, 2);
    assert_eq!(s.rapier.max_linear_velocity, Some(50.0));
    assert_eq!(
        Scenario::parse(GOOD, "ok.toml")
            .unwrap()
            .rapier
            .max_linear_velocity,
        None
    );
}

#[test]
fn a_missing_key_is_named_with_its_table() {
    // Found by tests/scenario/fuzz.rs: the message named `xi` but not its table, and the
    // refusal had no field.
    let t = GOOD.replace("xi = 1.0\n", "");
    let e = refused(&t);
    assert_eq!(e.field.as_deref(), Some("initial.xi"), "{e}");
    assert_eq!(e.position, Some((line_of(&t, "[initial]"), 1)), "{e}");
    let t = format!("{GOOD}\n[forces]\nspring = {{ stiffness = 1.0 }}\n");
    let e = refused(&t);
    assert_eq!(e.field.as_deref(), Some("forces.spring.rest_length"), "{e}");
    assert_eq!(e.position.map(|p| p.0), Some(line_of(&t, "spring")), "{e}");
    // At the top level, whatever the first line holds.
    let t = GOOD.replace("duration = 1.0\n", "");
    let e = refused(&t);
    assert_eq!(e.field.as_deref(), Some("duration"), "{e}");
}

#[test]
fn an_unknown_key_in_a_header_is_named() {
    // Found by tests/scenario/fuzz.rs: `[olerances.chaplygin]` was refused at its place but
    // with no field.
    let t = format!("{GOOD}\n[olerances.chaplygin]\nmax_position_error = 1e-9\n");
    let msg = refused_at(&t, line_of(&t, "[olerances"), "field `olerances`");
    assert!(msg.contains("unknown field"), "{msg}");
    let t = format!("{GOOD}\n[bodies.m3]\nx = 1.0\n");
    refused_at(&t, line_of(&t, "[bodies.m3]"), "field `bodies.m3`");
}

#[test]
fn a_file_that_is_not_utf8_is_refused_at_its_first_bad_byte() {
    // Found by tests/scenario/fuzz.rs: such a file was refused as unreadable, with no place.
    let dir = crate::common::fresh_dir("not-utf8");
    let path = dir.join("bad.toml");
    let mut bytes = GOOD.as_bytes().to_vec();
    let at = GOOD.find("m2").unwrap() + 1;
    bytes[at] = 0xff;
    std::fs::write(&path, &bytes).unwrap();
    let e = Scenario::from_file(&path).unwrap_err();
    assert_eq!(e.position, Some((line_of(GOOD, "m2"), 2)), "{e}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{}:{}:2: ", path.display(), line_of(GOOD, "m2")))
            && shown.contains("not UTF-8")
            && shown.contains("0xff"),
        "{shown}"
    );
}

#[test]
fn a_number_too_large_for_its_energy_to_be_finite() {
    // Found by tests/scenario/fuzz.rs: xi_dot = 1e200 loaded, with an initial energy of inf,
    // and ran to a table of infinite errors. 1e50 is the largest magnitude.
    for (key, line, field) in [
        ("xi_dot", "xi_dot = 1e200", "initial.xi_dot"),
        ("m1", "m1 = 1e51", "bodies.m1"),
        ("x1", "x1 = -1e300", "initial.x1"),
    ] {
        let t = with(key, line);
        let msg = refused_at(&t, line_of(&t, key), field);
        assert!(msg.contains("at most 1e50 in magnitude"), "{msg}");
    }
    let t = format!("{GOOD}\n[forces]\ngravity = [0.0, -1e60]\n");
    let t = t.replace("\"closed-form\", ", "");
    refused_at(&t, line_of(&t, "gravity"), "forces.gravity");
    // At the bound it loads.
    Scenario::parse(&with("xi_dot", "xi_dot = 1e50"), "ok.toml").unwrap();
}

#[test]
fn a_dotted_key_with_spaced_dots_is_named_without_the_spaces() {
    // Found by tests/scenario/fuzz.rs: `0	.max_constraint_violation` was named with its tab.
    let t = format!("{GOOD}\n[tolerances.chaplygin]\nbogus . max_energy_drift = 1.0\n");
    let e = refused(&t);
    assert_eq!(
        e.field.as_deref(),
        Some("tolerances.chaplygin.bogus.max_energy_drift"),
        "{e}"
    );
    assert_eq!(e.position.map(|p| p.0), Some(line_of(&t, "bogus")), "{e}");
}
