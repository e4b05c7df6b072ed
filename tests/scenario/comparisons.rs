//! Every file in comparisons/ runs within its own tolerances: a new file is covered with no
//! new code.

use nhfork::run::{Verdict, run_scenario};
use nhfork::scenario::Scenario;

fn files() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_comparison_file_meets_its_own_tolerances() {
    let files = files();
    // Fails if the directory is misread: no files would pass vacuously.
    assert!(files.len() >= 6, "{files:?}");
    let mut failures = Vec::new();
    for path in &files {
        let s = Scenario::from_file(path).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !s.tolerances.is_empty(),
            "{}: no tolerances to check",
            path.display()
        );
        let run = run_scenario(&s);
        for (r, m) in run.runs.iter().zip(run.metrics()) {
            if let Verdict::Fail(why) = &m.verdict {
                failures.push(format!("{} {}: {}", s.name, r.method.name, why.join("; ")));
            }
            let t = s.tolerances_for(r.method.name);
            // A chaotic scene's is checked up to a horizon (`position_error_until`).
            if r.method.name != s.reference {
                assert!(
                    t.max_position_error.is_some(),
                    "{} {}: no position tolerance",
                    s.name,
                    r.method.name
                );
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_embedded_default_is_comparisons_paper_toml() {
    let file = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons/paper.toml"),
    )
    .unwrap();
    assert_eq!(file, nhfork::scenario::EMBEDDED_PAPER);
    assert_eq!(Scenario::embedded_default().name, "paper");
}

#[test]
fn every_tolerance_binds() {
    // A tolerance at least as large as its quantity can be checks nothing: a position error
    // beyond the scene's extent of motion, a constraint violation beyond its top speed (the
    // scales of `nhfork stability`, from the reference's samples), an energy drift of 1 or
    // more (all of the energy; the methods that gain energy without bound are left out of the
    // files, each with its reason). Such a figure is replaced in the file by a reason.
    let mut loose = Vec::new();
    for path in files() {
        let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let reference = nhfork::run::run_method(&s, nhfork::methods::reference_of(&s));
        let scale = nhfork::stability::SceneScale::of(&s, &reference);
        for m in &s.methods {
            let t = s.tolerances_for(m);
            let checks = [
                ("max_position_error", t.max_position_error, scale.extent),
                (
                    "max_constraint_violation",
                    t.max_constraint_violation,
                    scale.speed,
                ),
                ("max_energy_drift", t.max_energy_drift, 1.0),
            ];
            for (key, tolerance, bound) in checks {
                if let Some(x) = tolerance.filter(|x| *x >= bound) {
                    loose.push(format!("{} {} {key} = {x:e} ≥ {bound:.3e}", s.name, m));
                }
            }
        }
    }
    assert!(loose.is_empty(), "{}", loose.join("\n"));
}
