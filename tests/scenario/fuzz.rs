//! The parser under random input: every file of comparisons/ (fork, sleigh and bodies), mutated,
//! either loads or is refused with the file, and with the line and column wherever toml places
//! the fault; no mutation makes it panic.
//!
//! The seed is new on every run and printed on failure; `NHFORK_FUZZ_SEED=<seed>` replays a
//! run, and `NHFORK_FUZZ_CASES=<n>` runs more (or fewer) than the 10,000 cases.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::Instant;

use nhfork::scenario::{Scenario, ScenarioError, SystemScene};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

mod mutate;

use mutate::{Mutation, apply, mutations};

/// Cases per run: the issue asks for at least 10,000.
const CASES: u32 = 10_000;

/// The name the mutated text is parsed under.
const ORIGIN: &str = "mutated.toml";

/// The files of comparisons/, with their text.
fn originals() -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("comparisons");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// The seed of this run: `NHFORK_FUZZ_SEED`, else the clock's nanoseconds.
fn seed() -> u64 {
    match std::env::var("NHFORK_FUZZ_SEED") {
        Ok(s) => s.trim().parse().expect("NHFORK_FUZZ_SEED must be a u64"),
        Err(_) => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64,
    }
}

fn cases() -> u32 {
    std::env::var("NHFORK_FUZZ_CASES").map_or(CASES, |s| s.trim().parse().unwrap())
}

/// A runner whose ChaCha generator is seeded from `seed` alone, without failure files (the
/// seed replays a failure instead).
fn runner(seed: u64, cases: u32) -> TestRunner {
    let mut bytes = [0u8; 32];
    for (k, chunk) in bytes.chunks_mut(8).enumerate() {
        chunk.copy_from_slice(
            &(seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)).to_le_bytes(),
        );
    }
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// Where toml places a syntax error in `text`, if the text is not TOML. Its own document
/// parser, which types no value: an integer beyond i64 is a float to a field of type f64.
fn syntax_error_at(text: &str) -> Option<Option<(usize, usize)>> {
    let e = toml::de::DeTable::parse(text).err()?;
    Some(e.span().map(|s| line_column(text, s.start)))
}

/// 1-based line and column (in characters) of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}

/// A refusal names the file; a syntax error is placed where toml places it, and any other
/// refusal names the field and its place.
fn check_refusal(text: &str, e: &ScenarioError) -> Result<(), String> {
    let shown = e.to_string();
    if e.file != ORIGIN || !shown.starts_with(&format!("{ORIGIN}:")) {
        return Err(format!("the refusal does not name the file: {shown}"));
    }
    if let Some((line, column)) = e.position {
        let lines = text.split('\n').count();
        if line == 0 || line > lines || column == 0 {
            return Err(format!("{line}:{column} is outside the text: {shown}"));
        }
        if !shown.starts_with(&format!("{ORIGIN}:{line}:{column}: ")) {
            return Err(format!("the position is not shown: {shown}"));
        }
    }
    match syntax_error_at(text) {
        Some(Some(at)) if e.position != Some(at) => Err(format!(
            "toml places the syntax error at {}:{}, the refusal at {:?}: {shown}",
            at.0, at.1, e.position
        )),
        Some(None) => Err(format!("toml gave no place for a syntax error: {shown}")),
        Some(_) => Ok(()),
        None if e.field.is_none() || e.position.is_none() => Err(format!(
            "a refusal of valid TOML must name the field and its place: {shown}"
        )),
        None => field_on_its_line(text, e),
    }
}

/// A refusal placed on a `key = value` line names a field of that key (a value of an inline
/// table or an array names the key the line starts with, and more). A missing key is on no
/// line: toml places it at its table, and a key missing from the top level at 1:1.
fn field_on_its_line(text: &str, e: &ScenarioError) -> Result<(), String> {
    let (Some(field), Some((line, _))) = (&e.field, e.position) else {
        return Ok(());
    };
    if e.message.starts_with("missing field") {
        return Ok(());
    }
    let line_text = text.split('\n').nth(line - 1).unwrap_or_default().trim();
    let Some((key, _)) = line_text.split_once('=') else {
        return Ok(());
    };
    let key = key.trim();
    if line_text.starts_with(['[', '#']) || key.contains(['"', '\'']) {
        return Ok(());
    }
    let first = key.split('.').next().unwrap_or_default().trim();
    match field.split(['.', '[']).any(|segment| segment == first) {
        true => Ok(()),
        false => Err(format!(
            "the field is not the key `{key}` of line {line}: {e}"
        )),
    }
}

/// What a scenario that loads promises: finite positive timing, methods to run, a start of
/// finite energy.
fn check_loaded(s: &Scenario) -> Result<(), String> {
    let timing = [s.duration, s.dt, s.sample_every];
    if !timing.iter().all(|x| x.is_finite() && *x > 0.0) {
        return Err(format!("loaded with timing {timing:?}"));
    }
    if s.methods.is_empty() || s.sample_intervals() == 0 || s.steps_per_sample() == 0 {
        return Err(format!(
            "loaded with methods {:?}, {} samples of {} steps",
            s.methods,
            s.sample_intervals(),
            s.steps_per_sample()
        ));
    }
    let energy = match &s.system {
        SystemScene::Fork(f) => f.energy(&f.initial_state()),
        SystemScene::Sleigh(f) => f.energy(&f.initial_state()),
        SystemScene::Bodies(f) => f.energy(&f.initial_state()),
    };
    if !energy.is_finite() {
        return Err(format!("loaded with an initial energy of {energy}"));
    }
    Ok(())
}

/// How a mutated text fared.
#[derive(Clone, Copy, Debug)]
enum Outcome {
    Loaded,
    /// Refused as not TOML.
    Syntax,
    /// TOML, refused by the schema or the checks of the values.
    Invalid,
    NotUtf8,
}

/// The parser under test.
type Parser = fn(&str, &str) -> Result<Scenario, ScenarioError>;

/// Parses `bytes` with `parse` (through a file when they are not UTF-8) and judges the outcome.
fn judge(bytes: &[u8], scratch: &Path, parse: Parser) -> Result<Outcome, String> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return judge_not_utf8(bytes, scratch).map(|()| Outcome::NotUtf8);
    };
    match catch_unwind(AssertUnwindSafe(|| parse(text, ORIGIN))) {
        Err(panic) => Err(format!("the parser panicked: {}", panic_text(&panic))),
        Ok(Ok(s)) => check_loaded(&s).map(|()| Outcome::Loaded),
        Ok(Err(e)) => check_refusal(text, &e).map(|()| match syntax_error_at(text) {
            Some(_) => Outcome::Syntax,
            None => Outcome::Invalid,
        }),
    }
}

/// Text that is not UTF-8 cannot come through `parse`: it is written to `scratch` and read
/// with `from_file`, which must refuse it naming the file.
fn judge_not_utf8(bytes: &[u8], scratch: &Path) -> Result<(), String> {
    std::fs::write(scratch, bytes).map_err(|e| e.to_string())?;
    match catch_unwind(|| Scenario::from_file(scratch)) {
        Err(panic) => Err(format!("from_file panicked: {}", panic_text(&panic))),
        Ok(Ok(_)) => Err("text that is not UTF-8 loaded".to_string()),
        Ok(Err(e)) => {
            let shown = e.to_string();
            let named = shown.starts_with(&format!("{}:", scratch.display()));
            if named && e.position.is_some() {
                Ok(())
            } else {
                Err(format!("not placed in the file: {shown}"))
            }
        }
    }
}

fn panic_text(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(not a string)".to_string())
}

/// A file of comparisons/ and the mutations made to it.
fn case(files: usize) -> impl Strategy<Value = (usize, Vec<Mutation>)> {
    (0..files, prop::collection::vec(mutations(), 1..4))
}

#[test]
fn no_mutation_of_a_comparison_file_panics_the_parser_or_goes_unplaced() {
    let files = originals();
    assert!(files.len() >= 3, "comparisons/ holds {} files", files.len());
    let (seed, cases) = (seed(), cases());
    let scratch = crate::common::fresh_dir("fuzz").join("not-utf8.toml");
    let counts = std::cell::RefCell::new([0usize; 4]);
    let start = Instant::now();
    let result = runner(seed, cases).run(&case(files.len()), |(file, changes)| {
        let outcome = judge(&apply(&files[file].1, &changes), &scratch, Scenario::parse);
        let outcome = outcome.map_err(TestCaseError::fail)?;
        counts.borrow_mut()[outcome as usize] += 1;
        Ok(())
    });
    let [loaded, syntax, invalid, not_utf8] = counts.into_inner();
    eprintln!(
        "fuzz: {cases} cases in {:.2?} (seed {seed}): {loaded} loaded, {syntax} not TOML, \
         {invalid} refused as TOML, {not_utf8} not UTF-8",
        start.elapsed()
    );
    if let Err(e) = result {
        panic!(
            "seed {seed} (replay with NHFORK_FUZZ_SEED={seed}): {}",
            failure(&files, &e)
        );
    }
    // Every outcome is met, so that no check above is vacuous. Measured over seven runs of
    // 10,000 cases (2.0-5.0 s each): 1521-1601 loaded, 4310-4375 not TOML, 2962-3029 refused
    // as TOML, 1043-1134 not UTF-8; each must be at least 1% of the cases (a margin of 10x on
    // the least).
    for (n, what) in [
        (loaded, "loaded"),
        (syntax, "not TOML"),
        (invalid, "refused as TOML"),
        (not_utf8, "not UTF-8"),
    ] {
        assert!(n * 100 >= cases as usize, "only {n} of {cases} {what}");
    }
}

/// The failing case, with the mutated text that replays it.
fn failure(files: &[(String, Vec<u8>)], e: &TestError<(usize, Vec<Mutation>)>) -> String {
    match e {
        TestError::Fail(why, (file, changes)) => format!(
            "{why}\nfile comparisons/{}, mutations {changes:?}\n--- mutated text ---\n{}",
            files[*file].0,
            String::from_utf8_lossy(&apply(&files[*file].1, changes))
        ),
        TestError::Abort(why) => format!("aborted: {why}"),
    }
}

#[test]
fn a_panic_in_the_parser_is_a_failing_case() {
    let scratch = crate::common::fresh_dir("fuzz-panic").join("not-utf8.toml");
    let panics: Parser = |_, _| panic!("deliberate");
    let e = judge(b"dt = 1.0", &scratch, panics).unwrap_err();
    assert_eq!(e, "the parser panicked: deliberate");
    assert!(matches!(
        judge(b"dt = 1.0", &scratch, Scenario::parse),
        Ok(Outcome::Invalid)
    ));
}

#[test]
fn a_seed_replays_its_cases() {
    let files = originals();
    let draw = |seed: u64| -> Vec<String> {
        let mut runner = runner(seed, 1);
        (0..100)
            .map(|_| {
                format!(
                    "{:?}",
                    case(files.len()).new_tree(&mut runner).unwrap().current()
                )
            })
            .collect()
    };
    assert_eq!(draw(7), draw(7));
    assert_ne!(draw(7), draw(8));
}
