//! The Rerun recording of a sweep: application id `nhfork-sweep` (so its layout never replaces
//! the one of `nhfork run`'s recordings), recording id `nhfork-sweep-<scenario>`, written with
//! the stream and encoder of [`crate::record::rrd`], so the file has its footer.
//!
//! The sequence timeline `sweep_point` is the position of a point in its list: the k-th dt for
//! the fixed-step methods, the k-th tolerance for `chaplygin`. Each measured point logs, for
//! each metric, a scalar at `sweep/<metric>/<method>` and its base-10 logarithm at
//! `sweep/log10_<metric>/<method>` (the views show these, since the values span many
//! decades). A failed point logs no scalar (a gap) and a warning in `sweep/log` naming the
//! failure. A default blueprint shows the log10 series, one view per metric, and the log.

use rerun::blueprint::{Blueprint, ContainerLike, Grid, TextLogView, TimeSeriesView, Vertical};
use rerun::log::LogMsg;
use rerun::{
    AsComponents, Color, RecordingStream, Scalars, SeriesLines, SeriesPoints, TextLog, TextLogLevel,
};

use super::{Measured, Outcome, Precision, SweepReport};
use crate::method::method_rgb;
use crate::record::OutputFile;
use crate::record::rrd::{Recording, append, blueprint_store, close_rrd, open_rrd, rerun_error};

/// The application id of sweep recordings.
pub const APPLICATION_ID: &str = "nhfork-sweep";

/// The sequence timeline over the points.
pub const TIMELINE: &str = "sweep_point";

/// The text log of failures.
const LOG_ENTITY: &str = "sweep/log";

/// A recorded series: its key, title, and value at a measured point.
struct Series {
    key: &'static str,
    title: &'static str,
    value: fn(&Measured, u64) -> f64,
}

/// The series, in the order of their views.
const SERIES: [Series; 7] = [
    Series {
        key: "max_position_error",
        title: "max position error over samples (L∞)",
        value: |m, _| m.max_position_error,
    },
    Series {
        key: "final_position_error",
        title: "position error at the final time",
        value: |m, _| m.final_position_error,
    },
    Series {
        key: "max_constraint_violation",
        title: "max constraint violation",
        value: |m, _| m.max_constraint_violation,
    },
    Series {
        key: "max_energy_drift",
        title: "max relative energy drift",
        value: |m, _| m.max_energy_drift,
    },
    Series {
        key: "wall_min_s",
        title: "wall time of a run, min (s)",
        value: |m, _| m.wall.as_secs_f64(),
    },
    Series {
        key: "steps_per_s",
        title: "steps per second",
        value: |m, _| m.steps_per_second,
    },
    Series {
        key: "steps",
        title: "steps",
        value: |_, steps| steps as f64,
    },
];

fn color(method: &str) -> Color {
    let (r, g, b) = method_rgb(method);
    Color::from_rgb(r, g, b)
}

/// Writes the recording of `report` to `out` (whole or absent).
pub fn write_rrd(out: OutputFile, report: &SweepReport) -> Result<(), String> {
    let fail = |e: rerun::external::re_log_encoding::EncodeError| {
        format!("{}: cannot write the recording: {e}", out.path().display())
    };
    let mut encoder = open_rrd(out.partial_path()).map_err(fail)?;
    append(&mut encoder, &blueprint_messages()?).map_err(fail)?;
    append(&mut encoder, &recording_messages(report)?).map_err(fail)?;
    close_rrd(encoder).map_err(fail)?;
    out.commit()
}

/// The messages of the sweep's recording.
fn recording_messages(report: &SweepReport) -> Result<Vec<LogMsg>, String> {
    let recording = Recording::start_as(
        APPLICATION_ID,
        &format!("{APPLICATION_ID}-{}", report.scenario),
    )?;
    let rec = &recording.stream;
    rec.send_recording_name(format!("sweep {}", report.scenario))
        .map_err(rerun_error)?;
    for method in &report.methods {
        style(rec, method.name)?;
    }
    for method in &report.methods {
        for (k, p) in report.points_of(method.name).enumerate() {
            rec.set_time_sequence(TIMELINE, k as i64);
            match &p.outcome {
                Outcome::Measured(m) => {
                    for s in &SERIES {
                        let v = (s.value)(m, p.steps);
                        scalar(rec, &format!("sweep/{}/{}", s.key, method.name), v)?;
                        if v > 0.0 {
                            let path = format!("sweep/log10_{}/{}", s.key, method.name);
                            scalar(rec, &path, v.log10())?;
                        }
                    }
                }
                Outcome::Failed(f) => {
                    let at = match p.precision {
                        Precision::Dt(dt) => format!("dt = {dt:e}"),
                        Precision::Tolerance(t) => format!("tolerance = {t:e}"),
                    };
                    let text = format!("{} at {at} failed: {}", method.name, f.reason);
                    rec.log(
                        LOG_ENTITY,
                        &TextLog::new(text).with_level(TextLogLevel::WARN),
                    )
                    .map_err(rerun_error)?;
                }
            }
        }
    }
    Ok(recording.finish())
}

/// The method's name and colour on each of its series, once.
fn style(rec: &RecordingStream, method: &str) -> Result<(), String> {
    for s in &SERIES {
        for path in [
            format!("sweep/{}/{method}", s.key),
            format!("sweep/log10_{}/{method}", s.key),
        ] {
            let lines = SeriesLines::new()
                .with_names([method])
                .with_colors([color(method)]);
            let points = SeriesPoints::new()
                .with_names([method])
                .with_colors([color(method)]);
            rec.log_static(path.as_str(), &[&lines as &dyn AsComponents, &points])
                .map_err(rerun_error)?;
        }
    }
    Ok(())
}

fn scalar(rec: &RecordingStream, path: &str, value: f64) -> Result<(), String> {
    if value.is_finite() {
        rec.log(path, &Scalars::single(value))
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// The default blueprint of `nhfork-sweep`: a grid of the log10 series, the log below.
fn blueprint_messages() -> Result<Vec<LogMsg>, String> {
    let views = SERIES.iter().map(|s| -> ContainerLike {
        TimeSeriesView::new(format!("log10 {}", s.title))
            .with_origin(format!("sweep/log10_{}", s.key))
            .into()
    });
    let root = Vertical::new([
        Grid::new(views).with_grid_columns(2).into(),
        TextLogView::new("failures").with_origin(LOG_ENTITY).into(),
    ])
    .with_row_shares([4.0, 1.0]);
    let blueprint = Blueprint::new(root)
        .with_auto_views(false)
        .with_auto_layout(false);
    blueprint_store(blueprint, APPLICATION_ID)
}
