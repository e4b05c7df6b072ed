//! The CSV of every sample: one row per method per sample time, in full f64 precision.
//!
//! The columns depend on the system, and one file holds one system:
//!
//! - the fork ([`COLUMNS`]): both masses, ξ, φ, the energy, and the reactions R1 = (r1x, r1y)
//!   and R2 = (r2x, r2y);
//! - the sleigh ([`SLEIGH_COLUMNS`]): the centre of mass's pose and velocities, the energy, and
//!   the blade's reaction R = (rx, ry) at the blade point;
//! - the bodies ([`BODIES_COLUMNS`]): a row per dynamic body, named, with its centre of mass's
//!   pose (θ unwrapped) and velocities, and the system's total energy repeated on each of its
//!   rows. The bodies report no reactions.
//!
//! The reaction columns are empty (not NaN) where the method reports none, e.g. an engine
//! method at t = 0 before its first step (or, which a finite state should never give, where
//! they are not finite).

use std::io::Write;

use super::OutputFile;
use crate::method::{Sample, SystemState};
use crate::run::{Metrics, SampleMetrics, ScenarioRun};
use crate::scenario::SystemKind;

/// The fork's columns after `method` (and before them `scenario`, with several scenarios).
pub const COLUMNS: &str = "t,x1,y1,x2,y2,vx1,vy1,vx2,vy2,xi,phi,energy,r1x,r1y,r2x,r2y";

/// The sleigh's columns after `method` (and before them `scenario`, with several scenarios):
/// the centre of mass (θ unwrapped, as the method reports it) and the blade's reaction.
pub const SLEIGH_COLUMNS: &str = "t,x,y,theta,vx,vy,omega,energy,rx,ry";

/// The bodies' columns after `method` (and before them `scenario`, with several scenarios):
/// one row per dynamic body.
pub const BODIES_COLUMNS: &str = "t,body,x,y,theta,vx,vy,omega,energy";

/// The columns of a system's CSV after `method`.
pub fn columns(kind: SystemKind) -> &'static str {
    match kind {
        SystemKind::Fork => COLUMNS,
        SystemKind::Sleigh => SLEIGH_COLUMNS,
        SystemKind::Bodies => BODIES_COLUMNS,
    }
}

/// The one system of `runs`, or why they cannot share a CSV (None for no runs).
pub fn system_of(runs: &[&crate::scenario::Scenario]) -> Result<Option<SystemKind>, String> {
    let Some(first) = runs.first() else {
        return Ok(None);
    };
    match runs.iter().find(|s| s.kind() != first.kind()) {
        None => Ok(Some(first.kind())),
        Some(other) => Err(format!(
            "--csv: {} ({}) is a {} scenario and {} ({}) a {} one; their columns differ \
             (fork: {COLUMNS}; sleigh: {SLEIGH_COLUMNS}; bodies: {BODIES_COLUMNS}), so one CSV \
             cannot hold both: write one CSV per system",
            first.name,
            first.origin,
            first.kind(),
            other.name,
            other.origin,
            other.kind()
        )),
    }
}

/// Shortest text that reads back as the same f64.
pub fn number(x: f64) -> String {
    ryu::Buffer::new().format(x).to_string()
}

/// Writes the samples of `runs` to `out`; with several scenarios, rows start with the
/// scenario's name. Refused if the runs are of more than one system ([`system_of`]).
pub fn write_csv(out: OutputFile, runs: &[(ScenarioRun, Vec<Metrics>)]) -> Result<(), String> {
    let scenarios: Vec<_> = runs.iter().map(|(r, _)| &r.scenario).collect();
    let kind = system_of(&scenarios)?.unwrap_or(SystemKind::Fork);
    let file = std::fs::File::create(out.partial_path())
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    let mut w = std::io::BufWriter::new(file);
    let with_scenario = runs.len() > 1;
    write_rows(&mut w, runs, kind, with_scenario)
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    w.into_inner()
        .map_err(|e| format!("{}: {e}", out.path().display()))?
        .sync_all()
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    out.commit()
}

/// The state's columns from `t` to `energy`; `phi` carries the fork's unwrapped angle from
/// sample to sample.
fn state_values(s: &Sample, sm: &SampleMetrics, phi: &mut f64) -> Vec<f64> {
    match &s.state {
        SystemState::Fork(st) => {
            *phi = st.to_paper_near(*phi).phi;
            vec![
                s.t,
                st.r1.x,
                st.r1.y,
                st.r2.x,
                st.r2.y,
                st.v1.x,
                st.v1.y,
                st.v2.x,
                st.v2.y,
                st.xi(),
                *phi,
                sm.energy,
            ]
        }
        SystemState::Sleigh(st) => {
            vec![s.t, st.x, st.y, st.theta, st.vx, st.vy, st.omega, sm.energy]
        }
        SystemState::Bodies(_) => unreachable!("the bodies' rows are written by body_rows"),
    }
}

/// The bodies' rows of one sample: one per dynamic body, after the row's leading fields.
fn body_rows(
    w: &mut impl Write,
    lead: &str,
    scene: &crate::scenario::PlanarScene,
    s: &Sample,
    sm: &SampleMetrics,
) -> std::io::Result<()> {
    let Some(st) = s.bodies_state() else {
        return Ok(());
    };
    for &i in scene.scene.dynamic_bodies() {
        let b = &st.bodies[i];
        write!(w, "{lead},{},{}", number(s.t), scene.scene.bodies()[i].name)?;
        let values = [
            b.position.x,
            b.position.y,
            b.angle,
            b.velocity.x,
            b.velocity.y,
            b.omega,
        ];
        for v in values.into_iter().chain([sm.energy]) {
            write!(w, ",{}", number(v))?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// The reactions' columns: the numbers, or as many empty fields.
fn reaction_fields(w: &mut impl Write, s: &Sample, kind: SystemKind) -> std::io::Result<()> {
    match s
        .reactions
        .as_ref()
        .filter(|r| r.is_finite() && r.kind() == kind)
    {
        Some(r) => {
            for v in r.components() {
                write!(w, ",{}", number(v))?;
            }
        }
        None => match kind {
            SystemKind::Fork => write!(w, ",,,,")?,
            SystemKind::Sleigh => write!(w, ",,")?,
            SystemKind::Bodies => {}
        },
    }
    Ok(())
}

fn write_rows(
    w: &mut impl Write,
    runs: &[(ScenarioRun, Vec<Metrics>)],
    kind: SystemKind,
    with_scenario: bool,
) -> std::io::Result<()> {
    if with_scenario {
        write!(w, "scenario,")?;
    }
    writeln!(w, "method,{}", columns(kind))?;
    for (run, metrics) in runs {
        for (method_run, m) in run.runs.iter().zip(metrics) {
            let mut phi = match &run.scenario.system {
                crate::scenario::SystemScene::Fork(f) => f.initial.phi,
                _ => 0.0,
            };
            for (s, sm) in method_run.samples.iter().zip(&m.series) {
                let lead = match with_scenario {
                    true => format!("{},{}", run.scenario.name, method_run.method.name),
                    false => method_run.method.name.to_string(),
                };
                if let crate::scenario::SystemScene::Bodies(scene) = &run.scenario.system {
                    body_rows(w, &lead, scene, s, sm)?;
                    continue;
                }
                write!(w, "{lead}")?;
                for v in state_values(s, sm, &mut phi) {
                    write!(w, ",{}", number(v))?;
                }
                reaction_fields(w, s, kind)?;
                writeln!(w)?;
            }
        }
    }
    Ok(())
}
