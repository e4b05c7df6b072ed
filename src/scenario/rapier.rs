//! The `[rapier]` table of a scenario file: the settings of the rapier worlds, plain data that
//! the engine builds its worlds from (as `engine::RapierSettings`, with feature `f64` alone).

/// The settings of a rapier world, with rapier's defaults; the speed cap is off unless set. A
/// scenario's `[rapier]` gives them.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RapierSettings {
    /// Solver substeps per step (`IntegrationParameters::num_solver_iterations`, default 4).
    pub substeps: usize,
    /// PGS iterations per substep (`num_internal_pgs_iterations`, default 1).
    pub pgs_iterations: usize,
    /// Warm-start coefficient in [0, 1] (default 1).
    pub warmstart: f64,
    /// Speed cap per substep (`normalized_max_linear_velocity`); None: no cap.
    pub max_linear_velocity: Option<f64>,
    /// Length unit (default 1).
    pub length_unit: f64,
}

impl Default for RapierSettings {
    fn default() -> Self {
        Self {
            substeps: 4,
            pgs_iterations: 1,
            warmstart: 1.0,
            max_linear_velocity: None,
            length_unit: 1.0,
        }
    }
}
