//! The DOP853 reference: what it keeps, though it imposes neither the constraint nor the
//! energy, and the incline.

use nalgebra::Vector2;
use nhfork::sleigh::{
    SleighForces, SleighInitial, SleighParams, kinetic_energy, potential_energy, residual,
    total_energy,
};

use super::closed_form::SEED;
use super::{SCHEMA_INITIAL, random_sleigh, reference_run, schema_params};
use crate::common::Rng;

/// Over the samples of [0, 8]: max |A q̇|; max |E − E0| over the largest kinetic energy of
/// the run (the energy that changes hands); and the largest change of the potential energy
/// over the initial kinetic energy.
fn drifts(params: SleighParams, forces: SleighForces, initial: &SleighInitial) -> [f64; 3] {
    let start = initial.to_state(&params);
    let (e0, t0) = (
        total_energy(&params, &forces, &start),
        kinetic_energy(&params, &start),
    );
    let v0 = potential_energy(&params, &forces, &start);
    let run = reference_run(params, forces, start, 8.0);
    let t_max = run
        .iter()
        .map(|(_, s)| kinetic_energy(&params, s))
        .fold(t0, f64::max);
    let mut out = [0.0f64; 3];
    for (_, s) in &run {
        out[0] = out[0].max(residual(&params, s).abs());
        out[1] = out[1].max((total_energy(&params, &forces, s) - e0).abs() / t_max);
        out[2] = out[2].max((potential_energy(&params, &forces, s) - v0).abs() / t0);
    }
    out
}

/// The schema sleigh and 12 seeded ones, as the closed-form tests use.
fn sets() -> Vec<(SleighParams, SleighInitial)> {
    let mut rng = Rng(SEED);
    let mut sets = vec![(schema_params(), SCHEMA_INITIAL)];
    sets.extend((0..12).map(|k| random_sleigh(&mut rng, k % 2 == 0)));
    sets
}

#[test]
fn reference_keeps_the_constraint_and_the_energy_up_to_its_error() {
    for (k, (params, initial)) in sets().into_iter().enumerate() {
        let [res, energy, _] = drifts(params, SleighForces::default(), &initial);
        // Measured, worst of the 13 sets: |A q̇| 1.6e-11 (set 8), |E − E0| / T 1.4e-10
        // (set 6, b · p = 0.006); the schema sleigh's are 6.8e-13 and 2.7e-13.
        assert!(res <= 5e-11, "set {k}: constraint residual {res:e}");
        assert!(energy <= 5e-10, "set {k}: energy drift {energy:e}");
    }
}

#[test]
fn the_incline_conserves_total_energy() {
    for gravity in [Vector2::new(0.0, -1.0), Vector2::new(0.3, -0.7)] {
        for (k, (params, initial)) in sets().into_iter().enumerate() {
            let [res, energy, fall] = drifts(params, SleighForces { gravity }, &initial);
            // Measured, worst of both gravities and the 13 sets: |A q̇| 2.1e-10 and
            // |E − E0| / T 7.5e-11 (set 8, b · p = 0.12, g = [0, -1]); the schema sleigh's are
            // 6.4e-12 and 1.4e-13.
            assert!(res <= 7e-10, "g = {gravity:?}, set {k}: residual {res:e}");
            assert!(
                energy <= 3e-10,
                "g = {gravity:?}, set {k}: energy drift {energy:e}"
            );
            // The potential must change by a good part of the initial kinetic energy, so that
            // the energy balance is a real exchange (least measured: 0.53 T0, set 6).
            assert!(
                fall > 0.1,
                "g = {gravity:?}, set {k}: potential changed by {fall} T0"
            );
        }
    }
}
