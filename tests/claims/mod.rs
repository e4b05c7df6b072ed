//! `nhfork claims`: every verdict follows from its numbers (a threshold on the other side of the
//! value flips it), every claim 1–6 has rows, and the outputs are whole.

use std::path::Path;
use std::process::Command;
use std::sync::OnceLock;

use nhfork::claims::{
    Expect, Form, Outcome, Report, Row, STATEMENTS, Source, Value, Verdict, evaluate, outcome,
    paper_law, record, render, row_verdict, statement_verdict, summaries,
};
use nhfork::fork::Residuals;

/// The report, measured once for all the tests here.
fn report() -> &'static Report {
    static REPORT: OnceLock<Report> = OnceLock::new();
    REPORT.get_or_init(evaluate)
}

#[test]
fn a_row_verdict_is_a_function_of_value_threshold_prediction_and_form() {
    use Expect::{Exceeds, Vanishes};
    assert_eq!(
        row_verdict(1e-12, 1e-9, Vanishes, Form::Printed),
        Verdict::Holds
    );
    assert_eq!(
        row_verdict(1e-12, 1e-9, Vanishes, Form::Corrected),
        Verdict::HoldsAfterCorrection
    );
    assert_eq!(
        row_verdict(1e-6, 1e-9, Vanishes, Form::Printed),
        Verdict::DoesNotHold
    );
    assert_eq!(
        row_verdict(1e-6, 1e-9, Exceeds, Form::Printed),
        Verdict::Holds
    );
    assert_eq!(
        row_verdict(1e-12, 1e-9, Exceeds, Form::Corrected),
        Verdict::DoesNotHold
    );
    // The threshold itself counts as vanishing; NaN bears nothing out.
    assert_eq!(
        row_verdict(1e-9, 1e-9, Vanishes, Form::Printed),
        Verdict::Holds
    );
    for e in [Vanishes, Exceeds] {
        assert_eq!(
            row_verdict(f64::NAN, 1e-9, e, Form::Printed),
            Verdict::DoesNotHold
        );
    }
    // A family is decided by its worst member.
    assert_eq!(Vanishes.deciding(&[1e-12, 3.0, 1e-15]), 3.0);
    assert_eq!(Exceeds.deciding(&[1e-12, 3.0, 1e-15]), 1e-15);
    assert!(Vanishes.deciding(&[1.0, f64::NAN]).is_nan());
}

#[test]
fn a_statement_verdict_is_a_function_of_its_rows() {
    // (satisfied, special)
    assert_eq!(outcome(&[]), Outcome::Absent);
    assert_eq!(outcome(&[(true, false), (true, true)]), Outcome::All);
    assert_eq!(
        outcome(&[(true, true), (false, false), (true, true)]),
        Outcome::SpecialOnly
    );
    assert_eq!(outcome(&[(false, true), (true, false)]), Outcome::Mixed);
    assert_eq!(outcome(&[(false, false)]), Outcome::Mixed);
    use Outcome::*;
    assert_eq!(statement_verdict(All, Absent), Verdict::Holds);
    assert_eq!(statement_verdict(All, Mixed), Verdict::Holds);
    assert_eq!(statement_verdict(Mixed, All), Verdict::HoldsAfterCorrection);
    assert_eq!(
        statement_verdict(Absent, All),
        Verdict::HoldsAfterCorrection
    );
    assert_eq!(
        statement_verdict(SpecialOnly, Absent),
        Verdict::HoldsOnlyInSpecialCases
    );
    assert_eq!(
        statement_verdict(SpecialOnly, All),
        Verdict::HoldsAfterCorrection
    );
    assert_eq!(statement_verdict(Mixed, Mixed), Verdict::DoesNotHold);
    assert_eq!(statement_verdict(Mixed, Absent), Verdict::DoesNotHold);
}

/// A threshold on the other side of `value` from `threshold`.
fn other_side(value: f64, threshold: f64) -> f64 {
    if value <= threshold {
        if value > 0.0 {
            value / 2.0
        } else {
            value - 1.0
        }
    } else {
        2.0 * value
    }
}

/// The same computation with a threshold on the other side of every measured value flips every
/// row's verdict, and so the statements' verdicts follow the rows.
#[test]
fn every_verdict_flips_with_a_threshold_on_the_other_side() {
    let rows = &report().rows;
    assert!(!rows.is_empty());
    let mut flipped = 0;
    for r in rows {
        for (expect, form) in [(r.printed, Form::Printed), (r.corrected, Form::Corrected)] {
            let Some(e) = expect else { continue };
            let v = r.value.deciding(e);
            assert!(v.is_finite(), "{} {}: value {v}", r.id, r.data);
            let before = row_verdict(v, r.threshold, e, form);
            let t = other_side(v, r.threshold);
            let after = row_verdict(v, t, e, form);
            assert_ne!(
                before, after,
                "{} {} {:?}: {v:e} vs {t:e}",
                r.id, r.data, form
            );
            assert_eq!(
                e.satisfied(v, r.threshold),
                !e.satisfied(v, t),
                "{} {}",
                r.id,
                r.data
            );
            flipped += 1;
        }
    }
    // Fails if a row has neither a printed nor a corrected expectation (no verdict checked).
    assert!(flipped >= rows.len());
}

/// A perturbed measurement on the other side of its threshold flips the row's verdict through
/// the row's own methods: every value of the family moved across it (each data set's value
/// scaled, so that the deciding one lands on the other side) changes `printed_verdict` and
/// `corrected_verdict`.
#[test]
fn every_verdict_flips_with_its_measurement_on_the_other_side() {
    let rows = &report().rows;
    let mut flipped = 0;
    for r in rows {
        let verdicts = |row: &Row| (row.printed_verdict(), row.corrected_verdict());
        for (expect, form) in [(r.printed, Form::Printed), (r.corrected, Form::Corrected)] {
            let Some(e) = expect else { continue };
            let v = r.value.deciding(e);
            // Below the threshold: every value up past it; above: every value down below it.
            let moved: Vec<f64> = r
                .value
                .values
                .iter()
                .map(|&x| {
                    if v <= r.threshold {
                        x.abs() * 10.0 + 10.0 * r.threshold
                    } else {
                        x.min(r.threshold) * 0.1
                    }
                })
                .collect();
            let perturbed = Row {
                value: Value::of(moved),
                ..r.clone()
            };
            let pick = |(p, c): (Option<Verdict>, Option<Verdict>)| match form {
                Form::Printed => p,
                Form::Corrected => c,
            };
            assert_ne!(
                pick(verdicts(r)),
                pick(verdicts(&perturbed)),
                "{} {} {form:?}: {v:e} against {:e}",
                r.id,
                r.data,
                r.threshold
            );
            flipped += 1;
        }
    }
    assert!(flipped >= rows.len(), "{flipped}");
}

/// No threshold is a literal of its row: each is the rule's, `MARGIN` × the error bound of
/// the way the row was measured.
#[test]
fn every_threshold_is_the_rules() {
    let rule = [
        Source::Formula.threshold(),
        Source::Motion.threshold(),
        Source::Engine { dt: 1e-3 }.threshold(),
    ];
    for r in &report().rows {
        assert!(
            rule.contains(&r.threshold),
            "{} {}: threshold {:e}",
            r.id,
            r.data,
            r.threshold
        );
    }
}

/// Moving every threshold of a statement across its values changes the statement's verdict:
/// 5c (ξ²φ̇ = const) holds only in the special cases at its thresholds, holds everywhere with
/// thresholds above every value, and fails everywhere with thresholds below every value.
#[test]
fn a_statement_verdict_moves_with_its_thresholds() {
    let rows: Vec<Row> = report()
        .rows
        .iter()
        .filter(|r| r.id == "5c")
        .cloned()
        .collect();
    assert_eq!(rows.len(), 4);
    let at = |scale: Option<f64>| {
        let rows: Vec<Row> = rows
            .iter()
            .map(|r| {
                let mut r = r.clone();
                if let Some(s) = scale {
                    r.threshold = s;
                }
                r
            })
            .collect();
        summaries(&rows)[0].verdict
    };
    assert_eq!(at(None), Verdict::HoldsOnlyInSpecialCases);
    assert_eq!(at(Some(1e3)), Verdict::Holds);
    assert_eq!(at(Some(-1.0)), Verdict::DoesNotHold);
}

#[test]
fn the_table_has_every_claim_1_to_6_and_every_statement() {
    let r = report();
    let claims: std::collections::BTreeSet<u8> =
        r.rows.iter().map(|x| x.statement().claim).collect();
    assert_eq!(claims, (1..=6).collect());
    let s = summaries(&r.rows);
    assert_eq!(s.len(), STATEMENTS.len(), "every statement has rows");
    let md = render::markdown(r);
    for st in STATEMENTS {
        assert!(md.contains(&format!("| {} | ", st.id)), "{}", st.id);
    }
    // Paper data, special cases and random data all appear.
    for data in ["paper", "circle", "line", "random"] {
        assert!(r.rows.iter().any(|x| x.data.starts_with(data)), "{data}");
    }
    assert!(r.stops.is_empty(), "{:?}", r.stops);
    // One CSV line per row, plus the header.
    assert_eq!(render::csv(r).lines().count(), r.rows.len() + 1);
}

/// The findings, as computed: pinned so that a change in the measurements shows here.
#[test]
fn the_verdicts_as_measured() {
    let got: Vec<(&str, Verdict)> = summaries(&report().rows)
        .iter()
        .map(|s| (s.id, s.verdict))
        .collect();
    use Verdict::*;
    let expected = [
        ("1a", HoldsAfterCorrection),
        ("1b", HoldsAfterCorrection),
        ("1c", Holds),
        ("2", Holds),
        ("3a", Holds),
        ("3b", HoldsAfterCorrection),
        ("3c", HoldsAfterCorrection),
        ("4a", Holds),
        ("4b", Holds),
        ("5a", HoldsAfterCorrection),
        ("5b", Holds),
        ("5c", HoldsOnlyInSpecialCases),
        ("5d", Holds),
        ("5e", HoldsAfterCorrection),
        ("6a", HoldsAfterCorrection),
        ("6b", HoldsAfterCorrection),
        ("6c", HoldsAfterCorrection),
        ("6d", HoldsAfterCorrection),
    ];
    assert_eq!(got, expected);
}

/// Section 4 in numbers: the line coincides, the paper's data and the circle part.
#[test]
fn section_4_distances_and_search() {
    for d in &report().section4 {
        let far = d
            .choices
            .iter()
            .map(|c| c.distances.as_ref().expect("no stop")[2])
            .fold(0.0, f64::max);
        println!("{}: search {:?}; fit {:?}", d.data, d.search, d.fit);
        match d.data.as_str() {
            // line: measured far 1.1e-14, residual 3.8e-15, rms 9e-35; bound 1e-12.
            // paper/circle: measured far 3.94/3.98, residual 0.036/0.65, rms 0.062/0.95.
            "line" => {
                assert!(far <= 1e-12, "{far:e}");
                assert!(d.search.residual <= 1e-12);
                assert!(d.fit.as_ref().unwrap().rms <= 1e-12);
            }
            "paper" | "circle" => {
                assert!(far > 0.5, "{far:e}");
                assert!(d.search.residual > 1e-2);
                assert!(d.fit.as_ref().unwrap().rms > 1e-2);
            }
            other => panic!("unexpected data set {other}"),
        }
    }
}

#[test]
fn the_laws_of_motion_as_printed_and_corrected() {
    let corrected = paper_law(0.0, false);
    assert_eq!(corrected.r1, nalgebra::Vector2::new(-0.5, -0.5));
    assert_eq!(corrected.r2, nalgebra::Vector2::new(0.5, -0.5));
    let printed = paper_law(0.0, true);
    // Fails if the printed law loses its e factor at t = 0 (measured 0).
    assert!((printed.r1.x + std::f64::consts::E / 2.0).abs() < 1e-15);
    // Knife edges of the corrected law: measured 1.7e-16, bound 1e-14; the printed law's
    // measured 4.54 at t = 1.
    for k in 0..50 {
        let t = 0.1 * k as f64;
        assert!(Residuals::of(&paper_law(t, false)).max_knife() < 1e-14);
    }
    assert!(Residuals::of(&paper_law(1.0, true)).max_knife() > 1.0);
    // The velocities are the derivatives of the positions: measured 8.3e-11 and 3.6e-10
    // (|d| = 1.0, 7.7; rounding of the difference quotient), bound 1e-9 × max(|d|, 1).
    for printed in [false, true] {
        let (t, h) = (1.3, 1e-6);
        let d = (paper_law(t + h, printed).r1 - paper_law(t - h, printed).r1) / (2.0 * h);
        assert!((d - paper_law(t, printed).v1).norm() < 1e-9 * d.norm().max(1.0));
    }
}

#[test]
fn the_recording_shows_the_vakonomic_motions_beside_the_actual_one() {
    let runs = record::runs();
    assert_eq!(runs.len(), 3);
    for (run, metrics) in &runs {
        let names: Vec<&str> = run.runs.iter().map(|r| r.method.name).collect();
        assert_eq!(names, ["closed-form", "vakonomic", "vakonomic-paper-form"]);
        assert_eq!(run.reference.method.name, "closed-form");
        assert_eq!(metrics.len(), 3);
        assert!(run.runs.iter().all(|r| r.stop.is_none()));
    }
}

/// A value shown for a family names the worst member.
#[test]
fn a_family_value_is_shown_with_its_side() {
    let mut r = report().rows[0].clone();
    r.value = Value::of(vec![1.0, 2.0]);
    r.printed = Some(Expect::Vanishes);
    r.corrected = Some(Expect::Exceeds);
    assert_eq!(render::shown_value(&r), "max 2.00e0, min 1.00e0");
    r.value = Value::of(vec![3.0]);
    assert_eq!(render::shown_value(&r), "3.00e0");
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("nhfork-claims-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_command_prints_the_table_and_writes_whole_files() {
    let d = temp_dir("cli");
    let o = Command::new(env!("CARGO_BIN_EXE_nhfork"))
        .args(["claims", "--md", "c.md", "--csv", "c.csv", "--rrd", "c.rrd"])
        .current_dir(&d)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(stdout.contains("## Verdicts"));
    let md = std::fs::read_to_string(d.join("c.md")).unwrap();
    assert_eq!(md, stdout);
    let csv = std::fs::read_to_string(d.join("c.csv")).unwrap();
    assert!(csv.starts_with("claim,id,statement,"));
    assert!(std::fs::metadata(d.join("c.rrd")).unwrap().len() > 1000);
    let leftovers: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // An output that cannot be written is refused before anything is measured.
    let o = Command::new(env!("CARGO_BIN_EXE_nhfork"))
        .args(["claims", "--md", "no/such/dir/c.md"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    assert!(!Path::new(&d.join("no")).exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// The committed file `comparisons/results/<name>`.
fn committed(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons/results")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_committed_claims_files_are_what_the_claims_measure() {
    // comparisons/results/claims.{md,csv} as `nhfork results` wrote them, against the report
    // measured now: the table line by line, the CSV field by field (numbers to 1e-9 of their
    // size, so that another machine's libm passes and a changed result does not). Fails when
    // a change moves a value, a threshold or a verdict and the files were not remade.
    let fresh = render::csv(report());
    let old = committed("claims.csv");
    assert_eq!(
        fresh.lines().count(),
        old.lines().count(),
        "rows added or lost"
    );
    let same = crate::common::same_field;
    let fields = |l: &str| crate::stability::csv_fields(l);
    for (k, (a, b)) in fresh.lines().zip(old.lines()).enumerate() {
        let (fa, fb) = (fields(a), fields(b));
        assert_eq!(fa.len(), fb.len(), "line {}: {a}", k + 1);
        for (x, y) in fa.iter().zip(&fb) {
            assert!(
                same(x, y),
                "claims.csv line {}: {x} now, {y} committed",
                k + 1
            );
        }
    }
    let md = render::markdown(report());
    let old_md = committed("claims.md");
    for (k, (a, b)) in md.lines().zip(old_md.lines()).enumerate() {
        assert_eq!(a, b, "claims.md line {}", k + 1);
    }
    assert_eq!(md.lines().count(), old_md.lines().count());
}

/// The README's tables, each with the name of the committed file it was taken from: the rows
/// (header included, rule lines left out) between `<!-- table: NAME -->` and `<!-- end table -->`.
fn readme_tables(readme: &str) -> Vec<(&str, Vec<&str>)> {
    const OPEN: &str = "<!-- table: ";
    const END: &str = "<!-- end table -->";
    let mut tables = Vec::new();
    let mut rest = readme;
    while let Some(at) = rest.find(OPEN) {
        let after = &rest[at + OPEN.len()..];
        let close = after.find(" -->").expect("a table marker ends with -->");
        let body = &after[close..];
        let end = body
            .find(END)
            .unwrap_or_else(|| panic!("{END} after {OPEN}{}", &after[..close]));
        let rows = body[..end]
            .lines()
            .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
            .collect();
        tables.push((&after[..close], rows));
        rest = &body[end..];
    }
    tables
}

#[test]
fn the_readmes_tables_are_lines_of_the_committed_results() {
    // Each README table behind a `<!-- table: NAME -->` marker is a copy of the committed
    // comparisons/results/NAME: every row a line of it (the test above and
    // tests/stability/results.rs hold those files to what the program computes), and the
    // cost table, NAME = bench.csv, the CSV rendered whole (the bench's timings are the
    // machine's; no test remakes them). Prose around the tables may change freely.
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let tables = readme_tables(&readme);
    let names: Vec<&str> = tables.iter().map(|(name, _)| *name).collect();
    for shown in ["bench.csv", "claims.md"] {
        assert!(
            names.contains(&shown),
            "no {shown} table in the README: {names:?}"
        );
    }
    for (name, rows) in tables {
        assert!(!rows.is_empty(), "the README's table of {name} is empty");
        if name == "bench.csv" {
            // Fails if a row, a size or a figure differs from the committed CSV's.
            let from_csv = nhfork::bench::markdown::ratio_table_from_csv(&committed(name)).unwrap();
            let made: Vec<&str> = from_csv
                .lines()
                .filter(|l| !l.starts_with("|---"))
                .collect();
            assert_eq!(rows, made, "the README's cost table against bench.csv");
            let bench = committed("bench.md");
            for row in &rows {
                assert!(bench.lines().any(|l| l == *row), "not in bench.md: {row}");
            }
        } else {
            if name == "claims.md" {
                // The verdicts: a header and one row per claim.
                assert_eq!(rows.len(), STATEMENTS.len() + 1, "{rows:?}");
            }
            let file = committed(name);
            for row in &rows {
                assert!(file.lines().any(|l| l == *row), "not in {name}: {row}");
            }
        }
    }
}

#[test]
fn the_readmes_table_markers_are_read_by_name_not_by_prose() {
    // Fails if the marker reader misses a table, drops its header, keeps a rule line or a
    // line of prose, or runs past `<!-- end table -->`.
    let text = "intro\n<!-- table: a.md -->\n| h |\n|---|\n| 1 |\nprose\n<!-- end table -->\n\
                | outside |\n<!-- table: b.csv -->\n| x |\n<!-- end table -->\n";
    assert_eq!(
        readme_tables(text),
        [("a.md", vec!["| h |", "| 1 |"]), ("b.csv", vec!["| x |"])]
    );
    assert!(readme_tables("no tables here").is_empty());
}
