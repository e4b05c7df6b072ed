//! The impact law with Coulomb friction, solved with the joints: Poisson's restitution in two
//! phases, compression then restitution, each a Coulomb friction problem (Anitescu & Potra
//! 1997; Stronge 2000), by projected Gauss–Seidel over the contacts with an exact solve per
//! contact. The guide ("Contacts solved with the joints") states the law and shows that it
//! never adds kinetic energy.

use super::RANK_TOLERANCE;
use super::delassus::{Delassus, add};
use super::group::{GroupFailure, GroupSolver, gram, respond};
use super::impact::{ContactStage, ImpactLaw, TakenImpact, energy_change};
use super::snapshot::{Row, Vel};
use crate::joints::dense;

/// A coefficient of friction beyond which an impact grips as it would with this one (the
/// arithmetic of the slip directions stays finite).
const MAX_FRICTION: f64 = 1e6;

/// The joints' part of the law: K = A M⁻¹ Aᵀ factored, the impulses λ⁰ that project u⁻ onto
/// the joints, and Y = K⁻¹ A M⁻¹ Gᵀ, through which a contact impulse P moves them by −Yᵀ P.
struct JointPart {
    lambda0: Vec<f64>,
    y: Vec<f64>,
    k: Vec<f64>,
    scales: Vec<f64>,
    factor: dense::Factor,
}

impl JointPart {
    /// K x = b, in place.
    fn solve(&self, b: &mut [f64]) {
        dense::solve_factored(&self.k, &self.scales, self.factor, b, self.scales.len());
    }
}

impl GroupSolver<'_> {
    /// The frictional impact law at `probe` for the velocities `vel` (see the module's doc):
    /// rounds of compression and restitution, each phase a Coulomb problem over every
    /// touching contact through the joints, until no contact closes (the last round plastic).
    /// The joints hold after it, and the kinetic energy does not rise.
    pub(super) fn frictional_impact(
        &mut self,
        law: &ImpactLaw,
        time: f64,
        stage: &mut ContactStage,
    ) -> Result<bool, GroupFailure> {
        let rows = self.friction_rows(law);
        let (mut system, joint) = self.delassus(law, &rows)?;
        let mut total = system.rounds(law.closing).map_err(|u| system.failure(u))?;
        // The proof that no energy is added needs one e for all the contacts that took an
        // impulse; where theirs differ and some was added, the law is taken at their smallest.
        let pushed: Vec<f64> = (0..system.n)
            .filter(|&k| total[2 * k] > 0.0)
            .map(|k| system.e[k])
            .collect();
        let lowest = pushed.iter().copied().fold(f64::INFINITY, f64::min);
        if pushed.iter().any(|&e| e != lowest) && system.energy_of(&system.v0, &total) > 0.0 {
            system.e.fill(lowest);
            total = system.rounds(law.closing).map_err(|u| system.failure(u))?;
        }
        self.finish_frictional(law, &rows, &joint, &total, time, stage)?;
        Ok(true)
    }

    /// Each touching contact's normal row (the law's) and tangential row, in pairs.
    fn friction_rows(&self, law: &ImpactLaw) -> Vec<Row> {
        let mut rows = Vec::with_capacity(2 * law.touching.len());
        for (c, normal) in law.touching {
            let (_, n, _, _) = c.in_f64();
            let t = nalgebra::Vector2::new(-n.y, n.x);
            rows.push(*normal);
            rows.push(self.contact_row_along(c, t).unwrap_or_default());
        }
        rows
    }

    /// The Delassus system of the contact rows `rows` through the law's joint rows, at the
    /// velocities `vel`, and the joints' part.
    fn delassus(
        &self,
        law: &ImpactLaw,
        rows: &[Row],
    ) -> Result<(Delassus, JointPart), GroupFailure> {
        let (nj, m) = (law.joint_rows.len(), rows.len());
        let a = law.joint_rows;
        let (mut k, mut scales) = (vec![0.0; nj * nj], vec![0.0; nj]);
        gram(self.states, a, a, &mut k);
        let factor = dense::factor_spd(&mut k, &mut scales, nj, RANK_TOLERANCE).map_err(|dep| {
            GroupFailure::Dependent {
                rows: vec![dep.row],
                pivot: dep.pivot,
            }
        })?;
        let mut joint = JointPart {
            lambda0: Vec::new(),
            y: Vec::new(),
            k,
            scales,
            factor,
        };
        let mut lambda0: Vec<f64> = a.iter().map(|r| -r.apply(self.vel)).collect();
        joint.solve(&mut lambda0);
        let mut u0 = self.vel.to_vec();
        respond(self.states, a, &lambda0, &mut u0);
        joint.lambda0 = lambda0;
        let (mut c, mut d) = (vec![0.0; m * nj], vec![0.0; m * m]);
        gram(self.states, rows, a, &mut c);
        gram(self.states, rows, rows, &mut d);
        let free_diagonal = (0..m).map(|r| d[r * m + r]).collect();
        let mut y = c.clone();
        for r in 0..m {
            joint.solve(&mut y[r * nj..(r + 1) * nj]);
        }
        for r in 0..m {
            for s in 0..m {
                let through: f64 = (0..nj).map(|j| c[r * nj + j] * y[s * nj + j]).sum();
                d[r * m + s] -= through;
            }
        }
        // Symmetric but for round-off: made so, as the block solves read it.
        for r in 0..m {
            for s in 0..r {
                let mean = 0.5 * (d[r * m + s] + d[s * m + r]);
                (d[r * m + s], d[s * m + r]) = (mean, mean);
            }
        }
        let mut system = Delassus {
            n: m / 2,
            d,
            free_diagonal,
            v0: rows.iter().map(|r| r.apply(&u0)).collect(),
            mu: (law.touching.iter()).map(|(c, _)| friction_of(c)).collect(),
            e: law.touching.iter().map(|(c, _)| c.in_f64().3).collect(),
            slot: rows[0].entries[0].map_or(0, |e| e.slot),
            amplification: 1.0,
        };
        system.amplification = (0..system.n)
            .map(|k| system.conditioning(k))
            .fold(1.0, f64::max);
        joint.y = y;
        Ok((system, joint))
    }

    /// The law's impulses `total` taken, if they meet it ([`ImpactLaw::check_met`]): the
    /// velocities after them, the joints' impulses and rows, the impacts (every contact that
    /// took a normal impulse) and the contacts they leave at rest.
    fn finish_frictional(
        &mut self,
        law: &ImpactLaw,
        rows: &[Row],
        joint: &JointPart,
        total: &[f64],
        time: f64,
        stage: &mut ContactStage,
    ) -> Result<(), GroupFailure> {
        let nj = law.joint_rows.len();
        let (after, lambda) = self.after_impulses(law.joint_rows, rows, joint, total);
        law.check_met(self.states, &after)?;
        let energy_change = energy_change(self.states, self.vel, &after);
        self.vel.copy_from_slice(&after);
        let mut holding = self.holding_rows(law.joint_rows, stage);
        for (k, (c, row)) in law.touching.iter().enumerate() {
            let (pn, pt) = (total[2 * k], total[2 * k + 1]);
            if pn <= 0.0 {
                continue;
            }
            let taken = TakenImpact {
                impulse: [pn, pt],
                closing: -law.before[k],
                energy_change,
                time,
            };
            self.take_impact(c, *row, taken, stage, &mut holding);
        }
        self.s.rows[..nj].copy_from_slice(law.joint_rows);
        for (imp, l) in self.s.impulse.iter_mut().zip(&lambda) {
            *imp += l;
        }
        Ok(())
    }
}

impl GroupSolver<'_> {
    /// The velocities after the contact impulses `total` along `rows` and the joints'
    /// reactions to them, λ = λ⁰ − Yᵀ P along `joint_rows`, and those reactions. The
    /// round-off of large impulses' terms is projected back off the joints (once more by K).
    fn after_impulses(
        &self,
        joint_rows: &[Row],
        rows: &[Row],
        joint: &JointPart,
        total: &[f64],
    ) -> (Vec<Vel>, Vec<f64>) {
        let nj = joint_rows.len();
        let mut lambda: Vec<f64> = (0..nj)
            .map(|j| {
                let through: f64 = (0..rows.len())
                    .map(|r| joint.y[r * nj + j] * total[r])
                    .sum();
                joint.lambda0[j] - through
            })
            .collect();
        let mut after = self.vel.to_vec();
        respond(self.states, joint_rows, &lambda, &mut after);
        respond(self.states, rows, total, &mut after);
        let mut correction: Vec<f64> = joint_rows.iter().map(|r| -r.apply(&after)).collect();
        joint.solve(&mut correction);
        respond(self.states, joint_rows, &correction, &mut after);
        add(&mut lambda, &correction);
        (after, lambda)
    }
}

/// A contact's μ as the law takes it: a negative or NaN one is 0, and beyond
/// [`MAX_FRICTION`] it grips as that.
fn friction_of(c: &super::contacts::ObstacleContact) -> f64 {
    let mu = super::wide(c.friction);
    if mu > 0.0 { mu.min(MAX_FRICTION) } else { 0.0 }
}
