//! The bodies' contacts in rapier against the reference `chaplygin` (issue 19, item 6): the
//! impacts of a run against the reference's, matched by pair and order, the worst
//! impact-time error, the deepest penetration at any step's end, and the kinetic energy's
//! drift at e = 1 (nothing imposes it). These are the figures of
//! comparisons/results/contacts.md; `--nocapture` prints its rows.

use nhfork::bodies::{BodiesScene, BodiesState, Contact, contact_gap, contact_row, contacts};
use nhfork::bodies::{Wall, kinetic_energy};
use nhfork::engine::Scheme;
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;
use nhfork::scenario::Scenario;

use crate::common::comparison;

/// A pair rapier's own solver resolved is taken as an impact where its normal speed turns
/// from closing to opening within this gap (m): a step at 1 m/s moves 1 mm.
const RAPIER_IMPACT_GAP: f64 = 1e-3;

/// Who resolved an impact.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Resolver {
    /// The reference, at its located time.
    Reference,
    /// The joints' solve, at the time it reports.
    Joints,
    /// Rapier's own contact solve (a plain body's contact out of the joints' reach), at the
    /// end of the step where its normal speed turned.
    Rapier,
}

/// One impact.
#[derive(Clone, Copy, Debug)]
struct Hit {
    t: f64,
    contact: Contact,
    by: Resolver,
}

/// What a run shows at its step ends.
#[derive(Debug, Default)]
struct Run {
    hits: Vec<Hit>,
    /// The most negative gap of any pair, as a depth (0 if none went in).
    deepest: f64,
    /// max |E − E0| / E0 of the kinetic energy.
    energy_drift: f64,
}

/// Watches a run's step ends: depth, energy, and the pairs whose normal speed turns.
struct Watch<'a> {
    scene: &'a BodiesScene,
    pairs: Vec<Contact>,
    e0: f64,
    /// Per pair: its normal speed at the last step end.
    rates: Vec<f64>,
    run: Run,
}

impl<'a> Watch<'a> {
    fn new(scene: &'a BodiesScene, start: &BodiesState) -> Self {
        let pairs = contacts(scene);
        let rates = pairs.iter().map(|&c| rate(scene, start, c)).collect();
        Self {
            e0: kinetic_energy(scene, start),
            scene,
            pairs,
            rates,
            run: Run::default(),
        }
    }

    /// The state at step end `t`; `listed` are the pairs the joints reported in the step,
    /// and any other pair that turned from closing to opening at contact is rapier's impact.
    fn note(&mut self, t: f64, s: &BodiesState, listed: &[Contact]) {
        let scene = self.scene;
        let drift = (kinetic_energy(scene, s) - self.e0).abs() / self.e0;
        self.run.energy_drift = self.run.energy_drift.max(drift);
        for (k, &c) in self.pairs.iter().enumerate() {
            let (gap, now) = (contact_gap(scene, s, c), rate(scene, s, c));
            self.run.deepest = self.run.deepest.max(-gap);
            let turned = self.rates[k] < 0.0 && now > 0.0 && gap < RAPIER_IMPACT_GAP;
            if turned && !listed.contains(&c) {
                let by = Resolver::Rapier;
                self.run.hits.push(Hit { t, contact: c, by });
            }
            self.rates[k] = now;
        }
    }
}

/// The pair's normal speed, the rate of its gap.
fn rate(scene: &BodiesScene, s: &BodiesState, c: Contact) -> f64 {
    contact_row(scene, s, c).dot(&s.velocities(scene))
}

/// The reference's run, watched at the scenario's step ends.
fn reference_run(s: &Scenario) -> Run {
    let b = s.bodies();
    let mut reference = BodiesReference::new(b.scene.clone(), &b.start, REFERENCE_TOLERANCE);
    let mut watch = Watch::new(&b.scene, &b.start);
    let steps = (s.duration / s.dt).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * s.dt;
        let state = (reference.advance_to(t)).unwrap_or_else(|e| panic!("{}: {e:?}", s.name));
        watch.note(t, &state, &[]);
    }
    watch.run.hits.retain(|h| h.by != Resolver::Rapier);
    let hits = reference.impacts().iter().map(|i| Hit {
        t: i.t,
        contact: i.contact,
        by: Resolver::Reference,
    });
    watch.run.hits.extend(hits);
    watch.run
}

/// The wall that disk `body` touches in `s`: the nearest.
fn touched_wall(walls: &[Wall], s: &BodiesState, body: usize) -> usize {
    let gap = |w: &Wall| w.gap(s.bodies[body].position, 0.0);
    (0..walls.len())
        .min_by(|&i, &j| gap(&walls[i]).total_cmp(&gap(&walls[j])))
        .expect("a wall")
}

/// The model's pair of an impact between `body` and `other` (None: a wall).
fn pair_of(scene: &BodiesScene, s: &BodiesState, body: usize, other: Option<usize>) -> Contact {
    match other {
        Some(o) => Contact::Pair {
            bodies: [body.min(o), body.max(o)],
        },
        None => Contact::Wall {
            body,
            wall: touched_wall(scene.walls(), s, body),
        },
    }
}

macro_rules! plugin_run {
    ($name:ident, $flavour:ident) => {
        /// The scenario in rapier on the plugin under `scheme`, in this precision, watched at
        /// every step's end.
        fn $name(s: &Scenario, scheme: Scheme) -> Run {
            use nhfork::engine::$flavour::bodies::RapierBodies;
            let b = s.bodies();
            let mut world = RapierBodies::of_scenario(s, Some(scheme), s.dt, 1);
            let handles = world.handles()[0].clone();
            let scene_body = |h| handles.iter().position(|&x| x == h);
            let index = |h| scene_body(h).expect("a scene body");
            let mut watch = Watch::new(&b.scene, &b.start);
            let steps = (s.duration / s.dt).round() as usize;
            for k in 0..steps {
                world
                    .step()
                    .unwrap_or_else(|e| panic!("{} step {k}: {e}", s.name));
                let state = world.state();
                let hits: Vec<Hit> = (world.impacts())
                    .map(|(t, i)| Hit {
                        t: k as f64 * s.dt + t,
                        // A wall's fixed body is no scene body: the pair is the wall.
                        contact: pair_of(
                            &b.scene,
                            &state,
                            index(i.body),
                            i.other.and_then(scene_body),
                        ),
                        by: Resolver::Joints,
                    })
                    .collect();
                let listed: Vec<Contact> = hits.iter().map(|h| h.contact).collect();
                watch.note((k + 1) as f64 * s.dt, &state, &listed);
                watch.run.hits.extend(hits);
            }
            watch.run.hits.sort_by(|a, b| a.t.total_cmp(&b.t));
            watch.run
        }
    };
}

plugin_run!(plugin_run_f64, f64);
plugin_run!(plugin_run_f32, f32);

/// A method's impacts against the reference's.
#[derive(Debug)]
struct Matched {
    /// How many of the first impacts name the same pairs in the same order as the reference's.
    agreeing: usize,
    /// The worst |t − t_ref| over those the joints resolved.
    joints_error: f64,
    /// The same over those before the first that rapier resolved: the joints' own error.
    joints_first_error: f64,
    /// The worst |t − t_ref| over those rapier resolved (at a step's end).
    rapier_error: f64,
    /// The worst |t − t_ref| over every impact matched by pair and order (the k-th of a pair
    /// with the reference's k-th of it).
    matched_error: f64,
}

fn matched(run: &Run, reference: &Run) -> Matched {
    let pairs = run.hits.iter().zip(&reference.hits);
    let agreeing: Vec<(&Hit, &Hit)> = pairs.take_while(|(a, b)| a.contact == b.contact).collect();
    let worst = |by: Resolver| {
        (agreeing.iter().filter(|(a, _)| a.by == by))
            .map(|(a, b)| (a.t - b.t).abs())
            .fold(0.0, f64::max)
    };
    let first = (agreeing.iter()).take_while(|(a, _)| a.by == Resolver::Joints);
    let joints_first_error = first.map(|(a, b)| (a.t - b.t).abs()).fold(0.0, f64::max);
    let mut matched_error = 0.0_f64;
    for c in contacts_of(reference) {
        let of = |r: &Run| -> Vec<f64> {
            (r.hits.iter().filter(|h| h.contact == c).map(|h| h.t)).collect()
        };
        for (a, b) in of(run).iter().zip(&of(reference)) {
            matched_error = matched_error.max((a - b).abs());
        }
    }
    Matched {
        agreeing: agreeing.len(),
        joints_error: worst(Resolver::Joints),
        joints_first_error,
        rapier_error: worst(Resolver::Rapier),
        matched_error,
    }
}

/// The pairs that appear in a run's impacts, each once.
fn contacts_of(run: &Run) -> Vec<Contact> {
    let mut out: Vec<Contact> = Vec::new();
    for h in &run.hits {
        if !out.contains(&h.contact) {
            out.push(h.contact);
        }
    }
    out
}

/// A method's run on a scenario.
type RunOf = fn(&Scenario) -> Run;

/// The methods measured, and how to run them.
const METHODS: [(&str, RunOf); 3] = [
    ("rapier-geometric-f64", |s| {
        plugin_run_f64(s, Scheme::Geometric)
    }),
    ("rapier-geometric-f32", |s| {
        plugin_run_f32(s, Scheme::Geometric)
    }),
    ("rapier-projection-f64", |s| {
        plugin_run_f64(s, Scheme::Projection)
    }),
];

/// How many of a run's impacts each resolver took.
fn resolved_by(run: &Run, by: Resolver) -> usize {
    run.hits.iter().filter(|h| h.by == by).count()
}

/// The reference's impacts by kind: with walls, sleigh–sleigh, sleigh–puck, puck–puck
/// (a sleigh is a body with a knife edge).
fn kinds(s: &Scenario, run: &Run) -> [usize; 4] {
    let scene = &s.bodies().scene;
    let sleigh = |i: usize| scene.knife_edges().iter().any(|e| e.body == i);
    let mut out = [0; 4];
    for h in &run.hits {
        let k = match h.contact {
            Contact::Wall { .. } => 0,
            Contact::Pair { bodies: [a, b] } => 3 - usize::from(sleigh(a)) - usize::from(sleigh(b)),
        };
        out[k] += 1;
    }
    out
}

#[test]
#[ignore = "prints comparisons/results/contacts.md's rows: run with --ignored --nocapture"]
fn contacts_table() {
    println!(
        "| scene | method | impacts (joints + rapier) | agreeing | worst time error, joints before rapier's first | worst time error, joints | worst time error, rapier | worst time error, by pair | deepest (m) | energy drift |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for file in ["pileup.toml", "push.toml", "two-sleighs.toml"] {
        let s = comparison(file);
        let reference = reference_run(&s);
        let e1 = s.bodies().scene.restitution() == 1.0;
        let drift = |r: &Run| {
            if e1 {
                format!("{:.2e}", r.energy_drift)
            } else {
                "-".into()
            }
        };
        // The figures hold only if the reference found every touch (see the pileup's test).
        assert!(
            reference.deepest == 0.0,
            "{file}: the reference stepped over a touch"
        );
        let [w, ss, sp, pp] = kinds(&s, &reference);
        let n = reference.hits.len();
        println!(
            "| {} | chaplygin | {n} ({w} wall, {ss} sleigh–sleigh, {sp} sleigh–puck, {pp} puck–puck) | - | - | - | - | - | {:.2e} | {} |",
            s.name,
            reference.deepest,
            drift(&reference)
        );
        for (method, run_of) in METHODS {
            let run = run_of(&s);
            let m = matched(&run, &reference);
            let (j, r) = (
                resolved_by(&run, Resolver::Joints),
                resolved_by(&run, Resolver::Rapier),
            );
            println!(
                "| {} | {method} | {} ({j} + {r}) | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {} |",
                s.name,
                run.hits.len(),
                m.agreeing,
                m.joints_first_error,
                m.joints_error,
                m.rapier_error,
                m.matched_error,
                run.deepest,
                drift(&run)
            );
        }
    }
}

/// Per scene and method, bounds on: the worst impact-time error of the joints' impacts, the
/// worst over every impact matched by pair and order, the deepest penetration, the kinetic
/// energy's drift; each 3x the figure measured on 2026-12-18 (2-core Intel Xeon @ 2.00GHz VM)
/// rounded up, 1e-14 where the measured figure is 0.
const ELASTIC_BOUNDS: [(&str, &str, [f64; 4]); 6] = [
    // Measured 6.83e-9, 6.83e-9, 0, 1.09e-7 (the puck's wall impact the joints' too, with
    // `set_every_contact`; it was rapier's, 1.84e-5 s off at a step's end).
    (
        "push.toml",
        "rapier-geometric-f64",
        [3e-8, 3e-8, 1e-14, 4e-7],
    ),
    // Measured 4.02e-5, 4.02e-5, 0, 3.71e-6.
    (
        "push.toml",
        "rapier-geometric-f32",
        [2e-4, 2e-4, 1e-14, 2e-5],
    ),
    // Measured 1.98e-3, 1.98e-3, 1.03e-3, 5.86e-4.
    (
        "push.toml",
        "rapier-projection-f64",
        [6e-3, 6e-3, 4e-3, 2e-3],
    ),
    // Measured 1.82e-13, 1.82e-13, 0, 2.94e-7.
    (
        "two-sleighs.toml",
        "rapier-geometric-f64",
        [6e-13, 6e-13, 1e-14, 9e-7],
    ),
    // Measured 5.05e-5, 5.05e-5, 0, 4.48e-6.
    (
        "two-sleighs.toml",
        "rapier-geometric-f32",
        [2e-4, 2e-4, 1e-14, 2e-5],
    ),
    // Measured 8.94e-4, 8.94e-4, 1.49e-3, 1.62e-3.
    (
        "two-sleighs.toml",
        "rapier-projection-f64",
        [3e-3, 3e-3, 5e-3, 5e-3],
    ),
];

/// The method's run by name.
fn method_run(method: &str, s: &Scenario) -> Run {
    let (_, run_of) = (METHODS.iter().find(|(m, _)| *m == method)).expect("a measured method");
    run_of(s)
}

#[test]
fn at_e_1_the_plugin_meets_the_references_impacts_one_for_one_in_time_and_on_its_energy() {
    for (file, method, [joints, by_pair, deepest, drift]) in ELASTIC_BOUNDS {
        let s = comparison(file);
        let reference = reference_run(&s);
        let run = method_run(method, &s);
        let m = matched(&run, &reference);
        let n = reference.hits.len();
        let at = format!("{file} {method}");
        assert!(
            n > 0 && run.hits.len() == n && m.agreeing == n,
            "{at}: {m:?} of {n}"
        );
        assert!(m.joints_error < joints, "{at}: {m:?}");
        assert!(m.matched_error < by_pair, "{at}: {m:?}");
        assert!(run.deepest < deepest, "{at}: {:e} deep", run.deepest);
        assert!(
            run.energy_drift < drift,
            "{at}: drift {:e}",
            run.energy_drift
        );
    }
}

#[test]
fn the_pileup_has_impacts_of_every_kind_and_the_reference_steps_over_no_touch() {
    // Measured: 55 with walls, 5 sleigh–sleigh, 30 sleigh–puck, 17 puck–puck; a third of each.
    let s = comparison("pileup.toml");
    let reference = reference_run(&s);
    let [w, ss, sp, pp] = kinds(&s, &reference);
    assert!(
        w >= 18 && ss >= 1 && sp >= 10 && pp >= 5,
        "{:?}",
        [w, ss, sp, pp]
    );
    // A touch stepped over leaves two disks overlapping at the step ends in between (4.1e-4 m
    // deep with puck-3 at [-0.8, 0.55]); a touch found ends each step clear.
    assert!(reference.deepest == 0.0, "{:e} deep", reference.deepest);
}

#[test]
fn in_the_pileup_the_first_impacts_agree_with_the_references_pair_for_pair() {
    // Per method: how many of the first impacts name the reference's pairs in its order, the
    // worst time error over them, and the deepest penetration. Every contact is the joints'
    // (`set_every_contact`). Asked: a third of the agreeing impacts measured, 3x the errors.
    let bounds = [
        // Measured 69 agreeing, 4.82e-2 s (the chaos at work by the 69th), 0 m.
        ("rapier-geometric-f64", [23.0, 0.15, 1e-14]),
        // Measured 25, 8.98e-4 s, 0 m (f32 runs repeat exactly).
        ("rapier-geometric-f32", [8.0, 3e-3, 1e-14]),
        // Measured 19, 3.25e-2 s, 1.75e-3 m.
        ("rapier-projection-f64", [6.0, 0.1, 6e-3]),
    ];
    let s = comparison("pileup.toml");
    let reference = reference_run(&s);
    for (method, [agreeing, time, deepest]) in bounds {
        let run = method_run(method, &s);
        let m = matched(&run, &reference);
        assert!(
            m.agreeing as f64 >= agreeing && m.joints_first_error < time,
            "{method}: {m:?}"
        );
        assert!(run.deepest < deepest, "{method}: {:e} deep", run.deepest);
    }
}
