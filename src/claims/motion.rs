//! The actual (nonholonomic) motion the claims are measured on: the Lagrange–d'Alembert
//! equations in Cartesian coordinates with the reactions as multipliers
//! ([`crate::reference::vakonomic`], `Chart::Cartesian`), at rtol = atol = 1e-12. None of the
//! claimed integrals is a state variable there, so their drift is a measurement, not an
//! identity of the integrator.

use std::collections::BTreeMap;

use nalgebra::Vector2;

use super::data::{DURATION, DataSet, Family, SAMPLE_EVERY};
use crate::fork::{ForkState, unwrap_angle};
use crate::method::Stop;
use crate::reference::vakonomic::{Chart, Equations, track};

/// The integrator tolerance of the motions: the claims' one, which the verdicts' error bound is.
pub const TOLERANCE: f64 = super::verdict::MOTION_TOLERANCE;

/// A motion sampled every [`SAMPLE_EVERY`] over [0, [`DURATION`]].
#[derive(Clone, Debug)]
pub struct Motion {
    /// Sample times.
    pub times: Vec<f64>,
    /// States.
    pub states: Vec<ForkState>,
    /// φ, continuous along the motion.
    pub phis: Vec<f64>,
    /// The ideal reactions (R1, R2) = (m1 a1 − F1, m2 a2 − F2).
    pub reactions: Vec<(Vector2<f64>, Vector2<f64>)>,
    /// An early stop, if any (the samples end there).
    pub stop: Option<Stop>,
}

/// The sample times.
pub fn sample_times() -> Vec<f64> {
    let n = (DURATION / SAMPLE_EVERY).round() as usize;
    (0..=n).map(|k| k as f64 * SAMPLE_EVERY).collect()
}

/// The nonholonomic motion of a data set.
pub fn motion(set: &DataSet) -> Motion {
    let eq = Equations::nonholonomic(Chart::Cartesian, set.masses, set.forces);
    let mut tr = track(eq, &set.initial, Vector2::zeros(), TOLERANCE);
    let mut m = Motion {
        times: Vec::new(),
        states: Vec::new(),
        phis: Vec::new(),
        reactions: Vec::new(),
        stop: None,
    };
    let mut phi = set.initial.phi;
    for t in sample_times() {
        match tr.advance_to(t) {
            Ok(y) => {
                let s = eq.fork_state(&y);
                phi = unwrap_angle(s.phi(), phi);
                m.times.push(t);
                m.states.push(s);
                m.phis.push(phi);
                m.reactions.push(
                    eq.constraint_forces(&y)
                        .unwrap_or((Vector2::repeat(f64::NAN), Vector2::repeat(f64::NAN))),
                );
            }
            Err(stop) => {
                m.stop = Some(stop);
                break;
            }
        }
    }
    m
}

/// The motions of every data set of some families, by data set name.
pub struct Motions(BTreeMap<String, Motion>);

impl Motions {
    /// Integrates every data set once.
    pub fn of<'a>(families: impl IntoIterator<Item = &'a Family>) -> Self {
        let mut map = BTreeMap::new();
        for f in families {
            for s in &f.sets {
                map.entry(s.name.clone()).or_insert_with(|| motion(s));
            }
        }
        Self(map)
    }

    /// The motion of a data set.
    pub fn get(&self, set: &DataSet) -> &Motion {
        &self.0[&set.name]
    }

    /// Every motion, for reporting early stops.
    pub fn iter(&self) -> impl Iterator<Item = (&String, &Motion)> {
        self.0.iter()
    }
}
