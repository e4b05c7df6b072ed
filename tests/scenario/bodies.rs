//! The bodies' scenario files (`system = "bodies"`): every refusal with its file, line, column
//! and field, the methods that run them, and the start: the file's velocities projected onto
//! the constraints in the kinetic metric, and reported.

use nalgebra::{DMatrix, Vector2};
use nhfork::bodies::{jacobian, rotate};
use nhfork::record::table;
use nhfork::run::run_scenario;
use nhfork::scenario::{PlanarScene, Scenario, SystemKind};

use crate::common::{PAPER, sleigh_text, text};

/// A fixed post with a disk; a cart on a knife edge with a disk; an arm on a revolute to the
/// cart and a spring to the post; gravity and a floor. Every table of the schema, with the
/// velocities on the constraints and every disk clear of the floor and of the others.
const SCENE: &str = r#"system = "bodies"
duration = 0.1
dt = 0.001
sample_every = 0.01
methods = ["chaplygin"]

[[body]]
name = "post"
mass = 1.0
inertia = 1.0
position = [0.0, 0.0]
angle = 0.0
velocity = [0.0, 0.0]
omega = 0.0
radius = 0.1
fixed = true

[[body]]
name = "cart"
mass = 2.0
inertia = 0.5
position = [1.0, 0.5]
angle = 0.0
velocity = [1.0, 0.0]
omega = 0.0
radius = 0.2

[[body]]
name = "arm"
mass = 1.0
inertia = 0.1
position = [1.5, 0.5]
angle = 0.0
velocity = [1.0, 0.0]
omega = 0.0

[[knife_edge]]
body = "cart"
point = [0.0, 0.0]
blade = [2.0, 0.0]

[[revolute]]
bodies = ["cart", "arm"]
anchors = [[0.25, 0.0], [-0.25, 0.0]]

[[spring]]
bodies = ["post", "arm"]
anchors = [[0.0, 0.0], [0.0, 0.0]]
stiffness = 1.0
rest_length = 1.0

[forces]
gravity = [0.0, -1.0]

[[walls]]
point = [0.0, -1.0]
normal = [0.0, 1.0]

[contacts]
restitution = 0.5
"#;

/// `text` with its first `from` replaced by `to`.
pub(super) fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "no {from:?} in the text");
    text.replacen(from, to, 1)
}

/// The byte offset of the `n`-th (from 0) `needle` in `text`.
pub(super) fn nth(text: &str, needle: &str, n: usize) -> usize {
    let found = text.match_indices(needle).nth(n);
    found
        .unwrap_or_else(|| panic!("no {needle:?} number {n}"))
        .0
}

/// The byte offset of the value of the first line that starts `line` (a `key = value` line).
pub(super) fn value_of(text: &str, line: &str) -> usize {
    let at = nth(text, line, 0);
    at + text[at..].find("= ").expect("a `key = value` line") + 2
}

/// The 1-based line and column (in characters) of a byte offset of `text`.
fn place(text: &str, offset: usize) -> (usize, usize) {
    let lines: Vec<&str> = text[..offset].split('\n').collect();
    let last = lines.last().expect("split gives at least one piece");
    (lines.len(), last.chars().count() + 1)
}

/// Refused at the byte `offset` of `text`, naming the file and exactly `field`; the message.
pub(super) fn refused_at(text: &str, offset: usize, field: &str) -> String {
    let Err(e) = Scenario::parse(text, "bad.toml") else {
        panic!("accepted:\n{text}");
    };
    let (line, column) = place(text, offset);
    let msg = e.to_string();
    assert_eq!(e.file, "bad.toml", "{msg}");
    assert_eq!(e.position, Some((line, column)), "{msg}");
    assert_eq!(e.field.as_deref(), Some(field), "{msg}");
    let head = format!("bad.toml:{line}:{column}: field `{field}`: ");
    assert!(msg.starts_with(&head), "{msg}");
    msg
}

/// The text of SCENE's first `[[table]]` entry, from its header to the blank line after it.
fn entry_of(table: &str) -> &'static str {
    let start = nth(SCENE, &format!("[[{table}]]"), 0);
    let end = SCENE[start..]
        .find("\n\n")
        .map_or(SCENE.len(), |e| start + e + 1);
    &SCENE[start..end]
}

#[test]
fn the_scene_is_read_with_every_table() {
    let s = Scenario::parse(SCENE, "cart.toml").unwrap();
    assert_eq!((s.kind(), s.name.as_str()), (SystemKind::Bodies, "cart"));
    let b = s.bodies();
    let scene = &b.scene;
    assert_eq!(scene.bodies().len(), 3);
    assert_eq!(scene.dynamic_bodies(), [1, 2], "the post is fixed");
    assert_eq!(scene.dof_count(), 6);
    let counts = [
        scene.knife_edges().len(),
        scene.revolutes().len(),
        scene.springs().len(),
        scene.walls().len(),
    ];
    assert_eq!(counts, [1, 1, 1, 1]);
    assert_eq!(
        scene.knife_edges()[0].blade,
        Vector2::new(1.0, 0.0),
        "normalised"
    );
    assert_eq!(scene.gravity(), Vector2::new(0.0, -1.0));
    assert_eq!(scene.restitution(), 0.5);
    assert_eq!(
        b.start,
        scene.initial_state(),
        "on the constraints: nothing moves"
    );
    assert_eq!(s.reference, "chaplygin");
}

#[test]
fn revolute_anchors_apart_at_the_start_are_refused_with_their_distance() {
    // The arm 2e-9 further along x: twice the largest gap the scene allows.
    let arm_x = 1.500000002;
    let t = edit(
        SCENE,
        "position = [1.5, 0.5]",
        &format!("position = [{arm_x}, 0.5]"),
    );
    let msg = refused_at(&t, value_of(&t, "anchors = [[0.25"), "revolute[0].anchors");
    let cart = Vector2::new(1.0, 0.5) + rotate(0.0, Vector2::new(0.25, 0.0));
    let arm = Vector2::new(arm_x, 0.5) + rotate(0.0, Vector2::new(-0.25, 0.0));
    let gap = (cart - arm).norm();
    assert!(msg.contains(&format!("{gap:.3e} apart at t = 0")), "{msg}");
    assert!(msg.contains("at most 1e-9 allowed"), "{msg}");
    // Where each anchor is, so that the user knows which way to move a body.
    for (name, at) in [("cart", cart), ("arm", arm)] {
        let written = format!("`{name}`'s at ({}, {})", at.x, at.y);
        assert!(msg.contains(&written), "{msg} should say {written}");
    }
    // Half the allowed gap is accepted.
    let t = edit(
        SCENE,
        "position = [1.5, 0.5]",
        "position = [1.5000000005, 0.5]",
    );
    assert!(Scenario::parse(&t, "ok.toml").is_ok());
}

#[test]
fn unknown_body_names_are_refused_with_the_names_there_are() {
    for (from, to, unknown, field) in [
        (
            "body = \"cart\"",
            "body = \"cat\"",
            "cat",
            "knife_edge[0].body",
        ),
        (
            "[\"cart\", \"arm\"]",
            "[\"cart\", \"ram\"]",
            "ram",
            "revolute[0].bodies",
        ),
        (
            "[\"post\", \"arm\"]",
            "[\"pots\", \"arm\"]",
            "pots",
            "spring[0].bodies",
        ),
    ] {
        let t = edit(SCENE, from, to);
        let msg = refused_at(&t, nth(&t, &format!("\"{unknown}\""), 0), field);
        assert!(
            msg.contains(&format!("no [[body]] is named `{unknown}`")),
            "{msg}"
        );
        assert!(msg.contains("the bodies are: post, cart, arm"), "{msg}");
    }
}

#[test]
fn a_duplicate_body_name_is_refused_at_the_second() {
    let t = edit(SCENE, "name = \"arm\"", "name = \"cart\"");
    let msg = refused_at(&t, nth(&t, "\"cart\"", 1), "body[2].name");
    assert!(
        msg.contains("`cart` is already the name of body[1]"),
        "{msg}"
    );
}

#[test]
fn a_knife_edge_on_a_fixed_body_is_refused() {
    let t = edit(SCENE, "body = \"cart\"", "body = \"post\"");
    let msg = refused_at(&t, nth(&t, "\"post\"", 1), "knife_edge[0].body");
    assert!(msg.contains("`post` is fixed"), "{msg}");
}

#[test]
fn a_zero_blade_is_refused() {
    let t = edit(SCENE, "blade = [2.0, 0.0]", "blade = [0.0, 0.0]");
    let msg = refused_at(&t, value_of(&t, "blade ="), "knife_edge[0].blade");
    assert!(msg.contains("non-zero direction"), "{msg}");
}

#[test]
fn a_mass_or_inertia_not_positive_is_refused() {
    for (key, good) in [("mass", "2.0"), ("inertia", "0.5")] {
        for value in ["0.0", "-1.0"] {
            let line = format!("{key} = {value}");
            let t = edit(SCENE, &format!("{key} = {good}"), &line);
            let msg = refused_at(&t, value_of(&t, &line), &format!("body[1].{key}"));
            let got = value.parse::<f64>().unwrap();
            assert!(
                msg.contains(&format!("must be positive, got {got}")),
                "{msg}"
            );
        }
    }
}

#[test]
fn a_disk_that_starts_inside_a_wall_is_refused_at_the_wall() {
    // A ceiling at y = 0.6: the cart's disk (radius 0.2 at y = 0.5) is 0.1 inside it.
    let t = format!("{SCENE}\n[[walls]]\npoint = [0.0, 0.6]\nnormal = [0.0, -1.0]\n");
    let msg = refused_at(&t, nth(&t, "[[walls]]", 1), "walls[1]");
    let depth = 0.2 - (0.6 - 0.5);
    assert!(
        msg.contains("body `cart` (radius 0.2 at (1, 0.5))"),
        "{msg}"
    );
    assert!(
        msg.contains(&format!("{depth:.3e} inside walls[1]")),
        "{msg}"
    );
}

#[test]
fn a_spring_not_stiff_is_refused() {
    for value in ["0.0", "-1.0"] {
        let t = edit(SCENE, "stiffness = 1.0", &format!("stiffness = {value}"));
        let msg = refused_at(&t, value_of(&t, "stiffness ="), "spring[0].stiffness");
        let got = value.parse::<f64>().unwrap();
        assert!(
            msg.contains(&format!("must be positive, got {got}")),
            "{msg}"
        );
    }
}

#[test]
fn dependent_constraints_are_refused_at_the_one_that_repeats_the_others() {
    let t = format!("{SCENE}\n{}", entry_of("knife_edge"));
    let msg = refused_at(&t, nth(&t, "[[knife_edge]]", 1), "knife_edge[1]");
    assert!(msg.contains("lost rank: knife_edge 1"), "{msg}");
}

#[test]
fn the_other_systems_tables_are_refused_in_a_bodies_file() {
    let t = format!("{SCENE}\n[initial]\nx = 0.0\n");
    let msg = refused_at(&t, nth(&t, "[initial]", 0), "initial");
    assert!(
        msg.contains("each [[body]] gives its own position"),
        "{msg}"
    );
    let t = format!("{SCENE}\n[bodies]\nm1 = 1.0\n");
    let msg = refused_at(&t, nth(&t, "[bodies]", 0), "bodies");
    assert!(msg.contains("each body is a [[body]] table"), "{msg}");
}

#[test]
fn the_bodies_tables_are_refused_in_a_fork_or_a_sleigh_file() {
    let fork = text(PAPER, "duration = 1.0\ndt = 0.001\nsample_every = 0.01", "");
    let sleigh = sleigh_text("", "");
    for table in ["body", "knife_edge", "revolute", "spring"] {
        for (file, kind) in [(&fork, "fork"), (&sleigh, "sleigh")] {
            let t = format!("{file}\n{}", entry_of(table));
            let msg = refused_at(&t, nth(&t, &format!("[[{table}]]"), 0), table);
            let says = format!("in a {kind} scenario: it is a table of system = \"bodies\"");
            assert!(msg.contains(&says), "{msg}");
        }
    }
}

#[test]
fn an_unknown_key_in_a_body_is_refused_at_the_key() {
    let t = edit(SCENE, "radius = 0.2", "radius = 0.2\ncolour = \"red\"");
    let msg = refused_at(&t, nth(&t, "colour", 0), "body[1].colour");
    assert!(msg.contains("unknown field `colour`"), "{msg}");
}

#[test]
fn methods_that_do_not_run_the_bodies_are_refused_at_their_name() {
    for name in ["closed-form", "vakonomic", "rapier-chetayev-f64"] {
        let list = format!("methods = [\"chaplygin\", \"{name}\"]");
        let t = edit(SCENE, "methods = [\"chaplygin\"]", &list);
        let msg = refused_at(&t, nth(&t, &format!("\"{name}\""), 0), "methods");
        assert!(
            msg.contains(&format!("`{name}` does not apply to the bodies")),
            "{msg}"
        );
        assert!(
            msg.contains("mclachlan-perlmutter"),
            "{msg} should list the bodies' methods"
        );
        let reference = format!("methods = [\"chaplygin\"]\nreference = \"{name}\"");
        let t = edit(SCENE, "methods = [\"chaplygin\"]", &reference);
        refused_at(&t, nth(&t, &format!("\"{name}\""), 0), "reference");
    }
}

#[test]
fn the_plugins_methods_run_scenes_where_two_moving_disks_may_meet() {
    let with = |text: &str, methods: &str| edit(text, "methods = [\"chaplygin\"]", methods);
    // The arm's disk and the cart's may meet.
    let two = edit(
        SCENE,
        "position = [1.5, 0.5]",
        "position = [1.5, 0.5]\nradius = 0.1",
    );
    for name in [
        "rapier-geometric-f64",
        "rapier-projection-f64",
        "rapier-motor-f64",
    ] {
        let t = with(&two, &format!("methods = [\"chaplygin\", \"{name}\"]"));
        let s = Scenario::parse(&t, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.methods, ["chaplygin", name]);
    }
    // Without `methods`, the default has the plugin's methods.
    let s = Scenario::parse(&two.replace("methods = [\"chaplygin\"]\n", ""), "ok.toml").unwrap();
    assert!(
        s.methods.contains(&"rapier-geometric-f64"),
        "{:?}",
        s.methods
    );
}

/// The file's velocities (v_x, v_y, ω) of the cart and the arm, off the constraints: the cart
/// slides across its blade, and the arm's anchor moves away from the cart's.
const CART_V: [f64; 3] = [1.0, 0.3, 0.2];
const ARM_V: [f64; 3] = [0.5, -0.2, 1.0];

/// SCENE with the cart's and the arm's velocities `CART_V` and `ARM_V`.
fn off_the_constraints() -> String {
    let line = |[vx, vy, w]: [f64; 3]| format!("velocity = [{vx:?}, {vy:?}]\nomega = {w:?}");
    let on = "velocity = [1.0, 0.0]\nomega = 0.0";
    let t = edit(SCENE, on, &line(CART_V));
    edit(&t, on, &line(ARM_V))
}

/// An orthonormal basis of the null space of `j` (as columns): the right singular vectors of
/// `j`, padded with zero rows to a square, whose singular values vanish.
fn null_space(j: &DMatrix<f64>) -> DMatrix<f64> {
    let n = j.ncols();
    let mut square = DMatrix::zeros(n, n);
    square.rows_mut(0, j.nrows()).copy_from(j);
    let svd = square.svd(false, true);
    let v_t = svd.v_t.expect("asked for V");
    let top = svd.singular_values.max();
    let null: Vec<usize> = (0..n)
        .filter(|&k| svd.singular_values[k] <= 1e-12 * top)
        .collect();
    DMatrix::from_fn(n, null.len(), |r, c| v_t[(null[c], r)])
}

/// The largest |J v'| of the start: measured 2.2e-16 (round-off of O(1) speeds), times 3.
const ON_THE_CONSTRAINTS: f64 = 7e-16;
/// The largest |zᵀ M (v − v')| over the null space's basis z: measured 8.3e-17, times 3.
const M_ORTHOGONAL: f64 = 2.5e-16;

#[test]
fn the_start_is_the_files_velocities_moved_least_in_the_kinetic_metric() {
    let s = Scenario::parse(&off_the_constraints(), "off.toml").unwrap();
    let (scene, start) = (&s.bodies().scene, &s.bodies().start);
    let given = scene.initial_state();
    assert_eq!(
        given.bodies[1].omega, CART_V[2],
        "initial_state is the file's"
    );
    for (a, b) in given.bodies.iter().zip(&start.bodies) {
        assert_eq!(
            (a.position, a.angle),
            (b.position, b.angle),
            "positions are kept"
        );
    }
    let (v, projected) = (given.velocities(scene), start.velocities(scene));
    let j = jacobian(scene, start);
    assert!(
        (&j * &v).amax() > 0.1,
        "the file's velocities break the constraints"
    );
    let residual = (&j * &projected).amax();
    assert!(residual <= ON_THE_CONSTRAINTS, "{residual:e}");
    // The least move in ‖·‖_M: v − v' is M-orthogonal to every feasible velocity.
    let null = null_space(&j);
    assert_eq!(
        null.ncols(),
        scene.dof_count() - j.nrows(),
        "J has full rank"
    );
    let m = DMatrix::from_diagonal(&scene.mass_diagonal());
    let across = (null.transpose() * &m * (&v - &projected)).amax();
    assert!(across <= M_ORTHOGONAL, "{across:e}");
    // Which the least move in the plain Euclidean norm is not, with these unequal masses: the
    // check tells the metrics apart.
    let jjt = (&j * j.transpose()).cholesky().unwrap();
    let euclidean = j.transpose() * jjt.solve(&(&j * &v));
    assert!((null.transpose() * &m * euclidean).amax() > 1e-2);
}

#[test]
fn the_run_names_each_moved_body_with_its_figures() {
    let s = Scenario::parse(&off_the_constraints(), "off.toml").unwrap();
    let (b, lines) = (s.bodies(), s.bodies().moves());
    for (name, i, [vx, vy, w]) in [("cart", 1, CART_V), ("arm", 2, ARM_V)] {
        let start = &b.start.bodies[i];
        let dv = (Vector2::new(vx, vy) - start.velocity).norm();
        let dw = (w - start.omega).abs();
        assert!(dv.max(dw) > PlanarScene::REPORTED_MOVE, "{name} moved");
        let head = format!("body `{name}`: its initial velocity was projected");
        let line = lines.iter().find(|l| l.starts_with(&head));
        let line = line.unwrap_or_else(|| panic!("no line for {name}: {lines:?}"));
        assert!(
            line.ends_with(&format!("v by {dv:.3e} and ω by {dw:.3e}")),
            "{line}"
        );
    }
    assert_eq!(lines.len(), 2, "the fixed post never moves: {lines:?}");
    let run = run_scenario(&s);
    let out = table::summary(&run, &run.metrics());
    for line in &lines {
        assert!(out.contains(&format!("\n  {line}\n")), "{out}");
    }
}

#[test]
fn a_start_on_the_constraints_or_moved_by_round_off_gives_no_line() {
    let s = Scenario::parse(SCENE, "cart.toml").unwrap();
    assert!(s.bodies().moves().is_empty());
    let run = run_scenario(&s);
    let out = table::summary(&run, &run.metrics());
    assert!(out.contains("system bodies: 3 bodies (1 fixed)"), "{out}");
    assert!(!out.contains("projected"), "{out}");
    // A sideways speed of 1e-13 moves the cart, by less than what is reported; 1e-11 is.
    for (vy, lines) in [("1e-13", 0), ("1e-11", 1)] {
        let t = edit(
            SCENE,
            "velocity = [1.0, 0.0]",
            &format!("velocity = [1.0, {vy}]"),
        );
        let b = Scenario::parse(&t, "cart.toml").unwrap().bodies().clone();
        let moved = b.moved.iter().map(|m| m.linear.max(m.angular));
        let largest = moved.fold(0.0, f64::max);
        assert!(
            largest > 0.0,
            "the projection moved something for vy = {vy}"
        );
        let reported = largest > PlanarScene::REPORTED_MOVE;
        assert_eq!((reported, b.moves().len()), (lines == 1, lines), "{vy}");
    }
}

#[test]
fn a_lateral_force_limit_not_positive_and_finite_is_refused_at_its_value() {
    for value in ["0.0", "-1.0", "inf", "nan"] {
        let line = format!("max_lateral_force = {value}");
        let t = edit(
            SCENE,
            "blade = [2.0, 0.0]",
            &format!("blade = [2.0, 0.0]\n{line}"),
        );
        let msg = refused_at(
            &t,
            value_of(&t, "max_lateral_force ="),
            "knife_edge[0].max_lateral_force",
        );
        assert!(msg.contains("must be a positive, finite force"), "{msg}");
        assert!(msg.contains("leave the key out for no limit"), "{msg}");
    }
    let t = edit(
        SCENE,
        "blade = [2.0, 0.0]",
        "blade = [2.0, 0.0]\nmax_lateral_force = 2.5",
    );
    let s = Scenario::parse(&t, "ok.toml").unwrap();
    assert_eq!(
        s.bodies().scene.knife_edges()[0].max_lateral_force,
        Some(2.5)
    );
    let plain = Scenario::parse(SCENE, "ok.toml").unwrap();
    assert_eq!(
        plain.bodies().scene.knife_edges()[0].max_lateral_force,
        None
    );
}

/// A skate launched across its limited blade, with the `methods` line `methods`.
fn limited_skate(methods: &str) -> String {
    format!(
        "system = \"bodies\"\nduration = 0.1\ndt = 0.01\nsample_every = 0.01\n{methods}\n\n\
         [[body]]\nname = \"skate\"\nmass = 1.0\ninertia = 0.2\nposition = [0.0, 0.0]\n\
         angle = 0.0\nvelocity = [1.0, 0.5]\nomega = 0.0\n\n\
         [[knife_edge]]\nbody = \"skate\"\npoint = [0.0, 0.0]\nblade = [1.0, 0.0]\n\
         max_lateral_force = 0.3\n"
    )
}

#[test]
fn the_methods_whose_blades_cannot_skid_are_refused_on_a_scene_with_a_limit() {
    for name in [
        "mclachlan-perlmutter",
        "rapier-motor-f64",
        "rapier-motor-f32",
    ] {
        let t = limited_skate(&format!("methods = [\"chaplygin\", \"{name}\"]"));
        let msg = refused_at(&t, nth(&t, &format!("\"{name}\""), 0), "methods");
        assert!(
            msg.contains(&format!(
                "`{name}` cannot run a scene with a `max_lateral_force`"
            )),
            "{msg}"
        );
        assert!(
            msg.contains(
                "chaplygin, rapier-projection-f64, rapier-projection-f32, rapier-geometric-f64, \
                 rapier-geometric-f32"
            ),
            "{msg}"
        );
    }
    // Without `methods`, the default is those that skid.
    let s = Scenario::parse(&limited_skate(""), "ok.toml").unwrap();
    let skid = [
        "chaplygin",
        "rapier-projection-f64",
        "rapier-projection-f32",
        "rapier-geometric-f64",
        "rapier-geometric-f32",
    ];
    assert_eq!(s.methods, skid);
}

#[test]
fn a_limited_blades_slip_at_the_start_is_kept_and_the_rest_projected() {
    // The cart's blade limited, the arm off the revolute: the revolute's rows are projected
    // (the anchors' velocities agree), the blade's slip is left as the file gives it.
    let arm = "velocity = [1.0, 0.0]\nomega = 0.0\n\n[[knife_edge]]";
    let off = edit(SCENE, arm, &arm.replace("[1.0, 0.0]", "[1.0, 0.3]"));
    let t = edit(
        &off,
        "blade = [2.0, 0.0]",
        "blade = [2.0, 0.0]\nmax_lateral_force = 1.0",
    );
    let s = Scenario::parse(&t, "ok.toml").unwrap();
    let (scene, start) = (&s.bodies().scene, &s.bodies().start);
    let j = jacobian(scene, start) * start.velocities(scene);
    // Measured: the revolute's rows 0 and 0 (round-off of O(1) speeds at most); the blade's
    // slip 0.0667 m/s.
    assert!(j[1].abs() < 1e-16 && j[2].abs() < 1e-16, "{j}");
    assert!(j[0].abs() > 0.05, "{j}");
}
