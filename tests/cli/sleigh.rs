//! The sleigh through the binary: `run` with its outputs, mixed files, `sweep`, `stability`,
//! and the refusals.

use std::path::Path;
use std::process::Output;

use crate::common::{comparison_path as comparisons, fresh_dir, nhfork_in, output_text as text};

fn nhfork(args: &[&str], dir: &Path) -> Output {
    nhfork_in(dir, args)
}

const SLEIGHS: [&str; 3] = ["sleigh.toml", "sleigh-incline.toml", "sleigh-offset.toml"];

#[test]
fn the_sleigh_scenes_run_and_write_a_csv_and_a_recording() {
    let d = fresh_dir("cli-sleigh");
    let files: Vec<String> = SLEIGHS.iter().map(|f| comparisons(f)).collect();
    let mut args: Vec<&str> = vec!["run"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--csv", "out.csv", "--rrd", "out.rrd"]);
    let o = nhfork(&args, &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    assert!(
        out.contains("system sleigh") && out.contains("mclachlan-perlmutter"),
        "{out}"
    );
    let csv = std::fs::read_to_string(d.join("out.csv")).unwrap();
    assert!(csv.starts_with("scenario,method,t,x,y,theta,vx,vy,omega,energy,rx,ry\n"));
    for name in ["sleigh,", "sleigh-incline,", "sleigh-offset,"] {
        assert!(csv.lines().any(|l| l.starts_with(name)), "{name}");
    }
    assert!(std::fs::metadata(d.join("out.rrd")).unwrap().len() > 0);
}

#[test]
fn fork_and_sleigh_files_run_together_but_refuse_one_csv() {
    let d = fresh_dir("cli-mixed");
    let (paper, sleigh) = (comparisons("paper.toml"), comparisons("sleigh.toml"));
    let o = nhfork(&["run", &paper, &sleigh, "--csv", "out.csv"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--csv") && err.contains("one CSV per system"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "nothing ran: {}", text(&o));
    assert!(!d.join("out.csv").exists() && !d.join("out.csv.partial").exists());
    let o = nhfork(
        &[
            "run",
            &paper,
            &sleigh,
            "--methods",
            "chaplygin,mclachlan-perlmutter",
            "--rrd",
            "out.rrd",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(d.join("out.rrd").exists());
}

#[test]
fn fork_only_methods_are_refused_on_a_sleigh_and_the_bench_times_the_sleighs() {
    let d = fresh_dir("cli-sleigh-refused");
    let sleigh = comparisons("sleigh.toml");
    let o = nhfork(&["run", &sleigh, "--methods", "vakonomic"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("does not apply to the sleigh"),
        "{}",
        text(&o)
    );
    let o = nhfork(
        &[
            "run",
            &comparisons("sleigh-incline.toml"),
            "--methods",
            "closed-form",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("closed form"), "{}", text(&o));
    let o = nhfork(&["bench", &sleigh, "--quick"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        text(&o).contains("1. One sleigh (one body)"),
        "{}",
        text(&o)
    );
    assert!(!text(&o).contains("chetayev"), "{}", text(&o));
    let o = nhfork(
        &[
            "bench",
            &sleigh,
            "--quick",
            "--methods",
            "rapier-chetayev-f64",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("does not run the sleigh"), "{}", text(&o));
}

#[test]
fn sweep_runs_the_sleighs_step_and_its_reference_at_each_tolerance() {
    let d = fresh_dir("cli-sleigh-sweep");
    let csv = d.join("points.csv").display().to_string();
    let o = nhfork(
        &[
            "sweep",
            &comparisons("sleigh-offset.toml"),
            "--dts",
            "1/30,1/60,1/120,1/240",
            "--min-time",
            "0",
            "--csv",
            &csv,
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = text(&o);
    // Second order, fitted on the four points (measured p = 2.00).
    assert!(
        out.contains("mclachlan-perlmutter  fitted order p = 2.00"),
        "{out}"
    );
    assert!(out.contains("tol 1e-12"), "{out}");
    let points = std::fs::read_to_string(&csv).unwrap();
    assert!(points.lines().any(|l| l.contains("chaplygin")), "{points}");
}

#[test]
fn stability_maps_the_sleighs_fixed_step_methods() {
    let d = fresh_dir("cli-sleigh-stability");
    let o = nhfork(
        &[
            "stability",
            &comparisons("sleigh-incline.toml"),
            "--dts",
            "1/30,1/60",
            "--md",
            "map.md",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let md = std::fs::read_to_string(d.join("map.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| `mclachlan-perlmutter`"))
        .unwrap_or_else(|| panic!("{md}"));
    // Passed at both steps (errors 9.7e-4 and 2.4e-4 against chaplygin).
    assert_eq!(row.matches("| ok ").count(), 2, "{row}");
    // Beside it the sleigh's rapier methods in both precisions, and no fork-only method.
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| `")).collect();
    for name in ["rapier-motor", "rapier-projection", "rapier-geometric"] {
        assert_eq!(
            rows.iter()
                .filter(|l| l.starts_with(&format!("| `{name}`")))
                .count(),
            2,
            "{md}"
        );
    }
    assert_eq!(rows.len(), 7, "{md}");
}
