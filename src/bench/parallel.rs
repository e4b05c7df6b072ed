//! With the `parallel` feature: each world stepped on all of rayon's threads against the same
//! world on one thread, interleaved in rounds like the rest of the bench.

use super::{BenchConfig, Stats, Subject, measure, ratio_stats};
use crate::scenario::Scenario;

/// The smallest world whose speedup is measured: below it the joints' groups stay on the
/// caller's thread, and rapier's islands are few.
pub const SPEEDUP_FROM: usize = 10_000;

/// Per subject, per count of at least [`SPEEDUP_FROM`]: the one-thread time over the
/// all-threads time, over rounds. Empty counts where the configuration has none.
pub(super) fn speedups(
    scenario: &Scenario,
    subjects: &[Subject],
    config: &BenchConfig,
    progress: &mut dyn FnMut(&str),
) -> Vec<Vec<(usize, Option<Stats>)>> {
    let counts: Vec<usize> = config
        .counts
        .iter()
        .copied()
        .filter(|&n| n >= SPEEDUP_FROM)
        .collect();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build();
    let Ok(one) = one else {
        return vec![Vec::new(); subjects.len()];
    };
    let mut out = vec![Vec::new(); subjects.len()];
    for &n in &counts {
        let (steps, warmup, rounds) = (
            config.steps_for(n),
            config.warmup_for(n),
            config.scale_rounds,
        );
        for (i, s) in subjects.iter().enumerate() {
            let (mut serial, mut parallel) = (Vec::new(), Vec::new());
            for round in 0..rounds {
                progress(&format!(
                    "N = {n}, speedup round {}/{rounds}: {}",
                    round + 1,
                    s.name()
                ));
                let time = |b: Result<super::Batch, String>| b.ok().map(|b| b.ns_per_fork_step);
                serial.push(time(one.install(|| measure(scenario, s, n, warmup, steps))));
                parallel.push(time(measure(scenario, s, n, warmup, steps)));
            }
            out[i].push((n, ratio_stats(&serial, &parallel)));
        }
    }
    out
}
