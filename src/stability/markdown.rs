//! The map as markdown: the rules once, then one table per scene, rows = methods (with their
//! precision), columns = dt. Every number written is finite; anything else is written as "–".

use std::fmt::Write;

use super::{Cell, Outcome, Row, SceneMap, StabilityReport};

/// `x` in a short form: up to 4 significant digits in [1e-3, 1e4), else scientific.
pub fn short_number(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.2e}")
    }
}

/// An error or drift, two significant digits.
fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "–".into()
    }
}

/// A step or interval: `1/n` when it is the reciprocal of a whole number n ≥ 2, else its
/// value.
pub fn step_label(dt: f64) -> String {
    let n = (1.0 / dt).round();
    if n >= 2.0 && (n * dt - 1.0).abs() < 1e-9 {
        format!("1/{n}")
    } else {
        short_number(dt)
    }
}

/// The text of one cell.
pub fn cell_text(cell: &Cell) -> String {
    let t = |t: &f64| short_number(*t);
    let err = cell.max_position_error.map_or("–".into(), sci);
    // A limit passed before an early stop is shown beside it: that is how a blow-up that the
    // method reports as a meeting or a rank loss shows.
    let before = match &cell.first_exceeded {
        Some(e) if !cell.outcome.ok() => format!(" (exceeded t={})", t(&e.t)),
        _ => String::new(),
    };
    match &cell.outcome {
        Outcome::Passed => format!("ok {err}"),
        Outcome::Met {
            t: at,
            expected: true,
            ..
        } => format!("met t={} ({err})", t(at)),
        Outcome::Met { t: at, .. } => format!("met early t={}{before}", t(at)),
        Outcome::Rested {
            t: at,
            expected: true,
            ..
        } => format!("rested t={} ({err})", t(at)),
        Outcome::Rested { t: at, .. } => format!("rested early t={}{before}", t(at)),
        Outcome::Diverged { t: at, .. } => format!("diverged t={}{before}", t(at)),
        Outcome::LostRank { t: at, .. } => format!("rank lost t={}{before}", t(at)),
        Outcome::Integrator { t: at, .. } => format!("integrator t={}{before}", t(at)),
        Outcome::Exceeded(e) => {
            let what: Vec<&str> = e.crossed.iter().map(|(q, _, _)| q.short()).collect();
            format!("exceeded t={} ({})", t(&e.t), what.join("+"))
        }
    }
}

fn row_label(row: &Row) -> (String, String) {
    let precision = if row.method.engine.is_some() {
        row.precision.label().to_string()
    } else {
        format!("{} only", row.precision.label())
    };
    (format!("`{}`", row.family), precision)
}

/// The rules of the map, written once above the tables.
fn legend(report: &StabilityReport, out: &mut String) {
    let th = &report.thresholds;
    let dts: Vec<String> = report.dts.iter().map(|&d| step_label(d)).collect();
    let _ = writeln!(out, "# Stability map\n");
    let _ = writeln!(
        out,
        "Made by `nhfork stability`: each scenario × fixed-step method × dt (columns: {}), in f32 \
         and f64 where the method comes in both. Every cell is computed from its run; none is \
         written by hand. The CSV beside this file has every number and the full reasons.\n",
        dts.join(", ")
    );
    let _ = writeln!(out, "Cells, the first that applies:\n");
    let _ = writeln!(
        out,
        "1. `diverged t=…`, `rank lost t=…`, `met early t=…`, `rested early t=…`, \
         `integrator t=…`: the method stopped after its last valid state at t, for the reason \
         it reported: a non-finite or blown-up state (|v| > 1e12), a constraint matrix that \
         lost rank, a meeting of the masses that the reference does not have (neither the stop \
         nor the method's own estimate of the meeting time within one sampling interval of the \
         reference's meeting), impacts that accumulate (resting contact) more than one \
         sampling interval from the reference's, or its integrator gave up; `(exceeded t=…)` beside it: a limit (below) \
         was passed first, at that sample, as a blow-up does before the method stops;"
    );
    let _ = writeln!(
        out,
        "2. `exceeded t=… (what)`: the first sample time at which the position error, the \
         constraint violation or the energy drift passed the scene's limit (below);"
    );
    let _ = writeln!(
        out,
        "3. `met t=… (err)`, `rested t=… (err)`: stopped at the meeting of the masses, or at \
         the resting contact, where the reference stops too, within the limits until then;"
    );
    let _ = writeln!(
        out,
        "4. `ok err`: ran to the end within the limits.\n\n`err` is the max position error \
         max(|r1 − r1_ref|, |r2 − r2_ref|) (a sleigh's: over its centre of mass and blade point) \
         against the scene's reference over all samples."
    );
    let _ = writeln!(
        out,
        "\nLimits (stability thresholds, the same at every dt; the files' `[tolerances]` are \
         measured at each file's own dt and are not used here), checked at every sample:\n"
    );
    let _ = writeln!(
        out,
        "- position error > {} × the scene's extent (the largest displacement of either mass, \
         or of a sleigh's centre of mass or blade point, from its start in the reference motion);",
        short_number(th.position_fraction)
    );
    let _ = writeln!(
        out,
        "- constraint violation max(|v1·e_r|, |v2·e_φ|) (a sleigh's |n·v_P|) > {} × the scene's \
         top speed (the largest speed of either mass, or of a sleigh's centre of mass or blade \
         point, in the reference motion);",
        short_number(th.constraint_fraction)
    );
    let _ = writeln!(
        out,
        "- energy drift |E − E0|/|E0| > {} (absolute where E0 = 0).\n",
        short_number(th.energy_drift)
    );
    let _ = writeln!(
        out,
        "Rows: every fixed-step method that applies to the scene, whatever the file's `methods` \
         list says (the lists leave out methods that fail at the file's own dt, which is what \
         this map is for). `chaplygin-rk4` and `mclachlan-perlmutter` are reference solvers and \
         exist in f64 only; the rapier methods run in both. Methods without a dt (`closed-form`, `chaplygin`) are no \
         rows: each scene names its reference.\n"
    );
    let _ = writeln!(
        out,
        "Sampling: one interval per scene that every dt divides and that divides the duration: \
         the file's own `sample_every` if it qualifies, else the smallest multiple of the \
         largest dt that does.\n"
    );
}

fn scene(s: &SceneMap, dts: &[f64], out: &mut String) {
    let _ = writeln!(out, "## {}\n", s.name);
    if !s.description.is_empty() {
        let _ = writeln!(out, "{}\n", s.description);
    }
    let reference_end = match &s.reference_stop {
        Some(stop) => format!(" ({stop})"),
        None => String::new(),
    };
    let _ = writeln!(
        out,
        "`{}`: reference `{}`{reference_end}; {} s sampled every {} s; limits: position error > \
         {} (extent {}), constraint violation > {} (top speed {}), energy drift > {}.\n",
        s.origin,
        s.reference.name,
        short_number(s.duration),
        step_label(s.sample_every),
        short_number(s.limits.position_error),
        short_number(s.scale.extent),
        short_number(s.limits.constraint_violation),
        short_number(s.scale.speed),
        short_number(s.limits.energy_drift),
    );
    let mut header = vec!["method".to_string(), "precision".to_string()];
    header.extend(dts.iter().map(|&d| format!("dt = {}", step_label(d))));
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let _ = writeln!(
        out,
        "|---|---|{}",
        std::iter::repeat_n("---|", dts.len()).collect::<String>()
    );
    for row in &s.rows {
        let (name, precision) = row_label(row);
        let cells: Vec<String> = row.cells.iter().map(cell_text).collect();
        let _ = writeln!(out, "| {name} | {precision} | {} |", cells.join(" | "));
    }
    let _ = writeln!(out);
}

/// The whole map as markdown.
pub fn render(report: &StabilityReport) -> String {
    let mut out = String::new();
    legend(report, &mut out);
    for s in &report.scenes {
        scene(s, &report.dts, &mut out);
    }
    out
}
