//! The metrics of one sample, per system: the position error against the reference's sample,
//! the constraint residuals, the energy, the first integrals and the reactions.

use nalgebra::Vector2;

use crate::fork::{Integrals, Residuals};
use crate::method::{Reactions, Sample, SystemState};
use crate::scenario::{ForkScene, PlanarScene, SleighScene, SystemScene};

/// The constraint residuals of a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConstraintResiduals {
    /// The fork's knife edges v1·e_r and v2·e_φ (and the paper's v1·v2).
    Fork(Residuals),
    /// The sleigh's knife edge: the blade point's velocity across the blade, n · v_P.
    Sleigh(f64),
    /// The bodies' largest knife-edge residual |n · v_P| and largest revolute gap.
    Bodies {
        /// max |n · v_P| over the knife edges that hold (0 without any).
        knife: f64,
        /// max over the revolutes of the anchors' distance (0 without any).
        joint_gap: f64,
        /// max |n · v_P| over the knife edges that skid: their slip speed, which their limit
        /// allows (0 when none skids).
        slip: f64,
        /// The largest slip angle of those (radians; 0 when none skids), in a scene whose
        /// blades may skid (None in others).
        slip_angle: Option<f64>,
    },
}

impl ConstraintResiduals {
    /// The constraint violation: max(|v1·e_r|, |v2·e_φ|) for the fork, |n · v_P| for the
    /// sleigh.
    pub fn violation(&self) -> f64 {
        match self {
            Self::Fork(r) => r.max_knife(),
            Self::Sleigh(r) => r.abs(),
            Self::Bodies { knife, .. } => *knife,
        }
    }

    /// The bodies' largest revolute gap, if these are the bodies'.
    pub fn joint_gap(&self) -> Option<f64> {
        match self {
            Self::Bodies { joint_gap, .. } => Some(*joint_gap),
            _ => None,
        }
    }

    /// The bodies' largest slip angle of a skidding blade (radians), if these are the
    /// bodies'.
    pub fn slip_angle(&self) -> Option<f64> {
        match self {
            Self::Bodies { slip_angle, .. } => *slip_angle,
            _ => None,
        }
    }

    /// The bodies' largest slip speed of a skidding blade, if these are the bodies'.
    pub fn slip(&self) -> Option<f64> {
        match self {
            Self::Bodies { slip, .. } => Some(*slip),
            _ => None,
        }
    }

    /// The fork's residuals, if these are the fork's.
    pub fn fork(&self) -> Option<&Residuals> {
        match self {
            Self::Fork(r) => Some(r),
            _ => None,
        }
    }

    /// The sleigh's residual n · v_P, if this is the sleigh's.
    pub fn sleigh(&self) -> Option<f64> {
        match self {
            Self::Sleigh(r) => Some(*r),
            _ => None,
        }
    }
}

/// The metrics at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleMetrics {
    /// Simulated time.
    pub t: f64,
    /// The distance from the reference, where the reference has this sample: for the fork
    /// max(|r1 − r1_ref|, |r2 − r2_ref|) over the two masses, for the sleigh
    /// max(|r_C − r_C,ref|, |r_P − r_P,ref|) over the centre of mass C and the blade point P.
    pub position_error: Option<f64>,
    /// The constraint residuals.
    pub residuals: ConstraintResiduals,
    /// Total energy.
    pub energy: f64,
    /// |E − E0| / |E0| (absolute where E0 = 0).
    pub energy_drift: f64,
    /// The fork's ξ̇, ξφ̇ and ξ²φ̇; None for the sleigh, which has no such integrals.
    pub integrals: Option<Integrals>,
    /// The reactions the method reports at this sample, if any (as reported; the two
    /// reaction metrics leave out an engine method's sample at t = 0, before any step).
    pub reactions: Option<Reactions>,
    /// The largest distance of a reported reaction from the formula's at the reference's state
    /// of this sample: max(|R1 − R1f|, |R2 − R2f|) for the fork ([`crate::fork::reactions`]),
    /// |R − Rf| for the sleigh ([`crate::sleigh::reaction`]); None where the method reports
    /// no reactions or the reference has no such sample.
    pub reaction_error: Option<f64>,
    /// The fork's |R1·R2| / max(|R1|, |R2|)²: R1·R2 relative to the larger reaction, steady
    /// where one reaction passes through zero (the cosine is not); 0 when both are zero; None
    /// where the method reports no reactions, and for the sleigh.
    pub reaction_orthogonality: Option<f64>,
    /// With walls: how deep the deepest disk is inside a wall (0 when all are clear).
    pub penetration: Option<f64>,
}

impl SampleMetrics {
    /// The constraint violation ([`ConstraintResiduals::violation`]).
    pub fn constraint_violation(&self) -> f64 {
        self.residuals.violation()
    }
}

/// |R1·R2| / max(|R1|, |R2|)², or 0 when both reactions are zero.
fn orthogonality(r1: Vector2<f64>, r2: Vector2<f64>) -> f64 {
    let scale = r1.norm().max(r2.norm()).powi(2);
    if scale == 0.0 {
        0.0
    } else {
        r1.dot(&r2).abs() / scale
    }
}

/// Measures the samples of one run of a scene.
pub(super) struct Measure<'a> {
    /// The scene's system.
    pub system: &'a SystemScene,
    /// The energy at t = 0.
    pub e0: f64,
    /// True for an engine method, whose sample at t = 0 comes before any step: its reactions
    /// there are not compared.
    pub engine: bool,
}

impl<'a> Measure<'a> {
    /// For the runs of a scene with this system.
    pub fn new(system: &'a SystemScene, engine: bool) -> Self {
        let e0 = match system {
            SystemScene::Fork(f) => f.energy(&f.initial_state()),
            SystemScene::Sleigh(s) => s.energy(&s.initial_state()),
            SystemScene::Bodies(b) => b.energy(&b.start),
        };
        Self { system, e0, engine }
    }

    /// |E − E0| / |E0|, absolute where E0 = 0.
    fn drift(&self, energy: f64) -> f64 {
        let scale = if self.e0 != 0.0 { self.e0.abs() } else { 1.0 };
        (energy - self.e0).abs() / scale
    }

    /// The reactions to compare with the formula: none at an engine method's t = 0.
    fn compared(&self, s: &Sample) -> Option<Reactions> {
        s.reactions.filter(|_| !(self.engine && s.t == 0.0))
    }

    /// The metrics of `s`, against the reference's sample at the same time where there is one.
    pub fn sample(&self, s: &Sample, reference: Option<&Sample>) -> SampleMetrics {
        debug_assert!(reference.is_none_or(|r| r.t == s.t));
        match (self.system, &s.state) {
            (SystemScene::Fork(scene), SystemState::Fork(_)) => self.fork(scene, s, reference),
            (SystemScene::Sleigh(scene), SystemState::Sleigh(_)) => {
                self.sleigh(scene, s, reference)
            }
            (SystemScene::Bodies(scene), SystemState::Bodies(_)) => {
                self.bodies(scene, s, reference)
            }
            _ => panic!(
                "a {} sample in a {} scene",
                s.state.kind(),
                self.system.kind()
            ),
        }
    }

    /// The fork: position error max(|r1 − r1_ref|, |r2 − r2_ref|), the two knife edges, ξ̇ and
    /// ξφ̇, and the reactions against [`crate::fork::reactions`] at the reference's state.
    fn fork(&self, scene: &ForkScene, s: &Sample, reference: Option<&Sample>) -> SampleMetrics {
        let st = s.fork_state().expect("a fork sample");
        let at_reference = reference.and_then(Sample::fork_state);
        let position_error = at_reference.map(|r| (st.r1 - r.r1).norm().max((st.r2 - r.r2).norm()));
        let energy = scene.energy(st);
        // With walls the energy changes at each impact as the law says (by (1 − e²) of the
        // touching mass's kinetic energy): the drift is then taken from the reference's energy
        // at the same time, which carries those changes; past the reference's end (a resting
        // contact) nothing is judged.
        let energy_drift = match (&scene.walls, at_reference) {
            (Some(_), Some(r)) => {
                (energy - scene.energy(r)).abs() / self.e0.abs().max(f64::MIN_POSITIVE)
            }
            (Some(_), None) => 0.0,
            (None, _) => self.drift(energy),
        };
        let compared = self.compared(s).and_then(|r| match r {
            Reactions::Fork(r1, r2) => Some((r1, r2)),
            Reactions::Sleigh(_) => None,
        });
        let reaction_error = compared.zip(at_reference).map(|((r1, r2), r)| {
            let (f1, f2) = crate::fork::reactions(&scene.masses, &scene.forces, r);
            (r1 - f1).norm().max((r2 - f2).norm())
        });
        SampleMetrics {
            t: s.t,
            position_error,
            residuals: ConstraintResiduals::Fork(Residuals::of(st)),
            energy,
            energy_drift,
            integrals: Some(Integrals::of(st)),
            reactions: s.reactions,
            reaction_error,
            reaction_orthogonality: compared.map(|(r1, r2)| orthogonality(r1, r2)),
            penetration: scene.walls.as_ref().map(|w| penetration(w, st)),
        }
    }

    /// The sleigh: position error max(|r_C − r_C,ref|, |r_P − r_P,ref|) over the centre of
    /// mass and the blade point (so a heading error counts as |p| times itself), the blade
    /// point's velocity across the blade, and the reaction against
    /// [`crate::sleigh::reaction`] at the reference's state. No first integrals.
    fn sleigh(&self, scene: &SleighScene, s: &Sample, reference: Option<&Sample>) -> SampleMetrics {
        let st = s.sleigh_state().expect("a sleigh sample");
        let p = &scene.params;
        let at_reference = reference.and_then(Sample::sleigh_state);
        let position_error = at_reference.map(|r| {
            let centre = (st.position() - r.position()).norm();
            let blade_point = (st.blade_point(p) - r.blade_point(p)).norm();
            centre.max(blade_point)
        });
        let energy = scene.energy(st);
        let reaction_error = self
            .compared(s)
            .and_then(|r| match r {
                Reactions::Sleigh(r) => Some(r),
                _ => None,
            })
            .zip(at_reference)
            .map(|(r, at)| (r - crate::sleigh::reaction(p, &scene.forces, at)).norm());
        SampleMetrics {
            t: s.t,
            position_error,
            residuals: ConstraintResiduals::Sleigh(crate::sleigh::residual(p, st)),
            energy,
            energy_drift: self.drift(energy),
            integrals: None,
            reactions: s.reactions,
            reaction_error,
            reaction_orthogonality: None,
            penetration: None,
        }
    }
}

impl Measure<'_> {
    /// The bodies: position error max |r − r_ref| over every centre of mass and knife-edge
    /// point ([`crate::bodies::tracked_points`]), the largest knife-edge residual of the blades
    /// that hold and the largest slip of those that skid (the sample's
    /// [`Sample::skidding`]), the largest revolute gap; no reactions. With contacts, blades
    /// that may skid (whose friction takes energy), or drives and steerings (which do work),
    /// the energy drift is taken from the
    /// reference's energy at the same time, as the fork's with walls.
    fn bodies(&self, scene: &PlanarScene, s: &Sample, reference: Option<&Sample>) -> SampleMetrics {
        use crate::bodies::{
            contact_gap, contacts, knife_edge_residuals, knife_edge_slip_angles, revolute_gaps,
            tracked_points,
        };
        let st = s.bodies_state().expect("a bodies sample");
        let sc = &scene.scene;
        let at_reference = reference.and_then(Sample::bodies_state);
        let position_error = at_reference.map(|r| {
            let (mine, theirs) = (tracked_points(sc, st), tracked_points(sc, r));
            (mine.iter().zip(&theirs))
                .map(|((_, a), (_, b))| (a - b).norm())
                .fold(0.0, f64::max)
        });
        let energy = scene.energy(st);
        let touching = contacts(sc);
        // A skidding blade's friction takes energy as an impact does, and drives and steerings
        // do work: drift from the reference.
        let conserved = touching.is_empty() && !sc.has_lateral_limits() && !sc.is_timed();
        let energy_drift = match (conserved, at_reference) {
            (false, Some(r)) => {
                let theirs = scene.energy(r);
                // A driven scene may start at rest (E₀ = 0): its scale is the energy reached.
                let reached = if sc.is_timed() { theirs.abs() } else { 0.0 };
                (energy - theirs).abs() / self.e0.abs().max(reached).max(f64::MIN_POSITIVE)
            }
            (false, None) => 0.0,
            (true, _) => self.drift(energy),
        };
        let largest = |v: Vec<f64>| v.into_iter().map(f64::abs).fold(0.0, f64::max);
        let (mut holding, mut skidding) = (Vec::new(), Vec::new());
        for (k, w) in knife_edge_residuals(sc, st).into_iter().enumerate() {
            if s.skidding.contains(&k) {
                skidding.push(w);
            } else {
                holding.push(w);
            }
        }
        let angles = knife_edge_slip_angles(sc, st).into_iter().enumerate();
        let skidding_angles = angles
            .filter(|(k, _)| s.skidding.contains(k))
            .map(|(_, a)| a)
            .collect();
        let penetration = (!touching.is_empty()).then(|| {
            (touching.iter())
                .map(|&c| -contact_gap(sc, st, c))
                .fold(0.0, f64::max)
        });
        SampleMetrics {
            t: s.t,
            position_error,
            residuals: ConstraintResiduals::Bodies {
                knife: largest(holding),
                joint_gap: largest(revolute_gaps(sc, st)),
                slip: largest(skidding),
                slip_angle: sc.has_lateral_limits().then(|| largest(skidding_angles)),
            },
            energy,
            energy_drift,
            integrals: None,
            reactions: None,
            reaction_error: None,
            reaction_orthogonality: None,
            penetration,
        }
    }
}

/// How deep the deepest disk is inside a wall (0 when every disk is clear of every wall).
fn penetration(walls: &crate::fork::Walls, s: &crate::fork::ForkState) -> f64 {
    [s.r1, s.r2]
        .iter()
        .enumerate()
        .filter_map(|(k, r)| walls.nearest(k, *r))
        .fold(0.0, |deepest, (_, gap)| deepest.max(-gap))
}
