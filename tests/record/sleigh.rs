//! The sleigh's CSV and summary table.

use nhfork::record::{OutputFile, csv, table};
use nhfork::run::{Metrics, ScenarioRun, run_scenario};
use nhfork::scenario::Scenario;

use crate::common::{PAPER, fresh_dir, scenario, sleigh_text, text};

fn sleigh(name: &str) -> Scenario {
    scenario(
        &sleigh_text("methods = [\"chaplygin\", \"mclachlan-perlmutter\"]", "")
            .replace(
                "system = \"sleigh\"",
                &format!("system = \"sleigh\"\nname = \"{name}\""),
            )
            .replace("duration = 1.0", "duration = 0.1"),
    )
}

fn run(s: &Scenario) -> (ScenarioRun, Vec<Metrics>) {
    let r = run_scenario(s);
    let m = r.metrics();
    (r, m)
}

#[test]
fn a_sleigh_csv_has_the_sleighs_columns_and_every_sample_in_full_precision() {
    let dir = fresh_dir("sleigh-csv");
    let path = dir.join("one.csv");
    let runs = [run(&sleigh("one"))];
    csv::write_csv(OutputFile::reserve(&path).unwrap(), &runs).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("method,t,x,y,theta,vx,vy,omega,energy,rx,ry")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (r, m) = &runs[0];
    assert_eq!(rows.len(), 2 * 11);
    let mut row = rows.iter();
    for (method_run, metrics) in r.runs.iter().zip(m) {
        for (s, sm) in method_run.samples.iter().zip(&metrics.series) {
            let fields = row.next().unwrap();
            assert_eq!(fields.len(), 11, "{fields:?}");
            assert_eq!(fields[0], method_run.method.name);
            let st = s.sleigh_state().unwrap();
            let read: Vec<f64> = fields[1..9].iter().map(|v| v.parse().unwrap()).collect();
            assert_eq!(
                read,
                [s.t, st.x, st.y, st.theta, st.vx, st.vy, st.omega, sm.energy]
            );
            match s.sleigh_reaction() {
                Some(rx) => {
                    let read: Vec<f64> = fields[9..].iter().map(|v| v.parse().unwrap()).collect();
                    assert_eq!(read, [rx.x, rx.y]);
                }
                None => assert_eq!(&fields[9..], ["", ""]),
            }
        }
    }
    // mclachlan-perlmutter has no reaction before its first step, chaplygin always has one.
    assert!(
        rows.iter()
            .any(|f| f[0] == "mclachlan-perlmutter" && f[9].is_empty())
    );
    assert!(
        rows.iter()
            .filter(|f| f[0] == "chaplygin")
            .all(|f| !f[9].is_empty())
    );
}

#[test]
fn several_sleigh_scenarios_lead_with_the_scenario_and_mixed_systems_are_refused() {
    let dir = fresh_dir("sleigh-csv-many");
    let path = dir.join("two.csv");
    let runs = [run(&sleigh("one")), run(&sleigh("two"))];
    csv::write_csv(OutputFile::reserve(&path).unwrap(), &runs).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("scenario,method,t,x,y,theta,vx,vy,omega,energy,rx,ry\n"));
    assert_eq!(text.lines().filter(|l| l.starts_with("two,")).count(), 22);

    let fork = scenario(&text_of_fork());
    let mixed = [run(&fork), run(&sleigh("one"))];
    let path = dir.join("mixed.csv");
    let err = csv::write_csv(OutputFile::reserve(&path).unwrap(), &mixed).unwrap_err();
    assert!(
        err.contains("fork") && err.contains("sleigh") && err.contains("one CSV per system"),
        "{err}"
    );
    assert!(!path.exists() && !dir.join("mixed.csv.partial").exists());
}

fn text_of_fork() -> String {
    text(
        PAPER,
        "name = \"fork\"\nduration = 0.1\ndt = 0.001\nsample_every = 0.01\nmethods = [\"chaplygin\"]",
        "",
    )
}

#[test]
fn the_sleighs_table_shows_no_first_integrals_and_names_the_sleigh() {
    let (r, m) = run(&sleigh("one"));
    let out = table::summary(&r, &m);
    assert!(
        out.contains("system sleigh: m 1, I 0.2, blade point [-0.5, 0], blade [1, 0]"),
        "{out}"
    );
    for line in out
        .lines()
        .filter(|l| l.trim_start().starts_with("mclachlan-perlmutter"))
    {
        let cells: Vec<&str> = line.split_whitespace().collect();
        // method, steps, wall, pos err, constraint, energy, ξ̇, ξφ̇, reaction err, R1·R2, verdict
        assert_eq!(cells.len(), 11, "{line}");
        assert_eq!(&cells[6..8], ["-", "-"], "{line}");
        assert_eq!(cells[9], "-", "{line}");
        assert_ne!(
            cells[8], "-",
            "{line}: the sleigh's reaction error is measured"
        );
    }
    // The fork's table has no system line.
    let (r, m) = run(&scenario(&text_of_fork()));
    assert!(!table::summary(&r, &m).contains("system"));
}
