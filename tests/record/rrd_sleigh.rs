//! The sleigh in the Rerun recording: its entities and their values, its metrics, and the
//! blueprint's charts and trajectories for a file of sleigh runs and for a mixed one.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Vector2;
use nhfork::run::ScenarioRun;
use nhfork::scenario::Scenario;
use nhfork::sleigh::rotate;
use rerun::blueprint::components::{ViewClass, ViewOrigin};
use rerun::components::{LineStrip2D, Position2D};
use rerun::external::re_sdk_types::blueprint::archetypes::{ViewBlueprint, VisibleTimeRanges};
use rerun::{LineStrips2D, Points2D, StoreKind};

use super::rrd::{Decoded, TempDir, decode, run, step_of, write};
use crate::common::{scenario, sleigh_text};

/// The metrics a sleigh recording has.
const SLEIGH_METRICS: [&str; 4] = ["position_error", "blade", "energy_drift", "reaction_error"];

/// The schema's sleigh with its blade point off the blade's line, over 0.5 s.
fn offset_sleigh() -> Scenario {
    let t = sleigh_text(
        "methods = [\"closed-form\", \"chaplygin\", \"mclachlan-perlmutter\"]",
        "",
    )
    .replace("duration = 1.0", "duration = 0.5")
    .replace("blade_point = [-0.5, 0.0]", "blade_point = [-0.5, 0.2]");
    scenario(&t.replace(
        "system = \"sleigh\"",
        "system = \"sleigh\"\nname = \"offset\"",
    ))
}

fn expected_entities(run: &ScenarioRun) -> BTreeSet<String> {
    let mut paths =
        BTreeSet::from(["log", "world", "world/legend", "world/bounds"].map(str::to_owned));
    for r in &run.runs {
        let m = r.method.name;
        for leaf in [
            "body",
            "blade",
            "centre",
            "velocity",
            "reaction",
            "trajectory/centre",
            "trajectory/blade_point",
        ] {
            paths.insert(format!("world/{m}/{leaf}"));
        }
        for metric in SLEIGH_METRICS {
            paths.insert(format!("metrics/{metric}/{m}"));
        }
    }
    paths
}

fn close(a: [f32; 2], b: Vector2<f64>) -> bool {
    (f64::from(a[0]) - b.x).abs() <= 1e-6 * b.x.abs().max(1.0)
        && (f64::from(a[1]) - b.y).abs() <= 1e-6 * b.y.abs().max(1.0)
}

#[test]
fn a_sleigh_recording_draws_the_body_blade_and_paths_with_its_metrics() {
    let dir = TempDir::new("sleigh");
    let path = dir.join("sleigh.rrd");
    let s = offset_sleigh();
    let (scenario_run, metrics) = run(&s);
    write(&path, &[(scenario_run.clone(), metrics)]);
    let file = decode(&path);
    let store = file.recording("nhfork-offset");
    let entities: BTreeSet<String> = file
        .entity_paths(&store)
        .into_iter()
        .filter(|p| !p.starts_with("/__"))
        .map(|p| p.trim_start_matches('/').to_owned())
        .collect();
    assert_eq!(entities, expected_entities(&scenario_run));
    let params = s.sleigh().params;
    for r in &scenario_run.runs {
        let name = r.method.name;
        let last = r.samples.last().unwrap();
        let st = last.sleigh_state().unwrap();
        let step = step_of(&s, last.t);
        // C and P at every sample, the last at the state's centre and blade point.
        let centre = file.rows::<Position2D>(
            &store,
            &format!("world/{name}/centre"),
            Points2D::descriptor_positions().component,
        );
        assert_eq!(centre.len(), r.samples.len(), "{name}");
        let (at, _, points) = centre.last().unwrap();
        assert_eq!(*at, step);
        assert!(close(points[0].0.0, st.position()), "{name}");
        assert!(close(points[1].0.0, st.blade_point(&params)), "{name}");
        // The blade: a segment centred on P along the blade.
        let blade = file.rows::<LineStrip2D>(
            &store,
            &format!("world/{name}/blade"),
            LineStrips2D::descriptor_strips().component,
        );
        let segment = &blade.last().unwrap().2[0].0;
        let (a, b) = (segment[0], segment[1]);
        let mid = Vector2::new(
            f64::from(a.x() + b.x()) / 2.0,
            f64::from(a.y() + b.y()) / 2.0,
        );
        // f32 rounding: measured 1.1e-8 (mid) and 3.0e-8 (along); bounds 1e-6 and 1e-5.
        assert!((mid - st.blade_point(&params)).norm() < 1e-6, "{name}");
        let along = Vector2::new(f64::from(b.x() - a.x()), f64::from(b.y() - a.y())).normalize();
        assert!((along - st.blade(&params)).norm() < 1e-5, "{name}");
        // The outline: closed, about C, turned with the body.
        let body = file.rows::<LineStrip2D>(
            &store,
            &format!("world/{name}/body"),
            LineStrips2D::descriptor_strips().component,
        );
        let outline = &body.last().unwrap().2[0].0;
        assert_eq!(outline.first(), outline.last(), "{name}: closed");
        // Measured 2.3e-8 (f32 rounding); bound 1e-5.
        let nose = outline[2];
        let nose_dir =
            (Vector2::new(f64::from(nose.x()), f64::from(nose.y())) - st.position()).normalize();
        assert!(
            (nose_dir - rotate(st.theta, Vector2::x())).norm() < 1e-5,
            "{name}"
        );
        // One trajectory segment per sample after the first, from the previous position.
        for (what, point) in [
            (
                "centre",
                r.samples[r.samples.len() - 2]
                    .sleigh_state()
                    .unwrap()
                    .position(),
            ),
            (
                "blade_point",
                r.samples[r.samples.len() - 2]
                    .sleigh_state()
                    .unwrap()
                    .blade_point(&params),
            ),
        ] {
            let rows = file.rows::<LineStrip2D>(
                &store,
                &format!("world/{name}/trajectory/{what}"),
                LineStrips2D::descriptor_strips().component,
            );
            assert_eq!(rows.len(), r.samples.len() - 1, "{name} {what}");
            let from = rows.last().unwrap().2[0].0[0];
            assert!(close([from.x(), from.y()], point), "{name} {what}");
        }
        // The blade's residual is recorded for every sample; no fork metric is.
        let blade_residual = file.rows::<rerun::components::Scalar>(
            &store,
            &format!("metrics/blade/{name}"),
            rerun::Scalars::descriptor_scalars().component,
        );
        assert_eq!(blade_residual.len(), r.samples.len(), "{name}");
    }
}

/// The chart views and their origins in a file's blueprint, and the trajectories with a
/// time-range override.
fn layout(file: &Decoded) -> (BTreeMap<String, usize>, BTreeSet<String>, BTreeSet<String>) {
    let store = file
        .stores
        .iter()
        .find(|s| s.store_id.kind() == StoreKind::Blueprint)
        .unwrap()
        .store_id
        .clone();
    let mut views = BTreeMap::<String, usize>::new();
    let mut origins = BTreeSet::new();
    let mut overridden = BTreeSet::new();
    for chunk in file.chunks_of(&store) {
        for class in chunk
            .iter_component::<ViewClass>(ViewBlueprint::descriptor_class_identifier().component)
        {
            *views.entry(class[0].as_str().to_owned()).or_default() += 1;
        }
        for o in
            chunk.iter_component::<ViewOrigin>(ViewBlueprint::descriptor_space_origin().component)
        {
            origins.extend(
                o.iter()
                    .map(|o| o.0.0.as_str().trim_start_matches('/').to_owned()),
            );
        }
        if chunk
            .components()
            .contains_component(VisibleTimeRanges::descriptor_ranges().component)
        {
            let path = chunk.entity_path().to_string();
            let at = path.find("/overrides/world/").unwrap();
            overridden.insert(
                path[at + "/overrides/world/".len()..]
                    .trim_end_matches("/visualizers")
                    .to_owned(),
            );
        }
    }
    (views, origins, overridden)
}

#[test]
fn the_blueprint_charts_the_metrics_of_the_systems_in_the_file() {
    let dir = TempDir::new("sleigh-blueprint");
    let sleigh = run(&offset_sleigh());
    let path = dir.join("sleigh.rrd");
    write(&path, std::slice::from_ref(&sleigh));
    let (views, origins, overridden) = layout(&decode(&path));
    assert_eq!(views.get("TimeSeries"), Some(&SLEIGH_METRICS.len()));
    let charts: BTreeSet<String> = SLEIGH_METRICS
        .iter()
        .map(|m| format!("metrics/{m}"))
        .collect();
    assert!(origins.is_superset(&charts), "{origins:?}");
    assert!(!origins.contains("metrics/knife1") && !origins.contains("metrics/xi_dot"));
    let methods = ["closed-form", "chaplygin", "mclachlan-perlmutter"];
    let expected: BTreeSet<String> = methods
        .iter()
        .flat_map(|m| {
            [
                format!("{m}/trajectory/centre"),
                format!("{m}/trajectory/blade_point"),
            ]
        })
        .collect();
    assert_eq!(overridden, expected);

    // With a fork beside it: both systems' charts, and the fork's trajectories too.
    let fork = run(&scenario(&crate::common::text(
        crate::common::PAPER,
        "name = \"fork\"\nduration = 0.2\ndt = 0.001\nsample_every = 0.01\nmethods = [\"chaplygin\"]",
        "",
    )));
    let path = dir.join("mixed.rrd");
    write(&path, &[fork, sleigh]);
    let (views, origins, overridden) = layout(&decode(&path));
    assert_eq!(views.get("TimeSeries"), Some(&9));
    for m in [
        "knife1",
        "knife2",
        "blade",
        "xi_dot",
        "reaction_orthogonality",
    ] {
        assert!(
            origins.contains(&format!("metrics/{m}")),
            "{m}: {origins:?}"
        );
    }
    assert!(overridden.contains("chaplygin/trajectory/m1"));
    assert!(overridden.contains("chaplygin/trajectory/blade_point"));
    assert_eq!(overridden.len(), expected.len() + 2);
}
