//! Planar bodies in the Rerun recording, read back: each method's entities with one instance
//! per body, knife edge, revolute and spring, the paths, the bodies' metrics, the blueprint's
//! trajectories and the footer; and what the viewer shows: boxes that hold their blades, the
//! names clear of the bodies, the fixed pivot drawn, the first fit holding everything drawn and
//! the legend's rows apart beside it.

use std::collections::BTreeSet;

use nalgebra::Vector2;
use nhfork::bodies::{BodiesState, BodyState, rotate};
use nhfork::run::ScenarioRun;
use nhfork::scenario::Scenario;
use rerun::components::{LineStrip2D, Position2D, Scalar, Text};
use rerun::datatypes::TimeRangeBoundary;
use rerun::external::re_sdk_types::blueprint::archetypes::VisibleTimeRanges;
use rerun::log::Chunk;
use rerun::{Component, ComponentIdentifier, LineStrips2D, Points2D, Scalars, StoreId, StoreKind};

use super::rrd::{Decoded, TempDir, decode, run, write};

/// The methods of the short scenes: the reference and two of rapier's, one in f32.
const METHODS: [&str; 3] = ["chaplygin", "rapier-geometric-f64", "rapier-projection-f32"];

/// The metrics a bodies recording has.
const METRICS: [&str; 4] = ["position_error", "knife_edges", "joint_gap", "energy_drift"];

/// A file of comparisons/ over 0.2 s, with [`METHODS`].
fn short(file: &str) -> Scenario {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("comparisons")
        .join(file);
    let text = std::fs::read_to_string(&path).expect(file);
    let text = text.replace("duration = 5.0", "duration = 0.2");
    let s = Scenario::parse(&text, file).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.duration, 0.2, "{file}: its duration line changed");
    s.with_methods(METHODS.to_vec())
}

fn expected_entities(run: &ScenarioRun) -> BTreeSet<String> {
    let mut paths =
        BTreeSet::from(["log", "world", "world/legend", "world/bounds"].map(str::to_owned));
    for (k, r) in run.runs.iter().enumerate() {
        let m = r.method.name;
        for leaf in ["outlines", "blades", "joints", "springs", "centres"] {
            paths.insert(format!("world/{m}/{leaf}"));
        }
        paths.insert(format!("world/{m}/trajectory/centres"));
        if k == 0 {
            paths.insert(format!("world/{m}/names"));
        }
        for metric in METRICS {
            paths.insert(format!("metrics/{metric}/{m}"));
        }
    }
    paths
}

/// The values of one component of an entity at each sample, in step order.
fn rows<C: Component>(
    file: &Decoded,
    store: &StoreId,
    entity: &str,
    c: ComponentIdentifier,
) -> Vec<Vec<C>> {
    file.rows::<C>(store, entity, c)
        .into_iter()
        .map(|(_, _, v)| v)
        .collect()
}

fn strips(file: &Decoded, store: &StoreId, entity: &str) -> Vec<Vec<Vec<Vector2<f64>>>> {
    let c = LineStrips2D::descriptor_strips().component;
    let as_points = |s: &LineStrip2D| s.0.iter().map(|p| v(p.x(), p.y())).collect();
    (rows::<LineStrip2D>(file, store, entity, c).iter())
        .map(|row| row.iter().map(as_points).collect())
        .collect()
}

fn positions(file: &Decoded, store: &StoreId, entity: &str) -> Vec<Vec<Vector2<f64>>> {
    let c = Points2D::descriptor_positions().component;
    (rows::<Position2D>(file, store, entity, c).iter())
        .map(|row| row.iter().map(|p| v(p.x(), p.y())).collect())
        .collect()
}

fn v(x: f32, y: f32) -> Vector2<f64> {
    Vector2::new(f64::from(x), f64::from(y))
}

/// A drawn point in body `b`'s frame.
fn in_frame(b: &BodyState, p: Vector2<f64>) -> Vector2<f64> {
    rotate(-b.angle, p - b.position)
}

/// The half-sizes of a box outline drawn round body `b` (its first four corners, body frame).
fn box_half(b: &BodyState, outline: &[Vector2<f64>]) -> Vector2<f64> {
    (outline[..4].iter()).fold(Vector2::zeros(), |h, p| h.sup(&in_frame(b, *p).abs()))
}

/// Writes a short run of `file` and reads it back.
fn recorded(file: &str, dir: &TempDir) -> (Scenario, ScenarioRun, Decoded) {
    let s = short(file);
    let (scenario_run, metrics) = run(&s);
    let path = dir.join(&format!("{file}.rrd"));
    write(&path, &[(scenario_run.clone(), metrics)]);
    (s, scenario_run, decode(&path))
}

#[test]
fn a_bodies_recording_holds_each_body_edge_joint_spring_and_path_with_its_metrics() {
    let dir = TempDir::new("bodies");
    let (s, scenario_run, file) = recorded("train.toml", &dir);
    let store = file.recording("nhfork-train");
    let entities: BTreeSet<String> = (file.entity_paths(&store).into_iter())
        .filter(|p| !p.starts_with("/__"))
        .map(|p| p.trim_start_matches('/').to_owned())
        .collect();
    assert_eq!(entities, expected_entities(&scenario_run));
    let scene = &s.bodies().scene;
    let counts = [
        ("outlines", scene.bodies().len()),
        ("blades", scene.knife_edges().len()),
        ("springs", scene.springs().len()),
    ];
    assert_eq!(counts.map(|c| c.1), [4, 4, 1], "the train's");
    for r in &scenario_run.runs {
        let name = r.method.name;
        let samples = r.samples.len();
        for (leaf, n) in counts {
            let drawn = strips(&file, &store, &format!("world/{name}/{leaf}"));
            assert_eq!(drawn.len(), samples, "{name} {leaf}");
            assert!(drawn.iter().all(|row| row.len() == n), "{name} {leaf}");
        }
        for (leaf, n) in [("joints", scene.revolutes().len()), ("centres", 4)] {
            let drawn = positions(&file, &store, &format!("world/{name}/{leaf}"));
            assert_eq!(drawn.len(), samples, "{name} {leaf}");
            assert!(drawn.iter().all(|row| row.len() == n), "{name} {leaf}");
        }
        // One segment per dynamic body per sample after the first, from the previous centre.
        let paths = strips(&file, &store, &format!("world/{name}/trajectory/centres"));
        assert_eq!(paths.len(), samples - 1, "{name}");
        assert!(paths.iter().all(|row| row.len() == 4), "{name}");
        let before: &BodiesState = r.samples[samples - 2].bodies_state().unwrap();
        let last: &BodiesState = r.samples[samples - 1].bodies_state().unwrap();
        for (i, segment) in paths.last().unwrap().iter().enumerate() {
            // f32 rounding of positions about 2 m: measured 6e-8; bound 1e-6.
            assert!(
                (segment[0] - before.bodies[i].position).norm() < 1e-6,
                "{name} {i}"
            );
            assert!(
                (segment[1] - last.bodies[i].position).norm() < 1e-6,
                "{name} {i}"
            );
        }
        for metric in ["knife_edges", "joint_gap"] {
            let c = Scalars::descriptor_scalars().component;
            let series = rows::<Scalar>(&file, &store, &format!("metrics/{metric}/{name}"), c);
            assert_eq!(series.len(), samples, "{name} {metric}");
        }
    }
    assert_footer(&file);
    assert_eq!(
        overridden(&file),
        METHODS.map(|m| format!("{m}/trajectory/centres")).into()
    );
}

/// The blueprint's chunks that override a visible time range, with that component.
fn range_overrides(file: &Decoded) -> (Vec<&Chunk>, ComponentIdentifier) {
    let blueprint = file
        .stores
        .iter()
        .find(|s| s.store_id.kind() == StoreKind::Blueprint);
    let store = &blueprint.expect("a blueprint").store_id;
    let ranges = VisibleTimeRanges::descriptor_ranges().component;
    let chunks = file.chunks_of(store);
    (
        chunks
            .filter(|c| c.components().contains_component(ranges))
            .collect(),
        ranges,
    )
}

/// The trajectories with a visible-time-range override in the blueprint.
fn overridden(file: &Decoded) -> BTreeSet<String> {
    (range_overrides(file).0.into_iter())
        .map(|c| {
            let path = c.entity_path().to_string();
            let at =
                path.find("/overrides/world/").expect("an override") + "/overrides/world/".len();
            path[at..].trim_end_matches("/visualizers").to_owned()
        })
        .collect()
}

/// The decoder read to the end, and the footer lists every store with data.
fn assert_footer(file: &Decoded) {
    assert_eq!(
        file.bytes_read, file.file_len,
        "the decoder read to the end"
    );
    let in_footer: BTreeSet<StoreId> = file.manifests.iter().map(|m| m.store_id.clone()).collect();
    let with_data: BTreeSet<StoreId> = file.chunks.iter().map(|(s, _)| s.clone()).collect();
    assert_eq!(in_footer.len(), 2, "the recording and the blueprint");
    assert_eq!(in_footer, with_data);
}

/// Every value of one component of an entity, static or not.
fn all_values<C: Component>(
    file: &Decoded,
    store: &StoreId,
    entity: &str,
    c: ComponentIdentifier,
) -> Vec<C> {
    let entity = rerun::EntityPath::from(entity);
    (file.chunks_of(store).filter(|k| k.entity_path() == &entity))
        .flat_map(|k| {
            k.iter_component::<C>(c)
                .flat_map(|v| v.to_vec())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Every vertex and point drawn under `world/` but the legend's and the bounds'.
fn drawn(file: &Decoded, store: &StoreId) -> Vec<Vector2<f64>> {
    let left_out = ["/world/legend", "/world/bounds"];
    let mut points = Vec::new();
    for entity in file.entity_paths(store) {
        if !entity.starts_with("/world/") || left_out.contains(&entity.as_str()) {
            continue;
        }
        let strips = LineStrips2D::descriptor_strips().component;
        for strip in all_values::<LineStrip2D>(file, store, &entity, strips) {
            points.extend(strip.0.iter().map(|p| v(p.x(), p.y())));
        }
        let at = all_values::<Position2D>(
            file,
            store,
            &entity,
            Points2D::descriptor_positions().component,
        );
        points.extend(at.iter().map(|p| v(p.x(), p.y())));
    }
    points
}

/// The first fit holds everything drawn, and the legend is right of it all, its rows inside
/// the bounds and apart; returns the rows' gap over the bounds' height.
fn assert_view_holds_all(file: &Decoded, store: &StoreId) -> f64 {
    let c = Points2D::descriptor_positions().component;
    let corners = all_values::<Position2D>(file, store, "world/bounds", c);
    let (lo, hi) = (
        v(corners[0].x(), corners[0].y()),
        v(corners[1].x(), corners[1].y()),
    );
    let points = drawn(file, store);
    let inside = |p: &Vector2<f64>| lo.x <= p.x && p.x <= hi.x && lo.y <= p.y && p.y <= hi.y;
    let outside: Vec<_> = points.iter().filter(|p| !inside(p)).collect();
    assert!(
        outside.is_empty(),
        "beyond {lo}..{hi}: {:?}",
        &outside[..outside.len().min(3)]
    );
    let bars = all_values::<LineStrip2D>(
        file,
        store,
        "world/legend",
        LineStrips2D::descriptor_strips().component,
    );
    assert_eq!(bars.len(), METHODS.len());
    let left = (bars
        .iter()
        .flat_map(|b| b.0.iter().map(|p| f64::from(p.x()))))
    .fold(f64::INFINITY, f64::min);
    let right = points.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
    assert!(left > right, "legend at {left}, the scene up to {right}");
    let ys: Vec<f64> = bars.iter().map(|b| f64::from(b.0[0].y())).collect();
    assert!(
        ys.iter().all(|y| lo.y < *y && *y <= hi.y),
        "{ys:?} in {lo}..{hi}"
    );
    // Measured 0.135 on the train and the pendulum. With a margin of 0.5 m the pendulum's was
    // about 0.09 (estimated, not measured), and its names overlapped the next rows in the
    // headless screenshot; the bound sits a fifth under the measured figure.
    let gap = (ys[0] - ys[1]) / (hi.y - lo.y);
    assert!(
        gap > 0.11,
        "the legend's rows {gap:.3} of the bounds' height apart"
    );
    gap
}

#[test]
fn the_bodies_are_boxes_holding_their_blades_with_their_names_clear_and_in_view() {
    let dir = TempDir::new("bodies-view");
    let (s, scenario_run, file) = recorded("train.toml", &dir);
    let store = file.recording("nhfork-train");
    let scene = &s.bodies().scene;
    let names: Vec<String> = scene.bodies().iter().map(|b| b.name.clone()).collect();
    for (k, r) in scenario_run.runs.iter().enumerate() {
        let name = r.method.name;
        let last = r.samples.last().unwrap().bodies_state().unwrap();
        let outlines = strips(&file, &store, &format!("world/{name}/outlines"));
        let outlines = outlines.last().unwrap();
        let blades = strips(&file, &store, &format!("world/{name}/blades"));
        for (e, blade) in scene.knife_edges().iter().zip(blades.last().unwrap()) {
            let b = &last.bodies[e.body];
            let h = box_half(b, &outlines[e.body]);
            // A box, not a stick; the blade inside it, clear of its edges by a tenth of it.
            assert!(
                h.y >= 0.3 * h.x - 1e-6 && h.x >= 0.3 * h.y - 1e-6,
                "{name} {h}"
            );
            for end in blade {
                let q = in_frame(b, *end).abs();
                assert!(
                    q.x < 0.9 * h.x && q.y < 0.9 * h.y,
                    "{name} blade {q} in {h}"
                );
            }
        }
        // The names on the first method only, each beside its body, on no body's box.
        let c = Points2D::descriptor_labels().component;
        let labels = all_values::<Text>(&file, &store, &format!("world/{name}/names"), c);
        if k > 0 {
            assert!(labels.is_empty(), "{name}");
            continue;
        }
        assert_eq!(labels.len(), names.len() * r.samples.len(), "{name}");
        let texts: Vec<&str> = labels.iter().map(|t| t.as_str()).collect();
        assert!(texts.chunks(names.len()).all(|c| c == names), "{name}");
        let at = positions(&file, &store, &format!("world/{name}/names"));
        for p in at.last().unwrap() {
            for (i, b) in last.bodies.iter().enumerate() {
                let (q, h) = (in_frame(b, *p).abs(), box_half(b, &outlines[i]));
                assert!(q.x > h.x || q.y > h.y, "{name}: a name on {}", names[i]);
            }
        }
    }
    let gap = assert_view_holds_all(&file, &store);
    println!("train: legend gap / bounds' height {gap:.3}");
}

#[test]
fn a_fixed_pivot_is_drawn_crossed_in_grey_and_a_small_scene_keeps_its_legend_apart() {
    let dir = TempDir::new("bodies-pivot");
    let (s, scenario_run, file) = recorded("pendulum.toml", &dir);
    let store = file.recording("nhfork-pendulum");
    let scene = &s.bodies().scene;
    let pivot = scene.body_index("pivot").unwrap();
    let bob = scene.body_index("bob").unwrap();
    assert!(scene.bodies()[pivot].fixed && !scene.bodies()[bob].fixed);
    for r in &scenario_run.runs {
        let name = r.method.name;
        let entity = format!("world/{name}/outlines");
        let outlines = strips(&file, &store, &entity);
        assert_eq!(outlines.len(), r.samples.len(), "{name}");
        let last = r.samples.last().unwrap().bodies_state().unwrap();
        let row = outlines.last().unwrap();
        // The box, then both diagonals: 8 vertices; its half-size a quarter of the bob's at least.
        assert_eq!(row[pivot].len(), 8, "{name}");
        assert_eq!(row[pivot][0], row[pivot][4], "{name}: the box is closed");
        let (hp, hb) = (
            box_half(&last.bodies[pivot], &row[pivot]),
            box_half(&last.bodies[bob], &row[bob]),
        );
        assert!(
            hp.min() >= 0.25 * hb.max() - 1e-6,
            "{name}: pivot {hp}, bob {hb}"
        );
        let c = LineStrips2D::descriptor_colors().component;
        let colors = all_values::<rerun::components::Color>(&file, &store, &entity, c);
        assert_eq!(
            colors[pivot].to_array(),
            [150, 150, 150, 255],
            "{name}: grey"
        );
        assert_ne!(colors[bob], colors[pivot], "{name}");
    }
    let gap = assert_view_holds_all(&file, &store);
    println!("pendulum: legend gap / bounds' height {gap:.3}");
}

#[test]
fn a_busy_run_shows_the_last_two_seconds_of_each_path() {
    // The pileup draws 7 methods × 8 bodies' paths, more than the 32 that read well whole.
    let dir = TempDir::new("busy");
    let mut s = crate::common::comparison("pileup.toml");
    s.duration = 0.2;
    let (scenario_run, metrics) = run(&s);
    let path = dir.join("pileup.rrd");
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-pileup");
    for r in &scenario_run.runs {
        let name = r.method.name;
        let recent = strips(
            &file,
            &store,
            &format!("world/{name}/trajectory/recent_centres"),
        );
        assert_eq!(recent.len(), r.samples.len() - 1, "{name}");
        assert!(recent.iter().all(|row| row.len() == 8), "{name}");
        let whole = format!("/world/{name}/trajectory/centres");
        assert!(!file.entity_paths(&store).contains(&whole), "{name}");
    }
    let expected: BTreeSet<String> = (scenario_run.runs.iter())
        .map(|r| format!("{}/trajectory/recent_centres", r.method.name))
        .collect();
    assert_eq!(overridden(&file), expected);
    // From 2 s before the cursor to it: 2e9 ns on `time`, 2 s / dt = 2000 steps on `step`.
    let starts = trail_starts(&file);
    assert_eq!(starts.len(), 2 * expected.len());
    for (timeline, start) in starts {
        let back = if timeline == "time" {
            2_000_000_000
        } else {
            2000
        };
        assert_eq!(
            start,
            TimeRangeBoundary::CursorRelative((-back).into()),
            "{timeline}"
        );
    }
}

/// Each trajectory override's timeline and the start of its range (all end at the cursor).
fn trail_starts(file: &Decoded) -> Vec<(String, TimeRangeBoundary)> {
    let (chunks, ranges) = range_overrides(file);
    (chunks.into_iter())
        .flat_map(|c| {
            c.iter_component::<rerun::blueprint::components::VisibleTimeRange>(ranges)
                .flat_map(|v| v.to_vec())
                .collect::<Vec<_>>()
        })
        .map(|v| {
            assert_eq!(v.range.end, TimeRangeBoundary::AT_CURSOR);
            (v.timeline.as_str().to_owned(), v.range.start)
        })
        .collect()
}

/// A skate launched sideways (its blade skids until t = 3.24): the recording charts the
/// skidding blades' slip angle, atan2(|n · v_P|, |t · v_P|) in degrees, from each sample.
#[test]
fn a_skidding_scene_records_the_slip_angle_of_its_blades() {
    let text = crate::engine::skid::sideways().replace(
        "methods = [\"chaplygin\"]",
        "methods = [\"chaplygin\", \"rapier-geometric-f64\"]",
    );
    let s = Scenario::parse(&text, "skate.toml").unwrap_or_else(|e| panic!("{e}"));
    let dir = TempDir::new("skid");
    let (scenario_run, metrics) = run(&s);
    let path = dir.join("skate.rrd");
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-skate");
    assert_eq!(scenario_run.runs.len(), 2, "the reference and the engine");
    for r in &scenario_run.runs {
        let name = r.method.name;
        let c = Scalars::descriptor_scalars().component;
        let series = rows::<Scalar>(&file, &store, &format!("metrics/slip_angle/{name}"), c);
        assert_eq!(series.len(), r.samples.len(), "{name}");
        for (row, sample) in series.iter().zip(&r.samples) {
            let v = sample.bodies_state().unwrap().bodies[0].velocity;
            let skids = !sample.skidding.is_empty();
            let expected = if skids {
                v.y.abs().atan2(v.x.abs()).to_degrees()
            } else {
                0.0
            };
            // The file keeps the f64: the same figure to the last bit.
            assert!(row[0].0.0 == expected, "{name} at {}", sample.t);
        }
        assert!(series[0][0].0.0 > 30.0, "{name}: it starts skidding at 39°");
    }
    assert_footer(&file);
}
