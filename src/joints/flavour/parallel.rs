//! With the `parallel` feature: a stage's groups solved on rayon's pool, each chunk of groups
//! with a scratch of its own, the same arithmetic group by group as on the caller's thread.

use super::apply::{GroupPart, Stage, failure};
use super::error::NonholonomicError;
use super::forces::ForceFieldInF64;
use super::group::{GroupFailure, Scratch};
use super::solver::NonholonomicSolver;

/// Groups per rayon task, each task with its own scratch.
const PARALLEL_CHUNK: usize = 64;

impl NonholonomicSolver {
    /// A stage's groups on rayon's pool, in chunks of [`PARALLEL_CHUNK`], each
    /// with scratch buffers of its own that the solver keeps; the same arithmetic group by group,
    /// so the same result bit for bit. The first failure in the groups' order is the one
    /// reported.
    pub(super) fn solve_groups_in_parallel(
        &mut self,
        stage: Stage,
        h: f64,
        field: &dyn ForceFieldInF64,
    ) -> Result<(), NonholonomicError> {
        use rayon::prelude::*;
        let groups = &self.groups;
        let bodies = || groups.list.iter().map(|g| g.bodies.clone());
        let joints = || groups.list.iter().map(|g| g.joints.clone());
        let mut parts: Vec<(usize, GroupPart)> = split_by(&mut self.out, bodies())
            .into_iter()
            .zip(split_by(&mut self.kicks, bodies()))
            .zip(split_by(&mut self.mus, joints()))
            .zip(split_by(&mut self.impulses, joints()))
            .zip(split_by(&mut self.poses, bodies()))
            .enumerate()
            .filter(|(gi, _)| self.active[*gi])
            .map(|(gi, ((((out, kicks), mus), impulses), poses))| {
                let g = &groups.list[gi];
                let part = GroupPart {
                    joints: &groups.joints[g.joints.clone()],
                    states: &self.states[g.bodies.clone()],
                    out,
                    kicks,
                    mus,
                    impulses,
                    poses,
                    diagonal: g.diagonal,
                    plain: g.plain,
                };
                (gi, part)
            })
            .collect();
        // A scratch per chunk of groups, kept between stages: a stage allocates no scratch.
        let chunks = parts.len().div_ceil(PARALLEL_CHUNK);
        if self.scratches.len() < chunks {
            self.scratches.resize_with(chunks, Scratch::default);
        }
        let failures: Vec<(usize, GroupFailure)> = parts
            .par_chunks_mut(PARALLEL_CHUNK)
            .zip(self.scratches.par_iter_mut())
            .filter_map(|(chunk, scratch)| {
                chunk.iter_mut().find_map(|(gi, part)| {
                    let solved = part.solve(scratch, stage, h, field, None);
                    solved.err().map(|f| (*gi, f))
                })
            })
            .collect();
        match failures.into_iter().min_by_key(|(gi, _)| *gi) {
            Some((gi, f)) => Err(failure(groups, gi, f)),
            None => Ok(()),
        }
    }
}

/// `items` cut into the consecutive, ascending `ranges` (what lies between them is left out).
fn split_by<T>(
    items: &mut [T],
    ranges: impl Iterator<Item = std::ops::Range<usize>>,
) -> Vec<&mut [T]> {
    let mut parts = Vec::new();
    let (mut rest, mut at) = (items, 0);
    for r in ranges {
        let (_, tail) = std::mem::take(&mut rest).split_at_mut(r.start - at);
        let (part, tail) = tail.split_at_mut(r.len());
        parts.push(part);
        (rest, at) = (tail, r.end);
    }
    parts
}
