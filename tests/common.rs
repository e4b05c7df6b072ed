//! Helpers shared by the tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use nhfork::scenario::Scenario;

/// Runs the nhfork binary with `args` in `dir`.
pub fn nhfork_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nhfork"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The absolute path of a file of comparisons/.
pub fn comparison_path(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons")
        .join(name)
        .display()
        .to_string()
}

/// A fresh empty folder `nhfork-<name>-<pid>` under the system's temp folder.
pub fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("nhfork-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Standard output then standard error, as text.
pub fn output_text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A file of comparisons/, loaded and validated.
pub fn comparison(name: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons")
        .join(name);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A scenario from TOML text; panics with the error if the text is refused.
pub fn scenario(text: &str) -> Scenario {
    Scenario::parse(text, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

/// A scenario file's text with the given `[initial]` values and extra top-level lines.
pub fn text(initial: [f64; 6], top: &str, rest: &str) -> String {
    let [xi, xi_dot, phi, phi_dot, x1, y1] = initial;
    format!(
        "{top}\n[initial]\nxi = {xi:?}\nxi_dot = {xi_dot:?}\nphi = {phi:?}\nphi_dot = {phi_dot:?}\nx1 = {x1:?}\ny1 = {y1:?}\n{rest}\n"
    )
}

/// The paper's initial data: ξ0 = 1, ξ̇0 = 1, φ0 = 0, φ̇0 = 1, r1 = (−1/2, −1/2).
pub const PAPER: [f64; 6] = [1.0, 1.0, 0.0, 1.0, -0.5, -0.5];

/// The seeded generator the claims use (SplitMix64), so random data is the same on every run.
pub use nhfork::claims::data::Rng;

/// The scenario schema's sleigh (m = 1, I = 0.2, p = (−0.5, 0), b = (1, 0), at the origin with
/// speed 1 and ω = 0.5), over 1 s; `methods` is the methods line (empty for the default).
pub fn sleigh_text(methods: &str, rest: &str) -> String {
    format!(
        "system = \"sleigh\"\nduration = 1.0\ndt = 0.001\nsample_every = 0.01\n{methods}\n\n\
         [sleigh]\nmass = 1.0\ninertia = 0.2\nblade_point = [-0.5, 0.0]\nblade = [1.0, 0.0]\n\n\
         [initial]\nx = 0.0\ny = 0.0\ntheta = 0.0\nspeed = 1.0\nomega = 0.5\n{rest}\n"
    )
}

/// A fork with two walls: M1 at (−0.5, −0.5) with radius 0.1, M2 at (0.5, −0.5) with radius 0.2,
/// a floor at y = −1.2 and a slanted wall through (3, 0); the normals as written are not unit.
pub const WALLS: &str = r#"name = "walls"
duration = 1.0
dt = 0.001
sample_every = 0.01

[bodies]
m1 = 1.0
m2 = 1.0
r1 = 0.1
r2 = 0.2

[initial]
xi = 1.0
xi_dot = 1.0
phi = 0.0
phi_dot = 1.0
x1 = -0.5
y1 = -0.5

[[walls]]
point = [0.0, -1.2]
normal = [0.0, 2.0]

[[walls]]
point = [3.0, 0.0]
normal = [-3.0, 4.0]

[contacts]
restitution = 0.5
"#;

/// True when two fields of a results file say the same: equal text, or numbers within 1e-9 of
/// their size (so that a libm of another machine passes and a changed result does not).
pub fn same_field(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => x == y || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
        _ => a == b,
    }
}
