//! comparisons/results/yard.md stays what the yard computes: its untimed figures (each
//! variant's residual, joint gap, penetration and steps, and the failures with their step,
//! time and error) are remade by the same untimed pass and compared with the committed record,
//! cell by cell as the record prints them. The timings are not compared. To remake the record:
//! `nhfork bench --yard --md comparisons/results/yard.md`.

use nhfork::bench::yard::markdown::{failure_line, watch_cells};
use nhfork::bench::yard::{Variant, YardConfig, watch_variant};

fn committed() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons/results/yard.md");
    std::fs::read_to_string(path).expect("comparisons/results/yard.md")
}

/// The last four cells of the variant's row in the record.
fn watched_cells(record: &str, variant: Variant) -> Vec<String> {
    let start = format!("| {} |", variant.name());
    let line = (record.lines())
        .find(|l| l.starts_with(&start))
        .unwrap_or_else(|| panic!("no row for {}", variant.name()));
    let cells: Vec<String> = (line.trim_matches('|').split('|'))
        .map(|c| c.trim().to_string())
        .collect();
    cells[cells.len() - 4..].to_vec()
}

#[test]
fn the_committed_yard_record_is_what_the_yard_computes() {
    let record = committed();
    let config = YardConfig::default();
    for v in Variant::ALL {
        let (watch, failure) = watch_variant(&config, v).unwrap();
        assert_eq!(
            watched_cells(&record, v),
            watch_cells(&watch),
            "{}: the untimed figures moved; remake the record with `nhfork bench --yard --md \
             comparisons/results/yard.md`",
            v.name()
        );
        let failed = format!("- {} failed", v.name());
        match failure {
            Some(f) => assert!(
                record.lines().any(|l| l == failure_line(v, &f)),
                "{}: the failure moved: now {}",
                v.name(),
                failure_line(v, &f)
            ),
            None => assert!(!record.contains(&failed), "{}: no longer fails", v.name()),
        }
    }
}
