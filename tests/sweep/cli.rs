//! `nhfork sweep` as a user runs it.

use std::path::{Path, PathBuf};
use std::process::Output;

fn nhfork(args: &[&str]) -> Output {
    crate::common::nhfork_in(Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

fn comparisons(name: &str) -> String {
    crate::common::comparison_path(name)
}

fn temp_dir(name: &str) -> PathBuf {
    crate::common::fresh_dir(&format!("sweep-{name}"))
}

fn text(o: &Output) -> String {
    crate::common::output_text(o)
}

fn files(d: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn sweep_writes_three_charts_a_csv_and_a_recording() {
    let d = temp_dir("files");
    let dir = format!("{}/", d.display());
    let csv = d.join("points.csv").display().to_string();
    let rrd = d.join("points.rrd").display().to_string();
    let o = nhfork(&[
        "sweep",
        &comparisons("line.toml"),
        "--dts",
        "1/30,1/60",
        "--methods",
        "rapier-chetayev-f64,rapier-projection-f64,chaplygin",
        "--min-time",
        "0",
        "--svg",
        &dir,
        "--csv",
        &csv,
        "--rrd",
        &rrd,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(
        files(&d),
        [
            "line-convergence.svg",
            "line-energy.svg",
            "line-work-precision.svg",
            "points.csv",
            "points.rrd"
        ]
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("rapier-projection-f64  fitted order"),
        "{stdout}"
    );
    assert_eq!(stdout.matches("FAILED: ").count(), 2, "{stdout}");
    // Not a terminal: no progress bar.
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count();
    assert_eq!(rows, 1 + 2 + 2 + 9);
    assert!(std::fs::metadata(&rrd).unwrap().len() > 1000);
}

#[test]
fn svg_path_is_a_prefix_unless_a_directory() {
    let d = temp_dir("prefix");
    let prefix = d.join("paper").display().to_string();
    let o = nhfork(&[
        "sweep",
        &comparisons("paper.toml"),
        "--dts",
        "0.1,0.05",
        "--methods",
        "chaplygin-rk4",
        "--min-time",
        "0",
        "--svg",
        &prefix,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_eq!(
        files(&d),
        [
            "paper-convergence.svg",
            "paper-energy.svg",
            "paper-work-precision.svg"
        ]
    );
}

#[test]
fn sweep_refuses_unusable_input_before_it_runs() {
    let d = temp_dir("refused");
    let csv = d.join("x.csv").display().to_string();
    let cases: [(&[&str], &str); 4] = [
        (&["--dts", "0.03,0.02"], "does not divide the largest step"),
        (&["--dts", "1/30,x"], "not a number"),
        (
            &["--methods", "closed-form"],
            "neither a step nor a tolerance",
        ),
        (&["--methods", "nope"], "unknown method"),
    ];
    let paper = comparisons("paper.toml");
    for (args, message) in cases {
        let mut all = vec!["sweep", &paper];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--csv", &csv, "--min-time", "0"]);
        let o = nhfork(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(message), "{args:?}: {}", text(&o));
        assert!(files(&d).is_empty(), "{args:?}: {:?}", files(&d));
    }
}
