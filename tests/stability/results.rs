//! comparisons/results/stability.csv stays what the map computes: every scene but long.toml
//! (its 1000 s take two minutes of steps per dt column; `nhfork results` remakes it) is mapped
//! again with the defaults of `nhfork stability` and compared with the committed rows, field by
//! field. The map has no timings; numbers are compared to 1e-9 of their size, so that a libm
//! of another machine passes and a changed result does not.

use nhfork::stability::{StabilityConfig, csv, run_stability};

use super::csv_fields;
use crate::common::same_field as same;

fn committed() -> String {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons/results/stability.csv");
    std::fs::read_to_string(path).expect("comparisons/results/stability.csv")
}

#[test]
fn the_committed_stability_map_is_what_the_map_computes() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| p.file_stem().is_some_and(|s| s != "long"))
        .collect();
    files.sort();
    let scenarios: Vec<_> = files
        .iter()
        .map(|p| nhfork::scenario::Scenario::from_file(p).unwrap_or_else(|e| panic!("{e}")))
        .collect();
    let report = run_stability(&scenarios, &StabilityConfig::default(), &|_, _, _| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let fresh = csv::render(&report);
    let old = committed();
    let mut old_lines = old.lines();
    let header = old_lines.next().expect("a header");
    let mut fresh_lines = fresh.lines();
    assert_eq!(fresh_lines.next(), Some(header), "the columns changed");
    let key = |f: &[String]| f[..4].join(",");
    let rows: std::collections::HashMap<String, Vec<String>> =
        old_lines.map(csv_fields).map(|f| (key(&f), f)).collect();
    let names = csv_fields(header);
    let mut differences = Vec::new();
    let mut compared = 0;
    for line in fresh_lines {
        let f = csv_fields(line);
        let Some(o) = rows.get(&key(&f)) else {
            differences.push(format!("{}: not in the committed map", key(&f)));
            continue;
        };
        compared += 1;
        for ((name, a), b) in names.iter().zip(&f).zip(o) {
            if !same(a, b) {
                differences.push(format!("{} {name}: {a} now, {b} committed", key(&f)));
            }
        }
    }
    // Every committed row of these scenes was made again (long.toml's are the rest).
    let long = rows.keys().filter(|k| k.starts_with("long,")).count();
    assert_eq!(compared + long, rows.len(), "{differences:?}");
    assert!(compared > 1000, "{compared}");
    assert!(
        differences.is_empty(),
        "run `nhfork results` and commit:\n{}",
        differences.join("\n")
    );
}
