//! The cost of a step: each rapier method against a bare rapier step of the same bodies with
//! no joints, measured in one run and interleaved, and how that cost grows with the number of
//! forks in one world.
//!
//! # How it measures
//!
//! The machines this runs on are shared and noisy, so nothing rests on one timing:
//!
//! - every measurement builds its world afresh (not timed), warms it up with untimed steps,
//!   then times one batch of steps with [`std::time::Instant`]; a world that reaches the
//!   scenario's duration is rebuilt and warmed up again off the clock, so every timed step is
//!   a step of the scenario as written;
//! - a *round* measures every method and the bare world of each precision once, in an order
//!   that rotates from round to round, so a slow spell of the machine falls on all of them;
//! - the report gives, over the rounds, the median cost, the minimum and the quartiles, and
//!   the **ratio to the bare world as the median of the per-round ratios** (method / bare of
//!   the same precision in the same round), which cancels most of the machine's drift;
//! - with N forks in one world the batch has `max(min_steps, steps / N)` steps, so a batch
//!   lasts about as long whatever N, and the cost is reported per fork-step
//!   (batch time / (steps · N)).
//!
//! Beside the time:
//!
//! - two floors: `floor-*`, the bare world with every velocity written back unchanged (what
//!   rapier charges any plugin that sets velocities), and `motor-floor-*`, the motor world
//!   with its frames never re-aligned (what rapier's own solve of the motors costs);
//! - the spread of each row's cost from [`FLAT_FROM`] forks up, flat within [`FLAT_WITHIN`];
//! - each world's peak resident set per fork, in a child process ([`resident`]), when the
//!   configuration says how to start one;
//! - with the `parallel` feature, each row's one-thread time over its all-threads time.
//!
//! # The yard
//!
//! [`yard`] (`nhfork bench --yard`) measures one game-sized world instead of many copies of a
//! scenario: 100 vehicles on knife edges and 1,000 boxes in four walls at dt = 1/60 for 10 s,
//! with the plugin's knife edges, with rapier's knife-edge motors and with the knife edges
//! removed, timed in the same rotating rounds and reported with the same statistics, beside
//! the knife edges' residuals, the hitches' gaps and the deepest penetration over the run.
//!
//! A world can stop being valid during a long batch (the Chetayev scheme loses rank as
//! v1 → 0; masses that meet make the blades undefined). When a step fails, the clock stops,
//! the world is rebuilt from the scenario, and timing goes on; the report counts the rebuilds.
//! A method whose fresh world fails on its very first step cannot be measured on that
//! scenario: its row says why and has no numbers. Nothing here panics on a failed step.
//!
//! ```
//! use nhfork::bench::{BenchConfig, run_bench};
//! use nhfork::scenario::Scenario;
//!
//! let config = BenchConfig { rounds: 3, steps: 20, warmup: 5, counts: vec![1, 4], ..BenchConfig::quick() };
//! let report = run_bench(&Scenario::embedded_default(), &config, &mut |_| {}).unwrap();
//! let bare = report.row("bare-f64").unwrap();
//! assert!(bare.single.unwrap().median > 0.0);
//! let motor = report.row("rapier-motor-f64").unwrap();
//! assert!(motor.ratio.unwrap().median.is_finite());
//! ```

pub mod csv;
pub mod markdown;
pub mod memory;
#[cfg(feature = "parallel")]
pub mod parallel;
pub mod record;
pub mod resident;
mod stats;
pub mod text;
mod world;
pub mod yard;

use std::time::{Duration, Instant};

pub use crate::engine::Precision;
pub use stats::Stats;
pub use world::{bare_name, engine_info, engine_method, floor_name, motor_floor_name};

use crate::engine::{self, Scheme};
use crate::methods::{MethodInfo, MethodName, all_methods};
use crate::scenario::{Scenario, SystemKind};
use world::BenchWorld;

/// What to measure and how long.
#[derive(Clone, Debug)]
pub struct BenchConfig {
    /// The rapier methods, in the registry's order (see [`engine_methods`]).
    pub methods: Vec<&'static MethodInfo>,
    /// Rounds of the one-fork measurement.
    pub rounds: usize,
    /// Timed steps per batch with one fork.
    pub steps: usize,
    /// Untimed steps before each batch with one fork.
    pub warmup: usize,
    /// The numbers of forks per world for the scaling table.
    pub counts: Vec<usize>,
    /// Rounds of each scaling measurement with more than one fork.
    pub scale_rounds: usize,
    /// The fewest timed steps in a batch, however many forks.
    pub min_steps: usize,
    /// How to measure each world's peak resident set in a child process; None measures none.
    pub resident: Option<resident::ResidentProbe>,
}

/// The default rounds of the one-fork measurement.
pub const DEFAULT_ROUNDS: usize = 15;
/// The default rounds of each measurement with more than one fork.
pub const DEFAULT_SCALE_ROUNDS: usize = 15;
/// The default timed steps per batch with one fork.
pub const DEFAULT_STEPS: usize = 20000;
/// The default fewest timed steps in a batch, however many forks.
pub const DEFAULT_MIN_STEPS: usize = 20;
/// The default numbers of forks per world for the scaling table.
pub const DEFAULT_COUNTS: &[usize] = &[1, 10, 100, 1000, 10000, 100_000];

impl Default for BenchConfig {
    /// Every rapier method; [`DEFAULT_ROUNDS`] rounds of [`DEFAULT_STEPS`] steps with one fork,
    /// [`DEFAULT_SCALE_ROUNDS`] rounds for each N of [`DEFAULT_COUNTS`] (max([`DEFAULT_MIN_STEPS`],
    /// steps / N) steps); no resident set.
    fn default() -> Self {
        Self {
            methods: all_methods()
                .iter()
                .filter(|m| m.engine.is_some())
                .collect(),
            rounds: DEFAULT_ROUNDS,
            steps: DEFAULT_STEPS,
            warmup: 300,
            counts: DEFAULT_COUNTS.to_vec(),
            scale_rounds: DEFAULT_SCALE_ROUNDS,
            min_steps: DEFAULT_MIN_STEPS,
            resident: None,
        }
    }
}

impl BenchConfig {
    /// A configuration that runs in well under a second, for tests: 3 rounds of 50 steps,
    /// 1 and 10 forks.
    pub fn quick() -> Self {
        Self {
            rounds: 3,
            steps: 50,
            warmup: 10,
            counts: vec![1, 10],
            scale_rounds: 3,
            min_steps: 5,
            ..Self::default()
        }
    }

    /// Timed steps per batch with `count` forks: `max(min_steps, steps / count)`.
    pub fn steps_for(&self, count: usize) -> usize {
        (self.steps / count.max(1)).max(self.min_steps).max(1)
    }

    /// Untimed warm-up steps with `count` forks: `max(2, warmup / count)`, or none if the
    /// configuration asks for none.
    pub fn warmup_for(&self, count: usize) -> usize {
        if self.warmup == 0 {
            0
        } else {
            (self.warmup / count.max(1)).max(2)
        }
    }

    /// Rounds with `count` forks: [`BenchConfig::rounds`] for one, else
    /// [`BenchConfig::scale_rounds`].
    pub fn rounds_for(&self, count: usize) -> usize {
        if count == 1 {
            self.rounds
        } else {
            self.scale_rounds
        }
    }
}

/// The rapier methods of these names, in the registry's order, without repeats; refuses an
/// unknown name or a reference solver with a message that lists the rapier methods.
pub fn engine_methods(names: &[String]) -> Result<Vec<&'static MethodInfo>, String> {
    let engine_names = || {
        all_methods()
            .iter()
            .filter(|m| m.engine.is_some())
            .map(|m| m.name)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut chosen: Vec<&'static MethodInfo> = Vec::new();
    for name in names {
        let name = name.trim();
        let m = MethodName::lookup(name).map_err(|e| format!("--methods: {e}"))?;
        if engine_info(m).is_none() {
            return Err(format!(
                "--methods: `{name}` is a reference solver, not a rapier method; the benchmark \
                 measures only rapier methods: {}",
                engine_names()
            ));
        }
        if !chosen.iter().any(|c| c.name == m.name) {
            chosen.push(m);
        }
    }
    if chosen.is_empty() {
        return Err(format!(
            "--methods: no method given; rapier methods: {}",
            engine_names()
        ));
    }
    chosen.sort_by_key(|c| all_methods().iter().position(|m| m.name == c.name));
    Ok(chosen)
}

/// The machine the numbers come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Machine {
    /// The CPU's "model name" from /proc/cpuinfo ("unknown" if unreadable).
    pub cpu: String,
    /// [`std::thread::available_parallelism`] (1 if unknown).
    pub threads: usize,
}

impl Machine {
    /// This machine.
    pub fn detect() -> Self {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|text| {
                text.lines()
                    .filter_map(|l| l.split_once(':'))
                    .find(|(k, _)| k.trim() == "model name")
                    .map(|(_, v)| v.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".to_string());
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self { cpu, threads }
    }
}

/// One method's (or bare world's) cost with `count` forks per world.
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    /// Forks in the world.
    pub count: usize,
    /// Timed steps per batch.
    pub steps: usize,
    /// Nanoseconds per fork-step over the rounds (`None` if it could not be measured).
    pub ns_per_fork_step: Option<Stats>,
    /// Per-round ratio to the bare world of the same precision (`None` for a bare row).
    pub ratio: Option<Stats>,
    /// A plugin method's work over the floor, per round: (method − floor) / bare, the
    /// floor and the bare world of the same precision (`None` for the bare, floor and motor
    /// rows, which write no velocity through the plugin).
    pub work_over_floor: Option<Stats>,
    /// The world's live heap bytes per fork after its warm-up, over the rounds (`None` when
    /// the program's allocator is not [`memory::CountingAllocator`]).
    pub bytes_per_fork: Option<Stats>,
    /// The world's peak resident set per fork over its base's ([`resident::per_fork`]),
    /// measured once in a child process; None without [`BenchConfig::resident`].
    pub resident_per_fork: Option<f64>,
}

/// One row of the report: a rapier method, or a bare world.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The method's name, or `bare-f64` / `bare-f32`.
    pub name: String,
    /// The world's precision.
    pub flavour: Precision,
    /// The method's scheme; `None` for a bare or a floor world, `Motor` for the motor floor.
    pub scheme: Option<Scheme>,
    /// A floor: bare bodies whose velocities are written back once per step (`floor-*`), or
    /// with `Motor`, the motors with their frames never re-aligned (`motor-floor-*`).
    pub floor: bool,
    /// Nanoseconds per step with one fork over [`BenchConfig::rounds`] rounds.
    pub single: Option<Stats>,
    /// With one fork, the per-round ratio to the bare world of the same precision (`None`
    /// for a bare row).
    pub ratio: Option<Stats>,
    /// One entry per [`BenchConfig::counts`], in that order.
    pub scaling: Vec<Scaling>,
    /// Worlds rebuilt after a failed step, over all measurements.
    pub rebuilds: usize,
    /// The first step error that caused a rebuild.
    pub first_error: Option<String>,
    /// With the `parallel` feature, per world size of at least 10000: the one-thread time over
    /// the all-threads time, over rounds (empty without the feature).
    pub speedup: Vec<(usize, Option<Stats>)>,
    /// Why the row has no numbers (for some N or all), if it has not.
    pub failure: Option<String>,
}

/// A ratio of two methods' costs per round, such as geometric / motor.
#[derive(Clone, Debug, PartialEq)]
pub struct PairRatio {
    /// The numerator's method name.
    pub numerator: String,
    /// The denominator's method name.
    pub denominator: String,
    /// With one fork, over the rounds.
    pub single: Option<Stats>,
    /// One entry (count, ratio) per [`BenchConfig::counts`].
    pub scaling: Vec<(usize, Option<Stats>)>,
}

/// Everything one benchmark run measured.
#[derive(Clone, Debug)]
pub struct BenchReport {
    /// Where it ran.
    pub machine: Machine,
    /// The scenario's name and origin.
    pub scenario: String,
    /// Its system: what one world holds N of.
    pub system: SystemKind,
    /// The step, the scenario's `dt`.
    pub dt: f64,
    /// What was asked.
    pub config: BenchConfig,
    /// For each precision (f64 first), its bare world and then its methods in the registry's
    /// order.
    pub rows: Vec<Row>,
    /// `rapier-geometric-<f> / rapier-motor-<f>` for each precision that has both: the issue's
    /// goal is at most 1.3 per step.
    pub geometric_vs_motor: Vec<PairRatio>,
    /// The steps a world lives before it is rebuilt: the scenario's duration over `dt`.
    pub world_life: usize,
    /// Wall time of the whole run, construction included.
    pub wall: Duration,
}

impl BenchReport {
    /// The row of that name.
    pub fn row(&self, name: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.name == name)
    }
}

/// How the timed worlds use the machine's threads: one, unless the `parallel` feature spreads
/// rapier's islands and the joints' groups over rayon's pool.
pub fn threading() -> &'static str {
    if cfg!(feature = "parallel") {
        "rapier and the joints on all of them (feature `parallel`)"
    } else {
        "rapier runs single-threaded"
    }
}

/// The smallest world from which per-fork cost is held to be flat.
pub const FLAT_FROM: usize = 100;

/// The goal for a plugin scheme's work over the floor, in bare steps, at every N from
/// [`FLAT_FROM`] up: a third of what it was (issue 21). None for the motors.
pub fn work_over_floor_goal(scheme: Scheme) -> Option<f64> {
    match scheme {
        Scheme::Projection => Some(0.25),
        Scheme::Geometric => Some(0.7),
        Scheme::Chetayev => Some(0.4),
        Scheme::Motor => None,
    }
}

/// How far per-fork cost may spread over world sizes and still be flat: the largest over the
/// smallest median.
pub const FLAT_WITHIN: f64 = 1.5;

/// A row's spread over world sizes: its largest and smallest median, each with its N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// (N, median) where the median is smallest.
    pub low: (usize, f64),
    /// (N, median) where it is largest.
    pub high: (usize, f64),
}

impl Spread {
    /// Largest over smallest.
    pub fn factor(&self) -> f64 {
        self.high.1 / self.low.1
    }

    /// Within [`FLAT_WITHIN`].
    pub fn is_flat(&self) -> bool {
        self.factor() <= FLAT_WITHIN
    }
}

impl Row {
    /// The spread of the row's cost over the world sizes of at least `from` forks: of its ratio
    /// to the bare world, or for a bare row of its ns per fork-step (rapier's own). None with
    /// fewer than two sizes measured.
    pub fn spread_from(&self, from: usize) -> Option<Spread> {
        let bare = self.scheme.is_none() && !self.floor;
        let points: Vec<(usize, f64)> = self
            .scaling
            .iter()
            .filter(|s| s.count >= from)
            .filter_map(|s| {
                let value = if bare { s.ns_per_fork_step } else { s.ratio };
                Some((s.count, value?.median))
            })
            .collect();
        if points.len() < 2 {
            return None;
        }
        let by = |a: &&(usize, f64), b: &&(usize, f64)| a.1.total_cmp(&b.1);
        Some(Spread {
            low: *points.iter().min_by(by)?,
            high: *points.iter().max_by(by)?,
        })
    }
}

/// What one row measures.
#[derive(Clone, Copy, Debug)]
struct Subject {
    flavour: Precision,
    scheme: Option<Scheme>,
    method: Option<&'static MethodInfo>,
    floor: bool,
}

impl Subject {
    fn name(&self) -> String {
        match (self.method, self.floor) {
            (Some(m), _) => m.name.to_string(),
            (None, true) if self.scheme == Some(Scheme::Motor) => motor_floor_name(self.flavour),
            (None, true) => floor_name(self.flavour),
            (None, false) => bare_name(self.flavour),
        }
    }

    /// The bare world of a precision, which every other row is divided by.
    fn is_bare(&self) -> bool {
        self.method.is_none() && !self.floor
    }
}

/// One timed batch.
struct Batch {
    ns_per_fork_step: f64,
    /// The world's live heap bytes per fork after its warm-up, if the heap is counted.
    bytes_per_fork: Option<f64>,
    rebuilds: usize,
    first_error: Option<String>,
}

/// A world being timed: rebuilt when a step fails or when it reaches the scenario's duration.
struct Timed<'a, W> {
    scenario: &'a Scenario,
    scheme: Option<Scheme>,
    floor: bool,
    count: usize,
    world: W,
    /// Steps since the world was built.
    age: usize,
    rebuilds: usize,
    first_error: Option<String>,
}

impl<'a, W: BenchWorld> Timed<'a, W> {
    fn new(scenario: &'a Scenario, scheme: Option<Scheme>, floor: bool, count: usize) -> Self {
        Self {
            scenario,
            scheme,
            floor,
            count,
            world: Self::world(scenario, scheme, floor, count),
            age: 0,
            rebuilds: 0,
            first_error: None,
        }
    }

    /// A world at the scenario's initial state; a floor with a scheme holds its motors.
    fn world(scenario: &Scenario, scheme: Option<Scheme>, floor: bool, count: usize) -> W {
        let mut world = W::build(scenario, scheme, scenario.dt, count);
        if floor && scheme.is_some() {
            world.hold_motor_frames();
        }
        world
    }

    /// A new world at the scenario's initial state.
    fn renew(&mut self) {
        self.world = Self::world(self.scenario, self.scheme, self.floor, self.count);
        self.age = 0;
    }

    /// After a failed step: an error if the world had not made one good step, else a rebuild.
    fn failed(&mut self, e: String) -> Result<(), String> {
        if self.age == 0 {
            return Err(format!("a fresh world fails on its first step: {e}"));
        }
        self.rebuilds += 1;
        self.first_error.get_or_insert(e);
        self.renew();
        Ok(())
    }

    /// Up to `n` untimed steps, best effort: a world that fails while warming up is rebuilt
    /// and left cold.
    fn warm_up(&mut self, n: usize) -> Result<(), String> {
        for _ in 0..n {
            if let Err(e) = self.step() {
                return self.failed(e);
            }
            self.age += 1;
        }
        Ok(())
    }

    /// One step of the world (the floor's with its velocities written back first).
    #[inline]
    fn step(&mut self) -> Result<(), String> {
        if self.floor && self.scheme.is_none() {
            self.world.rewrite_velocities();
        }
        self.world.step()
    }

    /// Up to `n` steps on the clock; the time taken, the steps made (a failed step counts: its
    /// time is on the clock) and the error, if one stopped it.
    fn run(&mut self, n: usize) -> (Duration, usize, Option<String>) {
        let mut made = 0;
        let mut error = None;
        let start = Instant::now();
        while made < n {
            made += 1;
            if let Err(e) = self.step() {
                error = Some(e);
                break;
            }
        }
        let elapsed = start.elapsed();
        (elapsed, made, error)
    }
}

/// The steps a world lives: the scenario's duration, so every timed step is a step of the
/// scenario as it is written (at least 1).
fn life(scenario: &Scenario) -> usize {
    ((scenario.duration / scenario.dt).round() as usize).max(1)
}

/// Builds a world of `count` forks, warms it up, and times `steps` steps of it. A failed step
/// stops the clock, rebuilds the world and goes on; so does a world reaching the scenario's
/// duration, warmed up again. An error only if a fresh world fails on its first step.
fn time_batch<W: BenchWorld>(
    scenario: &Scenario,
    (scheme, floor): (Option<Scheme>, bool),
    count: usize,
    warmup: usize,
    steps: usize,
) -> Result<Batch, String> {
    let life = life(scenario);
    let warmup = warmup.min(life / 2);
    let before = memory::live_bytes();
    let mut t = Timed::<W>::new(scenario, scheme, floor, count);
    t.warm_up(warmup)?;
    let bytes_per_fork = before
        .zip(memory::live_bytes())
        .map(|(a, b)| b.saturating_sub(a) as f64 / count as f64);
    let mut elapsed = Duration::ZERO;
    let mut done = 0;
    while done < steps {
        if t.age >= life {
            t.renew();
            t.warm_up(warmup)?;
            continue;
        }
        let (time, made, error) = t.run((steps - done).min(life - t.age));
        elapsed += time;
        done += made;
        match error {
            Some(e) => {
                // The good steps before the failed one.
                t.age += made - 1;
                t.failed(e)?;
            }
            None => t.age += made,
        }
    }
    let Timed {
        rebuilds,
        first_error,
        ..
    } = t;
    Ok(Batch {
        ns_per_fork_step: elapsed.as_nanos() as f64 / (steps * count) as f64,
        bytes_per_fork,
        rebuilds,
        first_error,
    })
}

fn measure(
    scenario: &Scenario,
    s: &Subject,
    count: usize,
    warmup: usize,
    steps: usize,
) -> Result<Batch, String> {
    use engine::{f32, f64};
    let (scheme, n) = ((s.scheme, s.floor), count);
    match (scenario.kind(), s.flavour) {
        (SystemKind::Fork, Precision::F64) => {
            time_batch::<f64::fork::RapierForks>(scenario, scheme, n, warmup, steps)
        }
        (SystemKind::Fork, Precision::F32) => {
            time_batch::<f32::fork::RapierForks>(scenario, scheme, n, warmup, steps)
        }
        (SystemKind::Sleigh, Precision::F64) => {
            time_batch::<f64::sleigh::RapierSleigh>(scenario, scheme, n, warmup, steps)
        }
        (SystemKind::Sleigh, Precision::F32) => {
            time_batch::<f32::sleigh::RapierSleigh>(scenario, scheme, n, warmup, steps)
        }
        (SystemKind::Bodies, Precision::F64) => {
            time_batch::<f64::bodies::RapierBodies>(scenario, scheme, n, warmup, steps)
        }
        (SystemKind::Bodies, Precision::F32) => {
            time_batch::<f32::bodies::RapierBodies>(scenario, scheme, n, warmup, steps)
        }
    }
}

/// The subject a row name names: a bare or floor world, or a rapier method.
fn subject_named(name: &str) -> Option<Subject> {
    for flavour in [Precision::F64, Precision::F32] {
        if name == motor_floor_name(flavour) {
            return Some(Subject {
                flavour,
                scheme: Some(Scheme::Motor),
                method: None,
                floor: true,
            });
        }
        for floor in [false, true] {
            let named = if floor {
                floor_name(flavour)
            } else {
                bare_name(flavour)
            };
            if name == named {
                return Some(Subject {
                    flavour,
                    scheme: None,
                    method: None,
                    floor,
                });
            }
        }
    }
    let m = MethodName::find(name)?;
    let (flavour, scheme) = engine_info(m)?;
    Some(Subject {
        flavour,
        scheme: Some(scheme),
        method: Some(m),
        floor: false,
    })
}

/// The child's side of [`resident::ResidentProbe`]: builds `spec`'s world on `scenario`,
/// warms it up and steps it as a timed batch, then returns this process's peak resident
/// bytes.
pub fn probe_world(scenario: &Scenario, spec: resident::ProbeSpec) -> Result<u64, String> {
    if let Some(name) = spec.subject {
        let s = subject_named(name).ok_or_else(|| format!("--probe-memory: no row `{name}`"))?;
        if spec.count == 0 {
            return Err("--probe-memory: a world holds at least 1 fork".to_string());
        }
        measure(scenario, &s, spec.count, spec.warmup, spec.steps)?;
    }
    resident::peak_resident_bytes().ok_or_else(|| "no /proc/self/status here".to_string())
}

/// The order in which round `round` measures `count` subjects: from subject `round % count`
/// on, round the list, so that from round to round each subject takes every place in turn.
pub(crate) fn rotated(count: usize, round: usize) -> impl Iterator<Item = usize> {
    (0..count).map(move |k| (k + round) % count)
}

/// Per-round values of one subject with one count (`None`: not measured in that round).
pub type Rounds = Vec<Option<f64>>;

/// Per round, a / b where both were measured.
pub fn ratios(a: &Rounds, b: &Rounds) -> Vec<f64> {
    a.iter()
        .zip(b)
        .filter_map(|(x, y)| Some((*x)? / (*y)?))
        .collect()
}

/// The statistics of the rounds that were measured.
pub fn stats(values: &Rounds) -> Option<Stats> {
    Stats::of(&values.iter().flatten().copied().collect::<Vec<_>>())
}

/// Per round, (method − floor) / bare where all three were measured, and its statistics:
/// what a plugin does above what rapier charges it, in bare steps.
pub fn work_over_floor_of(method: &Rounds, floor: &Rounds, bare: &Rounds) -> Option<Stats> {
    let per_round = (method.iter().zip(floor).zip(bare))
        .filter_map(|((m, f), b)| Some(((*m)? - (*f)?) / (*b)?));
    Stats::of(&per_round.collect::<Vec<_>>())
}

/// The report's ratio of a to b: the statistics of the per-round ratios (not the ratio of
/// the medians).
pub fn ratio_stats(a: &Rounds, b: &Rounds) -> Option<Stats> {
    Stats::of(&ratios(a, b))
}

/// Runs the benchmark on `scenario`'s fork (its `dt` and `[rapier]` settings). `progress` is
/// told what is being measured, for a progress line. An error only for an unusable
/// configuration (no method, no rounds, a count of 0).
pub fn run_bench(
    scenario: &Scenario,
    config: &BenchConfig,
    progress: &mut dyn FnMut(&str),
) -> Result<BenchReport, String> {
    let started = Instant::now();
    check_config(scenario, config)?;
    let subjects = subjects(config);
    let m = measure_all(scenario, config, subjects, progress);
    let resident: Vec<Vec<Option<f64>>> = m
        .sizes
        .iter()
        .map(|&n| match &config.resident {
            Some(probe) => resident::per_subject(probe, &m.subjects, config, n, progress),
            None => vec![None; m.subjects.len()],
        })
        .collect();
    #[cfg(feature = "parallel")]
    let speedups = parallel::speedups(scenario, &m.subjects, config, progress);
    #[cfg(not(feature = "parallel"))]
    let speedups: Vec<Vec<(usize, Option<Stats>)>> = vec![Vec::new(); m.subjects.len()];
    Ok(BenchReport {
        machine: Machine::detect(),
        scenario: format!("{} ({})", scenario.name, scenario.origin),
        system: scenario.kind(),
        dt: scenario.dt,
        config: config.clone(),
        rows: m.rows(config, &resident, speedups),
        geometric_vs_motor: m.geometric_vs_motor(config),
        world_life: life(scenario),
        wall: started.elapsed(),
    })
}

/// Refuses a configuration the bench cannot measure on `scenario`.
fn check_config(scenario: &Scenario, config: &BenchConfig) -> Result<(), String> {
    if config.methods.is_empty() {
        return Err("no method to measure".to_string());
    }
    if config.rounds == 0 || config.scale_rounds == 0 || config.steps == 0 {
        return Err("rounds and steps must be at least 1".to_string());
    }
    if let Some(m) = config.methods.iter().find(|m| engine_info(m).is_none()) {
        return Err(format!("`{}` is not a rapier method", m.name));
    }
    if let Some(m) = config
        .methods
        .iter()
        .find(|m| !m.applies_to(scenario.kind()))
    {
        return Err(format!(
            "`{}` does not run the {} (scenario {})",
            m.name,
            scenario.kind(),
            scenario.name
        ));
    }
    // Whatever else keeps a method off the scene (walls, for now).
    if let Some(why) = config
        .methods
        .iter()
        .find_map(|m| m.check(&scenario.system).err())
    {
        return Err(format!("scenario {}: {why}", scenario.name));
    }
    if config.counts.contains(&0) {
        return Err("--counts: a world holds at least 1 fork".to_string());
    }
    Ok(())
}

/// The rows to measure: per precision with a method, its bare world and floor, the motor
/// floor if a motor method is measured, then the methods.
fn subjects(config: &BenchConfig) -> Vec<Subject> {
    let mut subjects = Vec::new();
    for flavour in [Precision::F64, Precision::F32] {
        let methods: Vec<_> = config
            .methods
            .iter()
            .filter_map(|m| {
                let (f, scheme) = engine_info(m)?;
                (f == flavour).then_some((m, scheme))
            })
            .collect();
        if methods.is_empty() {
            continue;
        }
        let world = |scheme, method, floor| Subject {
            flavour,
            scheme,
            method,
            floor,
        };
        subjects.push(world(None, None, false));
        subjects.push(world(None, None, true));
        if methods.iter().any(|(_, scheme)| *scheme == Scheme::Motor) {
            subjects.push(world(Some(Scheme::Motor), None, true));
        }
        for (m, scheme) in methods {
            subjects.push(world(Some(scheme), Some(m), false));
        }
    }
    subjects
}

/// The world sizes: one fork first (the first section), then the counts asked for.
fn sizes(config: &BenchConfig) -> Vec<usize> {
    let mut sizes = vec![1];
    for &n in &config.counts {
        if !sizes.contains(&n) {
            sizes.push(n);
        }
    }
    sizes
}

/// Every subject measured at every size, round by round.
struct Measured {
    subjects: Vec<Subject>,
    sizes: Vec<usize>,
    /// ns per fork-step, [size][subject][round].
    values: Vec<Vec<Rounds>>,
    /// Heap bytes per fork, likewise.
    bytes: Vec<Vec<Rounds>>,
    rebuilds: Vec<usize>,
    first_error: Vec<Option<String>>,
    failure: Vec<Option<String>>,
}

/// Measures every subject at every size; a subject whose fresh world fails is not measured
/// again.
fn measure_all(
    scenario: &Scenario,
    config: &BenchConfig,
    subjects: Vec<Subject>,
    progress: &mut dyn FnMut(&str),
) -> Measured {
    let n = subjects.len();
    let mut m = Measured {
        sizes: sizes(config),
        values: Vec::new(),
        bytes: Vec::new(),
        rebuilds: vec![0; n],
        first_error: vec![None; n],
        failure: vec![None; n],
        subjects,
    };
    for size in m.sizes.clone() {
        let (values, bytes) = m.rounds_at(scenario, config, size, progress);
        m.values.push(values);
        m.bytes.push(bytes);
    }
    m
}

impl Measured {
    /// Every round at `n` forks: each subject once per round, in an order rotating from round
    /// to round. Per subject, one entry per round (None if it could not be measured).
    fn rounds_at(
        &mut self,
        scenario: &Scenario,
        config: &BenchConfig,
        n: usize,
        progress: &mut dyn FnMut(&str),
    ) -> (Vec<Rounds>, Vec<Rounds>) {
        let rounds = config.rounds_for(n);
        let (steps, warmup) = (config.steps_for(n), config.warmup_for(n));
        let count = self.subjects.len();
        let mut values: Vec<Rounds> = vec![Vec::with_capacity(rounds); count];
        let mut bytes: Vec<Rounds> = vec![Vec::with_capacity(rounds); count];
        for round in 0..rounds {
            for i in rotated(count, round) {
                if self.failure[i].is_some() {
                    values[i].push(None);
                    bytes[i].push(None);
                    continue;
                }
                let s = &self.subjects[i];
                progress(&format!(
                    "N = {n}, round {}/{rounds}: {}",
                    round + 1,
                    s.name()
                ));
                let (value, held) = self.record(i, n, measure(scenario, s, n, warmup, steps));
                values[i].push(value);
                bytes[i].push(held);
            }
        }
        (values, bytes)
    }

    /// Keeps subject `i`'s rebuilds and first error, or its failure; its ns per fork-step
    /// and heap bytes per fork.
    fn record(
        &mut self,
        i: usize,
        n: usize,
        batch: Result<Batch, String>,
    ) -> (Option<f64>, Option<f64>) {
        match batch {
            Ok(b) => {
                self.rebuilds[i] += b.rebuilds;
                if self.first_error[i].is_none() {
                    self.first_error[i] = b.first_error.map(|e| format!("{e} (N = {n})"));
                }
                (Some(b.ns_per_fork_step), b.bytes_per_fork)
            }
            Err(e) => {
                self.failure[i] = Some(format!("{e} (N = {n})"));
                (None, None)
            }
        }
    }

    /// The index of world size `n`.
    fn at(&self, n: usize) -> usize {
        self.sizes
            .iter()
            .position(|&m| m == n)
            .expect("every size is measured")
    }

    /// Subject `i`'s ratio to the bare world of its precision at size index `size`.
    fn ratio_to_bare(&self, size: usize, i: usize) -> Option<Stats> {
        let s = &self.subjects[i];
        if s.is_bare() {
            return None;
        }
        let bare = self
            .subjects
            .iter()
            .position(|b| b.flavour == s.flavour && b.is_bare())
            .expect("each flavour has its bare world");
        let v = &self.values[size];
        ratio_stats(&v[i], &v[bare])
    }

    /// Subject `i`'s work over the floor of its precision at size index `size`, in bare
    /// steps of the same round; `None` unless it is a plugin method.
    fn work_over_floor(&self, size: usize, i: usize) -> Option<Stats> {
        let s = &self.subjects[i];
        if s.method.is_none() || matches!(s.scheme, None | Some(Scheme::Motor)) {
            return None;
        }
        let find = |floor: bool| {
            (self.subjects.iter()).position(|b| {
                b.flavour == s.flavour
                    && b.method.is_none()
                    && b.floor == floor
                    && b.scheme.is_none()
            })
        };
        let (bare, floor) = (find(false)?, find(true)?);
        let v = &self.values[size];
        work_over_floor_of(&v[i], &v[floor], &v[bare])
    }

    /// The report's rows, one per subject.
    fn rows(
        &self,
        config: &BenchConfig,
        resident: &[Vec<Option<f64>>],
        mut speedups: Vec<Vec<(usize, Option<Stats>)>>,
    ) -> Vec<Row> {
        let scaling = |i: usize| {
            let at = |n: usize| self.at(n);
            config
                .counts
                .iter()
                .map(|&n| Scaling {
                    count: n,
                    steps: config.steps_for(n),
                    ns_per_fork_step: stats(&self.values[at(n)][i]),
                    ratio: self.ratio_to_bare(at(n), i),
                    work_over_floor: self.work_over_floor(at(n), i),
                    bytes_per_fork: stats(&self.bytes[at(n)][i]),
                    resident_per_fork: resident[at(n)][i],
                })
                .collect()
        };
        let row = |(i, s): (usize, &Subject)| Row {
            name: s.name(),
            flavour: s.flavour,
            scheme: s.scheme,
            floor: s.floor,
            single: stats(&self.values[0][i]),
            ratio: self.ratio_to_bare(0, i),
            scaling: scaling(i),
            rebuilds: self.rebuilds[i],
            first_error: self.first_error[i].clone(),
            speedup: std::mem::take(&mut speedups[i]),
            failure: self.failure[i].clone(),
        };
        self.subjects.iter().enumerate().map(row).collect()
    }

    /// `rapier-geometric-<f> / rapier-motor-<f>` for each precision with both measured.
    fn geometric_vs_motor(&self, config: &BenchConfig) -> Vec<PairRatio> {
        let find = |name: &str| self.subjects.iter().position(|s| s.name() == name);
        let pair_of = |f: Precision| {
            let name = |scheme| {
                all_methods()
                    .iter()
                    .find(|m| {
                        m.engine
                            .is_some_and(|e| e.scheme == scheme && e.precision == f)
                    })
                    .map(|m| m.name.to_string())
            };
            let (num, den) = (name(Scheme::Geometric)?, name(Scheme::Motor)?);
            let (a, b) = (find(&num)?, find(&den)?);
            let pair = |size: usize| ratio_stats(&self.values[size][a], &self.values[size][b]);
            Some(PairRatio {
                single: pair(0),
                scaling: config
                    .counts
                    .iter()
                    .map(|&n| (n, pair(self.at(n))))
                    .collect(),
                numerator: num,
                denominator: den,
            })
        };
        [Precision::F64, Precision::F32]
            .into_iter()
            .filter_map(pair_of)
            .collect()
    }
}
