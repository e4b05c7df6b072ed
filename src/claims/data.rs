//! The data the claims are checked on: the paper's, the two special cases it names, and random
//! data from a fixed seed.

use nalgebra::Vector2;

use crate::fork::{Forces, Masses, PaperCoords, Spring};
use crate::run::run_method;
use crate::scenario::Scenario;

/// The seed of the random data (the paper's year).
pub const SEED: u64 = 2008;

/// Random general data sets.
pub const RANDOM_GENERAL: usize = 6;

/// Random data sets per special case (besides the named one).
pub const RANDOM_SPECIAL: usize = 3;

/// Random data sets with forces and unequal masses.
pub const RANDOM_FORCED: usize = 4;

/// Every motion is followed over [0, DURATION].
pub const DURATION: f64 = 5.0;

/// Samples of a motion are this far apart.
pub const SAMPLE_EVERY: f64 = 0.01;

/// One set of initial data, with its masses and forces.
#[derive(Clone, Debug, PartialEq)]
pub struct DataSet {
    /// A short name.
    pub name: String,
    /// Initial state.
    pub initial: PaperCoords,
    /// Masses.
    pub masses: Masses,
    /// Forces.
    pub forces: Forces,
}

/// Data sets checked together: a claim about all of them is decided by the worst.
#[derive(Clone, Debug, PartialEq)]
pub struct Family {
    /// As printed in the table.
    pub name: String,
    /// True for the paper's stated special cases (ξ̇0 = 0, φ̇0 = 0).
    pub special: bool,
    /// The data sets.
    pub sets: Vec<DataSet>,
}

/// A small deterministic generator (SplitMix64).
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// Initial data from (ξ0, ξ̇0, φ0, φ̇0, x1, y1), as scenario files give it.
pub fn coords([xi, xi_dot, phi, phi_dot, x1, y1]: [f64; 6]) -> PaperCoords {
    PaperCoords {
        x1,
        y1,
        xi,
        phi,
        xi_dot,
        u: xi * phi_dot,
    }
}

fn inertial(name: &str, d: [f64; 6]) -> DataSet {
    DataSet {
        name: name.to_string(),
        initial: coords(d),
        masses: Masses::default(),
        forces: Forces::default(),
    }
}

/// The paper's data: ξ0 = 1, ξ̇0 = 1, φ0 = 0, φ̇0 = 1, r1(0) = (−1/2, −1/2).
pub fn paper() -> DataSet {
    inertial("paper", [1.0, 1.0, 0.0, 1.0, -0.5, -0.5])
}

/// comparisons/circle.toml's data: ξ̇0 = 0.
pub fn circle() -> DataSet {
    inertial("circle", [1.0, 0.0, 0.0, 1.0, -0.5, -0.5])
}

/// comparisons/line.toml's data: φ̇0 = 0.
pub fn line() -> DataSet {
    inertial("line", [1.0, 1.0, 0.5, 0.0, -0.5, -0.5])
}

/// Which kind of random data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    General,
    Circle,
    Line,
}

/// Random initial data: ξ0 ∈ [0.5, 2], ξ̇0 ∈ [−0.3, 1.2] with |ξ̇0| ≥ 0.1 and ξ0 + 5 ξ̇0 ≥ 0.3 ξ0
/// (the masses stay apart over [0, 5]), φ0 ∈ [−π, π], φ̇0 ∈ [−1.5, 1.5] with |φ̇0| ≥ 0.2,
/// r1 ∈ [−1, 1]²; ξ̇0 = 0 for a circle, φ̇0 = 0 for a line.
fn draw(rng: &mut Rng, kind: Kind) -> [f64; 6] {
    loop {
        let xi = rng.range(0.5, 2.0);
        let xi_dot = rng.range(-0.3, 1.2);
        let phi = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
        let phi_dot = rng.range(-1.5, 1.5);
        let (x1, y1) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let xi_dot = if kind == Kind::Circle { 0.0 } else { xi_dot };
        let phi_dot = if kind == Kind::Line { 0.0 } else { phi_dot };
        let apart = xi + DURATION * xi_dot >= 0.3 * xi;
        let xi_ok = kind == Kind::Circle || xi_dot.abs() >= 0.1;
        let phi_ok = kind == Kind::Line || phi_dot.abs() >= 0.2;
        if apart && xi_ok && phi_ok {
            return [xi, xi_dot, phi, phi_dot, x1, y1];
        }
    }
}

/// The families of inertial data: the paper's, the circles (ξ̇0 = 0), the lines (φ̇0 = 0) and
/// general random data, each special family holding its comparisons/ file's data first.
pub struct Families {
    /// The paper's data.
    pub paper: Family,
    /// ξ̇0 = 0.
    pub circle: Family,
    /// φ̇0 = 0.
    pub line: Family,
    /// General random data.
    pub random: Family,
    /// Random data with gravity, a spring and m1 ≠ m2.
    pub forced: Family,
}

impl Families {
    /// All families, from [`SEED`].
    pub fn new() -> Self {
        let mut rng = Rng(SEED);
        let mut special = |named: DataSet, kind: Kind, label: &str| {
            let mut sets = vec![named];
            for k in 1..=RANDOM_SPECIAL {
                sets.push(inertial(&format!("{label}-{k}"), draw(&mut rng, kind)));
            }
            sets
        };
        let circles = special(circle(), Kind::Circle, "circle");
        let lines = special(line(), Kind::Line, "line");
        let random = (1..=RANDOM_GENERAL)
            .map(|k| inertial(&format!("random-{k}"), draw(&mut rng, Kind::General)))
            .collect();
        let forced = forced_sets(&mut rng);
        let family = |name: String, special: bool, sets: Vec<DataSet>| Family {
            name,
            special,
            sets,
        };
        Self {
            paper: family("paper".into(), false, vec![paper()]),
            circle: family(
                format!("circle ξ̇0 = 0 (circle.toml + {RANDOM_SPECIAL} random)"),
                true,
                circles,
            ),
            line: family(
                format!("line φ̇0 = 0 (line.toml + {RANDOM_SPECIAL} random)"),
                true,
                lines,
            ),
            random: family(
                format!("random ×{RANDOM_GENERAL} (seed {SEED})"),
                false,
                random,
            ),
            forced: family(
                format!("random ×{RANDOM_FORCED} with forces, m1 ≠ m2 (seed {SEED})"),
                false,
                forced,
            ),
        }
    }
}

impl Default for Families {
    fn default() -> Self {
        Self::new()
    }
}

/// Random forced data: general initial data with ξ̇0 ∈ [−0.3, 0.3], masses in [0.5, 2], gravity
/// in [−0.5, 0.5]², a spring k ∈ [1, 4] with rest length ξ0 · [0.8, 1.2]; drawn again until
/// the reduced equations run over [0, 5] without the masses meeting.
fn forced_sets(rng: &mut Rng) -> Vec<DataSet> {
    let mut sets = Vec::new();
    while sets.len() < RANDOM_FORCED {
        let mut d = draw(rng, Kind::General);
        d[1] = rng.range(-0.3, 0.3);
        let masses = Masses {
            m1: rng.range(0.5, 2.0),
            m2: rng.range(0.5, 2.0),
        };
        let forces = Forces {
            gravity: Vector2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5)),
            spring: Some(Spring {
                stiffness: rng.range(1.0, 4.0),
                rest_length: d[0] * rng.range(0.8, 1.2),
            }),
        };
        let set = DataSet {
            name: format!("forced-{}", sets.len() + 1),
            initial: coords(d),
            masses,
            forces,
        };
        let s = scenario(&set, &["chaplygin"], 0.001);
        let run = run_method(&s, crate::methods::registered(s.methods[0]));
        if run.stop.is_none() {
            sets.push(set);
        }
    }
    sets
}

/// A scenario of a data set over [0, DURATION], sampled every SAMPLE_EVERY, with `methods`.
pub fn scenario(set: &DataSet, methods: &[&str], dt: f64) -> Scenario {
    let p = &set.initial;
    let list = methods
        .iter()
        .map(|m| format!("\"{m}\""))
        .collect::<Vec<_>>()
        .join(", ");
    let mut text = format!(
        "name = \"{}\"\nduration = {DURATION:?}\ndt = {dt:?}\nsample_every = {SAMPLE_EVERY:?}\n\
         methods = [{list}]\nreference = \"chaplygin\"\n\n[bodies]\nm1 = {:?}\nm2 = {:?}\n\n\
         [initial]\nxi = {:?}\nxi_dot = {:?}\nphi = {:?}\nphi_dot = {:?}\nx1 = {:?}\ny1 = {:?}\n",
        set.name,
        set.masses.m1,
        set.masses.m2,
        p.xi,
        p.xi_dot,
        p.phi,
        p.phi_dot(),
        p.x1,
        p.y1
    );
    let f = &set.forces;
    text.push_str(&format!(
        "\n[forces]\ngravity = [{:?}, {:?}]\n",
        f.gravity.x, f.gravity.y
    ));
    if let Some(s) = f.spring {
        text.push_str(&format!(
            "spring = {{ stiffness = {:?}, rest_length = {:?} }}\n",
            s.stiffness, s.rest_length
        ));
    }
    let mut s = Scenario::parse(&text, "claims.toml").expect("claims data make a valid scenario");
    // The text rounds nothing ({:?} is round-trip), but u = ξ φ̇ is recomputed: keep it exact.
    s.fork_mut().initial = set.initial;
    s
}
