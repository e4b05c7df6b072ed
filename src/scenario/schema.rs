//! The scenario file as written: every value keeps its place in the file, so that a value that
//! parses but makes no sense can still be reported with its line and column.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// A value with its byte range in the file.
pub type At<T> = Spanned<T>;

/// The `system` key alone, read before the rest: it decides which `[initial]` and `[forces]`
/// the file has.
#[derive(Debug, Deserialize)]
pub struct RawSystem {
    pub system: Option<At<String>>,
}

/// The top level of a scenario file, with the `[initial]` table `I` and the `[forces]` table
/// `F` of its system. Both systems' body tables, and the fork's `[[walls]]` and `[contacts]`,
/// are read in either file, so that one in the wrong file is refused with its place and a
/// message, not as an unknown key.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario<I, F> {
    pub system: Option<At<String>>,
    pub name: Option<At<String>>,
    pub description: Option<At<String>>,
    pub duration: At<f64>,
    pub dt: At<f64>,
    pub sample_every: At<f64>,
    pub methods: Option<At<Vec<At<String>>>>,
    pub reference: Option<At<String>>,
    pub bodies: Option<At<RawBodies>>,
    pub sleigh: Option<At<RawSleighBody>>,
    pub body: Option<At<Vec<At<RawBody>>>>,
    pub knife_edge: Option<At<Vec<At<RawKnifeEdge>>>>,
    pub revolute: Option<At<Vec<At<RawRevolute>>>>,
    pub spring: Option<At<Vec<At<RawBodySpring>>>>,
    pub drive: Option<At<Vec<At<RawDrive>>>>,
    pub initial: I,
    pub forces: Option<F>,
    pub walls: Option<At<Vec<At<RawWall>>>>,
    pub contacts: Option<At<RawContacts>>,
    pub tolerances: Option<BTreeMap<At<String>, RawTolerances>>,
    pub rapier: Option<RawRapier>,
}

/// `[rapier]`: the IntegrationParameters a user would tune.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRapier {
    pub substeps: Option<At<i64>>,
    pub pgs_iterations: Option<At<i64>>,
    pub warmstart: Option<At<f64>>,
    pub max_linear_velocity: Option<At<f64>>,
    pub length_unit: Option<At<f64>>,
}

/// The fork's `[bodies]`: the masses and, for walls, the radii of their disks.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBodies {
    pub m1: Option<At<f64>>,
    pub m2: Option<At<f64>>,
    pub r1: Option<At<f64>>,
    pub r2: Option<At<f64>>,
}

/// One of the fork's `[[walls]]`: a half-plane through `point`, free along `normal`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWall {
    pub point: At<[f64; 2]>,
    pub normal: At<[f64; 2]>,
}

/// `[contacts]`: how the disks bounce off the walls (and, for bodies, off each other).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawContacts {
    pub restitution: Option<At<f64>>,
    pub friction: Option<At<f64>>,
}

/// The fork's `[initial]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub xi: At<f64>,
    pub xi_dot: At<f64>,
    pub phi: At<f64>,
    pub phi_dot: At<f64>,
    pub x1: At<f64>,
    pub y1: At<f64>,
}

/// The fork's `[forces]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawForces {
    pub gravity: Option<At<[f64; 2]>>,
    pub spring: Option<RawSpring>,
}

/// The sleigh's `[sleigh]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSleighBody {
    pub mass: At<f64>,
    pub inertia: At<f64>,
    pub blade_point: At<[f64; 2]>,
    pub blade: At<[f64; 2]>,
}

/// The sleigh's `[initial]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSleighInitial {
    pub x: At<f64>,
    pub y: At<f64>,
    pub theta: At<f64>,
    pub speed: At<f64>,
    pub omega: At<f64>,
}

/// The sleigh's `[forces]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSleighForces {
    pub gravity: Option<At<[f64; 2]>>,
}

/// One of the bodies' `[[body]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    pub name: At<String>,
    pub mass: At<f64>,
    pub inertia: At<f64>,
    pub position: At<[f64; 2]>,
    pub angle: At<f64>,
    pub velocity: At<[f64; 2]>,
    pub omega: At<f64>,
    pub radius: Option<At<f64>>,
    pub half_extents: Option<At<[f64; 2]>>,
    pub fixed: Option<At<bool>>,
}

/// One of the bodies' `[[knife_edge]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawKnifeEdge {
    pub body: At<String>,
    pub point: At<[f64; 2]>,
    pub blade: At<[f64; 2]>,
    pub max_lateral_force: Option<At<f64>>,
}

/// One of the bodies' `[[revolute]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRevolute {
    pub bodies: At<[At<String>; 2]>,
    pub anchors: At<[[f64; 2]; 2]>,
    pub steer: Option<At<Vec<At<[f64; 2]>>>>,
}

/// One of the bodies' `[[drive]]`: a force (body frame) and torque from a schedule.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDrive {
    pub body: At<String>,
    pub point: Option<At<[f64; 2]>>,
    pub schedule: At<Vec<At<[f64; 4]>>>,
}

/// One of the bodies' `[[spring]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBodySpring {
    pub bodies: At<[At<String>; 2]>,
    pub anchors: At<[[f64; 2]; 2]>,
    pub stiffness: At<f64>,
    pub rest_length: At<f64>,
}

/// The bodies' `[initial]`: there is none (each `[[body]]` holds its own start), so any such
/// table is refused with its place.
pub type RawBodiesInitial = Option<At<toml::Table>>;

/// The keys of the fork's `[initial]` and `[forces]`, as dotted paths.
pub const FORK_KEYS: &[&str] = &[
    "initial.xi",
    "initial.xi_dot",
    "initial.phi",
    "initial.phi_dot",
    "initial.x1",
    "initial.y1",
    "forces.gravity",
    "forces.spring",
];

/// The keys of the sleigh's `[initial]` and `[forces]`, as dotted paths.
pub const SLEIGH_KEYS: &[&str] = &[
    "initial.x",
    "initial.y",
    "initial.theta",
    "initial.speed",
    "initial.omega",
    "forces.gravity",
];

/// The keys of the bodies' `[forces]`, as dotted paths.
pub const BODIES_KEYS: &[&str] = &["forces.gravity"];

/// `[forces] spring = { ... }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpring {
    pub stiffness: At<f64>,
    pub rest_length: At<f64>,
}

/// `[tolerances.<method>]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTolerances {
    pub max_position_error: Option<At<f64>>,
    pub position_error_until: Option<At<f64>>,
    pub max_constraint_violation: Option<At<f64>>,
    pub max_energy_drift: Option<At<f64>>,
}
