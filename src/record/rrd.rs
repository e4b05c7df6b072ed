//! The Rerun recording: one recording per scenario run, all in one `.rrd` file, followed by a
//! default blueprint (the viewer's layout).
//!
//! Every recording has application id `nhfork` and recording id `nhfork-<scenario name>` (with
//! `-2`, `-3`… for a name that comes again), and holds, for each method `<m>` of a fork
//! scenario:
//!
//! - `world/<m>/masses`, `world/<m>/rod`, `world/<m>/velocity`: the fork at each sample;
//! - `world/<m>/reaction`: the reactions R1 from M1 and R2 from M2 at each sample where the
//!   method reports them, drawn at `REACTION_SCALE` (0.2 m per N), thicker and darker than
//!   the velocities;
//! - the point labels (M1, M2, R1, R2; the sleigh's C, P, R) on the first method only: the
//!   methods' bodies mostly coincide, and a dozen copies of a label pile up into a smudge;
//! - `world/<m>/trajectory/m1`, `.../m2`: one segment per sample, from the previous position.
//!   The blueprint shows these two entities over the time range from the beginning to the time
//!   cursor (a per-entity visible time range), so the segments add up to the path so far;
//!   the sleigh's paths and the bodies' alike, except a busy bodies run's (below);
//! - `metrics/<metric>/<m>`: one scalar series per metric, styled once with the method's colour;
//!
//! for each method of a sleigh scenario, the same under `world/<m>/` as `rrd/sleigh.rs` draws it
//! (`body`, `blade`, `centre`, `velocity`, `reaction`, `trajectory/centre`,
//! `trajectory/blade_point`) and the sleigh's metrics (its position error, `blade` for the
//! knife edge's residual, energy drift, reaction error); and `log`: the scenario at t = 0 and
//! every early stop. The blueprint has a chart for each metric of the systems in the file.
//!
//! Beside the methods, `world` holds a static transform that turns y over (scale (1, −1)), and
//! the 2D view looks at `world` from the root through it: Rerun's 2D views put y down, physics
//! puts it up, and so a floor whose normal is +y is drawn below the fork. Labels are drawn
//! upright in screen space, so the turn mirrors no text. `world/legend` names each method once,
//! in its colour, in a static column right of the motion, one row per method; `world/bounds`,
//! two points that draw nothing, holds the motion's region in the view's first fit.
//!
//! A bodies run that would draw more than 32 paths (methods × moving bodies) or runs longer
//! than 10 s draws its paths as `trajectory/recent_centres` instead, shown from 2 s before the
//! cursor (`RECENT_SECONDS`): the pileup's 56 whole paths over 20 s covered its box and hid
//! the disks (seen in its headless screenshot), while the train's 32 over 5 s and the fork's
//! and the sleigh's read well whole. One blueprint serves every recording of a file, so the
//! two trails are two entity names, each with its own range.
//!
//! The timelines are `time` (seconds, the time panel's default in the blueprint) and `step` (the
//! fixed-step index, t / dt rounded). The time panel follows the data, so the viewer opens a file
//! at its end, where the trajectories are whole (else it plays it from t = 0). The wall-clock
//! `log_time` timeline is off and chunks are cut by size, not by time, so two writes of the same
//! run hold the same chunks, rows and values. The files still differ in bytes: Rerun
//! gives every row and chunk a time-based id, the blueprint's views random ids, and the footer
//! lists its recordings in hash-map order.

use std::fmt::Display;
use std::fs::File;
use std::io::{BufWriter, IntoInnerError};
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use nalgebra::Vector2;
use rerun::blueprint::components::PlayState;
use rerun::blueprint::{
    Blueprint, BlueprintActivation, ContainerLike, Grid, Horizontal, Spatial2DView, TextLogView,
    TimePanel, TimeSeriesView, Vertical,
};
use rerun::components::Radius;
use rerun::datatypes::{TimeInt, TimeRange, TimeRangeBoundary, VisibleTimeRange};
use rerun::external::re_build_info::CrateVersion;
use rerun::external::re_log_encoding::{EncodeError, Encoder, EncodingOptions};
use rerun::external::re_sdk_types::blueprint::archetypes::{
    PlotLegend, ViewContents, VisibleTimeRanges,
};
use rerun::external::uuid::Uuid;
use rerun::log::{Chunk, ChunkBatcherConfig, LogMsg, RowId};
use rerun::sink::{CallbackSink, LogSink};
use rerun::{
    Arrows2D, Color, EntityPath, LineStrips2D, Points2D, RecordingStream, RecordingStreamBuilder,
    Scalars, SeriesLines, SeriesPoints, StoreId, TextLog, TextLogLevel, TimePoint, Timeline,
    Transform3D,
};

mod bodies;
mod sleigh;

use super::OutputFile;
use crate::fork::{ForkState, ImpactEvent};
use crate::method::{Sample, Stop, method_rgb};
use crate::run::{MethodRun, Metrics, SampleMetrics, ScenarioRun};
use crate::scenario::{Scenario, SystemKind, SystemScene};

/// The application id of every recording.
const APPLICATION_ID: &str = "nhfork";

/// The simulated-time timeline, in seconds: the one the viewer opens on.
const TIME: &str = "time";

/// The fixed-step index timeline.
const STEP: &str = "step";

/// The entity of the text log.
const LOG_ENTITY: &str = "log";

/// The entity every drawing is under; its transform turns physics' y up on the view's y down.
const WORLD: &str = "world";

/// The scale of [`WORLD`]'s transform: y turned over, x and z kept.
const Y_UP: [f32; 3] = [1.0, -1.0, 1.0];

/// The entity of the methods' names in the world view.
const LEGEND: &str = "world/legend";

/// The entity of the invisible corners that make the view hold the whole motion.
const BOUNDS: &str = "world/bounds";

/// A time series of the recording: its key in `metrics/<key>/<method>`, a title, its value at
/// a sample (None where there is none), and the systems that have it.
struct Metric {
    key: &'static str,
    title: &'static str,
    value: fn(&SampleMetrics) -> Option<f64>,
    systems: &'static [SystemKind],
}

const ALL: &[SystemKind] = &SystemKind::ALL;
const BOTH: &[SystemKind] = &[SystemKind::Fork, SystemKind::Sleigh];
const FORK: &[SystemKind] = &[SystemKind::Fork];
const SLEIGH: &[SystemKind] = &[SystemKind::Sleigh];
const BODIES: &[SystemKind] = &[SystemKind::Bodies];

/// The metrics recorded, in the order of their views.
const METRICS: [Metric; 12] = [
    Metric {
        key: "position_error",
        title: "position error vs reference",
        value: |m| m.position_error,
        systems: ALL,
    },
    Metric {
        key: "knife_edges",
        title: "knife edges: max |n·v_P|",
        value: |m| m.residuals.joint_gap().map(|_| m.constraint_violation()),
        systems: BODIES,
    },
    Metric {
        key: "slip_angle",
        title: "skidding blades: max slip angle (deg)",
        value: |m| m.residuals.slip_angle().map(f64::to_degrees),
        systems: BODIES,
    },
    Metric {
        key: "joint_gap",
        title: "revolutes: max anchor gap (m)",
        value: |m| m.residuals.joint_gap(),
        systems: BODIES,
    },
    Metric {
        key: "knife1",
        title: "knife edge 1: v1·e_r",
        value: |m| m.residuals.fork().map(|r| r.knife1),
        systems: FORK,
    },
    Metric {
        key: "knife2",
        title: "knife edge 2: v2·e_φ",
        value: |m| m.residuals.fork().map(|r| r.knife2),
        systems: FORK,
    },
    Metric {
        key: "blade",
        title: "sleigh's knife edge: n·v_P",
        value: |m| m.residuals.sleigh(),
        systems: SLEIGH,
    },
    Metric {
        key: "energy_drift",
        title: "relative energy drift",
        value: |m| Some(m.energy_drift),
        systems: ALL,
    },
    Metric {
        key: "xi_dot",
        title: "dξ/dt (first integral)",
        value: |m| m.integrals.map(|i| i.xi_dot),
        systems: FORK,
    },
    Metric {
        key: "xi_phi_dot",
        title: "ξ dφ/dt (first integral)",
        value: |m| m.integrals.map(|i| i.xi_phi_dot),
        systems: FORK,
    },
    Metric {
        key: "reaction_error",
        title: "reactions vs formula: max |R − R_f| (N)",
        value: |m| m.reaction_error,
        systems: BOTH,
    },
    Metric {
        key: "reaction_orthogonality",
        title: "reactions: |R1·R2| / max(|R1|, |R2|)²",
        value: |m| m.reaction_orthogonality,
        systems: FORK,
    },
];

/// The metrics a scenario's system has, in the order of their views: the slip angle only
/// where blades may skid.
fn metrics_of(scenario: &Scenario) -> impl Iterator<Item = &'static Metric> {
    let (kind, skids) = (scenario.kind(), may_skid(&scenario.system));
    METRICS
        .iter()
        .filter(move |m| m.systems.contains(&kind) && (m.key != "slip_angle" || skids))
}

/// Whether a system's blades may skid (a bodies scene with a `max_lateral_force`).
fn may_skid(system: &SystemScene) -> bool {
    matches!(system, SystemScene::Bodies(b) if b.scene.has_lateral_limits())
}

/// The two masses, as trajectory entity names.
const MASSES: [&str; 2] = ["m1", "m2"];

/// The trajectories a system's methods draw, under `world/<method>/trajectory/`.
fn trajectories_of(kind: SystemKind, trail: Trail) -> &'static [&'static str] {
    match (kind, trail) {
        (SystemKind::Fork, _) => &MASSES,
        (SystemKind::Sleigh, _) => &sleigh::TRAJECTORIES,
        (SystemKind::Bodies, Trail::Whole) => &bodies::TRAJECTORIES,
        (SystemKind::Bodies, Trail::Recent) => &bodies::RECENT_TRAJECTORIES,
    }
}

/// How much of a trajectory the world view shows at the time cursor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Trail {
    /// From the beginning: the path so far.
    Whole,
    /// The last [`RECENT_SECONDS`]: for a busy bodies run, whose whole paths tangle.
    Recent,
}

/// The trailing window of [`Trail::Recent`], in simulated seconds.
const RECENT_SECONDS: f64 = 2.0;

/// A bodies run draws its recent paths alone beyond this many (methods × moving bodies): the
/// train's 8 × 4 whole paths read well; the pileup's 7 × 8 cover its box.
const BUSY_PATHS: usize = 32;

/// ... or when it is longer than this (s): disks in a box cross it again and again.
const BUSY_DURATION: f64 = 10.0;

impl Trail {
    /// The trail of a scenario's runs: the bodies' recent paths where many or long, else whole
    /// (the fork's two masses and the sleigh's one body read well whole).
    fn of(scenario: &Scenario) -> Self {
        let SystemScene::Bodies(b) = &scenario.system else {
            return Trail::Whole;
        };
        let paths = scenario.methods.len() * b.scene.dynamic_bodies().len();
        if paths > BUSY_PATHS || scenario.duration > BUSY_DURATION {
            Trail::Recent
        } else {
            Trail::Whole
        }
    }
}

/// Sizes in UI points, so that they do not depend on the scene's extent.
const MASS_RADIUS: f32 = 5.0;
const ROD_RADIUS: f32 = 1.5;
const ARROW_RADIUS: f32 = 1.0;
const REACTION_RADIUS: f32 = 2.0;
const TRAJECTORY_RADIUS: f32 = 1.0;

/// The length a reaction's arrow is drawn with per newton of force: 0.2 m per N (the paper's
/// reactions are about 1 N, its fork about 1 m).
const REACTION_SCALE: f64 = 0.2;

/// How much darker than its method's colour a reaction's arrow is (each channel times this).
const REACTION_SHADE: f32 = 0.55;

/// Writes one recording per scenario run into one .rrd file (whole or absent).
pub fn write_rrd(out: OutputFile, runs: &[(ScenarioRun, Vec<Metrics>)]) -> Result<(), String> {
    let fail =
        |e: EncodeError| format!("{}: cannot write the recording: {e}", out.path().display());
    let mut encoder = open_rrd(out.partial_path()).map_err(fail)?;
    // The blueprint comes first, so the viewer has it before it lays out any data.
    append(&mut encoder, &blueprint_messages(runs)?).map_err(fail)?;
    for ((run, metrics), id) in runs.iter().zip(recording_ids(runs)) {
        append(&mut encoder, &record_scenario(&id, run, metrics)?).map_err(fail)?;
    }
    close_rrd(encoder).map_err(fail)?;
    out.commit()
}

/// An RRD stream written to a file.
pub(crate) type RrdEncoder = Encoder<BufWriter<File>>;

/// Starts the stream (its header) at `path`, compressed as Rerun's own file sink does.
pub(crate) fn open_rrd(path: &Path) -> Result<RrdEncoder, EncodeError> {
    let file = BufWriter::new(File::create(path)?);
    Encoder::new_eager(
        CrateVersion::LOCAL,
        EncodingOptions::PROTOBUF_COMPRESSED,
        file,
    )
}

pub(crate) fn append(encoder: &mut RrdEncoder, messages: &[LogMsg]) -> Result<(), EncodeError> {
    for msg in messages {
        encoder.append(msg)?;
    }
    Ok(())
}

/// Ends the stream with its end marker and footer (a manifest of every chunk of every store),
/// and makes sure it is all on disk.
pub(crate) fn close_rrd(mut encoder: RrdEncoder) -> Result<(), EncodeError> {
    encoder.finish()?;
    let file = encoder
        .into_inner()?
        .into_inner()
        .map_err(IntoInnerError::into_error)?;
    file.sync_all()?;
    Ok(())
}

/// The recording id of each run: `nhfork-<scenario name>`, then `-2`, `-3`… for a name that
/// comes again, so that two runs never share a recording.
fn recording_ids(runs: &[(ScenarioRun, Vec<Metrics>)]) -> Vec<String> {
    let mut ids: Vec<String> = Vec::new();
    for (run, _) in runs {
        let base = format!("{APPLICATION_ID}-{}", run.scenario.name);
        let mut id = base.clone();
        let mut n = 1;
        while ids.contains(&id) {
            n += 1;
            id = format!("{base}-{n}");
        }
        ids.push(id);
    }
    ids
}

/// The colour of a method, the same in every view and every file.
fn method_color(method: &str) -> Color {
    let (r, g, b) = method_rgb(method);
    Color::from_rgb(r, g, b)
}

/// The colour of a method's reaction arrows: the method's colour, darker.
fn reaction_color(method: &str) -> Color {
    let [r, g, b, _] = method_color(method).to_array();
    let shade = |c: u8| (f32::from(c) * REACTION_SHADE).round() as u8;
    Color::from_rgb(shade(r), shade(g), shade(b))
}

/// The entity of a trajectory (`what` is `m1` or `m2` of the fork, `centre` or `blade_point`
/// of the sleigh).
fn trajectory_path(method: &str, what: &str) -> String {
    format!("world/{method}/trajectory/{what}")
}

/// The entity of a metric's series for a method.
fn metric_path(metric: &str, method: &str) -> String {
    format!("metrics/{metric}/{method}")
}

pub(crate) fn rerun_error(e: impl Display) -> String {
    format!("rerun: {e}")
}

/// A recording stream whose messages are collected in memory, in order.
pub(crate) struct Recording {
    pub(crate) stream: RecordingStream,
    messages: Arc<Mutex<Vec<LogMsg>>>,
}

impl Recording {
    /// Starts a recording of [`APPLICATION_ID`] with this id, without the wall-clock timeline.
    fn start(recording_id: &str) -> Result<Self, String> {
        Self::start_as(APPLICATION_ID, recording_id)
    }

    /// Starts a recording of `application_id` with this id, without the wall-clock timeline.
    pub(crate) fn start_as(
        application_id: &'static str,
        recording_id: &str,
    ) -> Result<Self, String> {
        let messages = Arc::new(Mutex::new(Vec::new()));
        let sink = {
            let messages = Arc::clone(&messages);
            CallbackSink::new(move |batch: &[LogMsg]| {
                messages
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .extend_from_slice(batch);
            })
        };
        // No time-based flushes: chunks are cut by size only, so a run always gives the same.
        let batching = ChunkBatcherConfig {
            flush_tick: Duration::MAX,
            ..ChunkBatcherConfig::DEFAULT
        };
        let stream = RecordingStreamBuilder::new(application_id)
            .recording_id(recording_id)
            .batcher_config(batching)
            .enabled(true) // whatever the RERUN environment variable says
            .set_sinks(vec![Box::new(sink) as Box<dyn LogSink>])
            .map_err(rerun_error)?;
        stream.set_log_time_enabled(false);
        stream.set_log_tick_enabled(false);
        Ok(Self { stream, messages })
    }

    /// Ends the stream and returns everything it sent.
    pub(crate) fn finish(self) -> Vec<LogMsg> {
        let Self { stream, messages } = self;
        // The last handle: dropping it flushes the batcher and joins the thread feeding the sink.
        drop(stream);
        std::mem::take(&mut *messages.lock().unwrap_or_else(PoisonError::into_inner))
    }
}

/// The messages of one scenario's recording.
fn record_scenario(
    recording_id: &str,
    run: &ScenarioRun,
    metrics: &[Metrics],
) -> Result<Vec<LogMsg>, String> {
    let scenario = &run.scenario;
    if metrics.len() != run.runs.len() {
        return Err(format!(
            "scenario {}: {} metrics for {} methods",
            scenario.name,
            metrics.len(),
            run.runs.len()
        ));
    }
    let recording = Recording::start(recording_id)?;
    let rec = &recording.stream;
    rec.send_recording_name(scenario.name.clone())
        .map_err(rerun_error)?;
    set_time(rec, scenario, 0.0);
    let intro = format!("scenario {}: {}", scenario.name, scenario.description);
    rec.log(
        LOG_ENTITY,
        &TextLog::new(intro).with_level(TextLogLevel::INFO),
    )
    .map_err(rerun_error)?;
    rec.log_static(WORLD, &Transform3D::from_scale(Y_UP))
        .map_err(rerun_error)?;
    let extent = motion_extent(run);
    let walls: Vec<(Vector2<f64>, Vector2<f64>)> = match &scenario.system {
        SystemScene::Bodies(b) => b
            .scene
            .walls()
            .iter()
            .map(|w| (w.point, w.normal))
            .collect(),
        other => (other.walls().iter())
            .flat_map(|w| w.walls.iter().map(|w| (w.point, w.normal)))
            .collect(),
    };
    let margin = margin(scenario.kind(), extent.1);
    if !walls.is_empty() {
        log_walls(rec, &walls, &extent, margin)?;
    }
    let names: Vec<&str> = run.runs.iter().map(|r| r.method.name).collect();
    log_legend(rec, &names, &extent, margin)?;
    log_bounds(rec, bounds(scenario.kind(), &extent, margin, names.len()))?;
    // The static drawings into the file first: the viewer fits the 2D view to what it has when it
    // first draws it, and a large file is still loading then (seen in a screenshot of box.toml).
    rec.flush_blocking().map_err(rerun_error)?;
    for (k, (method_run, method_metrics)) in run.runs.iter().zip(metrics).enumerate() {
        let pen = Pen::of(
            method_run.method.name,
            k == 0,
            extent.1,
            Trail::of(scenario),
        );
        log_method(rec, scenario, pen, method_run, method_metrics)?;
        log_impacts(rec, scenario, pen, method_run, &run.reference.impacts)?;
    }
    Ok(recording.finish())
}

/// How a method is drawn: its name, its colour, whether it carries the point labels (only
/// the first method does, so that they do not pile up where the methods' bodies coincide), and
/// the radius of the motion's extent, which the view fits (the bodies' names stand off their
/// outlines by a share of it, so that they clear them at the view's scale), and the trail its
/// trajectories are drawn for.
#[derive(Clone, Copy)]
struct Pen<'a> {
    name: &'a str,
    color: Color,
    labelled: bool,
    reach: f64,
    trail: Trail,
}

impl<'a> Pen<'a> {
    fn of(name: &'a str, labelled: bool, reach: f64, trail: Trail) -> Self {
        let color = method_color(name);
        Self {
            name,
            color,
            labelled,
            reach,
            trail,
        }
    }

    /// The point labels `texts` if this method carries them, else none.
    fn labels<const N: usize>(&self, texts: [&'static str; N]) -> Vec<&'static str> {
        if self.labelled {
            texts.to_vec()
        } else {
            Vec::new()
        }
    }
}

/// The points a sample draws that the view must hold: the fork's masses, the sleigh's centre
/// (its outline is in the margin), every vertex and name the bodies draw.
fn drawn_points(system: &SystemScene, sample: &Sample) -> Vec<Vector2<f64>> {
    if let Some(s) = sample.fork_state() {
        vec![s.r1, s.r2]
    } else if let Some(s) = sample.sleigh_state() {
        vec![s.position()]
    } else if let (Some(s), SystemScene::Bodies(b)) = (sample.bodies_state(), system) {
        bodies::drawn_points(&b.scene, s)
    } else {
        Vec::new()
    }
}

/// The centre and radius of a circle round every point the methods' samples draw.
fn motion_extent(run: &ScenarioRun) -> (Vector2<f64>, f64) {
    let system = &run.scenario.system;
    let points: Vec<Vector2<f64>> = run
        .runs
        .iter()
        .flat_map(|m| m.samples.iter().flat_map(|s| drawn_points(system, s)))
        .filter(|p| p.x.is_finite() && p.y.is_finite())
        .collect();
    let n = points.len().max(1) as f64;
    let centre = points.iter().sum::<Vector2<f64>>() / n;
    let radius = points
        .iter()
        .map(|p| (p - centre).norm())
        .fold(0.0, f64::max);
    (centre, radius)
}

/// The walls, once: each a segment of its line across the region the motion covers
/// (`extent`: a centre and a radius) and `margin` beyond, so that the view keeps the masses'
/// scale.
fn log_walls(
    rec: &RecordingStream,
    walls: &[(Vector2<f64>, Vector2<f64>)],
    extent: &(Vector2<f64>, f64),
    margin: f64,
) -> Result<(), String> {
    let (centre, radius) = *extent;
    let lines = walls.iter().map(|&(at, normal)| {
        let along = Vector2::new(-normal.y, normal.x);
        let foot = at + along * along.dot(&(centre - at));
        let half = along * (1.2 * radius + margin);
        [point(&(foot - half)), point(&(foot + half))]
    });
    let strips = LineStrips2D::new(lines)
        .with_radii([Radius::new_ui_points(ROD_RADIUS)])
        .with_colors([Color::from_rgb(160, 160, 160)]);
    rec.log_static("world/walls", &strips).map_err(rerun_error)
}

/// How far the fork's and the sleigh's drawings reach beyond the points [`motion_extent`]
/// holds: the sleigh's outline, the disks.
const BODY_MARGIN: f64 = 0.5;

/// The bodies' margin, in radii of the motion's extent: the extent holds all they draw but
/// their names (which stand 0.2 of it off their outlines), and a fixed margin would shrink a
/// small scene (in the pendulum's screenshot, 0.5 m round a motion 0.6 m across crowded the
/// legend's rows onto each other).
const BODIES_MARGIN: f64 = 0.3;

/// The room left round the motion's extent of radius `radius` for what it does not hold.
fn margin(kind: SystemKind, radius: f64) -> f64 {
    match kind {
        SystemKind::Fork | SystemKind::Sleigh => BODY_MARGIN,
        SystemKind::Bodies => BODIES_MARGIN * radius,
    }
}

/// The corners of the region the view must hold: the motion's extent and `margin` beyond; for
/// the bodies, whose margin is a share of the extent, down to the name below the legend's last
/// bar too (in train.toml's screenshot it was cut off).
fn bounds(
    kind: SystemKind,
    extent: &(Vector2<f64>, f64),
    margin: f64,
    methods: usize,
) -> [Vector2<f64>; 2] {
    let (centre, reach) = (extent.0, Vector2::repeat(extent.1 + margin));
    let (mut lo, hi) = (centre - reach, centre + reach);
    if kind == SystemKind::Bodies {
        lo.y = lo.y.min(legend_row(extent, methods));
    }
    [lo, hi]
}

/// The corners of the region the motion covers (`bounds`), as points that draw nothing (no
/// radius, no opacity): the viewer fits the 2D view to what it holds when it first draws it,
/// which else would be the bodies at t = 0 and the static drawings, and not the motion to come.
fn log_bounds(rec: &RecordingStream, [lo, hi]: [Vector2<f64>; 2]) -> Result<(), String> {
    let corners = Points2D::new([point(&lo), point(&hi)])
        .with_radii([Radius::new_ui_points(0.0)])
        .with_colors([Color::from_unmultiplied_rgba(0, 0, 0, 0)]);
    rec.log_static(BOUNDS, &corners).map_err(rerun_error)
}

/// The legend's rows are this far apart, in radii of the motion's extent; the view fits the
/// scene, so this keeps them apart at any scene's size.
const LEGEND_SPACING: f64 = 0.35;

/// The length of a legend row's bar, in radii of the motion's extent: the viewer centres a name
/// below its bar, so the bar keeps a long name (`rapier-projection-f64`) inside the view.
const LEGEND_BAR: f64 = 1.2;

/// The extent's radius below which the legend is laid out as for this one (a scene at rest).
const LEGEND_MIN_RADIUS: f64 = 0.25;

/// Each method's name once, in its colour: a column of bars right of the region the motion and
/// the walls cover (`extent`: a centre and a radius; `margin` beyond), each named below, the
/// first at the top.
fn log_legend(
    rec: &RecordingStream,
    names: &[&str],
    extent: &(Vector2<f64>, f64),
    margin: f64,
) -> Result<(), String> {
    let (centre, radius) = (extent.0, extent.1.max(LEGEND_MIN_RADIUS));
    // Beyond the walls' ends (1.2 radii + margin from the centre, as `log_walls` draws them).
    let x = centre.x + 1.3 * radius + (margin + 0.1);
    let bars = (0..names.len()).map(|k| {
        let y = legend_row(extent, k);
        let end = x + LEGEND_BAR * radius;
        [point(&Vector2::new(x, y)), point(&Vector2::new(end, y))]
    });
    let legend = LineStrips2D::new(bars)
        .with_radii([Radius::new_ui_points(2.0 * ROD_RADIUS)])
        .with_colors(names.iter().map(|n| method_color(n)))
        .with_labels(names.iter().copied())
        .with_show_labels(true);
    rec.log_static(LEGEND, &legend).map_err(rerun_error)
}

/// The y of the legend's row `k` (0 at the top).
fn legend_row(extent: &(Vector2<f64>, f64), k: usize) -> f64 {
    let (centre, radius) = (extent.0, extent.1.max(LEGEND_MIN_RADIUS));
    centre.y + radius - LEGEND_SPACING * radius * k as f64
}

/// Sets both timelines to simulated time `t`.
fn set_time(rec: &RecordingStream, scenario: &Scenario, t: f64) {
    rec.set_duration_secs(TIME, t);
    rec.set_time_sequence(STEP, (t / scenario.dt).round() as i64);
}

/// Everything of one method: styles, then each sample, then its early stop.
fn log_method(
    rec: &RecordingStream,
    scenario: &Scenario,
    pen: Pen,
    run: &MethodRun,
    metrics: &Metrics,
) -> Result<(), String> {
    let (name, color) = (pen.name, pen.color);
    for metric in metrics_of(scenario) {
        let style = SeriesLines::new().with_names([name]).with_colors([color]);
        rec.log_static(metric_path(metric.key, name), &style)
            .map_err(rerun_error)?;
    }
    let mut previous: Option<&Sample> = None;
    for (sample, sample_metrics) in run.samples.iter().zip(&metrics.series) {
        set_time(rec, scenario, sample.t);
        if sample.state.is_finite() {
            match &scenario.system {
                SystemScene::Fork(f) => {
                    let radii = f.walls.as_ref().map(|w| w.radii);
                    log_fork_sample(rec, pen, radii, previous, sample)?;
                }
                SystemScene::Sleigh(s) => {
                    sleigh::log_sample(rec, pen, &s.params, previous, sample)?
                }
                SystemScene::Bodies(b) => bodies::log_sample(rec, pen, &b.scene, previous, sample)?,
            }
            previous = Some(sample);
        }
        for metric in metrics_of(scenario) {
            log_scalar(
                rec,
                &metric_path(metric.key, name),
                (metric.value)(sample_metrics),
            )?;
        }
    }
    if let Some(stop) = &run.stop {
        log_stop(rec, scenario, name, stop)?;
    }
    Ok(())
}

/// The entity of the impact-time errors (one series of points per method).
const IMPACT_TIME_ERROR: &str = "metrics/impact_time_error";

/// A method's impacts, each at its time: a mark where the disk touched, a log entry with the
/// reference's matching impact, and the impact-time error against it (the impacts matched in
/// order, as [`crate::run::impact_time_error`] matches them).
fn log_impacts(
    rec: &RecordingStream,
    scenario: &Scenario,
    pen: Pen,
    run: &MethodRun,
    reference: &[ImpactEvent],
) -> Result<(), String> {
    let (name, color) = (pen.name, pen.color);
    // The reference against itself says nothing.
    let reference = if name == scenario.reference {
        &[]
    } else {
        reference
    };
    if !run.impacts.is_empty() && !reference.is_empty() {
        let style = SeriesPoints::new().with_names([name]).with_colors([color]);
        rec.log_static(format!("{IMPACT_TIME_ERROR}/{name}"), &style)
            .map_err(rerun_error)?;
    }
    let mut matching = true;
    for (k, impact) in run.impacts.iter().enumerate() {
        let twin = reference.get(k).filter(|r| {
            matching &= (r.touching, r.wall) == (impact.touching, impact.wall);
            matching
        });
        log_impact(rec, scenario, name, color, impact, twin)?;
    }
    Ok(())
}

/// One impact at its time; `twin` is the reference's matching one.
fn log_impact(
    rec: &RecordingStream,
    scenario: &Scenario,
    method: &str,
    color: Color,
    impact: &ImpactEvent,
    twin: Option<&ImpactEvent>,
) -> Result<(), String> {
    set_time(rec, scenario, impact.t);
    let mark = Points2D::new([point(&impact.point)])
        .with_radii([Radius::new_ui_points(MASS_RADIUS)])
        .with_colors([color]);
    rec.log(format!("world/{method}/impacts"), &mark)
        .map_err(rerun_error)?;
    let mut text = format!(
        "{method}: {:?} hits wall {} at t = {:.12}; kinetic energy {:.6} -> {:.6}",
        impact.touching, impact.wall, impact.t, impact.energy_before, impact.energy_after
    );
    if let Some(r) = twin {
        let error = (impact.t - r.t).abs();
        text += &format!(
            "; the reference's at t = {:.12} (error {error:.2e}), its energy after {:.6}",
            r.t, r.energy_after
        );
        log_scalar(rec, &format!("{IMPACT_TIME_ERROR}/{method}"), Some(error))?;
    }
    rec.log(
        LOG_ENTITY,
        &TextLog::new(text).with_level(TextLogLevel::INFO),
    )
    .map_err(rerun_error)
}

/// The fork at one sample: the masses, rod and velocities, the new pieces of the
/// trajectories from the `previous` sample, and the reactions.
fn log_fork_sample(
    rec: &RecordingStream,
    pen: Pen,
    radii: Option<[f64; 2]>,
    previous: Option<&Sample>,
    sample: &Sample,
) -> Result<(), String> {
    let Some(state) = sample.fork_state() else {
        return Ok(());
    };
    log_fork(rec, pen, radii, state)?;
    if let Some(from) = previous.and_then(Sample::fork_state) {
        log_trajectory_segments(rec, pen, from, state)?;
    }
    if let Some(reactions) = sample.fork_reactions() {
        log_reactions(rec, pen, state, reactions)?;
    }
    Ok(())
}

/// A position or velocity as Rerun's 2D vector (single precision).
fn point(v: &Vector2<f64>) -> [f32; 2] {
    [v.x as f32, v.y as f32]
}

/// The masses, the rod and the velocities at the current time; the masses as disks of their
/// `radii` in a scene with walls, else as dots.
fn log_fork(
    rec: &RecordingStream,
    pen: Pen,
    radii: Option<[f64; 2]>,
    s: &ForkState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    let (r1, r2) = (point(&s.r1), point(&s.r2));
    let sizes = radii.map_or(vec![Radius::new_ui_points(MASS_RADIUS)], |[a, b]| {
        vec![
            Radius::new_scene_units(a as f32),
            Radius::new_scene_units(b as f32),
        ]
    });
    let masses = Points2D::new([r1, r2])
        .with_radii(sizes)
        .with_colors([color])
        .with_labels(pen.labels(["M1", "M2"]));
    let rod = LineStrips2D::new([[r1, r2]])
        .with_radii([Radius::new_ui_points(ROD_RADIUS)])
        .with_colors([color]);
    // Each velocity drawn as the displacement it makes in one second.
    let velocity = Arrows2D::from_vectors([point(&s.v1), point(&s.v2)])
        .with_origins([r1, r2])
        .with_radii([Radius::new_ui_points(ARROW_RADIUS)])
        .with_colors([color]);
    rec.log(format!("world/{method}/masses"), &masses)
        .map_err(rerun_error)?;
    rec.log(format!("world/{method}/rod"), &rod)
        .map_err(rerun_error)?;
    rec.log(format!("world/{method}/velocity"), &velocity)
        .map_err(rerun_error)
}

/// The reactions at the current time: R1 from M1 and R2 from M2, at [`REACTION_SCALE`]; left
/// out if not finite.
fn log_reactions(
    rec: &RecordingStream,
    pen: Pen,
    s: &ForkState,
    (r1, r2): (Vector2<f64>, Vector2<f64>),
) -> Result<(), String> {
    if !(r1.iter().chain(r2.iter()).all(|v| v.is_finite())) {
        return Ok(());
    }
    let arrows =
        Arrows2D::from_vectors([point(&(r1 * REACTION_SCALE)), point(&(r2 * REACTION_SCALE))])
            .with_origins([point(&s.r1), point(&s.r2)])
            .with_radii([Radius::new_ui_points(REACTION_RADIUS)])
            .with_colors([reaction_color(pen.name)])
            .with_labels(pen.labels(["R1", "R2"]));
    rec.log(format!("world/{}/reaction", pen.name), &arrows)
        .map_err(rerun_error)
}

/// The new piece of each trajectory: from the previous sample's position to the current one.
fn log_trajectory_segments(
    rec: &RecordingStream,
    pen: Pen,
    from: &ForkState,
    to: &ForkState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    for (mass, (a, b)) in MASSES.iter().zip([(&from.r1, &to.r1), (&from.r2, &to.r2)]) {
        let segment = LineStrips2D::new([[point(a), point(b)]])
            .with_radii([Radius::new_ui_points(TRAJECTORY_RADIUS)])
            .with_colors([color]);
        rec.log(trajectory_path(method, mass), &segment)
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// One value of a scalar series, skipped where absent or not finite.
fn log_scalar(rec: &RecordingStream, path: &str, value: Option<f64>) -> Result<(), String> {
    match value {
        Some(v) if v.is_finite() => rec.log(path, &Scalars::single(v)).map_err(rerun_error),
        _ => Ok(()),
    }
}

/// A warning in the text log at the time of an early stop.
fn log_stop(
    rec: &RecordingStream,
    scenario: &Scenario,
    method: &str,
    stop: &Stop,
) -> Result<(), String> {
    set_time(rec, scenario, stop.t);
    let text = format!("{method} {stop}");
    rec.log(
        LOG_ENTITY,
        &TextLog::new(text).with_level(TextLogLevel::WARN),
    )
    .map_err(rerun_error)
}

/// The methods of all runs with the system each runs and its trail, each once, in order of
/// first appearance.
fn method_names(runs: &[(ScenarioRun, Vec<Metrics>)]) -> Vec<(&'static str, SystemKind, Trail)> {
    let mut names = Vec::new();
    for (run, _) in runs {
        let (kind, trail) = (run.scenario.kind(), Trail::of(&run.scenario));
        for method in run.runs.iter().map(|r| (r.method.name, kind, trail)) {
            if !names.contains(&method) {
                names.push(method);
            }
        }
    }
    names
}

/// The default blueprint of application `nhfork`, as the messages of its own blueprint store:
/// the 2D world view left of a grid of time series (one per metric of the systems in `runs`),
/// the text log below, and the time panel on `time`, following the data: the viewer plays a file
/// from its start unless told otherwise, and the trajectories are whole only at the end.
fn blueprint_messages(runs: &[(ScenarioRun, Vec<Metrics>)]) -> Result<Vec<LogMsg>, String> {
    let methods = method_names(runs);
    let systems: Vec<SystemKind> = runs.iter().map(|(r, _)| r.scenario.kind()).collect();
    // From the root, so that `world`'s own transform (y up) is applied.
    let world: ContainerLike = Spatial2DView::new(WORLD)
        .with_origin("/")
        .with_contents([format!("+ /{WORLD}/**")])
        .into();
    let world_id = view_id(&world)?;
    // The slip angle's chart only where blades may skid.
    let skids = runs.iter().any(|(r, _)| may_skid(&r.scenario.system));
    let shown = METRICS
        .iter()
        .filter(|m| m.systems.iter().any(|k| systems.contains(k)))
        .filter(|m| m.key != "slip_angle" || skids);
    let mut charts: Vec<ContainerLike> = shown
        .map(|m| {
            TimeSeriesView::new(m.title)
                .with_origin(format!("metrics/{}", m.key))
                .into()
        })
        .collect();
    if runs
        .iter()
        .any(|(r, _)| r.scenario.system.walls().is_some())
    {
        let title = "impact time: |t − t_ref| (s)";
        charts.push(
            TimeSeriesView::new(title)
                .with_origin(IMPACT_TIME_ERROR)
                .into(),
        );
    }
    let chart_ids = charts.iter().map(view_id).collect::<Result<Vec<_>, _>>()?;
    // The world view wider than the charts: it holds the scene and the legend beside it.
    let top = Horizontal::new([world, Grid::new(charts).with_grid_columns(2).into()])
        .with_column_shares([3.0, 2.0]);
    let log = TextLogView::new("log").with_origin(LOG_ENTITY);
    let root = Vertical::new([top.into(), log.into()]).with_row_shares([4.0, 1.0]);
    let blueprint = Blueprint::new(root)
        .with_auto_views(false)
        .with_auto_layout(false)
        .with_time_panel(
            TimePanel::new()
                .with_timeline(TIME)
                .with_play_state(PlayState::Following),
        );

    let messages = blueprint_store(blueprint, APPLICATION_ID)?;
    let mut messages = messages;
    let store = match messages.first() {
        Some(m) => m.store_id().clone(),
        None => return Err("rerun: the blueprint came out empty".into()),
    };
    // Before the activation command, so that the viewer takes the blueprint whole.
    let at = messages
        .iter()
        .position(|m| matches!(m, LogMsg::BlueprintActivationCommand(_)))
        .unwrap_or(messages.len());
    let mut properties = trajectory_time_ranges(&store, world_id, &methods, recent_steps(runs))?;
    properties.extend(hidden_legends(&store, &chart_ids)?);
    messages.splice(at..at, properties);
    Ok(messages)
}

/// A blueprint as the messages of its own store for `application_id`, made the default and
/// active blueprint. The SDK builds the store and sends it through a recording stream; this
/// one carries it only, and its own (empty) recording is left out. The SDK announces the
/// blueprint's store twice (once per sink it sets); once is enough.
pub(crate) fn blueprint_store(
    blueprint: Blueprint,
    application_id: &'static str,
) -> Result<Vec<LogMsg>, String> {
    let carrier = Recording::start_as(
        application_id,
        &format!("{application_id}-blueprint-carrier"),
    )?;
    let activation = BlueprintActivation {
        make_active: true,
        make_default: true,
    };
    blueprint
        .send(&carrier.stream, activation)
        .map_err(rerun_error)?;
    let mut announced = false;
    Ok(carrier
        .finish()
        .into_iter()
        .filter(|m| m.store_id().is_blueprint())
        .filter(|m| match m {
            LogMsg::SetStoreInfo(_) => !std::mem::replace(&mut announced, true),
            _ => true,
        })
        .collect())
}

/// The id of a view, from its blueprint path `view/<uuid>`.
fn view_id(view: &ContainerLike) -> Result<Uuid, String> {
    let ContainerLike::View(view) = view else {
        return Err("rerun: not a view".into());
    };
    let path = view.blueprint_path();
    path.last()
        .and_then(|part| Uuid::parse_str(part.unescaped_str()).ok())
        .ok_or_else(|| format!("rerun: no view id in {path}"))
}

/// The time series' legends turned off: in the grid's small charts a legend of a dozen methods
/// covers the curves. The world view's legend names each method in its colour, and the
/// viewer names a curve under the pointer.
fn hidden_legends(store: &StoreId, views: &[Uuid]) -> Result<Vec<LogMsg>, String> {
    let at = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
    let legend = PlotLegend::new().with_visible(false);
    views
        .iter()
        .map(|view| {
            let path = EntityPath::from(format!("view/{view}/PlotLegend"));
            let chunk = Chunk::builder(path)
                .with_archetype(RowId::new(), at.clone(), &legend)
                .build()
                .map_err(rerun_error)?;
            Ok(LogMsg::ArrowMsg(
                store.clone(),
                chunk.to_arrow_msg().map_err(rerun_error)?,
            ))
        })
        .collect()
}

/// [`RECENT_SECONDS`] on the `step` timeline: in steps of the finest dt among the runs drawn
/// with [`Trail::Recent`] (the blueprint is one for the file), so that none shows less.
fn recent_steps(runs: &[(ScenarioRun, Vec<Metrics>)]) -> i64 {
    let recent = runs.iter().map(|(r, _)| &r.scenario);
    let dt = recent
        .filter(|s| Trail::of(s) == Trail::Recent)
        .map(|s| s.dt)
        .fold(f64::INFINITY, f64::min);
    (RECENT_SECONDS / dt).round() as i64
}

/// The visible time ranges of a trail on both timelines: to the cursor, from the beginning
/// or from [`RECENT_SECONDS`] (`recent_steps` on `step`) before it.
fn trail_ranges(trail: Trail, recent_steps: i64) -> VisibleTimeRanges {
    let start = |timeline: &str| match trail {
        Trail::Whole => TimeRangeBoundary::Infinite,
        // `time` counts nanoseconds.
        Trail::Recent if timeline == TIME => {
            TimeRangeBoundary::CursorRelative(TimeInt(-(RECENT_SECONDS * 1e9).round() as i64))
        }
        Trail::Recent => TimeRangeBoundary::CursorRelative(TimeInt(-recent_steps)),
    };
    VisibleTimeRanges::new([TIME, STEP].map(|timeline| VisibleTimeRange {
        timeline: timeline.into(),
        range: TimeRange {
            start: start(timeline),
            end: TimeRangeBoundary::AT_CURSOR,
        },
    }))
}

/// Per-entity visible time ranges for the trajectories in the world view, on both timelines:
/// to the time cursor from the beginning, or from [`RECENT_SECONDS`] before it for a busy
/// bodies run's (other entities keep latest-at).
///
/// The SDK's view builders do not offer per-entity overrides of the time range, so these are
/// written where the viewer reads them: at the entity's override path in the view's contents.
fn trajectory_time_ranges(
    store: &StoreId,
    view: Uuid,
    methods: &[(&str, SystemKind, Trail)],
    recent_steps: i64,
) -> Result<Vec<LogMsg>, String> {
    // Blueprint data is logged at time 0 of the `blueprint` timeline, as the SDK does.
    let at = TimePoint::default().with(Timeline::new_sequence("blueprint"), 0);
    let mut messages = Vec::new();
    for (method, kind, trail) in methods {
        let ranges = trail_ranges(*trail, recent_steps);
        for what in trajectories_of(*kind, *trail) {
            let entity = EntityPath::from(trajectory_path(method, what));
            let path = ViewContents::blueprint_base_visualizer_path_for_entity(view, &entity);
            let chunk = Chunk::builder(path)
                .with_archetype(RowId::new(), at.clone(), &ranges)
                .build()
                .map_err(rerun_error)?;
            messages.push(LogMsg::ArrowMsg(
                store.clone(),
                chunk.to_arrow_msg().map_err(rerun_error)?,
            ));
        }
    }
    Ok(messages)
}
