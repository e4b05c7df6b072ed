//! One sampling interval per scene that every dt of the map divides, so that every run of a
//! scene is measured at the same times against the same reference samples.

use crate::scenario::Scenario;

/// `whole / part` is a whole number ≥ 1, to within rounding of the decimal inputs (the same
/// test the scenario loader applies).
fn divides(part: f64, whole: f64) -> bool {
    let ratio = whole / part;
    let n = ratio.round();
    n >= 1.0 && (ratio - n).abs() <= 1e-9 * n.max(1.0)
}

/// The sampling interval for `scenario` at every dt of `dts`:
///
/// 1. the scenario's own `sample_every`, if every dt divides it;
/// 2. else the smallest whole multiple m · dt_max (m = 1, 2, …) of the largest dt that every dt
///    divides and that divides the duration;
/// 3. else none: refused with a message naming the scene.
///
/// With the default dts 1/30 · 2^-k every other dt divides the largest, so (2) gives 1/30
/// wherever the duration is a whole multiple of it.
pub fn common_sample_every(scenario: &Scenario, dts: &[f64]) -> Result<f64, String> {
    if dts.is_empty() {
        return Err("no dt given".into());
    }
    if let Some(bad) = dts.iter().find(|dt| !(dt.is_finite() && **dt > 0.0)) {
        return Err(format!("dt = {bad} must be positive and finite"));
    }
    let fits = |every: f64| {
        dts.iter().all(|&dt| divides(dt, every))
            && divides(every, scenario.duration)
            && dts
                .iter()
                .all(|&dt| scenario.with_timing(dt, every).is_ok())
    };
    if fits(scenario.sample_every) {
        return Ok(scenario.sample_every);
    }
    let largest = dts.iter().copied().fold(0.0, f64::max);
    let most = (scenario.duration / largest + 0.5).floor() as u64;
    (1..=most)
        .map(|m| m as f64 * largest)
        .find(|&every| fits(every))
        .ok_or_else(|| {
            format!(
                "{} ({}): no sampling interval fits every dt and the duration {} s: it must be a \
                 whole multiple of every dt and divide the duration; its own sample_every = {} \
                 does not, nor does any multiple of the largest dt {largest}; choose dts that \
                 divide it (e.g. 1/30 · 2^-k)",
                scenario.name, scenario.origin, scenario.duration, scenario.sample_every
            )
        })
}
