//! Planar bodies in the recording, under `world/<method>/`:
//!
//! - `outlines`: each dynamic body's outline: its disk where it has one, else a box round its
//!   centre of mass, its blade points and its anchors, padded ([`outline`]), both turning with
//!   the body;
//! - `blades`: each knife edge, a short thick segment through its point along its blade;
//! - `joints`: each revolute's anchor, as a point;
//! - `springs`: each spring, a thin segment between its anchors;
//! - `centres`: each body's centre of mass, labelled with its name on the first method only;
//! - `trajectory/centres`: one segment per dynamic body per sample, from the previous one
//!   (shown from the beginning to the cursor, as the fork's).
//!
//! Fixed bodies are drawn too, in grey, once per sample with the rest.

use nalgebra::Vector2;
use rerun::components::Radius;
use rerun::{Color, LineStrips2D, Points2D, RecordingStream};

use super::{
    MASS_RADIUS, Pen, ROD_RADIUS, TRAJECTORY_RADIUS, point, reaction_color, rerun_error,
    trajectory_path,
};
use crate::bodies::{BodiesScene, BodiesState, BodyState, rotate};
use crate::method::Sample;

/// The trajectories a bodies method draws.
pub(super) const TRAJECTORIES: [&str; 1] = ["centres"];

/// The blade is drawn this much thicker than the outline.
const BLADE_RADIUS: f32 = 2.5 * ROD_RADIUS;

/// Half a blade's drawn length, in metres.
const BLADE_HALF_LENGTH: f64 = 0.08;

/// The padding of an outline round the body's points, in metres.
const PADDING: f64 = 0.06;

/// Segments of a disk's drawn circle.
const CIRCLE_SEGMENTS: usize = 32;

/// Body `i`'s outline in its body frame, closed: its disk (with a spoke to show its turn), or
/// the box round its centre, blade points and anchors, padded.
fn outline(scene: &BodiesScene, i: usize) -> Vec<Vector2<f64>> {
    if let Some(r) = scene.bodies()[i].radius {
        let rim = (0..=CIRCLE_SEGMENTS).map(|k| {
            let a = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
            r * Vector2::new(a.cos(), a.sin())
        });
        return [Vector2::zeros()].into_iter().chain(rim).collect();
    }
    let edges = (scene.knife_edges().iter().filter(|e| e.body == i)).map(|e| e.point);
    let joints = (scene.revolutes().iter()).flat_map(|r| anchors_on(r.bodies, r.anchors, i));
    let springs = (scene.springs().iter()).flat_map(|s| anchors_on(s.bodies, s.anchors, i));
    let points: Vec<Vector2<f64>> = [Vector2::zeros()]
        .into_iter()
        .chain(edges)
        .chain(joints)
        .chain(springs)
        .collect();
    let lo = points
        .iter()
        .fold(Vector2::repeat(f64::MAX), |a, p| a.inf(p));
    let hi = points
        .iter()
        .fold(Vector2::repeat(f64::MIN), |a, p| a.sup(p));
    let (lo, hi) = (lo - Vector2::repeat(PADDING), hi + Vector2::repeat(PADDING));
    vec![
        lo,
        Vector2::new(hi.x, lo.y),
        hi,
        Vector2::new(lo.x, hi.y),
        lo,
    ]
}

/// The anchors of a joint or spring that lie on body `i`.
fn anchors_on(
    bodies: [usize; 2],
    anchors: [Vector2<f64>; 2],
    i: usize,
) -> impl Iterator<Item = Vector2<f64>> {
    (0..2)
        .filter(move |&k| bodies[k] == i)
        .map(move |k| anchors[k])
}

/// The bodies at one sample, and their new trajectory pieces from `previous`.
pub(super) fn log_sample(
    rec: &RecordingStream,
    pen: Pen,
    scene: &BodiesScene,
    previous: Option<&Sample>,
    sample: &Sample,
) -> Result<(), String> {
    let Some(state) = sample.bodies_state() else {
        return Ok(());
    };
    log_bodies(rec, pen, scene, state)?;
    if let Some(from) = previous.and_then(Sample::bodies_state) {
        log_trajectory_segments(rec, pen, scene, from, state)?;
    }
    Ok(())
}

/// The outlines, blades, joints, springs and centres.
fn log_bodies(
    rec: &RecordingStream,
    pen: Pen,
    scene: &BodiesScene,
    s: &BodiesState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    let grey = Color::from_rgb(150, 150, 150);
    let world = |b: &BodyState, p: Vector2<f64>| point(&b.point(p));
    let outlines = (0..s.bodies.len()).map(|i| {
        let b = &s.bodies[i];
        outline(scene, i)
            .into_iter()
            .map(|p| world(b, p))
            .collect::<Vec<_>>()
    });
    let colors = scene
        .bodies()
        .iter()
        .map(|b| if b.fixed { grey } else { color });
    let outlines = LineStrips2D::new(outlines)
        .with_radii([Radius::new_ui_points(ROD_RADIUS)])
        .with_colors(colors);
    let blades = scene.knife_edges().iter().map(|e| {
        let b = &s.bodies[e.body];
        let half = BLADE_HALF_LENGTH * rotate(b.angle, e.blade);
        let p = b.point(e.point);
        [point(&(p - half)), point(&(p + half))]
    });
    let blades = LineStrips2D::new(blades)
        .with_radii([Radius::new_ui_points(BLADE_RADIUS)])
        .with_colors([reaction_color(method)]);
    let joints = (scene.revolutes().iter()).map(|r| world(&s.bodies[r.bodies[0]], r.anchors[0]));
    let joints = Points2D::new(joints)
        .with_radii([Radius::new_ui_points(0.7 * MASS_RADIUS)])
        .with_colors([reaction_color(method)]);
    let springs = scene.springs().iter().map(|sp| {
        let [a, b] = sp.bodies.map(|i| &s.bodies[i]);
        [world(a, sp.anchors[0]), world(b, sp.anchors[1])]
    });
    let springs = LineStrips2D::new(springs)
        .with_radii([Radius::new_ui_points(0.6 * ROD_RADIUS)])
        .with_colors([color]);
    let names: Vec<String> = match pen.labelled {
        true => scene.bodies().iter().map(|b| b.name.clone()).collect(),
        false => Vec::new(),
    };
    let centres = Points2D::new(s.bodies.iter().map(|b| point(&b.position)))
        .with_radii([Radius::new_ui_points(0.6 * MASS_RADIUS)])
        .with_colors([color])
        .with_labels(names);
    for (entity, archetype) in [
        ("outlines", &outlines as &dyn rerun::AsComponents),
        ("blades", &blades),
        ("joints", &joints),
        ("springs", &springs),
        ("centres", &centres),
    ] {
        rec.log(format!("world/{method}/{entity}"), archetype)
            .map_err(rerun_error)?;
    }
    Ok(())
}

/// The new pieces of the dynamic bodies' paths: from the previous sample's centres to these.
fn log_trajectory_segments(
    rec: &RecordingStream,
    pen: Pen,
    scene: &BodiesScene,
    from: &BodiesState,
    to: &BodiesState,
) -> Result<(), String> {
    let pieces = (scene.dynamic_bodies().iter()).map(|&i| {
        [
            point(&from.bodies[i].position),
            point(&to.bodies[i].position),
        ]
    });
    let segments = LineStrips2D::new(pieces)
        .with_radii([Radius::new_ui_points(TRAJECTORY_RADIUS)])
        .with_colors([pen.color]);
    rec.log(trajectory_path(pen.name, TRAJECTORIES[0]), &segments)
        .map_err(rerun_error)
}
