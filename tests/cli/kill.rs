//! Output files under a kill: `nhfork run` and `nhfork sweep`, killed (SIGKILL) at random
//! moments, leave each output path empty or holding a complete file, and every .rrd its footer.
//!
//! The seed is new on every run and printed on failure; `NHFORK_KILL_SEED=<seed>` replays it.
//! The .rrd files are read with Rerun's decoder and, where the `rerun` CLI is found
//! (`NHFORK_RERUN`, else the venv .ci/run makes), checked by `rerun rrd verify` too.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rerun::external::re_log_encoding::DecoderApp;

use crate::common::Rng;

/// Trials, shared between `run` and `sweep`.
const TRIALS: usize = 50;

/// A command line and the files it writes (in the folder it runs in).
struct Job {
    name: &'static str,
    args: Vec<String>,
    outputs: Vec<&'static str>,
}

fn jobs() -> [Job; 2] {
    let paper = crate::common::comparison_path("paper.toml");
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    [
        Job {
            name: "run",
            args: args(&["run", &paper, "--csv", "out.csv", "--rrd", "out.rrd"]),
            outputs: vec!["out.csv", "out.rrd"],
        },
        Job {
            name: "sweep",
            args: args(&[
                "sweep",
                &paper,
                "--dts",
                "0.01,0.005",
                "--min-time",
                "0",
                "--csv",
                "s.csv",
                "--rrd",
                "s.rrd",
                "--svg",
                "s",
            ]),
            outputs: vec![
                "s.csv",
                "s.rrd",
                "s-work-precision.svg",
                "s-convergence.svg",
                "s-energy.svg",
            ],
        },
    ]
}

/// The job run in `dir`, killed after `delay` if it is still running; true if it was.
fn run_killed(job: &Job, dir: &Path, delay: Option<Duration>) -> bool {
    let mut child = Command::new(env!("CARGO_BIN_EXE_nhfork"))
        .args(&job.args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    if let Some(delay) = delay {
        std::thread::sleep(delay);
        // SIGKILL on unix; an error only if the process has already been reaped.
        let _ = child.kill();
    }
    let status = child.wait().unwrap();
    if status.success() {
        return false;
    }
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(status.signal(), Some(9), "{}: {status}", job.name);
    true
}

/// Why the file at `path` is not complete, if it is not: compared with the same output of an
/// unkilled run in `reference`.
fn incomplete(path: &Path, reference: &Path) -> Option<String> {
    let name = path.file_name()?.to_string_lossy().into_owned();
    let bytes = std::fs::read(path).ok()?;
    let expected = std::fs::read(reference.join(&name)).unwrap();
    if name.ends_with(".rrd") {
        rrd_incomplete(path)
    } else if name == "out.csv" {
        // The run's CSV is the same bit for bit on every run.
        (bytes != expected).then(|| format!("{} bytes, not the {}", bytes.len(), expected.len()))
    } else if name.ends_with(".csv") {
        csv_incomplete(&bytes, &expected)
    } else {
        svg_incomplete(&bytes)
    }
}

/// A sweep's CSV times its points, so only its shape repeats: the same rows, each with the
/// reference's number of fields, and a full last line.
fn csv_incomplete(bytes: &[u8], expected: &[u8]) -> Option<String> {
    let shape = |b: &[u8]| -> Vec<usize> {
        String::from_utf8_lossy(b)
            .lines()
            .map(|l| l.matches(',').count())
            .collect()
    };
    if !bytes.ends_with(b"\n") || shape(bytes) != shape(expected) {
        return Some(format!(
            "{} rows, not those of the reference",
            shape(bytes).len()
        ));
    }
    None
}

fn svg_incomplete(bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    match roxmltree::Document::parse(text) {
        Ok(doc) if doc.root_element().has_tag_name("svg") => None,
        Ok(_) => Some("not an SVG".to_string()),
        Err(e) => Some(format!("not whole XML: {e}")),
    }
}

/// Every message decodes, to the last byte, and the footer lists the stores.
fn rrd_incomplete(path: &Path) -> Option<String> {
    let len = std::fs::metadata(path).ok()?.len();
    let mut messages = DecoderApp::decode_lazy(BufReader::new(File::open(path).ok()?));
    let mut count = 0;
    for msg in &mut messages {
        if let Err(e) = msg {
            return Some(format!("message {count} does not decode: {e}"));
        }
        count += 1;
    }
    let read = messages.num_bytes_processed();
    match messages.rrd_manifests() {
        Ok(m) if !m.is_empty() && read == len && count > 0 => None,
        Ok(m) => Some(format!(
            "{count} messages, {} manifests, {read} of {len} bytes read",
            m.len()
        )),
        Err(e) => Some(format!("no footer: {e}")),
    }
}

/// The `rerun` CLI: `NHFORK_RERUN` (which must then exist), else the venv of .ci/run.
fn rerun_cli() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("NHFORK_RERUN") {
        let p = PathBuf::from(p);
        assert!(p.exists(), "NHFORK_RERUN={} does not exist", p.display());
        return Some(p);
    }
    let cache = std::env::var("NHFORK_CACHE")
        .map(PathBuf::from)
        .or_else(|_| std::env::var("HOME").map(|h| Path::new(&h).join(".cache")))
        .ok()?;
    Some(cache.join("nhfork-venv/bin/rerun")).filter(|p| p.exists())
}

/// `rerun rrd verify` on all `files` at once; it must say it verified every one of them (it
/// exits 0 on an empty file, verifying none).
fn rerun_verify(cli: &Path, files: &[PathBuf]) {
    let o = Command::new(cli)
        .args(["rrd", "verify"])
        .args(files)
        .output()
        .unwrap();
    let text = crate::common::output_text(&o);
    let verified = format!("{} file", files.len());
    assert!(
        o.status.success() && text.contains(&verified) && text.contains("verified without error"),
        "rerun rrd verify: {text}"
    );
}

fn seed() -> u64 {
    match std::env::var("NHFORK_KILL_SEED") {
        Ok(s) => s.trim().parse().expect("NHFORK_KILL_SEED must be a u64"),
        Err(_) => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64,
    }
}

/// What the trials found: kills that struck a running process, files found complete, partial
/// files left beside their paths.
#[derive(Default)]
struct Tally {
    killed: usize,
    complete: usize,
    /// Kills that struck while an output was being written: a partial file with content.
    writing: usize,
    stray: Vec<PathBuf>,
    rrds: Vec<PathBuf>,
}

/// One trial in `dir`: the job killed after `delay`, then every output path judged.
fn trial(job: &Job, dir: &Path, delay: Duration, reference: &Path, tally: &mut Tally) {
    let killed = run_killed(job, dir, Some(delay));
    tally.killed += usize::from(killed);
    for name in &job.outputs {
        let path = dir.join(name);
        if !path.exists() {
            assert!(killed, "{}: exited by itself without {name}", job.name);
            continue;
        }
        if let Some(why) = incomplete(&path, reference) {
            panic!(
                "{}: {} after a kill at {delay:?}: {why}",
                job.name,
                path.display()
            );
        }
        tally.complete += 1;
        if name.ends_with(".rrd") {
            tally.rrds.push(path);
        }
    }
    let mut writing = false;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !job.outputs.contains(&name.as_str()) {
            assert!(killed, "{}: exited by itself and left {name}", job.name);
            writing |= std::fs::metadata(&path).unwrap().len() > 0;
            tally.stray.push(path);
        }
    }
    tally.writing += usize::from(writing);
}

#[test]
fn a_kill_leaves_each_output_absent_or_complete() {
    let seed = seed();
    eprintln!("kill: seed {seed} (replay with NHFORK_KILL_SEED={seed})");
    let mut rng = Rng(seed);
    let root = crate::common::fresh_dir("kill");
    let start = Instant::now();
    // An unkilled run of each job: the outputs to compare with, and how long it takes.
    let timed: Vec<(Job, PathBuf, Duration)> = jobs()
        .into_iter()
        .map(|job| {
            let reference = root.join(format!("{}-reference", job.name));
            std::fs::create_dir_all(&reference).unwrap();
            let t = Instant::now();
            assert!(!run_killed(&job, &reference, None));
            (job, reference, t.elapsed())
        })
        .collect();
    let mut tally = Tally::default();
    for (job, reference, _) in &timed {
        let rrds = job.outputs.iter().filter(|n| n.ends_with(".rrd"));
        tally.rrds.extend(rrds.map(|n| reference.join(n)));
    }
    for k in 0..TRIALS {
        let (job, reference, full) = &timed[k % timed.len()];
        let dir = root.join(format!("{}-{k}", job.name));
        std::fs::create_dir_all(&dir).unwrap();
        // Anywhere in the run, and a little past its end.
        let delay = full.mul_f64(rng.range(0.0, 1.1));
        trial(job, &dir, delay, reference, &mut tally);
    }
    if let Some(cli) = rerun_cli() {
        rerun_verify(&cli, &tally.rrds);
    } else {
        eprintln!("kill: no rerun CLI found; the .rrd files were read with the decoder alone");
    }
    eprintln!(
        "kill: {TRIALS} trials in {:.1?}: {} killed while running ({} while writing), {} \
         outputs complete, {} partial files left beside their paths",
        start.elapsed(),
        tally.killed,
        tally.writing,
        tally.complete,
        tally.stray.len(),
    );
    // So that the trials test something. Measured over seven runs: 37-48 of the 50 kills struck
    // a running process, and 19-33 (in four runs) one that was writing; at least half and at
    // least 5 must. With the partial file at the output path itself, the first kill fails.
    assert!(tally.killed * 2 >= TRIALS, "{} kills struck", tally.killed);
    assert!(
        tally.writing >= 5,
        "{} kills struck a file being written",
        tally.writing
    );
    // Up to 150 MB of outputs.
    std::fs::remove_dir_all(&root).unwrap();
}
