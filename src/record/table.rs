//! The summary table printed for each scenario: one row per method.

use std::fmt::Write;

use crate::run::{Metrics, ScenarioRun, Verdict};

fn sci(x: f64) -> String {
    format!("{x:.2e}")
}

/// The table for one scenario run, as printed by `nhfork run`.
///
/// `constraint` is the largest constraint violation (the fork's max(|v1·e_r|, |v2·e_φ|), the
/// sleigh's |n·v_P|), `reaction err` the largest |R − R_formula| (N) against
/// [`crate::fork::reactions`] or [`crate::sleigh::reaction`] at the reference's state, and
/// `R1·R2` the fork's largest |R1·R2| / max(|R1|, |R2|)² (0 when perpendicular); "-" for a
/// method that reports no reactions. The sleigh has no ξ̇, ξφ̇ or R1·R2: "-" there.
///
/// `pos err` is the largest position error over the whole run, or, where the method's
/// tolerance has a horizon (`position_error_until`), over the samples up to it, marked
/// `(t≤…s)`, with the whole run's figure in a note under the table.
///
/// The bodies have their own columns ([`BODIES_HEADER`]): `constraint` is the largest
/// knife-edge residual |n·v_P|, `joint gap` the largest distance between a revolute's anchors,
/// and there are no first integrals or reactions.
pub fn summary(run: &ScenarioRun, metrics: &[Metrics]) -> String {
    let mut out = heading(run);
    let bodies = run.scenario.kind() == crate::scenario::SystemKind::Bodies;
    let header: &[&str] = if bodies { &BODIES_HEADER } else { &HEADER };
    let mut rows: Vec<Vec<String>> = vec![header.iter().map(|h| h.to_string()).collect()];
    let mut notes = Vec::new();
    for (r, m) in run.runs.iter().zip(metrics) {
        rows.push(if bodies { bodies_row(r, m) } else { row(r, m) });
        notes.extend(notes_of(run, r, m));
    }
    out.push_str(&aligned(&rows));
    for n in notes {
        let _ = writeln!(out, "{n}");
    }
    out
}

/// The table's column heads.
const HEADER: [&str; 11] = [
    "method",
    "steps",
    "wall ms",
    "pos err",
    "constraint",
    "energy",
    "ξ̇ drift",
    "ξφ̇ drift",
    "reaction err",
    "R1·R2",
    "verdict",
];

/// The bodies' column heads.
pub const BODIES_HEADER: [&str; 8] = [
    "method",
    "steps",
    "wall ms",
    "pos err",
    "constraint",
    "joint gap",
    "energy",
    "verdict",
];

/// The scenario's name, timing and reference, and a sleigh's parameters.
fn heading(run: &ScenarioRun) -> String {
    let s = &run.scenario;
    let mut out = String::new();
    let _ = writeln!(out, "scenario {} ({}): {}", s.name, s.origin, s.description);
    let _ = writeln!(
        out,
        "  duration {} s, dt {}, sample every {}, reference {}",
        s.duration, s.dt, s.sample_every, s.reference
    );
    if let crate::scenario::SystemScene::Bodies(b) = &s.system {
        let sc = &b.scene;
        let fixed = sc.bodies().iter().filter(|b| b.fixed).count();
        let _ = writeln!(
            out,
            "  system bodies: {} bodies ({fixed} fixed), {} knife edges, {} revolutes, {} \
             springs, {} walls, gravity [{}, {}]",
            sc.bodies().len(),
            sc.knife_edges().len(),
            sc.revolutes().len(),
            sc.springs().len(),
            sc.walls().len(),
            sc.gravity().x,
            sc.gravity().y
        );
        for line in b.moves() {
            let _ = writeln!(out, "  {line}");
        }
    }
    if let crate::scenario::SystemScene::Sleigh(sleigh) = &s.system {
        let p = &sleigh.params;
        let _ = writeln!(
            out,
            "  system sleigh: m {}, I {}, blade point [{}, {}], blade [{}, {}], gravity [{}, {}]",
            p.mass,
            p.inertia,
            p.blade_point.x,
            p.blade_point.y,
            p.blade.x,
            p.blade.y,
            sleigh.forces.gravity.x,
            sleigh.forces.gravity.y
        );
    }
    out
}

fn verdict(m: &Metrics) -> String {
    match &m.verdict {
        Verdict::Pass => "pass".to_string(),
        Verdict::Unchecked => "-".to_string(),
        Verdict::Fail(_) => "FAIL".to_string(),
    }
}

/// The `pos err` cell: the whole run's, or the horizon's with the horizon.
fn position_error(m: &Metrics) -> String {
    match m.horizon_position_error {
        Some(h) => format!("{}(t≤{}s)", h.max.map_or("-".into(), sci), h.until),
        None => m.max_position_error.map_or("-".into(), sci),
    }
}

/// One bodies method's cells.
fn bodies_row(r: &crate::run::MethodRun, m: &Metrics) -> Vec<String> {
    vec![
        r.method.name.to_string(),
        r.steps.to_string(),
        format!("{:.3}", r.wall.as_secs_f64() * 1e3),
        position_error(m),
        sci(m.max_constraint_violation),
        m.max_joint_gap.map_or("-".into(), sci),
        sci(m.max_energy_drift),
        verdict(m),
    ]
}

/// One method's cells.
fn row(r: &crate::run::MethodRun, m: &Metrics) -> Vec<String> {
    let verdict = verdict(m);
    vec![
        r.method.name.to_string(),
        r.steps.to_string(),
        format!("{:.3}", r.wall.as_secs_f64() * 1e3),
        position_error(m),
        sci(m.max_constraint_violation),
        sci(m.max_energy_drift),
        m.drifts.map_or("-".into(), |d| sci(d.xi_dot)),
        m.drifts.map_or("-".into(), |d| sci(d.xi_phi_dot)),
        m.max_reaction_error.map_or("-".into(), sci),
        m.max_reaction_orthogonality.map_or("-".into(), sci),
        verdict,
    ]
}

/// The notes under the table for one method: a horizon, penetration, impacts, an early stop, a
/// failure.
fn notes_of(run: &ScenarioRun, r: &crate::run::MethodRun, m: &Metrics) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some(h) = m.horizon_position_error {
        notes.push(format!(
            "  {}: pos err up to t = {} s only (its tolerance's horizon); over the whole run {}",
            r.method.name,
            h.until,
            m.max_position_error.map_or("-".into(), sci)
        ));
    }
    if let Some(depth) = m.max_penetration.filter(|d| *d > 0.0) {
        notes.push(format!(
            "  {}: a collider went {} m into a wall or another (deepest over the samples)",
            r.method.name,
            sci(depth)
        ));
    }
    if r.method.name != run.reference.method.name && !run.reference.impacts.is_empty() {
        notes.push(format!(
            "  {}: {} impacts (the reference has {}), worst impact-time error {}",
            r.method.name,
            r.impacts.len(),
            run.reference.impacts.len(),
            m.max_impact_time_error.map_or("-".into(), sci)
        ));
    } else if !r.impacts.is_empty() {
        let list: Vec<String> = r
            .impacts
            .iter()
            .map(|i| format!("{:?} on wall {} at t = {:.6}", i.touching, i.wall, i.t))
            .collect();
        notes.push(format!(
            "  {}: {} impacts: {}",
            r.method.name,
            r.impacts.len(),
            list.join(", ")
        ));
    }
    if let Some(slip) = m.max_slip.filter(|w| *w > 0.0) {
        notes.push(format!(
            "  {}: a skidding blade slipped at up to {} m/s (its limit lets it; not in `constraint`)",
            r.method.name,
            sci(slip)
        ));
    }
    if let Some(stop) = &r.stop {
        notes.push(format!("  {}: {}", r.method.name, stop));
    }
    if let Verdict::Fail(why) = &m.verdict {
        notes.push(format!("  {} fails: {}", r.method.name, why.join("; ")));
    }
    notes
}

/// The rows in columns: the method left-aligned, the figures right-aligned, a rule under the
/// head.
fn aligned(rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    for (i, row) in rows.iter().enumerate() {
        let _ = write!(out, " ");
        for (c, cell) in row.iter().enumerate() {
            let pad = widths[c] - cell.chars().count();
            if c == 0 {
                let _ = write!(out, " {cell}{}", " ".repeat(pad));
            } else {
                let _ = write!(out, "  {}{cell}", " ".repeat(pad));
            }
        }
        let _ = writeln!(out);
        if i == 0 {
            let total: usize = widths.iter().sum::<usize>() + 2 * widths.len();
            let _ = writeln!(out, "  {}", "-".repeat(total));
        }
    }
    out
}
