//! How the recording is drawn in the viewer, read back from the file: the world view's y axis
//! up (a floor whose normal is +y below the fork), the time panel on the `time` timeline in
//! seconds, and each method named once, apart from the others and from the motion.

use rerun::blueprint::components::{TimelineName as PanelTimeline, ViewClass, ViewOrigin};
use rerun::components::{LineStrip2D, Position2D, Scale3D, Text, Translation3D};
use rerun::external::re_sdk_types::blueprint::archetypes::{TimePanelBlueprint, ViewBlueprint};
use rerun::time::TimeType;
use rerun::{
    Component, ComponentIdentifier, EntityPath, LineStrips2D, Points2D, StoreId, StoreKind,
    TimelineName, Transform3D,
};

use super::rrd::{Decoded, TempDir, decode, run, write};
use crate::common::{PAPER, scenario, text};

/// The paper's fork over 1 s with wall.toml's floor at y = −1.2 (normal +y): M1's disk
/// (r = 0.1) strikes it at t = 0.63.
fn floor_scene() -> nhfork::scenario::Scenario {
    let top = "name = \"floor\"\ndescription = \"a floor below the fork\"\nduration = 1.0\n\
               dt = 0.001\nsample_every = 0.01\n\
               methods = [\"chaplygin\", \"rapier-geometric-f64\", \"rapier-projection-f32\"]\n\
               reference = \"chaplygin\"\n\n[bodies]\nm1 = 1.0\nm2 = 1.0\nr1 = 0.1\nr2 = 0.1\n";
    let rest =
        "[[walls]]\npoint = [0.0, -1.2]\nnormal = [0.0, 1.0]\n\n[contacts]\nrestitution = 1.0";
    scenario(&text(PAPER, top, rest))
}

fn blueprint_store(file: &Decoded) -> StoreId {
    let store = file
        .stores
        .iter()
        .find(|s| s.store_id.kind() == StoreKind::Blueprint);
    store.expect("a blueprint").store_id.clone()
}

/// Every value of one component of an entity, static or not, in the order logged.
fn values<C: Component>(
    file: &Decoded,
    store: &StoreId,
    entity: &EntityPath,
    component: ComponentIdentifier,
) -> Vec<C> {
    file.chunks_of(store)
        .filter(|c| c.entity_path() == entity)
        .flat_map(|c| {
            c.iter_component::<C>(component)
                .flat_map(|v| v.to_vec())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The origin of the blueprint's one 2D view.
fn world_view_origin(file: &Decoded) -> EntityPath {
    let store = blueprint_store(file);
    let class = ViewBlueprint::descriptor_class_identifier().component;
    let chunk = file
        .chunks_of(&store)
        .find(|c| {
            c.iter_component::<ViewClass>(class)
                .any(|v| v.iter().any(|v| v.as_str() == "2D"))
        })
        .expect("a 2D view");
    let origin = ViewBlueprint::descriptor_space_origin().component;
    let origins: Vec<ViewOrigin> = chunk
        .iter_component::<ViewOrigin>(origin)
        .flat_map(|v| v.to_vec())
        .collect();
    assert_eq!(origins.len(), 1, "one origin");
    EntityPath::from(origins[0].0.0.as_str())
}

/// How the world view maps an entity's coordinates on the screen, whose y points down: the
/// product of the scales of the transforms on the path from the view's origin (excluded: its
/// own transform places it in its parent) down to the entity. Each of them must be a pure
/// scale, so that the screen's coordinates are (sx x, sy y).
fn screen_scale(file: &Decoded, store: &StoreId, origin: &EntityPath, entity: &str) -> [f32; 2] {
    let entity = EntityPath::from(entity);
    assert!(entity.is_descendant_of(origin), "{entity} is in the view");
    let (scale, translation) = (
        Transform3D::descriptor_scale().component,
        Transform3D::descriptor_translation().component,
    );
    let mut factor = [1.0f32; 2];
    let mut path = entity.clone();
    while &path != origin {
        assert!(values::<Translation3D>(file, store, &path, translation).is_empty());
        let scales = values::<Scale3D>(file, store, &path, scale);
        assert!(scales.len() <= 1, "{path}: one static transform");
        if let Some(s) = scales.first() {
            factor = [factor[0] * s.0.0[0], factor[1] * s.0.0[1]];
        }
        path = path.parent().expect("below the origin");
    }
    factor
}

#[test]
fn a_floor_with_normal_up_is_drawn_below_the_fork() {
    let dir = TempDir::new("y-up");
    let path = dir.join("floor.rrd");
    let (scenario_run, metrics) = run(&floor_scene());
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-floor");
    let origin = world_view_origin(&file);
    assert!(
        origin.is_root(),
        "{origin}: the view sees `world`'s transform"
    );

    // The floor's line, as drawn.
    let floor = values::<LineStrip2D>(
        &file,
        &store,
        &EntityPath::from("world/walls"),
        LineStrips2D::descriptor_strips().component,
    );
    assert_eq!(floor.len(), 1, "one wall");
    let [fx, fy] = screen_scale(&file, &store, &origin, "world/walls");
    assert!(fx > 0.0, "x is not mirrored");
    let floor_screen_y: Vec<f32> = floor[0].0.iter().map(|p| fy * p.y()).collect();
    assert!(
        floor_screen_y.iter().all(|&y| y == floor_screen_y[0]),
        "level"
    );

    // Every method's masses at every sample: above the floor on the screen (smaller y, as the
    // screen's y points down), by at least the disks' radius 0.1 less M1's touching.
    for r in &scenario_run.runs {
        let entity = format!("world/{}/masses", r.method.name);
        let [mx, my] = screen_scale(&file, &store, &origin, &entity);
        assert_eq!([mx, my], [fx, fy], "{entity}: drawn in the floor's frame");
        let masses = values::<Position2D>(
            &file,
            &store,
            &EntityPath::from(entity.as_str()),
            Points2D::descriptor_positions().component,
        );
        assert_eq!(masses.len(), 2 * r.samples.len(), "{entity}");
        let lowest = masses
            .iter()
            .map(|p| my * p.y())
            .fold(f32::NEG_INFINITY, f32::max);
        // Measured: M1's centre reaches y = −1.1 (its disk touches), 0.1 above the floor.
        assert!(lowest < floor_screen_y[0] - 0.09, "{entity}: {lowest}");
    }
}

#[test]
fn the_time_panel_opens_on_time_in_seconds() {
    let dir = TempDir::new("time-panel");
    let path = dir.join("floor.rrd");
    write(&path, &[run(&floor_scene())]);
    let file = decode(&path);
    let panel = values::<PanelTimeline>(
        &file,
        &blueprint_store(&file),
        &EntityPath::from("time_panel"),
        TimePanelBlueprint::descriptor_timeline().component,
    );
    assert_eq!(
        panel.iter().map(|t| t.0.as_str()).collect::<Vec<_>>(),
        ["time"]
    );
    let store = file.recording("nhfork-floor");
    let time = TimelineName::from_static_str("time");
    let temporal: Vec<_> = file.chunks_of(&store).filter(|c| !c.is_static()).collect();
    assert!(!temporal.is_empty());
    for chunk in temporal {
        let timeline = chunk.timelines().get(&time).expect("on `time`");
        assert_eq!(timeline.timeline().typ(), TimeType::DurationNs, "seconds");
    }
}

/// Every label text logged at an entity, whatever its archetype.
fn labels(file: &Decoded, store: &StoreId, entity: &EntityPath) -> Vec<String> {
    let mut texts = Vec::new();
    for chunk in file.chunks_of(store).filter(|c| c.entity_path() == entity) {
        for (id, _) in chunk.components().iter() {
            if id.as_str().ends_with(":labels") {
                texts.extend(
                    chunk
                        .iter_component::<Text>(*id)
                        .flat_map(|v| v.iter().map(|t| t.as_str().to_owned()).collect::<Vec<_>>()),
                );
            }
        }
    }
    texts
}

#[test]
fn each_method_is_named_once_beside_the_motion() {
    let dir = TempDir::new("legend");
    let path = dir.join("floor.rrd");
    let (scenario_run, metrics) = run(&floor_scene());
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-floor");
    let names: Vec<&str> = scenario_run.runs.iter().map(|r| r.method.name).collect();

    // The legend names every method once, in order; no other entity names one.
    let legend = EntityPath::from("world/legend");
    assert_eq!(labels(&file, &store, &legend), names);
    for entity in file.entity_paths(&store) {
        let entity = EntityPath::from(entity.as_str());
        if entity != legend {
            let texts = labels(&file, &store, &entity);
            assert!(
                texts.iter().all(|t| !names.contains(&t.as_str())),
                "{entity}"
            );
        }
    }
    // The point labels (M1, M2, R1, R2) on the first method only, so that they do not pile up.
    for (k, name) in names.iter().enumerate() {
        let masses = labels(
            &file,
            &store,
            &EntityPath::from(format!("world/{name}/masses")),
        );
        let reactions = labels(
            &file,
            &store,
            &EntityPath::from(format!("world/{name}/reaction")),
        );
        let expected = if k == 0 {
            scenario_run.runs[0].samples.len()
        } else {
            0
        };
        assert_eq!(masses.len(), 2 * expected, "{name}");
        assert!(masses.chunks(2).all(|p| p == ["M1", "M2"]), "{name}");
        assert!(k == 0 || reactions.is_empty(), "{name}");
        assert!(reactions.chunks(2).all(|p| p == ["R1", "R2"]), "{name}");
    }

    assert_legend_clear(&file, &store, &legend, names.len());
}

/// Every point and line vertex drawn under `world/`, but the legend's and the bounds' (which
/// draw nothing).
fn drawn_points(file: &Decoded, store: &StoreId) -> Vec<[f32; 2]> {
    let left_out = ["/world/legend", "/world/bounds"];
    let entities = file.entity_paths(store).into_iter();
    let drawn = entities.filter(|p| p.starts_with("/world/") && !left_out.contains(&p.as_str()));
    let mut points = Vec::new();
    for entity in drawn {
        let entity = EntityPath::from(entity.as_str());
        let strips = LineStrips2D::descriptor_strips().component;
        for strip in values::<LineStrip2D>(file, store, &entity, strips) {
            points.extend(strip.0.iter().map(|v| v.0));
        }
        let positions = Points2D::descriptor_positions().component;
        let at = values::<Position2D>(file, store, &entity, positions);
        points.extend(at.iter().map(|p| p.0.0));
    }
    points
}

/// One bar per method, level, equally spaced from the top down, right of everything the motion
/// and the walls draw: no name covers a body, a path or another name.
fn assert_legend_clear(file: &Decoded, store: &StoreId, legend: &EntityPath, methods: usize) {
    let bars = values::<LineStrip2D>(
        file,
        store,
        legend,
        LineStrips2D::descriptor_strips().component,
    );
    assert_eq!(bars.len(), methods);
    let level = |b: &LineStrip2D| b.0.iter().all(|p| p.y() == b.0[0].y());
    assert!(bars.iter().all(level), "level");
    let ys: Vec<f32> = bars.iter().map(|b| b.0[0].y()).collect();
    let gaps: Vec<f32> = ys.windows(2).map(|w| w[0] - w[1]).collect();
    let even = |g: &f32| (g - gaps[0]).abs() < 1e-5 && *g > 0.0;
    assert!(gaps.iter().all(even), "{gaps:?}");

    let drawn = drawn_points(file, store);
    let left = bars
        .iter()
        .flat_map(|b| b.0.iter().map(|p| p.x()))
        .fold(f32::INFINITY, f32::min);
    let right = drawn.iter().map(|p| p[0]).fold(f32::NEG_INFINITY, f32::max);
    // The disks' radius (0.1) beyond the rightmost centre or line end.
    assert!(
        left > right + 0.1,
        "legend at {left}, the scene up to {right}"
    );
    // In the headless screenshots (1600 x 1000) the rows of box.toml came out 40 points apart
    // for names 20 points tall. Here the gap is 0.44 of the drawn height (measured); a twentieth
    // is the least that keeps the names apart in a view of that size.
    let (low, high) = drawn
        .iter()
        .map(|p| p[1])
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    let gap = gaps.first().copied().unwrap_or(f32::INFINITY);
    println!("legend: row gap / drawn height {:.3}", gap / (high - low));
    assert!(gap > (high - low) / 20.0, "{gap} of {}", high - low);
}

#[test]
fn the_first_fit_of_the_view_holds_the_whole_motion() {
    let dir = TempDir::new("bounds");
    let path = dir.join("floor.rrd");
    let (scenario_run, metrics) = run(&floor_scene());
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-floor");

    // The static drawings come before any sample, so the viewer has them at its first fit.
    let order: Vec<bool> = file
        .chunks_of(&store)
        .filter(|c| c.entity_path().to_string().starts_with("/world"))
        .map(|c| c.is_static())
        .collect();
    let first_sample = order.iter().position(|s| !s).expect("samples");
    assert!(order[first_sample..].iter().all(|s| !s), "{order:?}");

    // And the bounds' corners hold every mass of every method at every sample.
    let corners = values::<Position2D>(
        &file,
        &store,
        &EntityPath::from("world/bounds"),
        Points2D::descriptor_positions().component,
    );
    assert_eq!(corners.len(), 2);
    let (lo, hi) = (corners[0].0.0, corners[1].0.0);
    for r in &scenario_run.runs {
        for s in r.samples.iter().filter_map(|s| s.fork_state()) {
            for p in [s.r1, s.r2] {
                let (x, y) = (p.x as f32, p.y as f32);
                assert!(lo[0] <= x && x <= hi[0] && lo[1] <= y && y <= hi[1], "{p}");
            }
        }
    }
}
