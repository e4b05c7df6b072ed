//! Claim 6 (section 4): the vakonomic motion against the actual one.

use nalgebra::Vector2;

use super::data::{self, DataSet, Families, Family};
use super::verdict::Expect;
use super::verdict::{MOTION_TOLERANCE, Source};
use super::{Row, Value};
use crate::method::Stop;
use crate::reference::ClosedForm;
use crate::reference::vakonomic::{
    Chart, EquationFit, Multipliers, Search, fit_along_nonholonomic, search_lambda0,
    vakonomic_positions,
};

use Expect::{Exceeds, Vanishes};

/// The times at which the two motions are compared.
pub const COMPARE_AT: [f64; 3] = [1.0, 2.0, 5.0];

/// The box of the search over λ(0): each component in this interval.
pub const SEARCH_INTERVAL: (f64, f64) = (-3.0, 3.0);

/// Grid points per component before the Levenberg–Marquardt refinement.
pub const SEARCH_GRID: usize = 7;

/// The search fits the positions at t = 0.1, 0.2, …, 5.
pub fn search_times() -> Vec<f64> {
    (1..=50).map(|k| k as f64 * 0.1).collect()
}

/// The fit of λ(0) along the actual motion uses t = 0, 0.05, …, 5.
pub fn fit_times() -> Vec<f64> {
    (0..=100).map(|k| k as f64 * 0.05).collect()
}

/// Integrator tolerance of everything here: the claims' one, which the verdicts' error bound is.
pub const TOLERANCE: f64 = MOTION_TOLERANCE;

/// One choice of λ(0) and the distances it gives.
#[derive(Clone, Debug)]
pub struct Choice {
    /// How λ(0) was chosen.
    pub label: &'static str,
    /// λ(0) (first chart's convention, f = v2 − ξ̇ e_r).
    pub lambda0: Vector2<f64>,
    /// max(|Δr1|, |Δr2|) at [`COMPARE_AT`], or the stop that came first.
    pub distances: Result<[f64; 3], Stop>,
}

/// Everything measured on one data set.
#[derive(Clone, Debug)]
pub struct Detail {
    /// The data set.
    pub data: String,
    /// True for the paper's special cases.
    pub special: bool,
    /// λ(0) = 0, the paper form, C = 0, and the search's best.
    pub choices: Vec<Choice>,
    /// λ(0) fitted so that the actual motion solves the vakonomic equations.
    pub fit: Result<EquationFit, Stop>,
    /// The search over λ(0) for the vakonomic motion nearest the actual one.
    pub search: Search,
}

/// The nonholonomic (closed-form) positions at `times`.
fn actual(set: &DataSet, times: &[f64]) -> Vec<(Vector2<f64>, Vector2<f64>)> {
    let s = data::scenario(set, &["closed-form"], 1e-3);
    let cf = ClosedForm::new(&s);
    times
        .iter()
        .map(|&t| {
            let x = cf.state_at(t);
            (x.r1, x.r2)
        })
        .collect()
}

fn distances(set: &DataSet, lambda0: Vector2<f64>) -> Result<[f64; 3], Stop> {
    let v = vakonomic_positions(
        Chart::XiPhiR2,
        set.masses,
        set.forces,
        &set.initial,
        lambda0,
        &COMPARE_AT,
        TOLERANCE,
    )?;
    let a = actual(set, &COMPARE_AT);
    Ok(std::array::from_fn(|k| {
        (v[k].0 - a[k].0).norm().max((v[k].1 - a[k].1).norm())
    }))
}

/// The measurements on one (inertial) data set.
pub fn detail(set: &DataSet, special: bool) -> Detail {
    let m = &set.masses;
    let p = &set.initial;
    let times = search_times();
    let search = search_lambda0(
        set.masses,
        set.forces,
        p,
        &times,
        &actual(set, &times),
        SEARCH_INTERVAL,
        SEARCH_GRID,
        TOLERANCE,
    );
    let mut choices: Vec<Choice> = [
        ("λ(0) = 0", Multipliers::Zero),
        (
            "λ(0) = −m2 v2(0) (C = m1 v1(0))",
            Multipliers::paper_form(m, p),
        ),
        (
            "λ(0) = −p(0) (C = 0)",
            Multipliers::Integral {
                c: Vector2::zeros(),
            },
        ),
    ]
    .into_iter()
    .map(|(label, mult)| {
        let lambda0 = mult.initial(m, p);
        Choice {
            label,
            lambda0,
            distances: distances(set, lambda0),
        }
    })
    .collect();
    if search.lambda0.iter().all(|v| v.is_finite()) {
        choices.push(Choice {
            label: "λ(0) = the search's best",
            lambda0: search.lambda0,
            distances: distances(set, search.lambda0),
        });
    }
    Detail {
        data: set.name.clone(),
        special,
        choices,
        fit: fit_along_nonholonomic(
            Chart::XiPhiR2,
            set.masses,
            set.forces,
            p,
            &fit_times(),
            TOLERANCE,
        ),
        search,
    }
}

/// What claim 6 predicts for a data set: as printed, the motions coincide when φ = const
/// (φ̇0 = 0) or ξ̇ = 0 and part otherwise; as corrected, they coincide only when φ = const.
pub fn predicted(set: &DataSet, corrected: bool) -> Expect {
    // Each statement applied to the data: φ stays constant exactly when φ̇0 = 0 (u = ξφ̇ is a
    // first integral), and ξ̇ = 0 throughout exactly when ξ̇0 = 0 (ξ̇ is one too).
    let phi_constant = set.initial.u == 0.0;
    let xi_still = set.initial.xi_dot == 0.0;
    let coincide = if corrected {
        phi_constant
    } else {
        phi_constant || xi_still
    };
    if coincide { Vanishes } else { Exceeds }
}

/// (printed, corrected) predictions for a family, whose data sets all share them.
fn expectations(fam: &Family) -> (Expect, Expect) {
    let of = |corrected| {
        let e = predicted(&fam.sets[0], corrected);
        debug_assert!(fam.sets.iter().all(|s| predicted(s, corrected) == e));
        e
    };
    (of(false), of(true))
}

/// Claim 6: its rows, and the details on the paper's data, the circle and the line.
pub fn claim6(f: &Families, rows: &mut Vec<Row>) -> Vec<Detail> {
    let single = |fam: &Family| Family {
        name: fam.sets[0].name.clone() + if fam.special { ".toml" } else { "" },
        special: fam.special,
        sets: vec![fam.sets[0].clone()],
    };
    let named = [single(&f.paper), single(&f.circle), single(&f.line)];
    let details: Vec<Detail> = named
        .iter()
        .map(|fam| detail(&fam.sets[0], fam.special))
        .collect();

    let fit_of = |s: &DataSet| {
        fit_along_nonholonomic(
            Chart::XiPhiR2,
            s.masses,
            s.forces,
            &s.initial,
            &fit_times(),
            TOLERANCE,
        )
        .map_or(f64::NAN, |x| x.rms)
    };
    for fam in [&f.paper, &f.circle, &f.line, &f.random] {
        let (printed, corrected) = expectations(fam);
        rows.push(Row {
            id: "6a",
            data: fam.name.clone(),
            special: fam.special,
            quantity: "RMS residual of the vakonomic equations along the motion, best λ(0)",
            value: Value::of(fam.sets.iter().map(fit_of).collect()),
            threshold: Source::Motion.threshold(),
            printed: Some(printed),
            corrected: Some(corrected),
        });
    }
    for (fam, d) in named.iter().zip(&details) {
        let (printed, corrected) = expectations(fam);
        rows.push(Row {
            id: "6b",
            data: fam.name.clone(),
            special: fam.special,
            quantity: "search residual: RMS |Δr| over t ≤ 5, best λ(0) ∈ [−3, 3]² (m)",
            value: Value::of(vec![d.search.residual]),
            threshold: Source::Motion.threshold(),
            printed: Some(printed),
            corrected: Some(corrected),
        });
    }
    for (id, choice, quantity) in [
        ("6c", 0, "max over t = 1, 2, 5 of max|Δr|, λ(0) = 0 (m)"),
        (
            "6d",
            1,
            "max over t = 1, 2, 5 of max|Δr|, λ(0) = −m2 v2(0) (m)",
        ),
    ] {
        for (fam, d) in named.iter().zip(&details) {
            let (printed, corrected) = expectations(fam);
            let c = &d.choices[choice];
            let value = match &c.distances {
                Ok(ds) => Value::of(vec![ds.iter().copied().fold(0.0, f64::max)])
                    .shown(format!("{:.2e}, {:.2e}, {:.2e}", ds[0], ds[1], ds[2])),
                Err(stop) => Value::of(vec![f64::NAN]).shown(format!("stopped: {stop}")),
            };
            rows.push(Row {
                id,
                data: fam.name.clone(),
                special: fam.special,
                quantity,
                value,
                threshold: Source::Motion.threshold(),
                printed: Some(printed),
                corrected: Some(corrected),
            });
        }
    }
    details
}
