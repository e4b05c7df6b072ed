//! The report as text: a Markdown document (what `nhfork claims` prints and `--md` writes) and
//! a CSV of the rows.

use std::fmt::Write as _;

use super::data::{RANDOM_FORCED, RANDOM_GENERAL, RANDOM_SPECIAL, SEED};
use super::measure::ENGINE_DT;
use super::section4::{SEARCH_GRID, SEARCH_INTERVAL};
use super::{Expect, MARGIN, Report, Row, Source, Verdict, statement, summaries};

fn sci(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else {
        format!("{x:.2e}")
    }
}

/// The value as shown: the deciding number of each prediction the row checks ("max" for
/// "= 0", "min" for "≠ 0" when the family has several data sets).
pub fn shown_value(r: &Row) -> String {
    if let Some(s) = &r.value.shown {
        return s.clone();
    }
    let many = r.value.values.len() > 1;
    let mut expects: Vec<Expect> = r.printed.into_iter().chain(r.corrected).collect();
    expects.dedup();
    if !many {
        expects.truncate(1);
    }
    expects
        .iter()
        .map(|&e| {
            let v = sci(r.value.deciding(e));
            match (many, e) {
                (false, _) => v,
                (true, Expect::Vanishes) => format!("max {v}"),
                (true, Expect::Exceeds) => format!("min {v}"),
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn cell(expect: Option<Expect>, verdict: Option<Verdict>) -> String {
    match (expect, verdict) {
        (Some(e), Some(v)) => format!("{} → {v}", e.symbol()),
        _ => "—".into(),
    }
}

fn escape(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The Markdown report.
pub fn markdown(report: &Report) -> String {
    let mut out = String::new();
    preamble(&mut out);
    claims_table(&mut out, report);
    verdicts_table(&mut out, report);
    section4_distances(&mut out, report);
    section4_search(&mut out, report);
    out.push_str(NOTES);
    early_stops(&mut out, report);
    out
}

/// The title, what the rows measure on which data, and the rule every threshold follows.
fn preamble(out: &mut String) {
    let _ = writeln!(out, "# The claims of Zeković (2008), measured\n");
    let _ = writeln!(
        out,
        "Each row measures one quantity on one family of data. \"= 0\" predicts value ≤ threshold, \
         \"≠ 0\" predicts value > threshold; a family is decided by its worst data set (max for \
         = 0, min for ≠ 0). Families: the paper's data; circle (ξ̇0 = 0) and line (φ̇0 = 0), each \
         comparisons/*.toml's data and {RANDOM_SPECIAL} random; {RANDOM_GENERAL} random general \
         data sets; {RANDOM_FORCED} random data sets with gravity, a spring and m1 ≠ m2 \
         (SplitMix64 seed {SEED}). Motions over t ∈ [0, 5], sampled every 0.01: Lagrange–d'Alembert \
         in Cartesian coordinates (DOP853, 1e-12); section 4 against the closed form.\n"
    );
    let _ = writeln!(
        out,
        "Every threshold follows one rule: {MARGIN} × the measurement's own error bound, \
         relative to the quantity's scale. That bound is f64's ε ({:.1e}) for a formula on the \
         data themselves (1a), the integrators' tolerance ({:.0e}) for a quantity along the \
         motions, and ε/dt ({:.1e}) along the engine's steps of dt = {ENGINE_DT} (1c's engine \
         rows).\n",
        Source::Formula.error_bound(),
        Source::Motion.error_bound(),
        Source::Engine { dt: ENGINE_DT }.error_bound(),
    );
}

/// A row per claim, quantity and family of data: value, threshold, verdicts.
fn claims_table(out: &mut String, report: &Report) {
    let _ = writeln!(
        out,
        "| claim | in a few words | where | data | quantity | value | threshold | as printed | corrected |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    for r in &report.rows {
        let st = r.statement();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {:.0e} | {} | {} |",
            st.id,
            escape(st.text),
            st.location,
            escape(&r.data),
            escape(r.quantity),
            shown_value(r),
            r.threshold,
            cell(r.printed, r.printed_verdict()),
            cell(r.corrected, r.corrected_verdict()),
        );
    }
}

/// A row per claim: its verdict over every family, and the correction it needed.
fn verdicts_table(out: &mut String, report: &Report) {
    let _ = writeln!(out, "\n## Verdicts\n");
    let _ = writeln!(
        out,
        "| claim | in a few words | where | verdict | correction |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|");
    for s in summaries(&report.rows) {
        let st = statement(s.id);
        let correction = match (s.verdict, st.correction) {
            (Verdict::HoldsAfterCorrection, Some(c)) => c,
            _ => "",
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            st.id,
            escape(st.text),
            st.location,
            s.verdict,
            escape(correction)
        );
    }
}

/// Section 4: the vakonomic motion's distance from the actual one, per choice of λ(0).
fn section4_distances(out: &mut String, report: &Report) {
    let _ = writeln!(out, "\n## Section 4: the vakonomic and the actual motion\n");
    let _ = writeln!(
        out,
        "Distance max(|Δr1|, |Δr2|) between the vakonomic motion (first chart, DOP853 at 1e-12) \
         and the closed form; λ in the convention of f = (ẋ2 − ξ̇ cos φ, ẏ2 − ξ̇ sin φ).\n"
    );
    let _ = writeln!(out, "| data | λ(0) | (λx, λy) | t = 1 | t = 2 | t = 5 |");
    let _ = writeln!(out, "|---|---|---|---|---|---|");
    for d in &report.section4 {
        for c in &d.choices {
            let (a, b, e) = match &c.distances {
                Ok(x) => (sci(x[0]), sci(x[1]), sci(x[2])),
                Err(stop) => (format!("{stop}"), String::new(), String::new()),
            };
            let _ = writeln!(
                out,
                "| {} | {} | ({:.4}, {:.4}) | {a} | {b} | {e} |",
                d.data, c.label, c.lambda0.x, c.lambda0.y
            );
        }
    }
}

/// Section 4: the best λ(0) a search finds, and the fit along the actual motion.
fn section4_search(out: &mut String, report: &Report) {
    let _ = writeln!(
        out,
        "\n| data | search: best λ(0) in [{}, {}]² | residual (RMS over t = 0.1…5) | max distance | integrations | fit along the actual motion: λ(0) | RMS residual | max |",
        SEARCH_INTERVAL.0, SEARCH_INTERVAL.1
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
    for d in &report.section4 {
        let s = &d.search;
        let (fl, fr, fm) = match &d.fit {
            Ok(f) => (
                format!("({:.4}, {:.4})", f.lambda0.x, f.lambda0.y),
                sci(f.rms),
                sci(f.max),
            ),
            Err(stop) => (format!("{stop}"), String::new(), String::new()),
        };
        let _ = writeln!(
            out,
            "| {} | ({:.4}, {:.4}) | {} | {} | {} | {fl} | {fr} | {fm} |",
            d.data,
            s.lambda0.x,
            s.lambda0.y,
            sci(s.residual),
            sci(s.max_distance),
            s.evaluations
        );
    }
    let _ = writeln!(
        out,
        "\nThe search: a {SEARCH_GRID}×{SEARCH_GRID} grid on the box, then Levenberg–Marquardt from \
         the three best points. The fit: λ carried along the actual motion by the part of the \
         vakonomic equations λ̇ can satisfy; the rest (kinetic norm) is affine in λ(0), fitted by \
         linear least squares over t = 0, 0.05, …, 5."
    );
}

/// The runs that stopped early, if any.
fn early_stops(out: &mut String, report: &Report) {
    if !report.stops.is_empty() {
        let _ = writeln!(
            out,
            "\nEarly stops (the rows use the samples before them):\n"
        );
        for s in &report.stops {
            let _ = writeln!(out, "- {s}");
        }
    }
}

/// What each form of a statement is, and the misprints found.
const NOTES: &str = "
## Notes: printed and corrected forms

- 1a: (1.2) as printed, ẋ1 cos φ + ẏ1 sin φ = 0 and ẋ1 sin φ − ẏ2 cos φ = 0, leaves ẋ2 free;
  corrected, the second reads ẋ2 sin φ − ẏ2 cos φ = 0 (M2's knife edge, v2·e_φ = 0).
- 1b: (1.1) v1·v2 = 0 with v1·e_r = 0 gives v2·e_φ = 0 only if v1 ≠ 0; with v2·e_φ = 0 it
  gives v1·e_r = 0 only if v2 ≠ 0. The corrected statement adds those conditions, which fail
  on the paper's own special cases.
- 1c: the ideal reactions of the Lagrange–d'Alembert motion, and the reactions the engine
  measures (rapier-projection-f64: the impulses of its projection onto the knife edges,
  averaged over each step of 1e-3).
- 3a: C3 = φ0 − (ξ0φ̇0/ξ̇0) ln ξ0 so that φ(0) = φ0; (2.6) divides by ξ̇0, so the circle
  (ξ̇0 = 0, where φ = φ0 + φ̇0 t) is left to 4a.
- 3b, 3c: printed, the laws carry e^(t+1) where (t+1) = e^(ln(t+1)) is meant; the corrected
  rows use (t+1). The velocities are the formulas' derivatives.
- 5a: printed with +, the first integral is (Δx Δẏ + Δy Δẋ) = ξ(ξ̇ sin 2φ + ξφ̇ cos 2φ). With −
  for + it is Δr × Δv = ξ²φ̇, the quantity of 5c. Corrected: with − and divided by ξ, as the
  second integral is, it is ξφ̇, the second of (2.5), which is what section 3 says its two
  integrals are (\"each of the two linear integrals (2.5)\"). 5b, as printed, is ξ̇.
- 5c: P4 = ∂L/∂Q̇4 = ξ²φ̇ is the momentum of Q4, but Q4 is not cyclic in L (only in the
  constrained L*, H*): ∂L/∂Q4 = m1 ξ̇ ξφ̇ on the constraints, so d(ξ²φ̇)/dt = ξ̇ ξφ̇.
- 5d: the paper writes \"P4 = (Q̇3)\" for the momentum of Q3; P3 = m2 Q̇3 = m2 ξ̇ is meant.
- 5e: L* prints (Q̇3 Q̇4)² for (Q3 Q̇4)² (H* = … + P4²/(2 Q3²) has it right). Also a
  subscript: q2 = Q2 − Q_3 sin Q4 for Q3.
- 6: the vakonomic equations (derived in src/reference/vakonomic.rs) are m2 ξ̈ = F2·e_r + φ̇ λ_φ,
  m1 (ξφ̇)˙ = −F1·e_φ − (ξ̇/ξ) λ_φ, d/dt(λ + m1 v1 + m2 v2) = F1 + F2, λ_φ = λ·e_φ. (4.3)
  integrates to λ = C − (m1 v1 + m2 v2); the paper prints λ = C − v2 (and C − v1 in the
  alternative chart), dropping the other mass's momentum; with it, the paper's (4.6) reads
  C1 sin φ − C2 cos φ − ξφ̇ = 0 in the first chart too. 6a–6d predict, as printed, = 0 on the
  line and the circle and ≠ 0 otherwise; corrected, = 0 on the line only.
";

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn number(x: f64) -> String {
    if x.is_finite() {
        let mut b = ryu::Buffer::new();
        b.format(x).to_string()
    } else {
        format!("{x}")
    }
}

/// The rows as CSV: one line per row, values shortest round-trip.
pub fn csv(report: &Report) -> String {
    let mut out = String::from(
        "claim,id,statement,location,data,special,quantity,threshold,\
         printed_prediction,printed_value,printed_verdict,\
         corrected_prediction,corrected_value,corrected_verdict\n",
    );
    for r in &report.rows {
        let st = r.statement();
        let side = |e: Option<Expect>, v: Option<Verdict>| match (e, v) {
            (Some(e), Some(v)) => [
                e.symbol().to_string(),
                number(r.value.deciding(e)),
                v.to_string(),
            ],
            _ => [String::new(), String::new(), String::new()],
        };
        let fields: Vec<String> = [
            st.claim.to_string(),
            st.id.to_string(),
            st.text.to_string(),
            st.location.to_string(),
            r.data.clone(),
            r.special.to_string(),
            r.quantity.to_string(),
            number(r.threshold),
        ]
        .into_iter()
        .chain(side(r.printed, r.printed_verdict()))
        .chain(side(r.corrected, r.corrected_verdict()))
        .collect();
        let line: Vec<String> = fields.iter().map(|f| csv_field(f)).collect();
        out.push_str(&line.join(","));
        out.push('\n');
    }
    out
}
