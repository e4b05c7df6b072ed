//! The CSV of every sample: one row per method per sample time, in full f64 precision.
//!
//! The last four columns are the reactions R1 = (r1x, r1y) and R2 = (r2x, r2y) the method
//! reports at the sample; they are empty (not NaN) where it reports none, e.g. an engine method
//! at t = 0 before its first step (or, which a finite state should never give, where they are
//! not finite).

use std::io::Write;

use super::OutputFile;
use crate::run::{Metrics, ScenarioRun};

/// The columns after `method` (and before them `scenario`, with several scenarios).
pub const COLUMNS: &str = "t,x1,y1,x2,y2,vx1,vy1,vx2,vy2,xi,phi,energy,r1x,r1y,r2x,r2y";

/// Shortest text that reads back as the same f64.
pub fn number(x: f64) -> String {
    ryu::Buffer::new().format(x).to_string()
}

/// Writes the samples of `runs` to `out`; with several scenarios, rows start with the
/// scenario's name.
pub fn write_csv(out: OutputFile, runs: &[(ScenarioRun, Vec<Metrics>)]) -> Result<(), String> {
    let file = std::fs::File::create(out.partial_path())
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    let mut w = std::io::BufWriter::new(file);
    let with_scenario = runs.len() > 1;
    write_rows(&mut w, runs, with_scenario)
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    w.into_inner()
        .map_err(|e| format!("{}: {e}", out.path().display()))?
        .sync_all()
        .map_err(|e| format!("{}: {e}", out.path().display()))?;
    out.commit()
}

fn write_rows(
    w: &mut impl Write,
    runs: &[(ScenarioRun, Vec<Metrics>)],
    with_scenario: bool,
) -> std::io::Result<()> {
    if with_scenario {
        write!(w, "scenario,")?;
    }
    writeln!(w, "method,{COLUMNS}")?;
    for (run, metrics) in runs {
        for (method_run, m) in run.runs.iter().zip(metrics) {
            let mut phi = run.scenario.initial.phi;
            for (s, sm) in method_run.samples.iter().zip(&m.series) {
                phi = s.state.to_paper_near(phi).phi;
                let st = &s.state;
                let values = [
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
                    phi,
                    sm.energy,
                ];
                if with_scenario {
                    write!(w, "{},", run.scenario.name)?;
                }
                write!(w, "{}", method_run.method.name)?;
                for v in values {
                    write!(w, ",{}", number(v))?;
                }
                let reactions = s
                    .reactions
                    .map(|(r1, r2)| [r1.x, r1.y, r2.x, r2.y])
                    .filter(|r| r.iter().all(|v| v.is_finite()));
                match reactions {
                    Some(r) => {
                        for v in r {
                            write!(w, ",{}", number(v))?;
                        }
                    }
                    None => write!(w, ",,,,")?,
                }
                writeln!(w)?;
            }
        }
    }
    Ok(())
}
