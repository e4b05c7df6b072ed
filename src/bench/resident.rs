//! The resident set a world holds: each world is built, warmed up and stepped in a child
//! process of its own (`nhfork bench … --probe-memory`), whose peak resident set the child
//! reports. A process of its own, because a freed world's pages stay with the allocator and
//! would hide the next world's.

use std::path::PathBuf;
use std::process::Command;

use super::{BenchConfig, Subject};

/// How to start the child that probes one world: the `nhfork` binary and the scenario file
/// the bench measures (None: the embedded one).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResidentProbe {
    /// The `nhfork` executable.
    pub exe: PathBuf,
    /// The scenario file, as the bench was given it.
    pub scenario: Option<PathBuf>,
}

/// What one child builds: a subject's world (by its row name) of `count` forks, warmed up
/// and stepped as a timed batch is; `subject` None builds nothing (the process alone).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ProbeSpec<'a> {
    /// A row name (`bare-f64`, `floor-f32`, `rapier-geometric-f64`), or None.
    pub subject: Option<&'a str>,
    /// Forks in the world.
    pub count: usize,
    /// Untimed steps before the batch.
    pub warmup: usize,
    /// Steps of the batch.
    pub steps: usize,
}

impl ProbeSpec<'_> {
    /// The `--probe-memory` argument: `SUBJECT:COUNT:WARMUP:STEPS` (`none` for no world).
    pub fn argument(&self) -> String {
        let subject = self.subject.unwrap_or("none");
        format!("{subject}:{}:{}:{}", self.count, self.warmup, self.steps)
    }
}

/// Parses a `--probe-memory` argument; the subject is None for `none`.
pub fn parse_probe(text: &str) -> Result<ProbeSpec<'_>, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [subject, count, warmup, steps] = parts[..] else {
        return Err(format!(
            "--probe-memory: `{text}` is not SUBJECT:COUNT:WARMUP:STEPS"
        ));
    };
    let number = |s: &str, what: &str| {
        s.parse::<usize>()
            .map_err(|e| format!("--probe-memory: {what} `{s}`: {e}"))
    };
    Ok(ProbeSpec {
        subject: (subject != "none").then_some(subject),
        count: number(count, "count")?,
        warmup: number(warmup, "warm-up")?,
        steps: number(steps, "steps")?,
    })
}

impl ResidentProbe {
    /// The peak resident bytes of a child that makes `spec`'s world; None if the child could
    /// not run or reported no number.
    pub fn peak(&self, spec: ProbeSpec) -> Option<u64> {
        let mut command = Command::new(&self.exe);
        command.arg("bench");
        if let Some(file) = &self.scenario {
            command.arg(file);
        }
        let output = command
            .arg("--probe-memory")
            .arg(spec.argument())
            .output()
            .ok()?;
        if !output.status.success() {
            return None;
        }
        String::from_utf8(output.stdout).ok()?.trim().parse().ok()
    }
}

/// This process's peak resident set in bytes (VmHWM in /proc/self/status); None where there
/// is no such file.
pub fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    peak_of_status(&status)
}

/// The VmHWM line of a /proc/PID/status text, in bytes.
pub fn peak_of_status(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

/// Per fork, a world's peak resident set over its base's: (world − base) / count. The base
/// is the bare world of the same size for a method or a floor, and the process without a
/// world for a bare row. Page-sized noise is in it (4 kB over `count` forks).
pub fn per_fork(world: u64, base: u64, count: usize) -> f64 {
    (world as f64 - base as f64) / count.max(1) as f64
}

/// Each subject's peak resident set per fork with `count` forks, over its base's (see
/// [`per_fork`]), a child process per world.
pub(super) fn per_subject(
    probe: &ResidentProbe,
    subjects: &[Subject],
    config: &BenchConfig,
    count: usize,
    progress: &mut dyn FnMut(&str),
) -> Vec<Option<f64>> {
    let peak = |subject: Option<&str>| {
        probe.peak(ProbeSpec {
            subject,
            count,
            warmup: config.warmup_for(count),
            steps: config.steps_for(count),
        })
    };
    progress(&format!("N = {count}: peak resident set"));
    let alone = peak(None);
    let peaks: Vec<Option<u64>> = subjects.iter().map(|s| peak(Some(&s.name()))).collect();
    subjects
        .iter()
        .zip(&peaks)
        .map(|(s, peak)| {
            let base = if s.is_bare() {
                alone
            } else {
                let bare = subjects
                    .iter()
                    .position(|b| b.flavour == s.flavour && b.is_bare());
                bare.and_then(|b| peaks[b])
            };
            Some(per_fork((*peak)?, base?, count))
        })
        .collect()
}
