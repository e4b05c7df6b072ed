//! The bench's report as the plain text tables `nhfork bench` prints.

use std::fmt::Write as _;

use super::{BenchConfig, BenchReport, FLAT_FROM, FLAT_WITHIN, Stats};
use crate::scenario::SystemKind;

/// How the report names what a world holds: one unit, many, and its bodies.
struct Units {
    unit: &'static str,
    units: &'static str,
    bodies: &'static str,
}

impl Units {
    fn of(system: SystemKind) -> Self {
        let (unit, units, bodies) = match system {
            SystemKind::Fork => ("fork", "forks", "two bodies"),
            SystemKind::Sleigh => ("sleigh", "sleighs", "one body"),
            SystemKind::Bodies => ("scene", "scenes", "the scene's bodies"),
        };
        Self {
            unit,
            units,
            bodies,
        }
    }
}

/// A cost in nanoseconds: whole above 100, else with one decimal.
fn ns(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

fn ratio(x: f64) -> String {
    format!("{x:.2}")
}

fn or_dash(s: Option<Stats>, f: impl Fn(&Stats) -> String) -> String {
    s.as_ref().map_or_else(|| "-".to_string(), f)
}

/// Section 4: each row's spread from [`FLAT_FROM`] forks up, and its verdict.
fn flatness(r: &BenchReport, w: usize) -> String {
    let mut out = format!(
        "4. Flat per-fork cost from N = {FLAT_FROM}: largest / smallest median over the sizes \
         (of the ratio to bare; of ns per step for a bare row, rapier's own), flat if at most \
         {FLAT_WITHIN}\n"
    );
    for row in &r.rows {
        let line = match row.spread_from(FLAT_FROM) {
            Some(s) => format!(
                "{:.2} ({:.2} at N = {}, {:.2} at N = {}): {}",
                s.factor(),
                s.low.1,
                s.low.0,
                s.high.1,
                s.high.0,
                if s.is_flat() { "flat" } else { "not flat" }
            ),
            None => "- (fewer than two sizes measured)".to_string(),
        };
        let _ = writeln!(out, "{:<w$}  {line}", row.name);
    }
    out.push('\n');
    out
}

/// Section 5: peak resident bytes per fork, if measured.
fn resident(r: &BenchReport, w: usize, units: &str) -> String {
    let measured = r
        .rows
        .iter()
        .any(|row| row.scaling.iter().any(|s| s.resident_per_fork.is_some()));
    if !measured {
        return String::new();
    }
    let mut out = format!(
        "5. N {units} per world: peak resident bytes per fork over the bare world's (a bare \
         row: over the process without a world), a child process per world\n"
    );
    for row in &r.rows {
        let _ = write!(out, "{:<w$}", row.name);
        for s in &row.scaling {
            let cell = s
                .resident_per_fork
                .map_or("-".to_string(), |b| format!("{b:.0}"));
            let _ = write!(out, "  {cell:>8}");
        }
        let _ = writeln!(out);
    }
    out.push('\n');
    out
}

/// Section 6, with the `parallel` feature: one thread's time over all threads'.
fn speedup(r: &BenchReport, w: usize) -> String {
    if r.rows.iter().all(|row| row.speedup.is_empty()) {
        return String::new();
    }
    let mut out = format!(
        "6. Speedup on {} threads (feature `parallel`): one thread's time over all threads', \
         median of per-round ratios\n",
        r.machine.threads
    );
    for row in &r.rows {
        let _ = write!(out, "{:<w$}", row.name);
        for (n, s) in &row.speedup {
            let _ = write!(out, "  N = {n}: {:>5}", or_dash(*s, |s| ratio(s.median)));
        }
        let _ = writeln!(out);
    }
    out.push('\n');
    out
}

/// The report as plain text tables.
pub fn render(r: &BenchReport) -> String {
    let u = Units::of(r.system);
    let w = name_width(r);
    let mut out = preamble(r, &u);
    out.push_str(&single(r, w, &u));
    out.push_str(&per_fork_cost(r, w, &u));
    out.push_str(&ratios_to_bare(r, w, &u));
    out.push('\n');
    out.push_str(&flatness(r, w));
    out.push_str(&resident(r, w, u.units));
    out.push_str(&speedup(r, w));
    out.push_str(&notes(r));
    out
}

/// The width of the name column: the longest row or pair name, at least 8.
fn name_width(r: &BenchReport) -> usize {
    let rows = r.rows.iter().map(|row| row.name.len());
    let pairs = r
        .geometric_vs_motor
        .iter()
        .map(|p| 3 + p.numerator.len() + p.denominator.len());
    rows.chain(pairs).max().unwrap_or(0).max(8)
}

/// What was measured, on what, and how.
fn preamble(r: &BenchReport, u: &Units) -> String {
    let c = &r.config;
    let (unit, units) = (u.unit, u.units);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "nhfork bench: cost per step of the rapier methods and of a bare rapier step"
    );
    let _ = writeln!(
        out,
        "machine:  {} ({} threads available; {})",
        r.machine.cpu,
        r.machine.threads,
        super::threading()
    );
    let _ = writeln!(out, "scenario: {}, dt = {}", r.scenario, r.dt);
    let _ = writeln!(
        out,
        "one {unit}: {} rounds of {} timed steps after {} untimed",
        c.rounds,
        c.steps_for(1),
        c.warmup_for(1).min(r.world_life / 2)
    );
    let _ = writeln!(
        out,
        "N {units}: {} rounds of max({}, {} / N) timed steps after max(2, {} / N) untimed",
        c.scale_rounds, c.min_steps, c.steps, c.warmup
    );
    out.push_str(&method_notes(r.world_life));
    out
}

/// How every measurement is made, and what the floors are.
fn method_notes(world_life: usize) -> String {
    format!(
        "Each measurement builds its world afresh (not timed); a world that reaches the \
         scenario's duration ({world_life} steps) is rebuilt and warmed up again, off the clock.\n\
         Each round measures every row once, in an order rotating from round to round; a ratio \
         is the median over rounds of that round's ratio.\n\
         floor-*: the bare world with each body's velocity written back unchanged through \
         RigidBodySet::get_mut before every step: what rapier charges any plugin that sets \
         velocities (it handles each such body as a user change).\n\
         motor-floor-*: the motor world with its frames never re-aligned, so rapier never \
         rebuilds its joints: what rapier's own solve of the motors costs (not a valid scheme: \
         the knife edges keep their first directions).\n\n"
    )
}

/// Section 1: one fork per world, each row's cost and ratio; then the pairs' ratios.
fn single(r: &BenchReport, w: usize, u: &Units) -> String {
    let mut out = format!(
        "1. One {} ({}) per world: ns per step over {} rounds\n",
        u.unit, u.bodies, r.config.rounds
    );
    let _ = writeln!(
        out,
        "{:<w$}  {:>9}  {:>9}  {:>19}  {:>9}  {:>13}",
        "method", "median", "min", "q1-q3 (IQR/median)", "x bare", "q1-q3"
    );
    for row in &r.rows {
        let spread = or_dash(row.single, |s| {
            let percent = 100.0 * s.relative_iqr();
            format!("{}-{} ({percent:.0}%)", ns(s.q1), ns(s.q3))
        });
        let (x, xq) = match (row.scheme.is_some() || row.floor, row.ratio) {
            (false, _) => ("1".to_string(), String::new()),
            (true, s) => (or_dash(s, |s| ratio(s.median)), or_dash(s, quartiles)),
        };
        let median = or_dash(row.single, |s| ns(s.median));
        let min = or_dash(row.single, |s| ns(s.min));
        let _ = writeln!(
            out,
            "{:<w$}  {median:>9}  {min:>9}  {spread:>19}  {x:>9}  {xq:>13}",
            row.name
        );
    }
    out.push('\n');
    for p in &r.geometric_vs_motor {
        let median = or_dash(p.single, |s| ratio(s.median));
        let spread = or_dash(p.single, quartiles);
        let _ = writeln!(
            out,
            "{} / {} = {median} per step (q1-q3 {spread})",
            p.numerator, p.denominator
        );
    }
    if !r.geometric_vs_motor.is_empty() {
        out.push('\n');
    }
    out
}

/// A ratio's quartiles, `q1-q3`.
fn quartiles(s: &Stats) -> String {
    format!("{}-{}", ratio(s.q1), ratio(s.q3))
}

/// A scaling section's title, then its lines of world sizes and steps per batch.
fn scaling_header(title: &str, c: &BenchConfig, w: usize, units: &str) -> String {
    let mut out = format!("{title}\n");
    let _ = write!(out, "{:<w$}", format!("N {units}"));
    for s in &c.counts {
        let _ = write!(out, "  {s:>8}");
    }
    let _ = write!(out, "\n{:<w$}", "steps/batch");
    for &n in &c.counts {
        let _ = write!(out, "  {:>8}", c.steps_for(n));
    }
    out.push('\n');
    out
}

/// One line of a scaling section: the name, then a cell per world size.
fn scaling_line(name: &str, w: usize, cells: impl Iterator<Item = String>) -> String {
    let mut line = format!("{name:<w$}");
    for cell in cells {
        let _ = write!(line, "  {cell:>8}");
    }
    line.push('\n');
    line
}

/// Section 2: ns per fork-step at each world size.
fn per_fork_cost(r: &BenchReport, w: usize, u: &Units) -> String {
    let (unit, units) = (u.unit, u.units);
    let title = format!(
        "2. N {units} per world: ns per {unit}-step (batch time / (steps * N)), median over rounds"
    );
    let mut out = scaling_header(&title, &r.config, w, units);
    for row in &r.rows {
        let cells = row
            .scaling
            .iter()
            .map(|s| or_dash(s.ns_per_fork_step, |s| ns(s.median)));
        out.push_str(&scaling_line(&row.name, w, cells));
    }
    out.push('\n');
    out
}

/// Section 3: each scheme's and floor's ratio to bare at each world size, then the pairs'.
fn ratios_to_bare(r: &BenchReport, w: usize, u: &Units) -> String {
    let title = format!(
        "3. N {} per world: ratio to the bare world of the same precision, median over rounds",
        u.units
    );
    let mut out = scaling_header(&title, &r.config, w, u.units);
    let median = |s: &Option<Stats>| or_dash(*s, |s| ratio(s.median));
    for row in r
        .rows
        .iter()
        .filter(|row| row.scheme.is_some() || row.floor)
    {
        let cells = row.scaling.iter().map(|s| median(&s.ratio));
        out.push_str(&scaling_line(&row.name, w, cells));
    }
    for p in &r.geometric_vs_motor {
        let name = format!("{} / {}", p.numerator, p.denominator);
        let cells = p.scaling.iter().map(|(_, s)| median(s));
        out.push_str(&scaling_line(&name, w, cells));
    }
    out
}

/// The rebuilt worlds and failed rows, then the wall time.
fn notes(r: &BenchReport) -> String {
    let notes: Vec<String> = r
        .rows
        .iter()
        .flat_map(|row| {
            let rebuilt = (row.rebuilds > 0).then(|| {
                format!(
                    "{}: world rebuilt {} time(s) after a failed step (not timed); first: {}",
                    row.name,
                    row.rebuilds,
                    row.first_error.as_deref().unwrap_or("?")
                )
            });
            let failed = row
                .failure
                .as_ref()
                .map(|f| format!("{}: not measured from then on: {f}", row.name));
            rebuilt.into_iter().chain(failed)
        })
        .collect();
    let mut out = String::from("\n");
    if notes.is_empty() {
        out.push_str("No step failed; no world was rebuilt.\n");
    }
    for n in notes {
        let _ = writeln!(out, "note: {n}");
    }
    let _ = writeln!(
        out,
        "Wall time: {:.2} s (construction and warm-up included).",
        r.wall.as_secs_f64()
    );
    out
}
