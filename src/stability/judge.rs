//! The verdict on one run: from its stop reason (as the method reported it) and from its
//! samples against the scene's stability limits.
//!
//! Precedence, first that applies:
//!
//! 1. the method stopped, other than at a meeting of the masses that the reference has too:
//!    **diverged**, **lost rank**, **met early** (a meeting the reference does not have) or the
//!    integrator's own stop, or a resting contact the reference does not have. A meeting is the reference's when the reference stops at a meeting
//!    at t_ref and the method stopped at t ≥ t_ref − sample_every, or its own estimate of the
//!    meeting time lies within sample_every of t_ref;
//! 2. a sample passed a limit: **exceeded**, at the first such sample;
//! 3. the method stopped at the reference's meeting of the masses: **met**; or at the
//!    reference's resting contact (within one sampling interval): **rested**;
//! 4. **passed**.
//!
//! A limit passed before a stop of class 1 is kept beside the verdict
//! ([`crate::stability::Cell::first_exceeded`]).

use std::fmt;

use crate::method::{Stop, StopReason};
use crate::run::{MethodRun, Metrics};
use crate::scenario::{ForkScene, PlanarScene, Scenario, SleighScene, SystemScene};

/// The stability limits, as fractions of the scene's own scales; the same at every dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    /// Position error limit, as a fraction of the scene's extent of motion.
    pub position_fraction: f64,
    /// Constraint violation limit, as a fraction of the scene's top speed.
    pub constraint_fraction: f64,
    /// Energy drift limit |E − E0| / |E0| (absolute where E0 = 0).
    pub energy_drift: f64,
}

impl Thresholds {
    /// The same fraction for all three.
    pub fn uniform(fraction: f64) -> Self {
        Self {
            position_fraction: fraction,
            constraint_fraction: fraction,
            energy_drift: fraction,
        }
    }
}

/// The default stability limit: 10 % of each scale, and 10 % energy drift.
pub const DEFAULT_THRESHOLD: f64 = 0.1;

impl Default for Thresholds {
    /// [`DEFAULT_THRESHOLD`] of each scale, and as much energy drift.
    fn default() -> Self {
        Self::uniform(DEFAULT_THRESHOLD)
    }
}

/// A scene's scales, measured on the reference motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneScale {
    /// The largest displacement of a tracked point from its start, max over the reference's
    /// samples: the fork's masses, max(|r1 − r1(0)|, |r2 − r2(0)|), ξ0 where nothing moves; the
    /// sleigh's centre of mass and blade point, |p| (or 1 m for p = 0) where nothing moves.
    pub extent: f64,
    /// The largest speed of a tracked point, max over the reference's samples (the fork's
    /// max(|v1|, |v2|), the sleigh's max(|v_C|, |v_P|)); extent / duration where nothing moves.
    pub speed: f64,
}

impl SceneScale {
    /// The scales of `scenario` from its reference's samples.
    pub fn of(scenario: &Scenario, reference: &MethodRun) -> Self {
        let (mut extent, mut speed, still) = match &scenario.system {
            SystemScene::Fork(f) => fork_scale(f, reference),
            SystemScene::Sleigh(s) => sleigh_scale(s, reference),
            SystemScene::Bodies(b) => bodies_scale(b, reference),
        };
        if !(extent.is_finite() && extent > 0.0) {
            extent = still;
        }
        if !(speed.is_finite() && speed > 0.0) {
            speed = extent / scenario.duration;
        }
        Self { extent, speed }
    }
}

/// The fork's (extent, speed, extent where nothing moves).
fn fork_scale(f: &ForkScene, reference: &MethodRun) -> (f64, f64, f64) {
    let start = f.initial_state();
    let (mut extent, mut speed) = (0.0_f64, 0.0_f64);
    for st in reference.samples.iter().filter_map(|s| s.fork_state()) {
        extent = extent
            .max((st.r1 - start.r1).norm())
            .max((st.r2 - start.r2).norm());
        speed = speed.max(st.v1.norm()).max(st.v2.norm());
    }
    (extent, speed, f.initial.xi)
}

/// The bodies' (extent, speed, extent where nothing moves): over every centre of mass and
/// knife-edge point, as the position error tracks them; 1 m where nothing moves.
fn bodies_scale(b: &PlanarScene, reference: &MethodRun) -> (f64, f64, f64) {
    use crate::bodies::{TrackedPoint, tracked_points};
    let start = tracked_points(&b.scene, &b.start);
    let (mut extent, mut speed) = (0.0_f64, 0.0_f64);
    for st in reference.samples.iter().filter_map(|s| s.bodies_state()) {
        for ((which, p), (_, p0)) in tracked_points(&b.scene, st).iter().zip(&start) {
            extent = extent.max((p - p0).norm());
            let v = match *which {
                TrackedPoint::Centre(i) => st.bodies[i].velocity,
                TrackedPoint::KnifeEdge(k) => {
                    let e = &b.scene.knife_edges()[k];
                    st.bodies[e.body].point_velocity(e.point)
                }
            };
            speed = speed.max(v.norm());
        }
    }
    (extent, speed, 1.0)
}

/// The sleigh's (extent, speed, extent where nothing moves).
fn sleigh_scale(s: &SleighScene, reference: &MethodRun) -> (f64, f64, f64) {
    let p = &s.params;
    let start = s.initial_state();
    let (mut extent, mut speed) = (0.0_f64, 0.0_f64);
    for st in reference.samples.iter().filter_map(|s| s.sleigh_state()) {
        extent = extent
            .max((st.position() - start.position()).norm())
            .max((st.blade_point(p) - start.blade_point(p)).norm());
        speed = speed
            .max(st.velocity().norm())
            .max(st.blade_point_velocity(p).norm());
    }
    let size = p.blade_point.norm();
    (extent, speed, if size > 0.0 { size } else { 1.0 })
}

/// The limits of one scene: a sample passes a limit when its value is above it (or not a
/// number).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Max position error.
    pub position_error: f64,
    /// Max constraint violation.
    pub constraint_violation: f64,
    /// Max energy drift.
    pub energy_drift: f64,
}

impl Limits {
    /// The thresholds applied to a scene's scales.
    pub fn of(thresholds: &Thresholds, scale: &SceneScale) -> Self {
        Self {
            position_error: thresholds.position_fraction * scale.extent,
            constraint_violation: thresholds.constraint_fraction * scale.speed,
            energy_drift: thresholds.energy_drift,
        }
    }

    /// The limit on one quantity.
    pub fn of_quantity(&self, q: Quantity) -> f64 {
        match q {
            Quantity::PositionError => self.position_error,
            Quantity::ConstraintViolation => self.constraint_violation,
            Quantity::EnergyDrift => self.energy_drift,
        }
    }
}

/// A quantity with a limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// The position error ([`crate::run::SampleMetrics::position_error`]).
    PositionError,
    /// The constraint violation ([`crate::run::SampleMetrics::constraint_violation`]).
    ConstraintViolation,
    /// |E − E0| / |E0|.
    EnergyDrift,
}

impl Quantity {
    /// Its name in reasons and the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Self::PositionError => "position error",
            Self::ConstraintViolation => "constraint violation",
            Self::EnergyDrift => "energy drift",
        }
    }

    /// A short name for table cells.
    pub fn short(self) -> &'static str {
        match self {
            Self::PositionError => "position",
            Self::ConstraintViolation => "constraint",
            Self::EnergyDrift => "energy",
        }
    }
}

/// A time for reasons: six decimals, trailing zeros dropped.
pub fn time(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" {
        "0".into()
    } else {
        s.into()
    }
}

/// The first sample at which one or more quantities passed their limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Exceedance {
    /// The sample's time.
    pub t: f64,
    /// Each quantity that passed its limit there, with its value and the limit.
    pub crossed: Vec<(Quantity, f64, f64)>,
}

impl fmt::Display for Exceedance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what: Vec<String> = self
            .crossed
            .iter()
            .map(|(q, v, l)| format!("{} {v:.3e} > {l:.3e}", q.name()))
            .collect();
        write!(f, "{} at t = {}", what.join(", "), time(self.t))
    }
}

/// The verdict on one run.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Ran to the end within the limits.
    Passed,
    /// Stopped at a meeting of the masses: `expected` when the reference meets there too.
    Met {
        /// Time of the last valid state.
        t: f64,
        /// True when the reference stops at a meeting within one sampling interval.
        expected: bool,
        /// The stop's reason and the reference's end.
        detail: String,
    },
    /// Stopped at a resting contact (its impacts accumulating): `expected` when the reference
    /// comes to rest there too.
    Rested {
        /// Time of the last valid state.
        t: f64,
        /// True when the reference stops at a resting contact within one sampling interval.
        expected: bool,
        /// The stop's reason and the reference's end.
        detail: String,
    },
    /// Reported a non-finite or blown-up state.
    Diverged {
        /// Time of the last valid state.
        t: f64,
        /// The stop's reason.
        detail: String,
    },
    /// A constraint matrix lost rank.
    LostRank {
        /// Time of the last valid state.
        t: f64,
        /// The stop's reason.
        detail: String,
    },
    /// The integrator itself gave up.
    Integrator {
        /// Time of the last valid state.
        t: f64,
        /// The stop's reason.
        detail: String,
    },
    /// A sample passed a limit.
    Exceeded(Exceedance),
}

impl Outcome {
    /// A short tag for the CSV: `passed`, `meet`, `diverged`, `rank`, `integrator`, `exceeded`.
    pub fn tag(&self) -> &'static str {
        match self {
            Self::Passed => "passed",
            Self::Met { .. } => "meet",
            Self::Rested { .. } => "rest",
            Self::Diverged { .. } => "diverged",
            Self::LostRank { .. } => "rank",
            Self::Integrator { .. } => "integrator",
            Self::Exceeded(_) => "exceeded",
        }
    }

    /// The time the verdict refers to (None for a pass).
    pub fn time(&self) -> Option<f64> {
        match self {
            Self::Passed => None,
            Self::Met { t, .. }
            | Self::Rested { t, .. }
            | Self::Diverged { t, .. }
            | Self::LostRank { t, .. }
            | Self::Integrator { t, .. } => Some(*t),
            Self::Exceeded(e) => Some(e.t),
        }
    }

    /// True for a pass and for the reference's own meeting of the masses or resting contact.
    pub fn ok(&self) -> bool {
        matches!(
            self,
            Self::Passed | Self::Met { expected: true, .. } | Self::Rested { expected: true, .. }
        )
    }
}

/// The first sample of `metrics` at which a quantity passes its limit (NaN passes every limit).
pub fn first_exceedance(metrics: &Metrics, limits: &Limits) -> Option<Exceedance> {
    let above = |v: f64, l: f64| {
        !matches!(
            v.partial_cmp(&l),
            Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
        )
    };
    metrics.series.iter().find_map(|m| {
        let values = [
            (Quantity::PositionError, m.position_error),
            (
                Quantity::ConstraintViolation,
                Some(m.constraint_violation()),
            ),
            (Quantity::EnergyDrift, Some(m.energy_drift)),
        ];
        let crossed: Vec<(Quantity, f64, f64)> = values
            .into_iter()
            .filter_map(|(q, v)| {
                let (v, l) = (v?, limits.of_quantity(q));
                above(v, l).then_some((q, v, l))
            })
            .collect();
        (!crossed.is_empty()).then_some(Exceedance { t: m.t, crossed })
    })
}

/// What the reference did, for a stop's detail: it `did` so at `matched`'s time when it
/// stops the same way, else where it ends.
fn reference_end(reference: &MethodRun, matched: Option<&Stop>, did: &str) -> String {
    match (&reference.stop, matched) {
        (_, Some(r)) => format!("the reference {did} at t = {:.6}", r.t),
        (Some(r), None) => format!("the reference runs on to t = {:.6}", r.t),
        (None, None) => "the reference runs on to the end".to_string(),
    }
}

/// The verdict on `run`, measured as `metrics` against `reference`, and the first sample that
/// passed a limit (whatever the verdict). `sample_every` is the scene's sampling interval.
pub fn classify(
    run: &MethodRun,
    metrics: &Metrics,
    reference: &MethodRun,
    limits: &Limits,
    sample_every: f64,
) -> (Outcome, Option<Exceedance>) {
    let exceeded = first_exceedance(metrics, limits);
    let stop_outcome = run.stop.as_ref().map(|stop| {
        let t = stop.t;
        match &stop.reason {
            StopReason::MassesMeet { t_meet, .. } => {
                // The engine stops a step or two ahead of a meeting (a swept-distance check),
                // so its own estimate of the meeting time counts as well as its stop.
                let reference_meets = reference.stop.as_ref().filter(|r| {
                    matches!(r.reason, StopReason::MassesMeet { .. })
                        && (t >= r.t - sample_every || (t_meet - r.t).abs() <= sample_every)
                });
                let end = reference_end(reference, reference_meets, "meets");
                Outcome::Met {
                    t,
                    expected: reference_meets.is_some(),
                    detail: format!("{}; {end}", stop.reason),
                }
            }
            StopReason::Diverged { .. } => Outcome::Diverged {
                t,
                detail: stop.reason.to_string(),
            },
            StopReason::LostRank { .. } => Outcome::LostRank {
                t,
                detail: stop.reason.to_string(),
            },
            StopReason::RestingContact { .. } => {
                let rests = reference.stop.as_ref().filter(|r| {
                    matches!(r.reason, StopReason::RestingContact { .. })
                        && (t - r.t).abs() <= sample_every
                });
                let end = reference_end(reference, rests, "comes to rest");
                Outcome::Rested {
                    t,
                    expected: rests.is_some(),
                    detail: format!("{}; {end}", stop.reason),
                }
            }
            StopReason::Integrator { .. } | StopReason::SimultaneousImpacts { .. } => {
                Outcome::Integrator {
                    t,
                    detail: stop.reason.to_string(),
                }
            }
        }
    });
    let outcome = match (stop_outcome, &exceeded) {
        (Some(o), _) if !o.ok() => o,
        (_, Some(e)) => Outcome::Exceeded(e.clone()),
        (Some(o), None) => o,
        (None, None) => Outcome::Passed,
    };
    (outcome, exceeded)
}
