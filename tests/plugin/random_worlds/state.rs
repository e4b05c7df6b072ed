//! What a step of a random world must leave: the bodies' state read through rapier, the checks
//! of a step that succeeded and of one that failed, and the tally of outcomes.

use std::collections::{BTreeMap, HashMap};
use std::fmt;

use nhfork::joints::f64::prelude::*;

use super::spec::Built;

/// A knife edge holds to this fraction of its body's speed scale.
const RESIDUAL: f64 = 1e-9;
/// The speed scale's floor (m/s): a body at rest is held to 1e-12 m/s ...
const SPEED_FLOOR: f64 = 1e-3;
/// ... plus the velocity that a position's round-off of 1e-14 m makes over the step (the
/// geometric step and the projection onto rapier's joints close positions, and a velocity
/// of Φ/h follows): 1e-9 × LENGTH_FLOOR / h. Measured: a nearly locked group (its joints
/// leave it almost no freedom) kept 6.4e-11 m/s at a speed of 1.3e-10 m/s, 1.0× a floor of
/// 1e-6 m / h; 1e-5 gives that world a margin of 10.
const LENGTH_FLOOR: f64 = 1e-5;
/// A rapier joint the solver takes is closed to this (m; rad for a fixed joint's angle).
const GAP: f64 = 1e-8;

/// One body as rapier holds it: its pose and kinematic target, velocity, user force and
/// torque, gravity scale, and whether it is enabled and sleeps.
#[derive(Clone, Debug)]
pub struct BodyView {
    pub values: [f64; 15],
    pub enabled: bool,
    pub sleeping: bool,
}

impl BodyView {
    fn of(rb: &RigidBody) -> Self {
        let (p, q) = (rb.position(), rb.next_position());
        let (v, f) = (rb.linvel(), rb.user_force());
        Self {
            values: [
                p.translation.x,
                p.translation.y,
                p.rotation.cos(),
                p.rotation.sin(),
                q.translation.x,
                q.translation.y,
                q.rotation.cos(),
                q.rotation.sin(),
                v.x,
                v.y,
                rb.angvel(),
                f.x,
                f.y,
                rb.user_torque(),
                rb.gravity_scale(),
            ],
            enabled: rb.is_enabled(),
            sleeping: rb.is_sleeping(),
        }
    }

    fn same(&self, other: &Self) -> bool {
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        self.enabled == other.enabled
            && self.sleeping == other.sleeping
            && self
                .values
                .iter()
                .zip(&other.values)
                .all(|(a, b)| same(*a, *b))
    }

    fn speed(&self, extent: f64) -> f64 {
        self.values[8].hypot(self.values[9]) + self.values[10].abs() * extent
    }
}

/// Every body of the world, by handle.
pub struct WorldState(pub BTreeMap<(u32, u32), BodyView>);

impl WorldState {
    pub fn of(built: &Built) -> Self {
        Self::of_world(&built.world.bodies)
    }

    pub fn of_world(bodies: &RigidBodySet) -> Self {
        Self(
            bodies
                .iter()
                .map(|(h, rb)| (h.into_raw_parts(), BodyView::of(rb)))
                .collect(),
        )
    }
}

/// Every body as it was.
pub fn assert_same(before: &WorldState, after: &WorldState) {
    assert_eq!(before.0.len(), after.0.len());
    for (h, b) in &before.0 {
        assert!(
            after.0[h].same(b),
            "body {h:?}: {b:?} before, {:?} after",
            after.0[h]
        );
    }
}

/// A step that succeeded: every enabled body finite, every knife edge of a dynamic body held
/// (after impacts too), every rapier joint the solver takes closed.
pub fn check_success(
    built: &Built,
    before: &WorldState,
    after: &WorldState,
    impacts: usize,
    tally: &mut Tally,
) -> Result<(), String> {
    if let Some((h, _)) =
        (after.0.iter()).find(|(_, b)| b.enabled && !b.values.iter().all(|x| x.is_finite()))
    {
        return Err(format!("body {h:?} was left non-finite"));
    }
    let bodies = &built.world.bodies;
    let linked = links(built);
    if impacts > 0 {
        tally.impact_steps += 1;
    }
    for (k, joint) in built.joints.iter().filter(|(_, j)| j.enabled) {
        let body = joint.kind.bodies()[0].expect("a knife edge has a body");
        if !bodies.get(body).is_some_and(|b| b.is_dynamic()) {
            continue;
        }
        let speed = speed_scale(built, &linked, body, [before, after]);
        let r = built
            .joints
            .residual(bodies, k)
            .expect("the joint's bodies are there")
            .abs();
        let relative =
            r / (speed + SPEED_FLOOR + LENGTH_FLOOR / built.world.integration_parameters.dt);
        tally.residual = tally.residual.max(relative);
        if relative > RESIDUAL {
            return Err(format!(
                "knife edge {k} left {r:.3e} m/s at a speed scale of {speed:.3e} m/s ({impacts} impacts)"
            ));
        }
    }
    for (_, j) in built
        .world
        .impulse_joints
        .iter()
        .filter(|(_, j)| !j.data.is_enabled())
    {
        let (Some(a), Some(b)) = (bodies.get(j.body1()), bodies.get(j.body2())) else {
            continue;
        };
        let (fa, fb) = (
            *a.position() * j.data.local_frame1,
            *b.position() * j.data.local_frame2,
        );
        let gap = (fa.translation - fb.translation).length();
        let locked_angle = j.data.locked_axes.contains(JointAxesMask::ANG_X);
        let turn = if locked_angle {
            fa.rotation.angle_between(&fb.rotation).abs()
        } else {
            0.0
        };
        tally.gap = tally.gap.max(gap.max(turn));
        if gap > GAP || turn > GAP {
            return Err(format!(
                "a rapier joint of {:?} ({:?}) and {:?} ({:?}) opened by {gap:.3e} m and {turn:.3e} rad",
                j.body1(),
                a.body_type(),
                j.body2(),
                b.body_type()
            ));
        }
    }
    Ok(())
}

/// Each body's representative among the bodies linked to it by the joints (knife edges and
/// all of rapier's joints): a joint's solve mixes its bodies' velocities, and its residual's
/// round-off is that of the fastest of them.
fn links(built: &Built) -> HashMap<RigidBodyHandle, RigidBodyHandle> {
    let mut root: HashMap<RigidBodyHandle, RigidBodyHandle> = HashMap::new();
    fn find(
        root: &HashMap<RigidBodyHandle, RigidBodyHandle>,
        mut b: RigidBodyHandle,
    ) -> RigidBodyHandle {
        while let Some(&r) = root.get(&b).filter(|r| **r != b) {
            b = r;
        }
        b
    }
    let pairs = built.joints.iter().map(|(_, j)| j.kind.bodies());
    let rapier = built
        .world
        .impulse_joints
        .iter()
        .map(|(_, j)| [Some(j.body1()), Some(j.body2())]);
    for pair in pairs.chain(rapier) {
        if let [Some(a), Some(b)] = pair {
            let (ra, rb) = (find(&root, a), find(&root, b));
            root.insert(ra, rb);
        }
    }
    built.bodies.iter().map(|&b| (b, find(&root, b))).collect()
}

/// The speed scale of `body`'s knife edges: the largest over the step (`states`, before and
/// after) of |v| + |ω| · extent among the bodies linked to it.
fn speed_scale(
    built: &Built,
    linked: &HashMap<RigidBodyHandle, RigidBodyHandle>,
    body: RigidBodyHandle,
    states: [&WorldState; 2],
) -> f64 {
    let group = linked[&body];
    let mut speed = 0.0f64;
    for (b, _) in linked.iter().filter(|(_, r)| **r == group) {
        let key = b.into_raw_parts();
        for s in states.iter().filter_map(|s| s.0.get(&key)) {
            speed = speed.max(s.speed(built.extent[b]));
        }
    }
    speed
}

/// A step that failed: its error names a body or joint of the world, in its message too, and
/// every body is as it was before the step.
pub fn check_failure(
    built: &Built,
    e: &NonholonomicError,
    before: &WorldState,
    after: &WorldState,
) -> Result<(), String> {
    let shown = e.to_string();
    let named = names(e);
    if named.is_empty() {
        return Err("it names no body or joint".into());
    }
    if let NonholonomicError::LostRank { bodies, .. }
    | NonholonomicError::NotConverged { bodies, .. } = e
        && bodies.is_empty()
    {
        return Err("a lost rank or a Newton that did not converge names no body".into());
    }
    for name in &named {
        let known = match name {
            Named::Body(b) => built.bodies.contains(b),
            Named::Joint(j) => built.knives.contains(j),
            Named::Rapier(j) => built.rapier_joints.contains(j),
        };
        if !known {
            return Err(format!("it names {name:?}, which is not of the world"));
        }
    }
    if let Some(Named::Body(b)) = named.first()
        && !shown.contains(&format!("{:?}", b.into_raw_parts()))
    {
        return Err(format!("its message does not name the body: {shown}"));
    }
    if before.0.len() != after.0.len() {
        return Err("bodies came or went".into());
    }
    for (h, b) in &before.0 {
        if !after.0.get(h).is_some_and(|a| a.same(b)) {
            return Err(format!(
                "body {h:?} was {b:?} before the step and {:?} after",
                after.0.get(h)
            ));
        }
    }
    Ok(())
}

#[derive(Debug)]
enum Named {
    Body(RigidBodyHandle),
    Joint(NonholonomicJointHandle),
    Rapier(ImpulseJointHandle),
}

/// The bodies and joints an error names.
fn names(e: &NonholonomicError) -> Vec<Named> {
    use NonholonomicError as E;
    match e {
        E::LostRank {
            joints,
            rapier_joints,
            bodies,
            ..
        }
        | E::NotConverged {
            joints,
            rapier_joints,
            bodies,
            ..
        } => {
            let ours = joints.iter().map(|j| Named::Joint(*j));
            let rapier = rapier_joints.iter().map(|j| Named::Rapier(*j));
            // The bodies after the joints: with no joint to name, they are what it names.
            ours.chain(rapier)
                .chain(bodies.iter().map(|b| Named::Body(*b)))
                .collect()
        }
        E::MissingBody { joint, body } | E::MultibodyLink { joint, body } => {
            vec![Named::Body(*body), Named::Joint(*joint)]
        }
        E::BadLimit { joint, .. } | E::Unsupported { joint } => vec![Named::Joint(*joint)],
        E::NoMass { body }
        | E::NonFinite { body }
        | E::Quarantined { body }
        | E::ImpactsAccumulate { body, .. }
        | E::Stalled { body }
        | E::FrictionUnsolved { body, .. }
        | E::TooFast { body, .. } => vec![Named::Body(*body)],
    }
}

/// How a step ended.
pub enum Outcome {
    Stepped,
    Failed(NonholonomicError),
}

/// The runs' steps and failures, and the largest residual and gap met.
#[derive(Default)]
pub struct Tally {
    pub runs: usize,
    pub steps: usize,
    pub failures: BTreeMap<&'static str, usize>,
    pub residual: f64,
    pub gap: f64,
    /// Steps with an impact.
    pub impact_steps: usize,
}

impl Tally {
    pub fn count(&mut self, outcome: Outcome) {
        self.steps += 1;
        if let Outcome::Failed(e) = outcome {
            *self.failures.entry(variant(&e)).or_default() += 1;
        }
    }

    /// Every check above is met by enough steps not to be vacuous.
    pub fn assert_not_vacuous(&self, cases: u32) {
        let failed: usize = self.failures.values().sum();
        assert!(
            self.steps > 100 * cases as usize,
            "only {} steps",
            self.steps
        );
        assert!(failed * 20 >= cases as usize, "only {failed} failed steps");
        let non_finite = self.failures.get("NonFinite").copied().unwrap_or(0);
        assert!(
            non_finite * 20 >= cases as usize,
            "only {non_finite} non-finite inputs"
        );
    }
}

fn variant(e: &NonholonomicError) -> &'static str {
    use NonholonomicError as E;
    match e {
        E::LostRank { .. } => "LostRank",
        E::MissingBody { .. } => "MissingBody",
        E::BadLimit { .. } => "BadLimit",
        E::NoMass { .. } => "NoMass",
        E::NonFinite { .. } => "NonFinite",
        E::Quarantined { .. } => "Quarantined",
        E::NotConverged { .. } => "NotConverged",
        E::ImpactsAccumulate { .. } => "ImpactsAccumulate",
        E::Stalled { .. } => "Stalled",
        E::FrictionUnsolved { .. } => "FrictionUnsolved",
        E::Unsupported { .. } => "Unsupported",
        E::MultibodyLink { .. } => "MultibodyLink",
        E::TooFast { .. } => "TooFast",
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{} runs, {} steps ({} with impacts); failed steps {:?}; largest residual {:.2e} of the speed scale, largest gap {:.2e}",
            self.runs, self.steps, self.impact_steps, self.failures, self.residual, self.gap
        )
    }
}
