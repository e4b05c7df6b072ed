//! The scenario file as written: every value keeps its place in the file, so that a value that
//! parses but makes no sense can still be reported with its line and column.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::Spanned;

/// A value with its byte range in the file.
pub type At<T> = Spanned<T>;

/// The top level of a scenario file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub name: Option<At<String>>,
    pub description: Option<At<String>>,
    pub duration: At<f64>,
    pub dt: At<f64>,
    pub sample_every: At<f64>,
    pub methods: Option<At<Vec<At<String>>>>,
    pub reference: Option<At<String>>,
    pub bodies: Option<RawBodies>,
    pub initial: RawInitial,
    pub forces: Option<RawForces>,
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

/// `[bodies]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBodies {
    pub m1: Option<At<f64>>,
    pub m2: Option<At<f64>>,
}

/// `[initial]`.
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

/// `[forces]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawForces {
    pub gravity: Option<At<[f64; 2]>>,
    pub spring: Option<RawSpring>,
}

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
    pub max_constraint_violation: Option<At<f64>>,
    pub max_energy_drift: Option<At<f64>>,
}
