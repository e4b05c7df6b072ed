//! The binary as a user runs it: exit statuses, outputs, refusals.

mod help;
mod kill;
mod sleigh;
mod walls;

use std::path::{Path, PathBuf};
use std::process::Output;

fn nhfork(args: &[&str], dir: &Path) -> Output {
    crate::common::nhfork_in(dir, args)
}

fn comparisons(name: &str) -> String {
    crate::common::comparison_path(name)
}

fn temp_dir(name: &str) -> PathBuf {
    crate::common::fresh_dir(&format!("cli-{name}"))
}

fn text(o: &Output) -> String {
    crate::common::output_text(o)
}

#[test]
fn run_writes_a_csv_with_one_row_per_method_per_sample() {
    let d = temp_dir("csv");
    let o = nhfork(&["run", &comparisons("paper.toml"), "--csv", "out.csv"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let csv = std::fs::read_to_string(d.join("out.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("method,t,x1,y1,x2,y2,vx1,vy1,vx2,vy2,xi,phi,energy,r1x,r1y,r2x,r2y")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let s = nhfork::scenario::Scenario::from_file(Path::new(&comparisons("paper.toml"))).unwrap();
    assert_eq!(rows.len(), s.methods.len() * (s.sample_intervals() + 1));
    // 17 fields: the state columns are always numbers, the reactions are four numbers or four
    // empty fields (a method that reports none there).
    for r in &rows {
        assert_eq!(r.len(), 17, "{r:?}");
        assert!(
            r[1..13]
                .iter()
                .all(|v| v.parse::<f64>().unwrap().is_finite()),
            "{r:?}"
        );
        let reactions = &r[13..];
        assert!(
            reactions.iter().all(|v| v.is_empty())
                || reactions
                    .iter()
                    .all(|v| v.parse::<f64>().unwrap().is_finite()),
            "{r:?}"
        );
    }
    // The reference solver reports the formula's reactions, in full precision.
    let row = rows
        .iter()
        .find(|r| r[0] == "chaplygin" && r[1] == "5.0")
        .unwrap();
    let state = |i: usize| row[i].parse::<f64>().unwrap();
    let at = nhfork::fork::ForkState {
        r1: nalgebra::Vector2::new(state(2), state(3)),
        r2: nalgebra::Vector2::new(state(4), state(5)),
        v1: nalgebra::Vector2::new(state(6), state(7)),
        v2: nalgebra::Vector2::new(state(8), state(9)),
    };
    let (r1, r2) = nhfork::fork::reactions(&s.fork().masses, &s.fork().forces, &at);
    assert_eq!(
        [state(13), state(14), state(15), state(16)],
        [r1.x, r1.y, r2.x, r2.y]
    );
    // Full precision: the values read back to the exact closed form at t = 5.
    let last = rows
        .iter()
        .find(|r| r[0] == "closed-form" && r[1] == "5.0")
        .unwrap();
    let exact = nhfork::reference::ClosedForm::new(&s).state_at(5.0);
    assert_eq!(last[2].parse::<f64>().unwrap(), exact.r1.x);
    assert!(!d.join("out.csv.partial").exists());
    let table = String::from_utf8_lossy(&o.stdout);
    for m in &s.methods {
        assert!(table.contains(m), "{table}");
    }
}

#[test]
fn several_files_add_a_scenario_column() {
    let d = temp_dir("multi");
    let o = nhfork(
        &[
            "run",
            &comparisons("paper.toml"),
            &comparisons("circle.toml"),
            "--csv",
            "all.csv",
            "--methods",
            "chaplygin",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let csv = std::fs::read_to_string(d.join("all.csv")).unwrap();
    assert!(csv.starts_with("scenario,method,t,"));
    assert!(csv.contains("\npaper,chaplygin,") && csv.contains("\ncircle,chaplygin,"));
}

#[test]
fn bad_input_exits_2_before_anything_runs() {
    let d = temp_dir("bad");
    std::fs::write(
        d.join("bad.toml"),
        "duration = 1.0\ndt = 0.1\nsample_every = 0.1\nbogus = 1\n",
    )
    .unwrap();
    let o = nhfork(&["run", "bad.toml", "--csv", "x.csv"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("bad.toml:4:1: field `bogus`"),
        "{}",
        text(&o)
    );
    assert!(!d.join("x.csv").exists() && !d.join("x.csv.partial").exists());
    let o = nhfork(
        &["run", &comparisons("paper.toml"), "--methods", "nope"],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("unknown method `nope`"));
    let o = nhfork(
        &[
            "run",
            &comparisons("gravity.toml"),
            "--methods",
            "closed-form",
        ],
        &d,
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stdout).is_empty(), "nothing ran");
}

#[test]
fn unwritable_outputs_are_refused_before_the_run() {
    let d = temp_dir("unwritable");
    for flag in ["--csv", "--rrd"] {
        let o = nhfork(
            &[
                "run",
                &comparisons("paper.toml"),
                flag,
                "/nonexistent-dir/out",
            ],
            &d,
        );
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(
            text(&o).contains("/nonexistent-dir/out: cannot write"),
            "{}",
            text(&o)
        );
        assert!(
            String::from_utf8_lossy(&o.stdout).is_empty(),
            "{flag}: nothing ran"
        );
    }
}

#[test]
fn a_failed_tolerance_exits_1() {
    let d = temp_dir("fail");
    let paper = std::fs::read_to_string(comparisons("paper.toml")).unwrap();
    let strict = paper.split("[tolerances").next().unwrap().to_string()
        + "\n[tolerances.chaplygin-rk4]\nmax_position_error = 1e-30\n";
    std::fs::write(d.join("strict.toml"), strict).unwrap();
    let o = nhfork(&["run", "strict.toml"], &d);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("chaplygin-rk4 fails: position error"),
        "{}",
        text(&o)
    );
}

/// Every subcommand of src/cli/mod.rs, with words only its help has: its usage line and
/// options of its own (or, for claims, its subject).
const SUBCOMMANDS: [(&str, &[&str]); 7] = [
    ("run", &["Usage: nhfork run", "<FILES>", "--csv", "--rrd"]),
    ("bench", &["Usage: nhfork bench", "--counts", "--quick"]),
    ("results", &["Usage: nhfork results", "--dir", "--walls"]),
    (
        "claims",
        &["Usage: nhfork claims", "Measure each claim", "--md"],
    ),
    (
        "stability",
        &["Usage: nhfork stability", "--threshold", "--jobs"],
    ),
    ("sweep", &["Usage: nhfork sweep", "--min-time", "--svg"]),
    // clap's own: `help <subcommand>` is that subcommand's help.
    ("help", &["Usage: nhfork sweep", "--min-time"]),
];

#[test]
fn every_subcommand_has_help() {
    let d = temp_dir("help");
    let o = nhfork(&["--help"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let top = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        top.contains("Usage: nhfork [COMMAND]") && top.contains("With no command, runs"),
        "{top}"
    );
    // The list `--help` prints is this test's: a subcommand added without a check here, or
    // one missing from the help, fails.
    let listed: Vec<&str> = top
        .split("Commands:")
        .nth(1)
        .unwrap_or_else(|| panic!("no commands in\n{top}"))
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let expected: Vec<&str> = SUBCOMMANDS.iter().map(|(c, _)| *c).collect();
    assert_eq!(listed, expected, "{top}");
    for (command, words) in SUBCOMMANDS {
        let args = if command == "help" {
            vec!["help", "sweep"]
        } else {
            vec![command, "--help"]
        };
        let o = nhfork(&args, &d);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o));
        let out = String::from_utf8_lossy(&o.stdout);
        for word in words {
            assert!(out.contains(word), "{args:?}: no {word:?} in\n{out}");
        }
    }
}

#[test]
fn no_arguments_runs_the_paper_and_writes_its_recording() {
    let d = temp_dir("default");
    let o = nhfork(&[], &d);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("scenario paper") && out.contains("rerun nhfork-paper.rrd"),
        "{out}"
    );
    let size = std::fs::metadata(d.join("nhfork-paper.rrd")).unwrap().len();
    assert!(size > 10_000, "{size}");
    // The same table as `nhfork run comparisons/paper.toml`, wall times aside.
    let o2 = nhfork(
        &["run", &comparisons("paper.toml"), "--rrd", "again.rrd"],
        &d,
    );
    let strip = |s: &str| {
        s.lines()
            .filter(|l| !l.contains("scenario paper"))
            .map(|l| {
                l.split_whitespace()
                    .filter(|w| !w.contains('.') || w.contains('e'))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .take(6)
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&out), strip(&String::from_utf8_lossy(&o2.stdout)));
}
