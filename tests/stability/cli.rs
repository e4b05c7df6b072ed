//! The binary: outputs whole, the same table on stdout and in the file, refusals before any
//! output is made.

use std::path::{Path, PathBuf};
use std::process::Output;

use super::{assert_no_nan, csv_fields};

fn nhfork(args: &[&str], dir: &Path) -> Output {
    crate::common::nhfork_in(dir, args)
}

fn comparisons(name: &str) -> String {
    crate::common::comparison_path(name)
}

fn temp_dir(name: &str) -> PathBuf {
    crate::common::fresh_dir(&format!("stability-{name}"))
}

fn text(o: &Output) -> String {
    crate::common::output_text(o)
}

#[test]
fn stability_writes_the_table_and_one_csv_row_per_cell() {
    let d = temp_dir("out");
    let (stiff, line) = (comparisons("stiff-spring.toml"), comparisons("line.toml"));
    let o = nhfork(
        &[
            "stability",
            &stiff,
            &line,
            "--dts",
            "1/30,1/60",
            "--methods",
            "rapier-projection-f64,rapier-chetayev-f32",
            "--md",
            "map.md",
            "--csv",
            "map.csv",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let md = std::fs::read_to_string(d.join("map.md")).unwrap();
    assert_eq!(md, String::from_utf8_lossy(&o.stdout));
    assert_no_nan(&md);
    assert!(md.contains("| dt = 1/30 | dt = 1/60 |"), "{md}");
    assert!(md.contains("diverged t="), "{md}");
    assert!(md.contains("rank lost t=0"), "{md}");
    let csv = std::fs::read_to_string(d.join("map.csv")).unwrap();
    assert_no_nan(&csv);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 2 * 2 * 2, "{csv}");
    let width = csv_fields(lines[0]).len();
    assert!(lines.iter().all(|l| csv_fields(l).len() == width), "{csv}");
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn unusable_input_is_refused_before_any_output_exists() {
    let d = temp_dir("refused");
    std::fs::write(
        d.join("odd.toml"),
        "duration = 1.05\ndt = 0.05\nsample_every = 0.05\n[initial]\nxi = 1.0\nxi_dot = 1.0\n\
         phi = 0.0\nphi_dot = 1.0\nx1 = 0.0\ny1 = 0.0\n",
    )
    .unwrap();
    let paper = comparisons("paper.toml");
    for args in [
        vec!["stability", "odd.toml", "--dts", "1/30"],
        vec!["stability", &paper, "--dts", "0"],
        vec!["stability", &paper, "--dts", "1/0"],
        vec!["stability", &paper, "--methods", "chaplygin"],
        vec!["stability", &paper, "--methods", "nope"],
        vec!["stability", &paper, "--threshold", "-1"],
    ] {
        let mut args = args;
        args.extend(["--md", "map.md", "--csv", "map.csv"]);
        let o = nhfork(&args, &d);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(!d.join("map.md").exists() && !d.join("map.csv").exists());
        assert!(!d.join("map.md.partial").exists());
    }
    // With no FILES, comparisons/ of the working directory is read; here there is none.
    let o = nhfork(&["stability"], &d);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("comparisons"), "{}", text(&o));
}
