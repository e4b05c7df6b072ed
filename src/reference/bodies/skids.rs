//! Blades that skid in the bodies' reference: each limited blade's mode, its changes located
//! on the dense output (a holding blade's force reaching its limit, a skidding one's slip
//! reaching 0), and the friction's work.

use std::num::NonZeroUsize;

use gauss_quad::legendre::GaussLegendre;

use crate::bodies::{
    BladeMode, BodiesState, accelerations_skidding, friction_power, knife_edge_residuals,
    settle_modes,
};

use super::{BodiesEvent, BodiesReference};

/// Gauss–Legendre nodes per accepted step for the friction's work: the slip is smooth within
/// a step (a step ends at each change of mode), and DOP853's steps are short beside its
/// variation at the reference's tolerance.
const WORK_NODES: usize = 8;

/// One change of a blade's mode.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeChange {
    /// The knife edge.
    pub knife_edge: usize,
    /// The bracket of the change, at most
    /// [`IMPACT_TIME_TOLERANCE`](crate::reference::bounce::IMPACT_TIME_TOLERANCE) wide: the old
    /// mode still consistent at its first end (the force within the limit, or the slip of its
    /// sign), not at its second, where the integration restarts.
    pub bracket: [f64; 2],
    /// The mode before.
    pub from: BladeMode,
    /// The mode after (holding, or skidding the other way if the force that would hold it
    /// passes the limit).
    pub to: BladeMode,
    /// The state at the bracket's second end.
    pub state: BodiesState,
}

/// The friction's work so far, accrued step by step.
pub(super) struct FrictionWork {
    /// ∫ F |w| dt over the skidding blades, up to `until`.
    pub(super) work: f64,
    /// The time up to which `work` is accrued.
    pub(super) until: f64,
    /// The rule's nodes and weights on [−1, 1].
    nodes: Vec<(f64, f64)>,
}

impl FrictionWork {
    pub(super) fn new() -> Self {
        let rule = GaussLegendre::new(NonZeroUsize::new(WORK_NODES).expect("WORK_NODES > 0"));
        Self {
            work: 0.0,
            until: 0.0,
            nodes: rule.as_node_weight_pairs().to_vec(),
        }
    }
}

impl BodiesReference {
    /// Knife edge `k`'s consistency at `s` in its current mode: F − |λ| while it holds (its
    /// force within the limit), slip · w while it skids (its slip of its sign); None for a
    /// blade with no limit. Positive while the mode holds; a NaN (a rank loss) never ends it.
    fn margin(&self, s: &BodiesState, k: usize) -> Option<f64> {
        let limit = self.scene().knife_edges()[k].max_lateral_force?;
        let margin = match self.system.modes()[k] {
            BladeMode::Holding => {
                let modes = self.system.modes();
                let acc = accelerations_skidding(self.scene(), s, self.system.active(), modes);
                acc.map_or(f64::NAN, |a| limit - a.multipliers[k].abs())
            }
            BladeMode::Skidding { slip } => slip * knife_edge_residuals(self.scene(), s)[k],
        };
        Some(if margin.is_nan() { 1.0 } else { margin })
    }

    /// The first blade whose mode stops holding in the last step, with the bracket of the
    /// change on the dense output.
    pub(super) fn find_blade_change(&self) -> Option<(BodiesEvent, f64)> {
        if !self.scene().has_lateral_limits() {
            return None;
        }
        let margin_at = |t: f64, k: usize| {
            let s = self.state_of(&self.solver.interpolate(t));
            self.margin(&s, k).unwrap_or(1.0)
        };
        let event = |knife_edge, consistent_until| BodiesEvent::Blade {
            knife_edge,
            consistent_until,
        };
        self.first_turn(0..self.scene().knife_edges().len(), margin_at, event)
    }

    /// Changes knife edge `k`'s mode at `at`: a holding blade skids, its slip −sign λ; a
    /// skidding one holds, unless the force that would hold it passes its limit, and then it
    /// skids the other way ([`settle_modes`], which also lets any other blade that now needs
    /// too much skid). The integration restarts there.
    pub(super) fn change_blade(&mut self, k: usize, consistent_until: f64, at: f64) {
        self.accrue_work(at);
        let s = self.state_of(&self.solver.interpolate(at));
        let mut modes = self.system.modes().to_vec();
        let from = modes[k];
        modes[k] = match from {
            BladeMode::Holding => {
                let acc = accelerations_skidding(self.scene(), &s, self.system.active(), &modes);
                let lambda = acc.map_or(0.0, |a| a.multipliers[k]);
                BladeMode::Skidding {
                    slip: -lambda.signum(),
                }
            }
            BladeMode::Skidding { .. } => BladeMode::Holding,
        };
        let active = self.system.active();
        let modes = settle_modes(self.scene(), &s, active, modes.clone()).unwrap_or(modes);
        self.blade_changes.push(BladeChange {
            knife_edge: k,
            bracket: [consistent_until, at],
            from,
            to: modes[k],
            state: s.clone(),
        });
        self.system.set_modes(modes);
        self.restart(at, &s);
    }

    /// The blades' modes settled at `s` (after an impact or a release, whose change of the
    /// velocities or the rows may ask more of a holding blade than its limit).
    pub(super) fn settle_blades(&mut self, s: &BodiesState) {
        if !self.scene().has_lateral_limits() {
            return;
        }
        let modes = self.system.modes().to_vec();
        let active = self.system.active();
        let settled = settle_modes(self.scene(), s, active, modes.clone()).unwrap_or(modes);
        self.system.set_modes(settled);
    }

    /// Adds the friction's work over the last step up to `upto` (from where it was accrued),
    /// by Gauss–Legendre on the dense output.
    pub(super) fn accrue_work(&mut self, upto: f64) {
        if !self.scene().has_lateral_limits() {
            return;
        }
        let lo = self.work.until.max(self.solver.t_prev());
        if upto > lo && self.system.modes().iter().any(|m| m.skids()) {
            let (mid, half) = (0.5 * (lo + upto), 0.5 * (upto - lo));
            let power = |t: f64| {
                let s = self.state_of(&self.solver.interpolate(t));
                -friction_power(self.scene(), &s, self.system.modes())
            };
            let sum: f64 = (self.work.nodes.iter())
                .map(|&(x, w)| w * power(mid + half * x))
                .sum();
            self.work.work += half * sum;
        }
        self.work.until = self.work.until.max(upto);
    }
}
