//! Planar bodies in the recording, under `world/<method>/`:
//!
//! - `outlines`: each body's outline, turning with it: its disk (with a spoke) where it has
//!   one, else a box about its centre of mass holding its blade points and anchors, padded,
//!   at least [`MIN_ASPECT`] as wide as long and [`MIN_SIZE`] of the scene's largest, so that
//!   a trailer is a box and not a stick, and a fixed pivot is seen ([`Shapes`]); a fixed body
//!   in grey, its box crossed;
//! - `blades`: each knife edge, a thick segment through its point along its blade, half as
//!   long as its body along the blade ([`BLADE_FRACTION`]);
//! - `joints`: each revolute's anchor, as a point;
//! - `springs`: each spring, a thin segment between its anchors;
//! - `centres`: each body's centre of mass;
//! - `names`: on the first method only, each body's name beside its outline, on alternate
//!   sides by body index and in a light grey whatever the method's colour: at the centres,
//!   the names of a train's bodies covered each other and the blades (seen in the headless
//!   screenshots of train.toml);
//! - `trajectory/centres`: one segment per dynamic body per sample, from the previous one
//!   (shown from the beginning to the cursor, as the fork's); `trajectory/recent_centres`
//!   instead in a busy run, shown over the last 2 s (the module `rrd`'s docs give the rule).
//!
//! [`drawn_points`] gives what these draw, so that the view's first fit holds it all.

use nalgebra::Vector2;
use rerun::components::Radius;
use rerun::{Color, LineStrips2D, Points2D, RecordingStream};

use super::{
    MASS_RADIUS, Pen, ROD_RADIUS, TRAJECTORY_RADIUS, Trail, point, reaction_color, rerun_error,
    trajectory_path,
};
use crate::bodies::{BodiesScene, BodiesState, BodyState, KnifeEdge, rotate};
use crate::method::Sample;

/// The trajectories a bodies method draws: whole ([`super::Trail::Whole`]).
pub(super) const TRAJECTORIES: [&str; 1] = ["centres"];

/// The same, where only their recent pieces are shown ([`super::Trail::Recent`]).
pub(super) const RECENT_TRAJECTORIES: [&str; 1] = ["recent_centres"];

/// The blade is drawn this much thicker than the outline.
const BLADE_RADIUS: f32 = 2.5 * ROD_RADIUS;

/// Half a blade's drawn length, as a fraction of its body's half-size along the blade.
const BLADE_FRACTION: f64 = 0.5;

/// The padding of a box round the body's points, in metres.
const PADDING: f64 = 0.06;

/// A box's half-size across its points' line is at least this fraction of its half-size
/// along it (the sleigh's outline is at least half as wide as long; a trailer is slimmer).
const MIN_ASPECT: f64 = 0.3;

/// A box's half-sizes are at least this fraction of the largest half-size in the scene.
const MIN_SIZE: f64 = 0.25;

/// A name sits this far beyond its body's outline, as a fraction of the radius of the motion's
/// extent (which the view fits, so that the names clear the outlines at any scene's size;
/// within the bodies' margin of the view, 0.3 of it).
const NAME_GAP: f64 = 0.2;

/// The names' colour, legible on the dark view whatever the method's (chaplygin's is grey).
const NAME_RGB: [u8; 3] = [225, 225, 225];

/// The colour of fixed bodies.
const FIXED_RGB: [u8; 3] = [150, 150, 150];

/// Segments of a disk's drawn circle.
const CIRCLE_SEGMENTS: usize = 32;

/// How a body is drawn in its body frame, about its centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// Its disk collider, of this radius.
    Disk(f64),
    /// A box of these half-sizes.
    Box(Vector2<f64>),
}

impl Shape {
    /// The half-sizes of the shape's bounding box in the body frame.
    fn half(&self) -> Vector2<f64> {
        match *self {
            Shape::Disk(r) => Vector2::repeat(r),
            Shape::Box(h) => h,
        }
    }
}

/// Every body's shape, sized together so that none is lost beside the others.
#[derive(Clone, Debug, PartialEq)]
struct Shapes(Vec<Shape>);

impl Shapes {
    /// The shapes of a scene's bodies: disks and box colliders as they are; boxes round each
    /// other body's blade
    /// points and anchors (symmetric about the centre of mass), padded, then widened to
    /// [`MIN_ASPECT`] and raised to [`MIN_SIZE`] of the largest.
    fn of(scene: &BodiesScene) -> Self {
        let shapes: Vec<Shape> = (0..scene.bodies().len())
            .map(|i| match scene.bodies()[i].radius {
                Some(r) => Shape::Disk(r),
                None => Shape::Box(own_box(scene, i)),
            })
            .collect();
        let largest = shapes.iter().map(|s| s.half().max()).fold(0.0, f64::max);
        let floor = Vector2::repeat(MIN_SIZE * largest);
        // A box collider is drawn as it is.
        let collider = |i: usize| scene.bodies()[i].half_extents.map(Shape::Box);
        Self(
            (shapes.into_iter().enumerate())
                .map(|(i, s)| match s {
                    Shape::Box(h) => collider(i).unwrap_or(Shape::Box(h.sup(&floor))),
                    disk => disk,
                })
                .collect(),
        )
    }

    /// Body `i`'s half-sizes in its body frame.
    fn half_size(&self, i: usize) -> Vector2<f64> {
        self.0[i].half()
    }

    /// Body `i`'s outline in its body frame: its disk with a spoke from the centre (to show
    /// its turn), or its box, closed, crossed for a fixed body.
    fn outline(&self, i: usize, fixed: bool) -> Vec<Vector2<f64>> {
        match self.0[i] {
            Shape::Disk(r) => {
                let rim = (0..=CIRCLE_SEGMENTS).map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
                    r * Vector2::new(a.cos(), a.sin())
                });
                [Vector2::zeros()].into_iter().chain(rim).collect()
            }
            Shape::Box(h) => {
                let corner = |sx: f64, sy: f64| Vector2::new(sx * h.x, sy * h.y);
                let (lo, hi) = (corner(-1.0, -1.0), corner(1.0, 1.0));
                let (right, left) = (corner(1.0, -1.0), corner(-1.0, 1.0));
                let mut strip = vec![lo, right, hi, left, lo];
                if fixed {
                    // Both diagonals: the box, then lo → hi, back along the edge, right → left.
                    strip.extend([hi, right, left]);
                }
                strip
            }
        }
    }

    /// Half the drawn length of a knife edge's blade: [`BLADE_FRACTION`] of its body's
    /// half-size along the blade.
    fn blade_half_length(&self, edge: &KnifeEdge) -> f64 {
        let h = self.half_size(edge.body);
        BLADE_FRACTION * (edge.blade.x.abs() * h.x + edge.blade.y.abs() * h.y)
    }

    /// Where body `i`'s name goes in its body frame: `gap` beyond its outline across its x
    /// axis, on +y for even indices and −y for odd ones, so that the names of a chain alternate.
    fn name_offset(&self, i: usize, gap: f64) -> Vector2<f64> {
        let side = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
        Vector2::new(0.0, side * (self.half_size(i).y + gap))
    }
}

/// Body `i`'s box half-sizes before they are sized with the others: symmetric about the centre
/// of mass, holding its blade points and anchors, padded and widened to [`MIN_ASPECT`].
fn own_box(scene: &BodiesScene, i: usize) -> Vector2<f64> {
    let edges = (scene.knife_edges().iter().filter(|e| e.body == i)).map(|e| e.point);
    let joints = (scene.revolutes().iter()).flat_map(|r| anchors_on(r.bodies, r.anchors, i));
    let springs = (scene.springs().iter()).flat_map(|s| anchors_on(s.bodies, s.anchors, i));
    let reach = edges
        .chain(joints)
        .chain(springs)
        .fold(Vector2::zeros(), |a, p| a.sup(&p.abs()));
    let h = reach + Vector2::repeat(PADDING);
    Vector2::new(h.x.max(MIN_ASPECT * h.y), h.y.max(MIN_ASPECT * h.x))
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

/// What the bodies draw at a state, in world coordinates: the outlines' vertices and the blades'
/// ends (the names stand off by a share of the extent these make, within its margin).
pub(super) fn drawn_points(scene: &BodiesScene, s: &BodiesState) -> Vec<Vector2<f64>> {
    let shapes = Shapes::of(scene);
    let fixed = |i: usize| scene.bodies()[i].fixed;
    let outlines = (0..s.bodies.len()).flat_map(|i| {
        let b = &s.bodies[i];
        (shapes.outline(i, fixed(i)).into_iter()).map(move |p| b.point(p))
    });
    let blades = scene
        .knife_edges()
        .iter()
        .flat_map(|e| blade_ends(&shapes, s, e));
    outlines.chain(blades).collect()
}

/// The two ends of a knife edge's drawn blade, in world coordinates.
fn blade_ends(shapes: &Shapes, s: &BodiesState, e: &KnifeEdge) -> [Vector2<f64>; 2] {
    let b = &s.bodies[e.body];
    let half = shapes.blade_half_length(e) * rotate(b.angle, e.blade);
    let p = b.point(e.point);
    [p - half, p + half]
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
    let shapes = Shapes::of(scene);
    log_bodies(rec, pen, scene, &shapes, state)?;
    if pen.labelled {
        log_names(rec, pen, scene, &shapes, state)?;
    }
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
    shapes: &Shapes,
    s: &BodiesState,
) -> Result<(), String> {
    let (method, color) = (pen.name, pen.color);
    let world = |b: &BodyState, p: Vector2<f64>| point(&b.point(p));
    let outlines = scene.bodies().iter().zip(&s.bodies).enumerate();
    let outlines = outlines.map(|(i, (body, b))| {
        let strip = shapes.outline(i, body.fixed).into_iter();
        strip.map(|p| world(b, p)).collect::<Vec<_>>()
    });
    let [r, g, b] = FIXED_RGB;
    let grey = Color::from_rgb(r, g, b);
    let colors = (scene.bodies().iter()).map(|b| if b.fixed { grey } else { color });
    let outlines = LineStrips2D::new(outlines)
        .with_radii([Radius::new_ui_points(ROD_RADIUS)])
        .with_colors(colors);
    let blades = (scene.knife_edges().iter()).map(|e| blade_ends(shapes, s, e).map(|p| point(&p)));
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
    let centres = Points2D::new(s.bodies.iter().map(|b| point(&b.position)))
        .with_radii([Radius::new_ui_points(0.6 * MASS_RADIUS)])
        .with_colors([color]);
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

/// Each body's name beside its outline ([`Shapes::name_offset`]), as a label on a point that
/// draws nothing.
fn log_names(
    rec: &RecordingStream,
    pen: Pen,
    scene: &BodiesScene,
    shapes: &Shapes,
    s: &BodiesState,
) -> Result<(), String> {
    let gap = NAME_GAP * pen.reach;
    let at = s.bodies.iter().enumerate();
    let at = at.map(|(i, b)| point(&b.point(shapes.name_offset(i, gap))));
    let names = Points2D::new(at)
        .with_radii([Radius::new_ui_points(0.0)])
        .with_colors([Color::from_rgb(NAME_RGB[0], NAME_RGB[1], NAME_RGB[2])])
        .with_labels(scene.bodies().iter().map(|b| b.name.clone()))
        .with_show_labels(true);
    rec.log(format!("world/{}/names", pen.name), &names)
        .map_err(rerun_error)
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
    let what = match pen.trail {
        Trail::Whole => TRAJECTORIES[0],
        Trail::Recent => RECENT_TRAJECTORIES[0],
    };
    rec.log(trajectory_path(pen.name, what), &segments)
        .map_err(rerun_error)
}
