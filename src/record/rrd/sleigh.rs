//! The sleigh in the recording, under `world/<method>/`:
//!
//! - `body`: the body's outline, a pentagon about the centre of mass pointing along the body's
//!   x axis, sized to hold the blade point ([`Outline`]);
//! - `blade`: the knife edge, a short thick segment through the blade point along the blade;
//! - `centre`: the centre of mass C and the blade point P, as points (labelled on the first
//!   method only);
//! - `velocity`: v_C at C, drawn as the displacement it makes in one second;
//! - `reaction`: the blade's force R at P, at the fork's scale (0.2 m per N), where reported;
//! - `trajectory/centre`, `trajectory/blade_point`: one segment per sample, from the previous
//!   one (shown from the beginning to the cursor, as the fork's).

use nalgebra::Vector2;
use rerun::components::Radius;
use rerun::{Arrows2D, LineStrips2D, Points2D, RecordingStream};

use super::{
    ARROW_RADIUS, MASS_RADIUS, Pen, REACTION_RADIUS, REACTION_SCALE, ROD_RADIUS, TRAJECTORY_RADIUS,
    point, reaction_color, rerun_error, trajectory_path,
};
use crate::method::Sample;
use crate::sleigh::{SleighParams, SleighState, rotate};

/// The trajectories a sleigh's method draws.
pub(super) const TRAJECTORIES: [&str; 2] = ["centre", "blade_point"];

/// The blade is drawn this much thicker than the outline.
const BLADE_RADIUS: f32 = 2.5 * ROD_RADIUS;

/// The body's outline in the body frame: half-length `hx` along x, half-width `hy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Outline {
    hx: f64,
    hy: f64,
}

impl Outline {
    /// Long enough to hold the blade point with a margin of a fifth (at least 0.25 m), and at
    /// least half as wide as long.
    pub(super) fn of(params: &SleighParams) -> Self {
        let p = params.blade_point;
        let hx = 1.2 * p.x.abs().max(0.25);
        let hy = (1.2 * p.y.abs()).max(0.5 * hx);
        Self { hx, hy }
    }

    /// The closed outline in the body frame: a pentagon whose nose points along +x.
    fn corners(&self) -> [Vector2<f64>; 6] {
        let (hx, hy) = (self.hx, self.hy);
        [
            Vector2::new(-hx, -hy),
            Vector2::new(0.6 * hx, -hy),
            Vector2::new(hx, 0.0),
            Vector2::new(0.6 * hx, hy),
            Vector2::new(-hx, hy),
            Vector2::new(-hx, -hy),
        ]
    }

    /// Half the blade's drawn length.
    fn blade_half_length(&self) -> f64 {
        0.6 * self.hy
    }
}

/// The sleigh at one sample, its new trajectory pieces from `previous`, and its reaction.
pub(super) fn log_sample(
    rec: &RecordingStream,
    pen: Pen,
    params: &SleighParams,
    previous: Option<&Sample>,
    sample: &Sample,
) -> Result<(), String> {
    let Some(state) = sample.sleigh_state() else {
        return Ok(());
    };
    log_body(rec, pen, params, state)?;
    if let Some(from) = previous.and_then(Sample::sleigh_state) {
        log_trajectory_segments(rec, pen, params, from, state)?;
    }
    if let Some(r) = sample.sleigh_reaction() {
        log_reaction(rec, pen, params, state, r)?;
    }
    Ok(())
}

/// The outline, the blade, C and P, and v_C.
fn log_body(
    rec: &RecordingStream,
    pen: Pen,
    params: &SleighParams,
    s: &SleighState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    let outline = Outline::of(params);
    let world = |v: Vector2<f64>| point(&(s.position() + rotate(s.theta, v)));
    let body = LineStrips2D::new([outline.corners().map(world)])
        .with_radii([Radius::new_ui_points(ROD_RADIUS)])
        .with_colors([color]);
    let (p, along) = (s.blade_point(params), s.blade(params));
    let half = outline.blade_half_length() * along;
    let blade = LineStrips2D::new([[point(&(p - half)), point(&(p + half))]])
        .with_radii([Radius::new_ui_points(BLADE_RADIUS)])
        .with_colors([reaction_color(method)]);
    let centre = Points2D::new([point(&s.position()), point(&p)])
        .with_radii([
            Radius::new_ui_points(MASS_RADIUS),
            Radius::new_ui_points(0.6 * MASS_RADIUS),
        ])
        .with_colors([color])
        .with_labels(pen.labels(["C", "P"]));
    let velocity = Arrows2D::from_vectors([point(&s.velocity())])
        .with_origins([point(&s.position())])
        .with_radii([Radius::new_ui_points(ARROW_RADIUS)])
        .with_colors([color]);
    for (entity, archetype) in [
        ("body", &body as &dyn rerun::AsComponents),
        ("blade", &blade),
        ("centre", &centre),
        ("velocity", &velocity),
    ] {
        rec.log(format!("world/{method}/{entity}"), archetype)
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// The blade's force R at the blade point, at [`REACTION_SCALE`]; left out if not finite.
fn log_reaction(
    rec: &RecordingStream,
    pen: Pen,
    params: &SleighParams,
    s: &SleighState,
    r: Vector2<f64>,
) -> Result<(), String> {
    if !(r.x.is_finite() && r.y.is_finite()) {
        return Ok(());
    }
    let arrow = Arrows2D::from_vectors([point(&(r * REACTION_SCALE))])
        .with_origins([point(&s.blade_point(params))])
        .with_radii([Radius::new_ui_points(REACTION_RADIUS)])
        .with_colors([reaction_color(pen.name)])
        .with_labels(pen.labels(["R"]));
    rec.log(format!("world/{}/reaction", pen.name), &arrow)
        .map_err(rerun_error)
}

/// The new piece of the paths of C and P: from the previous sample's position to this one's.
fn log_trajectory_segments(
    rec: &RecordingStream,
    pen: Pen,
    params: &SleighParams,
    from: &SleighState,
    to: &SleighState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    let pieces = [
        (from.position(), to.position()),
        (from.blade_point(params), to.blade_point(params)),
    ];
    for (what, (a, b)) in TRAJECTORIES.iter().zip(pieces) {
        let segment = LineStrips2D::new([[point(&a), point(&b)]])
            .with_radii([Radius::new_ui_points(TRAJECTORY_RADIUS)])
            .with_colors([color]);
        rec.log(trajectory_path(method, what), &segment)
            .map_err(rerun_error)?;
    }
    Ok(())
}
