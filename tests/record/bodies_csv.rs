//! The bodies' CSV: a row per method, sample and dynamic body, in full precision, with the
//! system's energy on each of a sample's rows and θ unwrapped.

use std::f64::consts::PI;

use nhfork::record::{OutputFile, csv};
use nhfork::run::{Metrics, ScenarioRun, run_scenario};
use nhfork::scenario::Scenario;

use crate::common::{fresh_dir, scenario, sleigh_text};

/// A fixed post; a free body spinning at 4 rad/s, which turns past π within the second; a
/// sleigh on a knife edge behind its centre of mass, its velocity on the blade.
const SPIN: &str = r#"system = "bodies"
name = "spin"
duration = 1.0
dt = 0.001
sample_every = 0.05
methods = ["chaplygin", "mclachlan-perlmutter"]

[[body]]
name = "post"
mass = 1.0
inertia = 1.0
position = [0.0, -2.0]
angle = 0.0
velocity = [0.0, 0.0]
omega = 0.0
fixed = true

[[body]]
name = "spinner"
mass = 1.0
inertia = 0.1
position = [0.0, 2.0]
angle = 0.0
velocity = [0.0, 0.0]
omega = 4.0

[[body]]
name = "sleigh"
mass = 1.0
inertia = 0.2
position = [0.0, 0.0]
angle = 0.0
velocity = [1.0, 0.25]
omega = 0.5

[[knife_edge]]
body = "sleigh"
point = [-0.5, 0.0]
blade = [1.0, 0.0]
"#;

/// The spinner's ω in SPIN.
const SPIN_RATE: f64 = 4.0;

fn run(s: &Scenario) -> (ScenarioRun, Vec<Metrics>) {
    let r = run_scenario(s);
    let m = r.metrics();
    (r, m)
}

/// The CSV of `runs` in a fresh folder `name`, split into its header and rows of fields.
fn written(name: &str, runs: &[(ScenarioRun, Vec<Metrics>)]) -> (String, Vec<Vec<String>>) {
    let path = fresh_dir(name).join("out.csv");
    csv::write_csv(OutputFile::reserve(&path).unwrap(), runs).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let split = |l: &str| l.split(',').map(str::to_string).collect();
    (header, lines.map(split).collect())
}

#[test]
fn a_row_per_method_sample_and_dynamic_body_holds_the_samples_values() {
    let runs = [run(&scenario(SPIN))];
    let (header, rows) = written("bodies-csv", &runs);
    assert_eq!(header, "method,t,body,x,y,theta,vx,vy,omega,energy");
    let (r, m) = &runs[0];
    let planar = r.scenario.bodies();
    let scene = &planar.scene;
    let dynamic: Vec<&str> = (scene.dynamic_bodies().iter())
        .map(|&i| scene.bodies()[i].name.as_str())
        .collect();
    assert_eq!(dynamic, ["spinner", "sleigh"]);
    let samples = r.scenario.sample_intervals() + 1;
    assert_eq!(
        rows.len(),
        r.scenario.methods.len() * samples * dynamic.len()
    );
    assert!(
        rows.iter().all(|f| f[2] != "post"),
        "a fixed body has no rows"
    );
    let mut row = rows.iter();
    for (method_run, metrics) in r.runs.iter().zip(m) {
        assert_eq!(method_run.samples.len(), samples);
        for (sample, sm) in method_run.samples.iter().zip(&metrics.series) {
            let st = sample.bodies_state().unwrap();
            // The system's total energy, the same on each of the sample's rows.
            assert_eq!(sm.energy, planar.energy(st));
            for &i in scene.dynamic_bodies() {
                let f = row.next().unwrap();
                assert_eq!(f.len(), 10, "{f:?}");
                let name = scene.bodies()[i].name.as_str();
                assert_eq!(
                    (f[0].as_str(), f[2].as_str()),
                    (method_run.method.name, name)
                );
                let read: Vec<f64> = (f[1..2].iter().chain(&f[3..]))
                    .map(|v| v.parse().unwrap())
                    .collect();
                let b = &st.bodies[i];
                let (p, v) = (b.position, b.velocity);
                let want = [sample.t, p.x, p.y, b.angle, v.x, v.y, b.omega, sm.energy];
                assert_eq!(read, want, "{f:?}");
            }
        }
    }
}

/// The largest |θ − ω t| of the free spinner over the samples: measured 2.19e-13
/// (mclachlan-perlmutter) and 1.33e-15 (chaplygin), times 3.
const SPIN_ANGLE: f64 = 7e-13;

#[test]
fn theta_is_unwrapped_past_pi_for_a_body_that_spins() {
    let runs = [run(&scenario(SPIN))];
    let (_, rows) = written("bodies-csv-spin", &runs);
    for method in &runs[0].0.scenario.methods {
        let spinner = rows.iter().filter(|f| f[0] == *method && f[2] == "spinner");
        let (t, theta): (Vec<f64>, Vec<f64>) = spinner
            .map(|f| (f[1].parse::<f64>().unwrap(), f[5].parse::<f64>().unwrap()))
            .unzip();
        let last = *theta.last().unwrap();
        assert!(
            last > PI + 0.5,
            "{method}: the spinner turns past π, to {last}"
        );
        // Each step of a sample advances by ω Δt = 0.2 rad: never a jump back by 2π.
        assert!(theta.windows(2).all(|w| w[1] > w[0] && w[1] - w[0] < 1.0));
        let off = (t.iter().zip(&theta))
            .map(|(t, theta)| (theta - SPIN_RATE * t).abs())
            .fold(0.0, f64::max);
        assert!(off <= SPIN_ANGLE, "{method}: {off:e}");
    }
}

#[test]
fn several_bodies_scenarios_lead_with_their_names_and_no_other_system_joins_them() {
    let named =
        |name: &str| scenario(&SPIN.replace("name = \"spin\"", &format!("name = \"{name}\"")));
    let runs = [run(&named("one")), run(&named("two"))];
    let (header, rows) = written("bodies-csv-many", &runs);
    assert_eq!(
        header,
        "scenario,method,t,body,x,y,theta,vx,vy,omega,energy"
    );
    let per_scenario = 2 * (runs[0].0.scenario.sample_intervals() + 1) * 2;
    for name in ["one", "two"] {
        assert_eq!(rows.iter().filter(|f| f[0] == name).count(), per_scenario);
    }
    let sleigh = scenario(
        &sleigh_text("methods = [\"chaplygin\"]", "").replace("duration = 1.0", "duration = 0.1"),
    );
    let mixed = [run(&named("one")), run(&sleigh)];
    let path = fresh_dir("bodies-csv-mixed").join("mixed.csv");
    let err = csv::write_csv(OutputFile::reserve(&path).unwrap(), &mixed).unwrap_err();
    assert!(
        err.contains("bodies") && err.contains("one CSV per system"),
        "{err}"
    );
    assert!(!path.exists());
}
