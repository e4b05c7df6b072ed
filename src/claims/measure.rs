//! The measurements of claims 1–5 on the actual motion ([`super::motion`]).

use nalgebra::{SMatrix, Vector2};

use super::data::{DataSet, Families, Family, scenario};
use super::motion::{Motion, Motions};
use super::verdict::{Expect, Source};
use super::{Row, Value};
use crate::fork::{ForkState, Integrals, Residuals, e_phi, e_r, kinetic_energy};
use crate::run::run_method;

use Expect::{Exceeds, Vanishes};

/// Largest of a sequence (NaN if any is NaN, 0 if empty).
fn max_of(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |a: f64, v| {
        if a.is_nan() || v.is_nan() {
            f64::NAN
        } else {
            a.max(v)
        }
    })
}

/// |v1(0)| + |v2(0)|: the speed scale of a data set.
fn speed_scale(m: &Motion) -> f64 {
    let s = &m.states[0];
    (s.v1.norm() + s.v2.norm()).max(f64::MIN_POSITIVE)
}

/// Max over the motion of |g(t) − g(0)| / scale.
fn drift(m: &Motion, scale: f64, g: impl Fn(&ForkState) -> f64) -> f64 {
    let g0 = g(&m.states[0]);
    max_of(m.states.iter().map(|s| (g(s) - g0).abs() / scale))
}

/// One value per data set of a family.
fn per_set(f: &Family, value: impl Fn(&DataSet) -> f64) -> Value {
    Value::of(f.sets.iter().map(value).collect())
}

/// A row builder for one statement: its rows share the id and (by default) the quantity.
struct Rows<'a> {
    id: &'static str,
    rows: &'a mut Vec<Row>,
}

impl Rows<'_> {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        family: &Family,
        quantity: &'static str,
        value: Value,
        threshold: f64,
        printed: Option<Expect>,
        corrected: Option<Expect>,
    ) {
        self.rows.push(Row {
            id: self.id,
            data: family.name.clone(),
            special: family.special,
            quantity,
            value,
            threshold,
            printed,
            corrected,
        });
    }
}

/// 2|v1·v2| / (|v1|² + |v2|²) over the velocities allowed by the two rows of `b` (as equations
/// on (ẋ1, ẏ1, ẋ2, ẏ2)), at its largest: the spectral radius of P S P, where P projects onto
/// the allowed velocities and S is the form 2 v1·v2.
fn orthogonality_allowed(b: SMatrix<f64, 2, 4>) -> f64 {
    let bbt = b * b.transpose();
    let Some(inv) = bbt.try_inverse() else {
        return f64::NAN;
    };
    let p = SMatrix::<f64, 4, 4>::identity() - b.transpose() * inv * b;
    let mut s = SMatrix::<f64, 4, 4>::zeros();
    for i in 0..2 {
        s[(i, i + 2)] = 1.0;
        s[(i + 2, i)] = 1.0;
    }
    let form = p * s * p;
    let sym = 0.5 * (form + form.transpose());
    sym.symmetric_eigenvalues().amax()
}

/// (1.2) as printed at angle φ: ẋ1 cos φ + ẏ1 sin φ = 0, ẋ1 sin φ − ẏ2 cos φ = 0.
fn printed_12(phi: f64) -> SMatrix<f64, 2, 4> {
    let (s, c) = phi.sin_cos();
    SMatrix::<f64, 2, 4>::from_row_slice(&[c, s, 0.0, 0.0, s, 0.0, 0.0, -c])
}

/// (1.2) corrected: the second with ẋ2 for ẋ1, ẋ2 sin φ − ẏ2 cos φ = 0.
fn corrected_12(phi: f64) -> SMatrix<f64, 2, 4> {
    let (s, c) = phi.sin_cos();
    SMatrix::<f64, 2, 4>::from_row_slice(&[c, s, 0.0, 0.0, 0.0, 0.0, s, -c])
}

/// Speeds below this fraction of the data's speed scale count as zero when deciding whether an
/// equation v·w = 0 constrains w at all: the rank tolerance of its 1 × 2 row.
const ZERO_SPEED: f64 = 1e-12;

/// The largest |w·d| over unit w with v·w = 0: the length of unit `d`'s projection onto the
/// null space of the row v (the line v⊥, or the whole plane where v is zero at `scale`).
fn largest_allowed(v: Vector2<f64>, d: Vector2<f64>, scale: f64) -> f64 {
    let along = if v.norm() <= ZERO_SPEED * scale {
        Vector2::zeros()
    } else {
        v * (v.dot(&d) / v.norm_squared())
    };
    (d - along).norm()
}

/// Given v1 as on the motion, the v2 that (1.1) allows (v1·v2 = 0) and the first of (1.2) (which
/// v1 satisfies): the largest |v2·e_φ| / |v2| among them, i.e. how far (1.1) with the first of
/// (1.2) is from giving the second. Likewise with the roles swapped; the larger of the two.
fn either_gives_other(s: &ForkState, scale: f64) -> f64 {
    let phi = s.phi();
    let (er, ep) = (e_r(phi), e_phi(phi));
    largest_allowed(s.v1, ep, scale).max(largest_allowed(s.v2, er, scale))
}

/// The corrected 1b applied to a family's data: (1.1) with one of (1.2) gives the other only
/// while v1 ≠ 0 and v2 ≠ 0, so it predicts a residual where some state has a mass at rest (at
/// the rank tolerance of [`largest_allowed`]), and none elsewhere.
fn corrected_1b(fam: &Family, m: &Motions) -> Expect {
    let at_rest = fam.sets.iter().any(|set| {
        let mo = m.get(set);
        let scale = speed_scale(mo);
        let still = |v: Vector2<f64>| v.norm() <= ZERO_SPEED * scale;
        mo.states.iter().any(|x| still(x.v1) || still(x.v2))
    });
    if at_rest { Exceeds } else { Vanishes }
}

/// |R1·R2| / max(|R1|, |R2|)², 0 when both vanish.
fn reaction_angle((r1, r2): (Vector2<f64>, Vector2<f64>)) -> f64 {
    let scale = r1.norm().max(r2.norm()).powi(2);
    if scale == 0.0 {
        0.0
    } else {
        r1.dot(&r2).abs() / scale
    }
}

/// The engine method whose reactions 1c measures, and its step.
const ENGINE: &str = "rapier-projection-f64";
pub(super) const ENGINE_DT: f64 = 1e-3;

/// The engine's reactions, [`ENGINE`] (measured from momentum: each mass's momentum change over
/// a step less the applied forces' impulse, over the step), at dt = 1e-3: the largest |R1·R2| / max(|R1|, |R2|)² after the first step; NaN if the
/// engine stops early.
fn engine_reaction_angle(set: &DataSet) -> f64 {
    let s = scenario(set, &[ENGINE], ENGINE_DT);
    let run = run_method(&s, crate::methods::registered(s.methods[0]));
    if run.stop.is_some() {
        return f64::NAN;
    }
    max_of(
        run.samples
            .iter()
            .filter(|x| x.t > 0.0)
            .map(|x| x.fork_reactions().map_or(f64::NAN, reaction_angle)),
    )
}

/// Claim 1: the constraint equations and the reactions.
pub fn claim1(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let mut r = Rows { id: "1a", rows };
    for fam in [&f.paper, &f.random] {
        let along = |phis: &[f64], b: fn(f64) -> SMatrix<f64, 2, 4>| {
            max_of(phis.iter().map(|&p| orthogonality_allowed(b(p))))
        };
        r.push(
            fam,
            "max 2|v1·v2|/|v|² allowed by (1.2) as printed",
            per_set(fam, |s| along(&m.get(s).phis, printed_12)),
            Source::Formula.threshold(),
            Some(Vanishes),
            None,
        );
        r.push(
            fam,
            "max 2|v1·v2|/|v|² allowed by (1.2) corrected",
            per_set(fam, |s| along(&m.get(s).phis, corrected_12)),
            Source::Formula.threshold(),
            None,
            Some(Vanishes),
        );
    }
    let mut r = Rows { id: "1b", rows };
    for fam in [&f.paper, &f.circle, &f.line, &f.random] {
        let corrected = corrected_1b(fam, m);
        r.push(
            fam,
            "max |other knife residual|/|v| allowed by (1.1) + one of (1.2)",
            per_set(fam, |s| {
                let mo = m.get(s);
                let scale = speed_scale(mo);
                max_of(mo.states.iter().map(|x| either_gives_other(x, scale)))
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            Some(corrected),
        );
    }
    let mut r = Rows { id: "1c", rows };
    for fam in [&f.paper, &f.circle, &f.line, &f.forced] {
        r.push(
            fam,
            "max |R1·R2|/max|R|², ideal reactions of the motion",
            per_set(fam, |s| {
                max_of(m.get(s).reactions.iter().map(|&x| reaction_angle(x)))
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
    for fam in [&f.paper, &f.forced] {
        r.push(
            fam,
            "max |R1·R2|/max|R|², engine rapier-projection-f64",
            per_set(fam, engine_reaction_angle),
            Source::Engine { dt: ENGINE_DT }.threshold(),
            Some(Vanishes),
            None,
        );
    }
}

/// Claim 2: (2.5).
pub fn claim2(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let mut r = Rows { id: "2", rows };
    for fam in [&f.paper, &f.circle, &f.line, &f.random] {
        r.push(
            fam,
            "max drift of ξ̇ and ξφ̇ / (|v1|+|v2|)(0)",
            per_set(fam, |s| {
                let mo = m.get(s);
                let sc = speed_scale(mo);
                let a = drift(mo, sc, |x| Integrals::of(x).xi_dot);
                let b = drift(mo, sc, |x| Integrals::of(x).xi_phi_dot);
                a.max(b)
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
}

/// The laws of motion of the paper's example: `printed` with e^(t+1), else with (t+1).
/// (r1, r2, v1, v2) at t, velocities by differentiating the formulas.
pub fn paper_law(t: f64, printed: bool) -> ForkState {
    let (g, dg) = if printed {
        let e = (t + 1.0).exp();
        (e, e)
    } else {
        (t + 1.0, 1.0)
    };
    let l = (t + 1.0).ln();
    let dl = 1.0 / (t + 1.0);
    let (s, c) = l.sin_cos();
    let r1 = Vector2::new(0.5 * g * (s - c), -0.5 * g * (s + c));
    let v1 = Vector2::new(
        0.5 * dg * (s - c) + 0.5 * g * (c + s) * dl,
        -0.5 * dg * (s + c) - 0.5 * g * (c - s) * dl,
    );
    // r2 − r1 = (t + 1)(cos l, sin l), whose derivative is (c − s, s + c).
    let r2 = r1 + (t + 1.0) * Vector2::new(c, s);
    let v2 = v1 + Vector2::new(c - s, s + c);
    ForkState { r1, r2, v1, v2 }
}

/// (2.6) at t: (ξ, φ) as printed, with C3 = φ0 − (C2/C1) ln ξ0 so that φ(0) = φ0.
fn printed_26(set: &DataSet, t: f64) -> (f64, f64) {
    let p = &set.initial;
    let k = p.xi * p.phi_dot() / p.xi_dot;
    let c3 = p.phi - k * p.xi.ln();
    (p.xi_dot * t + p.xi, k * (p.xi_dot * t + p.xi).ln() + c3)
}

/// Claim 3: (2.6) and the printed laws of motion.
pub fn claim3(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let mut r = Rows { id: "3a", rows };
    for fam in [&f.paper, &f.line, &f.random] {
        r.push(
            fam,
            "max(|ξ − ξ(2.6)|, |φ − φ(2.6)|)",
            per_set(fam, |s| {
                let mo = m.get(s);
                max_of(
                    mo.times
                        .iter()
                        .zip(&mo.states)
                        .zip(&mo.phis)
                        .map(|((&t, st), &phi)| {
                            let (xi, ph) = printed_26(s, t);
                            (st.xi() - xi).abs().max((phi - ph).abs())
                        }),
                )
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
    let law_distance = |printed: bool| {
        let mo = m.get(&f.paper.sets[0]);
        max_of(mo.times.iter().zip(&mo.states).map(|(&t, s)| {
            let l = paper_law(t, printed);
            (l.r1 - s.r1).norm().max((l.r2 - s.r2).norm())
        }))
    };
    let law_knives = |printed: bool| {
        let mo = m.get(&f.paper.sets[0]);
        max_of(
            mo.times
                .iter()
                .map(|&t| Residuals::of(&paper_law(t, printed)).max_knife()),
        )
    };
    let mut r = Rows { id: "3b", rows };
    r.push(
        &f.paper,
        "max distance of the law with e^(t+1) to the motion (m)",
        Value::of(vec![law_distance(true)]),
        Source::Motion.threshold(),
        Some(Vanishes),
        None,
    );
    r.push(
        &f.paper,
        "max distance of the law with (t+1) to the motion (m)",
        Value::of(vec![law_distance(false)]),
        Source::Motion.threshold(),
        None,
        Some(Vanishes),
    );
    let mut r = Rows { id: "3c", rows };
    r.push(
        &f.paper,
        "max(|v1·e_r|, |v2·e_φ|) of the law with e^(t+1) (m/s)",
        Value::of(vec![law_knives(true)]),
        Source::Motion.threshold(),
        Some(Vanishes),
        None,
    );
    r.push(
        &f.paper,
        "max(|v1·e_r|, |v2·e_φ|) of the law with (t+1) (m/s)",
        Value::of(vec![law_knives(false)]),
        Source::Motion.threshold(),
        None,
        Some(Vanishes),
    );
}

/// Claim 4: the special cases.
pub fn claim4(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let mut r = Rows { id: "4a", rows };
    r.push(
        &f.circle,
        "max(|r2 − r2(0)|, ||r1−r2| − ξ0|, ||v1| − |v1(0)||)",
        per_set(&f.circle, |s| {
            let mo = m.get(s);
            let s0 = mo.states[0];
            max_of(mo.states.iter().map(|x| {
                (x.r2 - s0.r2)
                    .norm()
                    .max((x.xi() - s.initial.xi).abs())
                    .max((x.v1.norm() - s0.v1.norm()).abs())
            }))
        }),
        Source::Motion.threshold(),
        Some(Vanishes),
        None,
    );
    let mut r = Rows { id: "4b", rows };
    r.push(
        &f.line,
        "max(|r1 − r1(0)|, dist(r2, line M1M2 at t=0), ||v2| − |v2(0)||)",
        per_set(&f.line, |s| {
            let mo = m.get(s);
            let s0 = mo.states[0];
            let across = e_phi(s.initial.phi);
            max_of(mo.states.iter().map(|x| {
                (x.r1 - s0.r1)
                    .norm()
                    .max((x.r2 - s0.r1).dot(&across).abs())
                    .max((x.v2.norm() - s0.v2.norm()).abs())
            }))
        }),
        Source::Motion.threshold(),
        Some(Vanishes),
        None,
    );
}

/// Δr = r2 − r1 and Δv = v2 − v1 (the paper's q3 − q1, q4 − q2 and their rates).
fn rel(s: &ForkState) -> (Vector2<f64>, Vector2<f64>) {
    (s.r2 - s.r1, s.v2 - s.v1)
}

/// Claim 5: section 3.
pub fn claim5(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    claim5_relative(f, m, rows);
    claim5_integrals(f, m, rows);
    claim5_lagrangian(f, m, rows);
}

/// The drift along `s`'s motion of an integral linear in the velocities, scaled by
/// ξ0 (|v1|+|v2|)(0) (`with_length`) or (|v1|+|v2|)(0).
fn linear_drift(m: &Motions, s: &DataSet, with_length: bool, g: fn(&ForkState) -> f64) -> f64 {
    let mo = m.get(s);
    let sc = speed_scale(mo) * if with_length { s.initial.xi } else { 1.0 };
    drift(mo, sc, g)
}

/// 5a and 5b: the integrals in the relative coordinates Δr, Δv.
fn claim5_relative(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let all = [&f.paper, &f.circle, &f.line, &f.random];
    let linear = |s: &DataSet, with_length, g| linear_drift(m, s, with_length, g);
    let mut r = Rows { id: "5a", rows };
    for fam in all {
        r.push(
            fam,
            "max drift of ΔxΔẏ + ΔyΔẋ (as printed) / ξ0(|v1|+|v2|)(0)",
            per_set(fam, |s| {
                linear(s, true, |x| {
                    let (d, v) = rel(x);
                    d.x * v.y + d.y * v.x
                })
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
    for fam in all {
        r.push(
            fam,
            "max drift of (ΔxΔẏ − ΔyΔẋ)/ξ (= ξφ̇) / (|v1|+|v2|)(0)",
            per_set(fam, |s| {
                linear(s, false, |x| {
                    let (d, v) = rel(x);
                    (d.x * v.y - d.y * v.x) / d.norm()
                })
            }),
            Source::Motion.threshold(),
            None,
            Some(Vanishes),
        );
    }
    let mut r = Rows { id: "5b", rows };
    for fam in all {
        r.push(
            fam,
            "max drift of (ΔxΔẋ + ΔyΔẏ)/ξ / (|v1|+|v2|)(0)",
            per_set(fam, |s| {
                linear(s, false, |x| {
                    let (d, v) = rel(x);
                    d.dot(&v) / d.norm()
                })
            }),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
}

/// 5c and 5d: ξ²φ̇ and ξ̇ along the motions.
fn claim5_integrals(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    let all = [&f.paper, &f.circle, &f.line, &f.random];
    let linear = |s: &DataSet, with_length, g| linear_drift(m, s, with_length, g);
    let mut r = Rows { id: "5c", rows };
    for fam in all {
        r.push(
            fam,
            "max drift of ξ²φ̇ / ξ0(|v1|+|v2|)(0)",
            per_set(fam, |s| linear(s, true, |x| Integrals::of(x).xi2_phi_dot)),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
    let mut r = Rows { id: "5d", rows };
    for fam in all {
        r.push(
            fam,
            "max drift of Q̇3 = ξ̇ / (|v1|+|v2|)(0)",
            per_set(fam, |s| linear(s, false, |x| Integrals::of(x).xi_dot)),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
    }
}

/// 5e: the Lagrangian L*, as printed and corrected, against T along the motion.
fn claim5_lagrangian(f: &Families, m: &Motions, rows: &mut Vec<Row>) {
    // L* against T along the motion, relative to T(0).
    let lagrangian = |s: &DataSet, printed: bool| {
        let mo = m.get(s);
        let t0 = kinetic_energy(&s.masses, &mo.states[0]).max(f64::MIN_POSITIVE);
        max_of(mo.states.iter().map(|x| {
            let i = Integrals::of(x);
            let (xi, xi_dot, phi_dot) = (x.xi(), i.xi_dot, x.phi_dot());
            let q3q4 = if printed {
                xi_dot * phi_dot
            } else {
                xi * phi_dot
            };
            let l = 0.5 * s.masses.m2 * x.v2.norm_squared() + 0.5 * s.masses.m1 * q3q4 * q3q4;
            (l - kinetic_energy(&s.masses, x)).abs() / t0
        }))
    };
    let mut r = Rows { id: "5e", rows };
    for fam in [&f.paper, &f.random] {
        r.push(
            fam,
            "max |L*(printed (Q̇3Q̇4)²) − T| / T(0)",
            per_set(fam, |s| lagrangian(s, true)),
            Source::Motion.threshold(),
            Some(Vanishes),
            None,
        );
        r.push(
            fam,
            "max |L*(corrected (Q3Q̇4)²) − T| / T(0)",
            per_set(fam, |s| lagrangian(s, false)),
            Source::Motion.threshold(),
            None,
            Some(Vanishes),
        );
    }
}
