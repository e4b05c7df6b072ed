//! The reactions every method reports, against the formula of `nhfork::fork` (section
//! "Reactions", [`nhfork::fork::reactions`]) along the reference, and
//! R1 ⊥ R2.
//!
//! On the paper's data (m1 = m2, no forces) R2 is R1 turned by a right angle, in every method,
//! so R1·R2 comes out 0 there (measured ≤ 3e-14) and is not checked there. The engine's reactions are measured from momentum; the
//! schemes hold R1 ⊥ R2 by construction (their impulses lie along the blades' normals), so
//! the orthogonality checks that measurement, with unequal masses and gravity.

use nhfork::fork::reactions;
use nhfork::methods::{MethodName, all_methods};
use nhfork::record::OutputFile;
use nhfork::record::csv::write_csv;
use nhfork::reference::ClosedForm;
use nhfork::run::{Metrics, run_scenario};
use nhfork::scenario::Scenario;

use crate::common::{PAPER, scenario, text};

/// The engine methods in f64.
const ENGINE_F64: [&str; 2] = ["rapier-projection-f64", "rapier-geometric-f64"];

fn paper() -> Scenario {
    Scenario::from_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons/paper.toml"),
    )
    .expect("paper.toml")
}

/// The paper's initial data over 2 s, sampled every 0.02 s, at step `dt`, with `methods`, the
/// closed form as the reference and extra `rest` (e.g. `[bodies]`).
fn paper_at(dt: f64, methods: &[&str], rest: &str) -> Scenario {
    for m in methods {
        assert!(MethodName::find(m).is_some(), "no method {m}");
    }
    let list = methods
        .iter()
        .map(|m| format!("\"{m}\""))
        .collect::<Vec<_>>()
        .join(", ");
    scenario(&text(
        PAPER,
        &format!(
            "duration = 2.0\ndt = {dt:?}\nsample_every = 0.02\nmethods = [{list}]\n\
             reference = \"closed-form\""
        ),
        rest,
    ))
}

/// Each method's metrics, by name.
fn metrics_of(s: &Scenario) -> Vec<(&'static str, Metrics)> {
    let run = run_scenario(s);
    let metrics = run.metrics();
    run.runs
        .iter()
        .map(|r| r.method.name)
        .zip(metrics)
        .collect()
}

/// Reference against reference: the formula on both sides, so only the state error is left.
/// (The closed form against itself reads 0 by construction, and is not checked.)
#[test]
fn a_reference_solver_reports_the_formula_along_the_reference() {
    let methods = ["closed-form", "chaplygin"].map(|m| MethodName::find(m).expect("method"));
    let s = paper().with_methods(methods.map(|m| m.name).to_vec());
    let (name, m) = metrics_of(&s)
        .into_iter()
        .find(|(n, _)| *n == "chaplygin")
        .expect("chaplygin");
    let error = m.max_reaction_error.expect("chaplygin reports reactions");
    // Fails if chaplygin's reactions are not the formula's on its state: measured 4.5e-13,
    // bound 5e-12.
    assert!(error <= 5e-12, "{name}: {error:e}");
    assert!(m.series.iter().all(|x| x.reaction_error.is_some()));
}

/// The engine's reactions are step averages over the step before the sample, so they differ
/// from the formula at the sample time by O(dt), for either scheme.
#[test]
fn the_engine_reactions_approach_the_formula_as_dt_shrinks() {
    let coarse = metrics_of(&paper_at(0.01, &ENGINE_F64, ""));
    let fine = metrics_of(&paper_at(0.005, &ENGINE_F64, ""));
    for ((name, c), (_, f)) in coarse.iter().zip(&fine) {
        for m in [c, f] {
            let first = &m.series[0];
            assert_eq!(first.t, 0.0);
            assert_eq!(first.reaction_error, None, "{name}: no step before t = 0");
            assert_eq!(first.reaction_orthogonality, None, "{name}");
            assert!(m.series[1..].iter().all(|x| x.reaction_error.is_some()));
        }
        let (ec, ef) = (
            c.max_reaction_error.expect("reactions"),
            f.max_reaction_error.expect("reactions"),
        );
        println!("{name}: reaction error {ec:.3e} at dt = 0.01, {ef:.3e} at 0.005");
        // First order: measured 1.99 (projection), 2.00 (geometric); near 1 if not converging.
        assert!(ec / ef > 1.5, "{name}: {ec:e} / {ef:e}");
    }
}

/// The geometric scheme's step-averaged reaction is the formula's at the middle of the step to
/// second order (its O(dt) error against the sample time is the half-step offset).
#[test]
fn the_geometric_reaction_is_the_mid_step_reaction_to_second_order() {
    let error_at = |dt: f64| {
        let s = paper_at(dt, &["rapier-geometric-f64"], "");
        let run = run_scenario(&s);
        let exact = ClosedForm::new(&s);
        run.runs[0]
            .samples
            .iter()
            .filter_map(|x| x.fork_reactions().map(|r| (x.t, r)))
            .map(|(t, (r1, r2))| {
                let mid = exact.state_at(t - 0.5 * dt);
                let (f1, f2) = reactions(&s.fork().masses, &s.fork().forces, &mid);
                (r1 - f1).norm().max((r2 - f2).norm())
            })
            .fold(0.0, f64::max)
    };
    let (coarse, fine) = (error_at(0.01), error_at(0.005));
    println!("mid-step reaction error {coarse:.3e} at dt = 0.01, {fine:.3e} at 0.005");
    // Measured 1.7e-5 at dt = 0.01 and ratio 4.02 (second order); a first-order error reads 2.
    assert!(coarse < 1e-4, "{coarse:e}");
    assert!(coarse / fine > 3.0, "{coarse:e} / {fine:e}");
}

/// With m2 ≠ m1 the reactions are no longer a turned copy of each other. The engine's
/// reactions are measured from momentum (each mass's momentum change less the applied forces'
/// impulse), not from the solvers' multipliers. R1 ⊥ R2 still holds by construction in these
/// schemes, whose velocity changes beyond the forces lie along the blades' normals: so this
/// checks the measurement, not the physics. Under gravity it fails if the measurement leaves
/// the applied force in (R would gain m g) or takes it at the wrong point of the step.
#[test]
fn the_engine_reactions_measured_from_momentum_are_perpendicular_under_gravity() {
    let list = ENGINE_F64.map(|m| format!("\"{m}\"")).join(", ");
    let s = scenario(&text(
        PAPER,
        &format!(
            "duration = 2.0\ndt = 0.005\nsample_every = 0.02\nmethods = [{list}]\n\
             reference = \"chaplygin\""
        ),
        "[bodies]\nm1 = 1.0\nm2 = 3.0\n[forces]\ngravity = [0.3, -1.0]\n",
    ));
    for (name, m) in metrics_of(&s) {
        let orthogonality = m.max_reaction_orthogonality.expect("reactions");
        println!("{name}: orthogonality {orthogonality:e} with m2 = 3 m1, under gravity");
        // Measured 2.6e-14 (projection), 3.1e-14 (geometric); bound 1e-12.
        assert!(orthogonality <= 1e-12, "{name}: {orthogonality:e}");
        // Not trivially: both reactions are well away from zero at most samples (R2 passes
        // through 0 near t = 1.86 under this gravity; measured: both above 0.1 at 98 of the 100).
        let samples = &m.series[1..];
        let both = samples
            .iter()
            .filter(|x| {
                let (r1, r2) = x.reactions.and_then(|r| r.fork()).expect("reactions");
                r1.norm() > 0.1 && r2.norm() > 0.1
            })
            .count();
        assert!(
            both * 10 >= samples.len() * 9,
            "{name}: {both} of {}",
            samples.len()
        );
    }
}

/// The CSV for paper.toml, with every method: 17 columns and never "NaN"; the reactions are
/// empty only where a method reports none (an engine method at t = 0).
#[test]
fn the_csv_has_the_reaction_columns_and_no_nan() {
    let s = paper().with_methods(all_methods().iter().map(|m| m.name).collect());
    let run = run_scenario(&s);
    let metrics = run.metrics();
    let dir = std::env::temp_dir().join(format!("nhfork-reactions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("paper.csv");
    write_csv(
        OutputFile::reserve(&path).expect("reserve"),
        &[(run.clone(), metrics)],
    )
    .expect("write_csv");
    let csv = std::fs::read_to_string(&path).expect("written");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(!csv.contains("NaN"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    // The last five of 17 columns (index 12 on), which also fixes the count at 17.
    assert_eq!(&header[12..], ["energy", "r1x", "r1y", "r2x", "r2y"]);
    let mut rows = 0;
    for (line, (r, x)) in lines.zip(
        run.runs
            .iter()
            .flat_map(|r| r.samples.iter().map(move |x| (r, x))),
    ) {
        rows += 1;
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), 17, "{line}");
        assert_eq!(fields[0], r.method.name);
        match x.fork_reactions() {
            Some((r1, r2)) => {
                let read: Vec<f64> = fields[13..].iter().map(|v| v.parse().unwrap()).collect();
                assert_eq!(read, [r1.x, r1.y, r2.x, r2.y], "{line}");
            }
            None => assert_eq!(&fields[13..], ["", "", "", ""], "{line}"),
        }
        if r.method.engine.is_some() && x.t == 0.0 {
            assert!(x.reactions.is_none(), "{line}");
        } else if r.method.engine.is_some() {
            assert!(x.reactions.is_some(), "{line}");
        }
    }
    assert_eq!(
        rows,
        run.runs.iter().map(|r| r.samples.len()).sum::<usize>()
    );
}
