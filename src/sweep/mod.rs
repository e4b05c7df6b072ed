//! Work against precision (`nhfork sweep`): every fixed-step method at every dt of a list, and
//! the adaptive `chaplygin` at every tolerance of a list, each measured against the scene's
//! reference and timed.
//!
//! # What a point measures
//!
//! - **Error**: the max over the samples of the position error (L∞ over the samples; the
//!   fork's max(|r1 − r1_ref|, |r2 − r2_ref|), the sleigh's the same over its centre of mass
//!   and blade point, [`crate::run::SampleMetrics::position_error`]), against the scene's
//!   reference ([`Scenario::reference`]: the closed form without forces, `chaplygin` at
//!   rtol = atol = 1e-12 with forces). The adaptive sweep reaches
//!   1e-12 itself, so where the scene's reference is `chaplygin` the adaptive points are
//!   measured against DOP853 at [`TIGHT_REFERENCE_TOLERANCE`] instead (each point names its
//!   reference). Also the error at the final time, the max constraint violation and the max
//!   relative energy drift ([`crate::run::Metrics`]).
//! - **Samples**: every run samples at one interval, the largest dt, which every dt of the list
//!   must divide (1/30 s for the default list), so that every point is measured at the same
//!   times.
//! - **Cost**: the wall time of a whole run (building the method and advancing it through every
//!   sample), the minimum over repeated runs after one untimed warm-up, repeated until the
//!   timed runs add up to [`SweepConfig::min_time`]; and steps per second at that minimum.
//! - **Failure**: a run that stops earlier than the reference, by more than one sample interval
//!   (the rule of the run verdicts), is a failure point with its reason and no numbers, and
//!   is not timed. So is a run whose metrics are not all finite.
//!
//! Each fixed-step method gets a fitted order ([`order`]).
//!
//! ```
//! use std::time::Duration;
//! use nhfork::methods::MethodName;
//! use nhfork::scenario::Scenario;
//! use nhfork::sweep::{SweepConfig, SweepPlan, run_sweep};
//!
//! let config = SweepConfig {
//!     dts: vec![0.1, 0.05, 0.025],
//!     tolerances: vec![1e-6],
//!     methods: Some(vec![MethodName::find("chaplygin-rk4").unwrap()]),
//!     min_time: Duration::ZERO,
//! };
//! let plan = SweepPlan::new(&Scenario::embedded_default(), &config).unwrap();
//! let report = run_sweep(&plan, &|_, _, _| {});
//! assert_eq!(report.points.len(), 3);
//! let p = report.orders[0].order.unwrap();
//! assert!((p - 4.0).abs() < 0.5, "{p}");
//! ```

pub mod csv;
mod measure;
pub mod order;
mod plan;
pub mod rrd;
pub mod table;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use rayon::prelude::*;

pub use order::OrderFit;
pub use plan::{
    ADAPTIVE, Precision, SweepConfig, SweepPlan, TIGHT_REFERENCE_TOLERANCE, adaptive_at,
    default_dts, default_tolerances, methods_by_name, sample_interval,
};

use crate::method::SystemState;

use crate::methods::{self, MethodInfo};
use crate::reference::REFERENCE_TOLERANCE;
use crate::run::{MethodRun, run_method};
use crate::scenario::{Scenario, SystemScene};

/// The numbers of a point that ran as far as its reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Max over the samples of the position error (L∞ over the samples).
    pub max_position_error: f64,
    /// The position error at the last sample the run and the reference share.
    pub final_position_error: f64,
    /// Max of the constraint violation (the fork's max(|v1·e_r|, |v2·e_φ|), the sleigh's
    /// |n·v_P|).
    pub max_constraint_violation: f64,
    /// Max of |E − E0| / |E0|.
    pub max_energy_drift: f64,
    /// The fastest timed run.
    pub wall: Duration,
    /// How many runs were timed.
    pub repeats: usize,
    /// Steps per second in the fastest run.
    pub steps_per_second: f64,
}

/// Why a point failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// A short tag: a stop's (`diverged`, `rank`, `integrator`, `meet`), or `non-finite`,
    /// `no-reference`.
    pub tag: String,
    /// When the run stopped, for a stop.
    pub t: Option<f64>,
    /// The whole reason.
    pub reason: String,
}

impl Failure {
    /// A few words for charts: what happened and when.
    pub fn label(&self) -> String {
        let what = match self.tag.as_str() {
            "rank" => "lost rank",
            "meet" => "masses met",
            "diverged" => "diverged",
            "integrator" => "integrator gave up",
            "non-finite" => "non-finite metric",
            "no-reference" => "nothing to compare",
            other => other,
        };
        match self.t {
            Some(t) => format!("{what} at t = {t:.3}"),
            None => what.to_string(),
        }
    }
}

/// What became of a point.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// It ran as far as the reference.
    Measured(Measured),
    /// It did not.
    Failed(Failure),
}

/// One method at one step or tolerance.
#[derive(Clone, Debug)]
pub struct SweepPoint {
    /// The method as run.
    pub method: &'static MethodInfo,
    /// Its step or tolerance.
    pub precision: Precision,
    /// What its error is measured against, e.g. `closed-form`.
    pub reference: String,
    /// The reference's rtol = atol where it is the adaptive method (it is accurate to about
    /// that, relative to the scene's size); None for the closed form.
    pub reference_tolerance: Option<f64>,
    /// Steps taken (up to the stop, for a failure).
    pub steps: u64,
    /// Its numbers, or why there are none.
    pub outcome: Outcome,
}

impl SweepPoint {
    /// The numbers, unless the point failed.
    pub fn measured(&self) -> Option<&Measured> {
        match &self.outcome {
            Outcome::Measured(m) => Some(m),
            Outcome::Failed(_) => None,
        }
    }

    /// The failure, if it failed.
    pub fn failure(&self) -> Option<&Failure> {
        match &self.outcome {
            Outcome::Failed(f) => Some(f),
            Outcome::Measured(_) => None,
        }
    }
}

/// Every point of a sweep, and each fixed-step method's fitted order.
#[derive(Clone, Debug)]
pub struct SweepReport {
    /// The scenario's name.
    pub scenario: String,
    /// The sampling interval of every run.
    pub sample_every: f64,
    /// The length scale L of the order fit: the largest distance from the origin of a point
    /// whose error is measured (the fork's masses, the sleigh's centre of mass and blade
    /// point) in the reference, at least 1.
    pub length_scale: f64,
    /// The methods in the sweep's order.
    pub methods: Vec<&'static MethodInfo>,
    /// Every point, method by method.
    pub points: Vec<SweepPoint>,
    /// The fitted order of each fixed-step method, in the order of `methods`.
    pub orders: Vec<OrderFit>,
}

impl SweepReport {
    /// The points of one method, in the sweep's order.
    pub fn points_of<'a>(&'a self, method: &'a str) -> impl Iterator<Item = &'a SweepPoint> + 'a {
        self.points.iter().filter(move |p| p.method.name == method)
    }

    /// The fitted order of a method (None for the adaptive one or without enough points).
    pub fn order_of(&self, method: &str) -> Option<f64> {
        self.orders
            .iter()
            .find(|o| o.method == method)
            .and_then(|o| o.order)
    }

    /// The references the points are measured against, each once, in order.
    pub fn references(&self) -> Vec<&str> {
        let mut refs: Vec<&str> = Vec::new();
        for p in &self.points {
            if !refs.contains(&p.reference.as_str()) {
                refs.push(&p.reference);
            }
        }
        refs
    }
}

/// How a reference is named on charts and in files.
fn reference_label(method: &MethodInfo, tolerance: Option<f64>) -> String {
    match tolerance {
        Some(t) => format!("{} (DOP853, rtol = atol = {t:e})", method.name),
        None => method.name.to_string(),
    }
}

/// A reference run, its name, and its tolerance if adaptive.
struct Reference {
    run: MethodRun,
    label: String,
    tolerance: Option<f64>,
}

/// Runs the scene's reference (and, where that is the adaptive method, the tight one for the
/// adaptive sweep). A fixed-step reference runs at the smallest dt.
fn references(plan: &SweepPlan, smallest_dt: f64) -> (Reference, Option<Reference>) {
    let s = &plan.scenario;
    let timed = s
        .with_timing(smallest_dt, plan.sample_every)
        .unwrap_or_else(|_| s.clone());
    let reference = methods::reference_of(s);
    let adaptive_reference = reference.name == ADAPTIVE;
    let tolerance = adaptive_reference.then_some(REFERENCE_TOLERANCE);
    let sweeps_adaptive = plan
        .points
        .iter()
        .any(|(_, p)| matches!(p, Precision::Tolerance(_)));
    rayon::join(
        || Reference {
            run: run_method(&timed, reference),
            label: reference_label(reference, tolerance),
            tolerance,
        },
        || {
            (adaptive_reference && sweeps_adaptive).then(|| {
                let m =
                    adaptive_at(TIGHT_REFERENCE_TOLERANCE).expect("the tight tolerance is known");
                Reference {
                    run: run_method(&timed, m),
                    label: reference_label(m, Some(TIGHT_REFERENCE_TOLERANCE)),
                    tolerance: Some(TIGHT_REFERENCE_TOLERANCE),
                }
            })
        },
    )
}

/// One point to run: the method as run, at its timing, and what it is measured against.
struct Job<'a> {
    info: &'static MethodInfo,
    precision: Precision,
    scenario: Scenario,
    reference: &'a Reference,
    label: String,
}

impl<'a> Job<'a> {
    fn new(
        plan: &SweepPlan,
        method: &'static MethodInfo,
        precision: Precision,
        smallest: f64,
        scene: &'a Reference,
        tight: &'a Option<Reference>,
    ) -> Self {
        let (info, dt, reference) = match precision {
            Precision::Dt(dt) => (method, dt, scene),
            Precision::Tolerance(t) => (
                adaptive_at(t).expect("the plan checked the tolerance"),
                smallest,
                tight.as_ref().unwrap_or(scene),
            ),
        };
        let scenario = plan
            .scenario
            .with_timing(dt, plan.sample_every)
            .expect("the plan checked the timing");
        let label = format!(
            "{} {} = {:e}",
            method.name,
            precision.kind(),
            precision.value()
        );
        Job {
            info,
            precision,
            scenario,
            reference,
            label,
        }
    }
}

/// The largest distance from the origin of the points whose error is measured (the fork's
/// |r1|, |r2|; the sleigh's centre of mass and blade point) over a run's samples, at least 1.
fn length_scale(scenario: &Scenario, run: &MethodRun) -> f64 {
    run.samples
        .iter()
        .map(|s| match (&s.state, &scenario.system) {
            (SystemState::Fork(st), _) => st.r1.norm().max(st.r2.norm()),
            (SystemState::Sleigh(st), SystemScene::Sleigh(scene)) => st
                .position()
                .norm()
                .max(st.blade_point(&scene.params).norm()),
            (SystemState::Sleigh(st), _) => st.position().norm(),
            (SystemState::Bodies(st), SystemScene::Bodies(scene)) => {
                (crate::bodies::tracked_points(&scene.scene, st).iter())
                    .map(|(_, p)| p.norm())
                    .fold(0.0, f64::max)
            }
            (SystemState::Bodies(st), _) => st
                .bodies
                .iter()
                .map(|b| b.position.norm())
                .fold(0.0, f64::max),
        })
        .fold(1.0, f64::max)
}

/// Runs every point of `plan`: first every point's untimed, measured run, on all cores (rayon's
/// pool); then, one at a time with nothing else running, the timed runs. `progress(done,
/// total, label)` is called as runs end (total counts both passes).
pub fn run_sweep(plan: &SweepPlan, progress: &(dyn Fn(usize, usize, &str) + Sync)) -> SweepReport {
    let dts: Vec<f64> = plan
        .points
        .iter()
        .filter_map(|(_, p)| match p {
            Precision::Dt(d) => Some(*d),
            Precision::Tolerance(_) => None,
        })
        .collect();
    let smallest = dts.iter().copied().fold(plan.sample_every, f64::min);
    let (scene, tight) = references(plan, smallest);
    let jobs: Vec<Job> = plan
        .points
        .iter()
        .map(|&(method, precision)| Job::new(plan, method, precision, smallest, &scene, &tight))
        .collect();
    let total = 2 * jobs.len();
    let done = AtomicUsize::new(0);
    let tick = |job: &Job, pass: &str| {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress(k, total, &format!("{} ({pass})", job.label));
    };
    let found: Vec<measure::Accuracy> = jobs
        .par_iter()
        .map(|job| {
            let a = measure::accuracy(&job.scenario, job.info, &job.reference.run);
            tick(job, "measured");
            a
        })
        .collect();
    let mut points = Vec::with_capacity(jobs.len());
    for (job, accuracy) in jobs.iter().zip(found) {
        let (steps, outcome) = measure::time(&job.scenario, job.info, accuracy, plan.min_time);
        tick(job, "timed");
        points.push(SweepPoint {
            method: job.info,
            precision: job.precision,
            reference: job.reference.label.clone(),
            reference_tolerance: job.reference.tolerance,
            steps,
            outcome,
        });
    }
    let mut methods: Vec<&'static MethodInfo> = Vec::new();
    for (m, _) in &plan.points {
        if !methods.iter().any(|k| k.name == m.name) {
            methods.push(m);
        }
    }
    let length_scale = length_scale(&plan.scenario, &scene.run);
    let orders = methods
        .iter()
        .filter(|m| m.fixed_step)
        .map(|m| order::fit(m.name, &points, length_scale))
        .collect();
    SweepReport {
        scenario: plan.scenario.name.clone(),
        sample_every: plan.sample_every,
        length_scale,
        methods,
        points,
        orders,
    }
}
