//! The Rerun recording, read back with Rerun's own decoder: stores, entities, row counts,
//! values, the text log, the blueprint and the footer.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use nhfork::record::OutputFile;
use nhfork::record::rrd::write_rrd;
use nhfork::run::{Metrics, ScenarioRun, run_scenario};
use nhfork::scenario::Scenario;
use rerun::blueprint::components::{PlayState, ViewClass, ViewOrigin};
use rerun::components::{Color, LineStrip2D, Position2D, Scalar, Text, TextLogLevel, Vector2D};
use rerun::external::arrow::array::Array as _;
use rerun::external::re_log_encoding::{DecoderApp, RawRrdManifest};
use rerun::external::re_log_types::{BlueprintActivationCommand, StoreInfo};
use rerun::external::re_sdk_types::blueprint::archetypes::{
    PlotLegend, TimePanelBlueprint, ViewBlueprint, VisibleTimeRanges,
};
use rerun::log::{Chunk, LogMsg};
use rerun::{
    Arrows2D, Component, ComponentIdentifier, Points2D, Scalars, StoreId, StoreKind, TextLog,
    TimelineName,
};

const METHODS: [&str; 3] = ["closed-form", "chaplygin", "chaplygin-rk4"];
const METRICS: [&str; 8] = [
    "position_error",
    "knife1",
    "knife2",
    "energy_drift",
    "xi_dot",
    "xi_phi_dot",
    "reaction_error",
    "reaction_orthogonality",
];

/// The length of a reaction's arrow per newton, as the recording draws it.
const REACTION_SCALE: f64 = 0.2;

/// A scenario of the three reference methods from the given initial state.
fn scenario(name: &str, duration: f64, initial: &str) -> Scenario {
    let text = format!(
        "name = \"{name}\"\ndescription = \"test {name}\"\nduration = {duration}\ndt = 0.001\n\
         sample_every = 0.01\nmethods = [\"closed-form\", \"chaplygin\", \"chaplygin-rk4\"]\n\
         reference = \"closed-form\"\n\n[initial]\n{initial}\n"
    );
    Scenario::parse(&text, "test.toml").expect("valid scenario")
}

/// The paper's example, shortened.
fn paper_short() -> Scenario {
    scenario(
        "paper",
        0.5,
        "xi = 1.0\nxi_dot = 1.0\nphi = 0.0\nphi_dot = 1.0\nx1 = -0.5\ny1 = -0.5",
    )
}

/// ξ̇ < 0: the masses meet at t ≈ 1 and every method stops.
fn collapse() -> Scenario {
    scenario(
        "collapse",
        2.0,
        "xi = 1.0\nxi_dot = -1.0\nphi = 0.0\nphi_dot = 1.0\nx1 = 0.0\ny1 = 0.0",
    )
}

pub(super) fn run(scenario: &Scenario) -> (ScenarioRun, Vec<Metrics>) {
    let run = run_scenario(scenario);
    let metrics = run.metrics();
    (run, metrics)
}

/// A directory removed when dropped.
pub(super) struct TempDir(PathBuf);

impl TempDir {
    pub(super) fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("nhfork-rrd-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        Self(dir)
    }

    pub(super) fn join(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Writes the runs to `path` as the CLI does.
pub(super) fn write(path: &Path, runs: &[(ScenarioRun, Vec<Metrics>)]) {
    let out = OutputFile::reserve(path).expect("reserve");
    write_rrd(out, runs).expect("write_rrd");
}

/// Everything a file holds, as Rerun's decoder reads it.
pub(super) struct Decoded {
    pub(super) stores: Vec<StoreInfo>,
    pub(super) chunks: Vec<(StoreId, Chunk)>,
    pub(super) activations: Vec<BlueprintActivationCommand>,
    /// The store of each message, in order, with its kind.
    sequence: Vec<(Kind, StoreId)>,
    pub(super) manifests: Vec<RawRrdManifest>,
    pub(super) bytes_read: u64,
    pub(super) file_len: u64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Info,
    Data,
    Activation,
}

pub(super) fn decode(path: &Path) -> Decoded {
    let file_len = std::fs::metadata(path).expect("file exists").len();
    let mut messages = DecoderApp::decode_lazy(BufReader::new(File::open(path).expect("open")));
    let mut decoded = Decoded {
        stores: Vec::new(),
        chunks: Vec::new(),
        activations: Vec::new(),
        sequence: Vec::new(),
        manifests: Vec::new(),
        bytes_read: 0,
        file_len,
    };
    for msg in &mut messages {
        let msg = msg.expect("every message decodes");
        let kind = match &msg {
            LogMsg::SetStoreInfo(_) => Kind::Info,
            LogMsg::ArrowMsg(..) => Kind::Data,
            LogMsg::BlueprintActivationCommand(_) => Kind::Activation,
        };
        decoded.sequence.push((kind, msg.store_id().clone()));
        match msg {
            LogMsg::SetStoreInfo(set) => decoded.stores.push(set.info),
            LogMsg::ArrowMsg(store, arrow) => {
                decoded
                    .chunks
                    .push((store, Chunk::from_arrow_msg(&arrow).expect("chunk")));
            }
            LogMsg::BlueprintActivationCommand(cmd) => decoded.activations.push(cmd),
        }
    }
    decoded.manifests = messages.rrd_manifests().expect("footer manifests");
    decoded.bytes_read = messages.num_bytes_processed();
    decoded
}

impl Decoded {
    /// The store of a recording, by recording id.
    pub(super) fn recording(&self, id: &str) -> StoreId {
        let store = self
            .stores
            .iter()
            .find(|s| {
                s.store_id.kind() == StoreKind::Recording
                    && s.store_id.recording_id().as_str() == id
            })
            .unwrap_or_else(|| panic!("no recording {id}"));
        store.store_id.clone()
    }

    pub(super) fn chunks_of<'a>(
        &'a self,
        store: &'a StoreId,
    ) -> impl Iterator<Item = &'a Chunk> + 'a {
        self.chunks
            .iter()
            .filter(move |(s, _)| s == store)
            .map(|(_, c)| c)
    }

    pub(super) fn entity_paths(&self, store: &StoreId) -> BTreeSet<String> {
        self.chunks_of(store)
            .map(|c| c.entity_path().to_string())
            .collect()
    }

    /// The temporal rows of one component of an entity, as (step, time in ns, values), by step.
    pub(super) fn rows<C: Component>(
        &self,
        store: &StoreId,
        entity: &str,
        component: ComponentIdentifier,
    ) -> Vec<(i64, i64, Vec<C>)> {
        let entity = rerun::EntityPath::from(entity);
        let mut rows = Vec::new();
        for chunk in self
            .chunks_of(store)
            .filter(|c| c.entity_path() == &entity && !c.is_static())
        {
            let steps =
                chunk.iter_component_indices(TimelineName::from_static_str("step"), component);
            let times =
                chunk.iter_component_indices(TimelineName::from_static_str("time"), component);
            let values = chunk.iter_component::<C>(component);
            for (((step, _), (time, _)), v) in steps.zip(times).zip(values) {
                rows.push((step.as_i64(), time.as_i64(), v.to_vec()));
            }
        }
        rows.sort_by_key(|r| r.0);
        rows
    }

    /// Every row of a store without its ids: entity, timepoint and values, sorted.
    fn content(&self, store: &StoreId) -> Vec<String> {
        let mut rows = Vec::new();
        for chunk in self.chunks_of(store) {
            let mut timelines: Vec<_> = chunk.timelines().iter().collect();
            timelines.sort_by_key(|(name, _)| name.as_str().to_owned());
            let mut components: Vec<_> = chunk.components().iter().collect();
            components.sort_by_key(|(id, _)| id.as_str().to_owned());
            for i in 0..chunk.num_rows() {
                let mut row = format!("{} static={}", chunk.entity_path(), chunk.is_static());
                for (name, column) in &timelines {
                    row += &format!(" {name}={}", column.times_raw()[i]);
                }
                for (id, column) in &components {
                    if column.list_array.is_valid(i) {
                        row += &format!(" {id}={:?}", column.list_array.value(i));
                    }
                }
                rows.push(row);
            }
        }
        rows.sort();
        rows
    }
}

/// The entities of a run: those of every method, and `world/<m>/reaction` for the methods that
/// report reactions somewhere.
fn expected_entities(run: &ScenarioRun) -> BTreeSet<String> {
    let mut paths =
        BTreeSet::from(["log", "world", "world/legend", "world/bounds"].map(str::to_owned));
    for r in &run.runs {
        let m = r.method.name;
        if r.samples.iter().any(|s| s.reactions.is_some()) {
            paths.insert(format!("world/{m}/reaction"));
        }
        for leaf in [
            "masses",
            "rod",
            "velocity",
            "trajectory/m1",
            "trajectory/m2",
        ] {
            paths.insert(format!("world/{m}/{leaf}"));
        }
        for metric in METRICS {
            paths.insert(format!("metrics/{metric}/{m}"));
        }
    }
    paths
}

pub(super) fn step_of(scenario: &Scenario, t: f64) -> i64 {
    (t / scenario.dt).round() as i64
}

#[test]
fn one_recording_per_scenario_with_entities_rows_and_values() {
    let dir = TempDir::new("recordings");
    let path = dir.join("runs.rrd");
    let runs = [run(&paper_short()), run(&collapse())];
    write(&path, &runs);
    let file = decode(&path);

    // Stores: both recordings in order, all of application `nhfork` (as is the blueprint).
    let recordings: Vec<String> = file
        .stores
        .iter()
        .filter(|s| s.store_id.kind() == StoreKind::Recording)
        .map(|s| s.store_id.recording_id().as_str().to_owned())
        .collect();
    assert_eq!(recordings, ["nhfork-paper", "nhfork-collapse"]);
    assert!(
        file.stores
            .iter()
            .all(|s| s.store_id.application_id().as_str() == "nhfork")
    );

    for (scenario_run, metrics) in &runs {
        let scenario = &scenario_run.scenario;
        let store = file.recording(&format!("nhfork-{}", scenario.name));

        // Entities (leaving out Rerun's own `__properties`).
        let entities: BTreeSet<String> = file
            .entity_paths(&store)
            .into_iter()
            .filter(|p| !p.starts_with("/__"))
            .map(|p| p.trim_start_matches('/').to_owned())
            .collect();
        assert_eq!(
            entities,
            expected_entities(scenario_run),
            "{}",
            scenario.name
        );
        let names: Vec<&str> = scenario_run.runs.iter().map(|r| r.method.name).collect();
        assert_eq!(names, METHODS);
        assert!(
            entities.contains("world/chaplygin/reaction"),
            "a reference solver reports the formula's reactions"
        );

        // No timeline but ours: no wall-clock `log_time`, no `log_tick`.
        for chunk in file.chunks_of(&store).filter(|c| !c.is_static()) {
            let names: BTreeSet<&str> = chunk.timelines().keys().map(|n| n.as_str()).collect();
            assert_eq!(
                names,
                BTreeSet::from(["step", "time"]),
                "{}",
                chunk.entity_path()
            );
        }

        for (method_run, method_metrics) in scenario_run.runs.iter().zip(metrics) {
            let name = method_run.method.name;
            let samples = &method_run.samples;
            let last = samples.last().expect("samples");

            // One row per sample, on both timelines.
            let energy = file.rows::<Scalar>(
                &store,
                &format!("metrics/energy_drift/{name}"),
                Scalars::descriptor_scalars().component,
            );
            assert_eq!(energy.len(), samples.len(), "{name}");
            let (step, time, values) = energy.last().expect("rows");
            assert_eq!(*step, step_of(scenario, last.t));
            assert_eq!(*time, (last.t * 1e9).round() as i64);
            let expected = method_metrics.series.last().expect("series").energy_drift;
            assert_eq!(values.iter().map(|v| v.0.0).collect::<Vec<_>>(), [expected]);

            // The position error where the reference has the sample: everywhere here.
            let errors = file.rows::<Scalar>(
                &store,
                &format!("metrics/position_error/{name}"),
                Scalars::descriptor_scalars().component,
            );
            let expected: Vec<f64> = method_metrics
                .series
                .iter()
                .filter_map(|m| m.position_error)
                .collect();
            assert_eq!(expected.len(), samples.len(), "{name}");
            assert_eq!(
                errors.iter().map(|r| r.2[0].0.0).collect::<Vec<_>>(),
                expected,
                "{name}"
            );

            // Every scalar logged is finite.
            for metric in METRICS {
                let rows = file.rows::<Scalar>(
                    &store,
                    &format!("metrics/{metric}/{name}"),
                    Scalars::descriptor_scalars().component,
                );
                assert!(
                    rows.iter().flat_map(|r| &r.2).all(|v| v.0.0.is_finite()),
                    "{metric} {name}"
                );
            }

            // The masses at the last sample, as single-precision positions.
            let masses = file.rows::<Position2D>(
                &store,
                &format!("world/{name}/masses"),
                Points2D::descriptor_positions().component,
            );
            assert_eq!(masses.len(), samples.len());
            let positions: Vec<[f32; 2]> = masses
                .last()
                .expect("rows")
                .2
                .iter()
                .map(|p| p.0.0)
                .collect();
            let s = *last.fork_state().unwrap();
            assert_eq!(
                positions,
                [
                    [s.r1.x as f32, s.r1.y as f32],
                    [s.r2.x as f32, s.r2.y as f32]
                ]
            );

            // Reactions: one pair of arrows per sample that has them, from the masses, scaled.
            let with_reactions: Vec<_> = samples
                .iter()
                .filter_map(|x| x.fork_reactions().map(|r| (x, r)))
                .collect();
            let vectors = file.rows::<Vector2D>(
                &store,
                &format!("world/{name}/reaction"),
                Arrows2D::descriptor_vectors().component,
            );
            let origins = file.rows::<Position2D>(
                &store,
                &format!("world/{name}/reaction"),
                Arrows2D::descriptor_origins().component,
            );
            assert_eq!(vectors.len(), with_reactions.len(), "{name}");
            assert_eq!(origins.len(), with_reactions.len(), "{name}");
            if let (Some((x, (r1, r2))), Some((step, _, arrows)), Some((_, _, from))) =
                (with_reactions.last(), vectors.last(), origins.last())
            {
                assert_eq!(*step, step_of(scenario, x.t), "{name}");
                let arrows: Vec<[f32; 2]> = arrows.iter().map(|v| v.0.0).collect();
                let scaled = |r: &nalgebra::Vector2<f64>| {
                    [(r.x * REACTION_SCALE) as f32, (r.y * REACTION_SCALE) as f32]
                };
                assert_eq!(arrows, [scaled(r1), scaled(r2)], "{name}");
                let from: Vec<[f32; 2]> = from.iter().map(|p| p.0.0).collect();
                let s = *x.fork_state().unwrap();
                assert_eq!(
                    from,
                    [
                        [s.r1.x as f32, s.r1.y as f32],
                        [s.r2.x as f32, s.r2.y as f32]
                    ],
                    "{name}"
                );
                // Drawn in another colour than the velocities.
                let colors = |entity: &str, component| {
                    file.rows::<Color>(&store, &format!("world/{name}/{entity}"), component)
                        .last()
                        .map(|r| r.2.clone())
                };
                let reaction = colors("reaction", Arrows2D::descriptor_colors().component);
                let velocity = colors("velocity", Arrows2D::descriptor_colors().component);
                assert!(reaction.is_some() && velocity.is_some(), "{name}");
                assert_ne!(reaction, velocity, "{name}");
                // And the reaction metrics where they exist: the error against the formula at
                // the reference's state.
                let errors = file.rows::<Scalar>(
                    &store,
                    &format!("metrics/reaction_error/{name}"),
                    Scalars::descriptor_scalars().component,
                );
                let expected: Vec<f64> = method_metrics
                    .series
                    .iter()
                    .filter_map(|m| m.reaction_error)
                    .collect();
                assert!(!expected.is_empty(), "{name}");
                assert_eq!(
                    errors.iter().map(|r| r.2[0].0.0).collect::<Vec<_>>(),
                    expected,
                    "{name}"
                );
            }

            // Trajectories: one segment per sample after the first, each from where the last ended.
            for (mass, pick) in [("m1", 0), ("m2", 1)] {
                let segments = file.rows::<LineStrip2D>(
                    &store,
                    &format!("world/{name}/trajectory/{mass}"),
                    rerun::LineStrips2D::descriptor_strips().component,
                );
                assert_eq!(segments.len(), samples.len() - 1, "{name} {mass}");
                let points: Vec<[f32; 2]> = samples
                    .iter()
                    .map(|x| {
                        let r = if pick == 0 {
                            x.fork_state().unwrap().r1
                        } else {
                            x.fork_state().unwrap().r2
                        };
                        [r.x as f32, r.y as f32]
                    })
                    .collect();
                for (k, (_, _, strips)) in segments.iter().enumerate() {
                    let strip: Vec<[f32; 2]> = strips[0].0.iter().map(|p| p.0).collect();
                    assert_eq!(strips.len(), 1);
                    assert_eq!(
                        strip,
                        [points[k], points[k + 1]],
                        "{name} {mass} segment {k}"
                    );
                }
            }
        }

        // The text log: the scenario at step 0, then one warning per early stop at its time.
        let text = file.rows::<Text>(&store, "log", TextLog::descriptor_text().component);
        let levels =
            file.rows::<TextLogLevel>(&store, "log", TextLog::descriptor_level().component);
        assert_eq!(text[0].0, 0);
        assert_eq!(
            text[0].2[0].as_str(),
            format!("scenario {}: test {}", scenario.name, scenario.name)
        );
        assert_eq!(levels[0].2[0].as_str(), "INFO");
        let stops: Vec<_> = scenario_run
            .runs
            .iter()
            .filter_map(|r| r.stop.as_ref().map(|s| (r.method.name, s)))
            .collect();
        assert_eq!(text.len(), 1 + stops.len());
        for (method, stop) in &stops {
            let line = format!("{method} stopped at t = {:.6}: {}", stop.t, stop.reason);
            let at = text
                .iter()
                .position(|r| r.2[0].as_str() == line)
                .unwrap_or_else(|| panic!("no line {line}"));
            assert_eq!(text[at].0, step_of(scenario, stop.t));
            assert_eq!(levels[at].2[0].as_str(), "WARN");
        }
        if scenario.name == "collapse" {
            assert_eq!(
                stops.len(),
                METHODS.len(),
                "every method stops where the masses meet"
            );
            assert!(
                // Measured 0.999–0.999999 (one dt = 0.001 before t = 1); bound 3e-3.
                stops.iter().all(|(_, s)| (s.t - 1.0).abs() < 3e-3),
                "{stops:?}"
            );
        } else {
            assert!(stops.is_empty());
        }
    }

    // No partial file is left, and the footer lists every store with data.
    assert!(!dir.join("runs.rrd.partial").exists());
    assert_eq!(
        file.bytes_read, file.file_len,
        "the decoder read to the end"
    );
    let in_footer: BTreeSet<StoreId> = file.manifests.iter().map(|m| m.store_id.clone()).collect();
    let with_data: BTreeSet<StoreId> = file.chunks.iter().map(|(s, _)| s.clone()).collect();
    assert_eq!(in_footer.len(), 3, "two recordings and the blueprint");
    assert_eq!(in_footer, with_data);
}

#[test]
fn the_blueprint_lays_out_the_views_and_accumulates_trajectories() {
    let dir = TempDir::new("blueprint");
    let path = dir.join("paper.rrd");
    write(&path, &[run(&paper_short())]);
    let file = decode(&path);

    let blueprints: Vec<&StoreInfo> = file
        .stores
        .iter()
        .filter(|s| s.store_id.kind() == StoreKind::Blueprint)
        .collect();
    assert_eq!(blueprints.len(), 1);
    let store = blueprints[0].store_id.clone();
    assert_eq!(store.application_id().as_str(), "nhfork");

    // Activated as the application's default and active blueprint, after all of its data and
    // before any recording, so the viewer lays out the recording with it (seen in a headless
    // viewer screenshot: a blueprint sent after the data was ignored for the heuristic one).
    assert_eq!(file.activations.len(), 1);
    assert_eq!(file.activations[0].blueprint_id, store);
    assert!(file.activations[0].make_default && file.activations[0].make_active);
    let first_recording = file
        .sequence
        .iter()
        .position(|(_, s)| s.kind() == StoreKind::Recording);
    let activation_at = file
        .sequence
        .iter()
        .position(|(k, s)| *k == Kind::Activation && *s == store);
    assert!(
        activation_at < first_recording,
        "{activation_at:?} {first_recording:?}"
    );
    let position = |kind: Kind| {
        file.sequence
            .iter()
            .rposition(|(k, s)| *k == kind && *s == store)
    };
    assert!(position(Kind::Data) < position(Kind::Activation));
    assert_eq!(
        file.sequence.iter().position(|(_, s)| *s == store),
        position(Kind::Info)
    );

    // Views: one 2D, one time series per metric, one text log, at the right origins.
    let mut views = BTreeMap::<String, usize>::new();
    for chunk in file.chunks_of(&store) {
        for class in chunk
            .iter_component::<ViewClass>(ViewBlueprint::descriptor_class_identifier().component)
        {
            *views.entry(class[0].as_str().to_owned()).or_default() += 1;
        }
    }
    assert_eq!(
        views,
        BTreeMap::from([
            ("2D".to_owned(), 1),
            ("TimeSeries".to_owned(), 8),
            ("TextLog".to_owned(), 1)
        ])
    );
    let origins: BTreeSet<String> = file
        .chunks_of(&store)
        .flat_map(|chunk| {
            chunk
                .iter_component::<ViewOrigin>(ViewBlueprint::descriptor_space_origin().component)
                .flat_map(|o| {
                    o.iter()
                        .map(|o| o.0.0.as_str().trim_start_matches('/').to_owned())
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
        })
        .collect();
    // The 2D view's origin is the root ("/", trimmed to ""), so that `world`'s transform applies.
    let mut expected = BTreeSet::from(["".to_owned(), "log".to_owned()]);
    expected.extend(METRICS.map(|m| format!("metrics/{m}")));
    assert_eq!(origins, expected);

    // Each trajectory is shown from the beginning to the cursor on both timelines.
    let ranges = VisibleTimeRanges::descriptor_ranges().component;
    for m in METHODS {
        for mass in ["m1", "m2"] {
            let suffix = format!("/overrides/world/{m}/trajectory/{mass}/visualizers");
            let chunk = file
                .chunks_of(&store)
                .find(|c| c.entity_path().to_string().ends_with(&suffix))
                .unwrap_or_else(|| panic!("no override for {m} {mass}"));
            let values: Vec<_> = chunk
                .iter_component::<rerun::blueprint::components::VisibleTimeRange>(ranges)
                .flat_map(|v| v.to_vec())
                .collect();
            let timelines: Vec<&str> = values.iter().map(|v| v.timeline.as_str()).collect();
            assert_eq!(timelines, ["time", "step"]);
            for v in &values {
                assert_eq!(v.range.start, rerun::datatypes::TimeRangeBoundary::Infinite);
                assert_eq!(v.range.end, rerun::datatypes::TimeRangeBoundary::AT_CURSOR);
            }
        }
    }
    // And nothing else is.
    let overridden = file
        .chunks_of(&store)
        .filter(|c| c.components().contains_component(ranges))
        .count();
    assert_eq!(overridden, 2 * METHODS.len());

    // Each time series hides its legend, which would cover the curves in the grid's cells.
    let visible = PlotLegend::descriptor_visible().component;
    let legends: Vec<bool> = file
        .chunks_of(&store)
        .filter(|c| c.entity_path().to_string().ends_with("/PlotLegend"))
        .flat_map(|c| {
            c.iter_component::<rerun::components::Visible>(visible)
                .flat_map(|v| v.iter().map(|v| v.0.0).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(legends, vec![false; 8]);
}

/// The viewer plays a file from its start unless the blueprint says otherwise, so a screenshot
/// taken as it loads caught the cursor at t ≈ 0.8 s, where the trajectories were short and lay
/// under the rods and masses (M2 moves along the rod). Following the data, it opens at the end.
#[test]
fn the_viewer_opens_a_file_at_its_end_where_the_trajectories_are_whole() {
    let dir = TempDir::new("play-state");
    let path = dir.join("paper.rrd");
    write(&path, &[run(&paper_short())]);
    let file = decode(&path);
    let store = file
        .stores
        .iter()
        .find(|s| s.store_id.kind() == StoreKind::Blueprint)
        .expect("a blueprint")
        .store_id
        .clone();
    let play_state = TimePanelBlueprint::descriptor_play_state().component;
    let states: Vec<PlayState> = file
        .chunks_of(&store)
        .filter(|c| c.entity_path() == &rerun::EntityPath::from("time_panel"))
        .flat_map(|c| {
            c.iter_component::<PlayState>(play_state)
                .flat_map(|v| v.to_vec())
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(states, [PlayState::Following]);
}

/// Rerun gives rows and chunks time-based ids and the blueprint random view ids, so two files
/// are never byte-identical; what is recorded must be.
#[test]
fn two_writes_record_the_same_rows() {
    let dir = TempDir::new("twice");
    let runs = [run(&paper_short())];
    let (a, b) = (dir.join("a.rrd"), dir.join("b.rrd"));
    write(&a, &runs);
    write(&b, &runs);
    let (a, b) = (decode(&a), decode(&b));
    let (store_a, store_b) = (a.recording("nhfork-paper"), b.recording("nhfork-paper"));
    assert_eq!(store_a, store_b);
    let (rows_a, rows_b) = (a.content(&store_a), b.content(&store_b));
    assert!(rows_a.len() > 51 * 3 * 11, "{} rows", rows_a.len());
    assert_eq!(rows_a, rows_b);
    let layout = |file: &Decoded, store: &StoreId| -> Vec<(String, usize)> {
        file.chunks_of(store)
            .map(|c| (c.entity_path().to_string(), c.num_rows()))
            .collect()
    };
    assert_eq!(
        layout(&a, &store_a),
        layout(&b, &store_b),
        "the same chunks, in the same order"
    );
}

#[test]
fn a_repeated_scenario_name_gets_its_own_recording() {
    let dir = TempDir::new("repeated");
    let path = dir.join("twice.rrd");
    let runs = [run(&paper_short()), run(&paper_short())];
    write(&path, &runs);
    let file = decode(&path);
    let ids: Vec<&str> = file
        .stores
        .iter()
        .filter(|s| s.store_id.kind() == StoreKind::Recording)
        .map(|s| s.store_id.recording_id().as_str())
        .collect();
    assert_eq!(ids, ["nhfork-paper", "nhfork-paper-2"]);
    let (a, b) = (file.recording(ids[0]), file.recording(ids[1]));
    assert_eq!(file.content(&a), file.content(&b));
}

#[test]
fn a_failed_write_leaves_no_file() {
    let dir = TempDir::new("failed");
    let path = dir.join("bad.rrd");
    let (scenario_run, _) = run(&paper_short());
    let out = OutputFile::reserve(&path).expect("reserve");
    assert!(dir.join("bad.rrd.partial").exists());
    let err = write_rrd(out, &[(scenario_run, Vec::new())]).expect_err("metrics are missing");
    assert!(err.contains("paper"), "{err}");
    assert!(!path.exists());
    assert!(!dir.join("bad.rrd.partial").exists());
}

#[test]
fn an_unwritable_path_is_refused_before_anything_runs() {
    let err = OutputFile::reserve(Path::new("/nonexistent-dir/x.rrd")).expect_err("refused");
    assert!(err.contains("/nonexistent-dir/x.rrd"), "{err}");
    assert!(!Path::new("/nonexistent-dir/x.rrd.partial").exists());
}

/// The embedded paper scenario (5 s, 501 samples, 3 methods); prints the file's size.
#[test]
fn the_paper_scenario_fits_in_a_small_file() {
    let dir = TempDir::new("paper");
    let path = dir.join("paper.rrd");
    let runs = [run(&Scenario::embedded_default())];
    write(&path, &runs);
    let size = std::fs::metadata(&path).expect("written").len();
    println!("paper.rrd: {size} bytes");
    let file = decode(&path);
    let store = file.recording("nhfork-paper");
    let rows = file.rows::<Scalar>(
        &store,
        "metrics/position_error/chaplygin-rk4",
        Scalars::descriptor_scalars().component,
    );
    assert_eq!(rows.len(), 501);
    // Measured 3.9 MB; bound 10 MB.
    assert!(size < 10_000_000, "{size} bytes");
}
