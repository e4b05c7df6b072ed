//! The runs that `nhfork claims --rrd` records: on the paper's data, the circle and the line,
//! the actual motion (closed form) beside the vakonomic motions from λ(0) = 0 and from
//! λ(0) = −m2 v2(0), through the same run loop and recording as `nhfork run`.

use super::data::{self, DataSet};
use crate::methods::MethodInfo;
use crate::reference::vakonomic::{Chart, Multipliers};
use crate::reference::{VAKONOMIC_TOLERANCE, Vakonomic};
use crate::run::{Metrics, ScenarioRun, run_method, run_scenario};
use crate::scenario::Scenario;

/// The vakonomic motion from λ(0) = C − p(0) with C = m1 v1(0), i.e. λ(0) = −m2 v2(0) (not in
/// the registry: recorded by `nhfork claims --rrd` only).
pub static VAKONOMIC_PAPER_FORM: MethodInfo = MethodInfo {
    name: "vakonomic-paper-form",
    summary: "vakonomic motion from λ(0) = −m2 v2(0) (the paper's λ = C − v2 with C = 0)",
    fixed_step: false,
    engine: None,
    fork: Some(|s| {
        Box::new(Vakonomic::with(
            s,
            Chart::XiPhiR2,
            Multipliers::paper_form(&s.fork().masses, &s.fork().initial),
            VAKONOMIC_TOLERANCE,
        ))
    }),
    sleigh: None,
    bodies: None,
};

/// The scenario of one data set: closed form (the reference) and `vakonomic`; [`runs`] adds
/// [`VAKONOMIC_PAPER_FORM`], which the registry does not know.
pub fn scenario(set: &DataSet) -> Scenario {
    let mut s = data::scenario(set, &["closed-form", "vakonomic"], 1e-3);
    s.name = format!("claims-{}", set.name);
    s.description = format!(
        "claim 6 on the {} data: the actual motion (closed-form) and the vakonomic motions from \
         λ(0) = 0 (vakonomic) and λ(0) = −m2 v2(0) (vakonomic-paper-form)",
        set.name
    );
    s.reference = "closed-form";
    s
}

/// The recorded runs, with their metrics: the scenario's, then [`VAKONOMIC_PAPER_FORM`]'s.
pub fn runs() -> Vec<(ScenarioRun, Vec<Metrics>)> {
    [data::paper(), data::circle(), data::line()]
        .iter()
        .map(|set| {
            let s = scenario(set);
            let mut run = run_scenario(&s);
            run.runs.push(run_method(&s, &VAKONOMIC_PAPER_FORM));
            let metrics = run.metrics();
            (run, metrics)
        })
        .collect()
}
