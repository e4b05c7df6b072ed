//! From text to a validated [`Scenario`]: parse with spans, then check every value.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

mod bodies;
mod fork;
mod schedules;
mod sleigh;
mod walls;

use serde::de::DeserializeOwned;

use super::schema::{
    At, BODIES_KEYS, FORK_KEYS, RawBodiesInitial, RawForces, RawInitial, RawScenario,
    RawSleighForces, RawSleighInitial, RawSystem, RawTolerances, SLEIGH_KEYS,
};
use super::{
    KNOWN_METHODS, KnownMethod, RapierSettings, Scenario, ScenarioError, SystemKind, SystemScene,
    Tolerances,
};

/// Reads and validates a scenario file.
pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| ScenarioError::file(&origin, format!("cannot read the file: {e}")))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| not_utf8(&origin, &bytes, &e))?;
    parse(text, &origin)
}

/// The refusal of a file that is not UTF-8, at its first byte that is not.
fn not_utf8(origin: &str, bytes: &[u8], e: &std::str::Utf8Error) -> ScenarioError {
    let good = e.valid_up_to();
    let valid = std::str::from_utf8(&bytes[..good]).unwrap_or_default();
    let byte = bytes.get(good).copied().unwrap_or_default();
    ScenarioError::at(
        origin,
        valid,
        Some(good..good),
        None,
        format!("the file is not UTF-8 text: byte 0x{byte:02x} here begins no character"),
    )
}

/// Validates scenario text: the `system` key first, then the whole file as that system's.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    let checker = Checker { text, origin };
    let head: RawSystem = checker.toml(None)?;
    let kind = checker.system(head.system.as_ref())?;
    match kind {
        SystemKind::Fork => {
            let raw: RawScenario<RawInitial, RawForces> = checker.toml(Some(kind))?;
            checker.scenario(raw, |c, raw| Ok(SystemScene::Fork(c.fork_scene(raw)?)))
        }
        SystemKind::Sleigh => {
            let raw: RawScenario<RawSleighInitial, RawSleighForces> = checker.toml(Some(kind))?;
            checker.scenario(raw, |c, raw| Ok(SystemScene::Sleigh(c.sleigh_scene(raw)?)))
        }
        SystemKind::Bodies => {
            let raw: RawScenario<RawBodiesInitial, RawSleighForces> = checker.toml(Some(kind))?;
            checker.scenario(raw, |c, raw| Ok(SystemScene::Bodies(c.bodies_scene(raw)?)))
        }
    }
}

/// The dotted key written on the line of `offset` (with its `[table]` prefix), if the line is a
/// `key = value` line: toml names an unknown or missing key itself, but not the key whose value
/// has the wrong type.
fn field_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    if header(&text[line_start..line_end]).is_some() {
        return header_key(&text[line_start..line_end], offset - line_start);
    }
    let line = text[line_start..line_end].trim();
    let (key, _) = line.split_once('=')?;
    let key = key.trim().trim_matches('"');
    if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
        return None;
    }
    // A dotted key may space its dots: `a . b` is `a.b`.
    let key: Vec<&str> = key.split('.').map(|k| k.trim().trim_matches('"')).collect();
    let key = key.join(".");
    let before = &text[..line_start];
    let table = before
        .lines()
        .rev()
        .find_map(|l| header(l).map(|h| table_path(h, before)));
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}

/// The dotted key of a `[table]` header up to the key at byte `offset` of the line: `bodies.x`
/// for the `x` of `[bodies.x]`, which toml places an unknown key of a header at.
fn header_key(line: &str, offset: usize) -> Option<String> {
    let end = line[offset..]
        .find(['.', ']'])
        .map_or(line.len(), |i| offset + i);
    let path: Vec<&str> = line[..end]
        .trim_start()
        .trim_start_matches('[')
        .split('.')
        .map(|k| k.trim().trim_matches(['"', '\'']))
        .collect();
    (!path.iter().any(|k| k.is_empty())).then(|| path.join("."))
}

/// The key toml's "missing field `key`" names.
fn missing_key(message: &str) -> Option<&str> {
    message
        .strip_prefix("missing field `")?
        .split_once('`')
        .map(|(key, _)| key)
}

/// The dotted path of the key `key` missing from the table toml places at `span`: a
/// `[table]` header, an inline table on a `key = value` line, or (an empty span) the top level.
fn missing_field(text: &str, span: Range<usize>, key: &str) -> String {
    if span.is_empty() {
        return key.to_string();
    }
    let offset = span.start.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let table = match header(&text[line_start..line_end]) {
        Some(h) => Some(table_path(h, &text[..line_end])),
        None => field_at(text, offset),
    };
    match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    }
}

/// The header of a `[table]` or `[[array]]` line, without its comment.
fn header(line: &str) -> Option<&str> {
    let l = line.split('#').next().unwrap_or_default().trim();
    (l.starts_with('[') && l.ends_with(']')).then_some(l)
}

/// The name of the array a `[[name]]` header adds an entry to.
fn array_name(header_line: &str) -> Option<&str> {
    header_line
        .strip_prefix("[[")
        .and_then(|h| h.strip_suffix("]]"))
        .map(str::trim)
}

/// The dotted path of the table a header opens: `bodies` for `[bodies]`, and `walls[k]` for the
/// `k`-th (from 0) `[[walls]]` in `before`, the text up to the key's line.
fn table_path(header_line: &str, before: &str) -> String {
    match array_name(header_line) {
        Some(name) => {
            let entries = before
                .lines()
                .filter(|l| header(l).and_then(array_name) == Some(name))
                .count();
            format!("{name}[{}]", entries.saturating_sub(1))
        }
        None => header_line.trim_matches(['[', ']']).trim().to_string(),
    }
}

/// The largest magnitude of a number of a scenario. An energy is a sum over the bodies of
/// products of three inputs (m v², k d², m g y), so 1e50 keeps it finite with a margin of 1e150
/// (f64 overflows at 1.8e308); beyond, a file loaded and ran with an infinite energy.
pub(super) const MAX_MAGNITUDE: f64 = 1e50;

/// The refusal of a finite number beyond [`MAX_MAGNITUDE`].
pub(super) const TOO_LARGE: &str = "must be at most 1e50 in magnitude (so that the energies stay \
                                    finite)";

/// Finite and at most [`MAX_MAGNITUDE`] in magnitude.
pub(super) fn in_range(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_MAGNITUDE
}

/// `whole / part` as an integer, if it is one to within rounding of the decimal inputs.
pub(super) fn whole_multiple(whole: f64, part: f64) -> Option<usize> {
    let ratio = whole / part;
    let n = ratio.round();
    (n >= 1.0 && (ratio - n).abs() <= 1e-9 * n.max(1.0)).then_some(n as usize)
}

struct Checker<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Checker<'_> {
    fn error(&self, span: Range<usize>, field: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::at(
            self.origin,
            self.text,
            Some(span),
            Some(field.to_string()),
            message,
        )
    }

    fn finite(&self, v: &At<f64>, field: &str) -> Result<f64, ScenarioError> {
        let x = *v.get_ref();
        if !x.is_finite() {
            Err(self.error(v.span(), field, format!("must be a finite number, got {x}")))
        } else if !in_range(x) {
            Err(self.error(v.span(), field, format!("{TOO_LARGE}, got {x}")))
        } else {
            Ok(x)
        }
    }

    fn positive(&self, v: &At<f64>, field: &str) -> Result<f64, ScenarioError> {
        let x = self.finite(v, field)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.error(v.span(), field, format!("must be positive, got {x}")))
        }
    }

    fn non_negative(&self, v: &At<f64>, field: &str) -> Result<f64, ScenarioError> {
        let x = self.finite(v, field)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.error(v.span(), field, format!("must not be negative, got {x}")))
        }
    }

    fn method(
        &self,
        name: &At<String>,
        field: &str,
    ) -> Result<&'static KnownMethod, ScenarioError> {
        KnownMethod::lookup(name.get_ref()).map_err(|e| self.error(name.span(), field, e))
    }

    /// `text` as `T`, with toml's errors placed and named; `kind` adds, to an unknown key that
    /// belongs to the other system, which system it belongs to.
    fn toml<T: DeserializeOwned>(&self, kind: Option<SystemKind>) -> Result<T, ScenarioError> {
        toml::from_str(self.text).map_err(|e| {
            let span = e.span();
            let mut message = e.message().trim().to_string();
            let field = span.clone().and_then(|s| match missing_key(&message) {
                Some(key) => Some(missing_field(self.text, s, key)),
                None => field_at(self.text, s.start),
            });
            if let (Some(kind), Some(field)) = (kind, &field)
                && message.starts_with("unknown field")
                && let Some(owner) = other_system_of(kind, field)
            {
                message = format!(
                    "{message}; `{field}` is a key of the {owner}, and this is a {kind} scenario \
                     (system = \"{kind}\")"
                );
            }
            ScenarioError::at(self.origin, self.text, span, field, message)
        })
    }

    /// The `system` key: `fork` when absent.
    fn system(&self, system: Option<&At<String>>) -> Result<SystemKind, ScenarioError> {
        let Some(name) = system else {
            return Ok(SystemKind::Fork);
        };
        SystemKind::from_name(name.get_ref().trim()).ok_or_else(|| {
            let known: Vec<&str> = SystemKind::ALL.iter().map(|k| k.name()).collect();
            self.error(
                name.span(),
                "system",
                format!(
                    "unknown system `{}`; known systems: {}",
                    name.get_ref(),
                    known.join(", ")
                ),
            )
        })
    }

    /// A table of the other system (`[bodies]` in a sleigh file, `[sleigh]` in a fork file),
    /// refused at its header.
    fn foreign_table<T>(
        &self,
        table: &Option<At<T>>,
        field: &str,
        message: &str,
    ) -> Result<(), ScenarioError> {
        match table {
            Some(t) => Err(self.error(t.span(), field, message)),
            None => Ok(()),
        }
    }

    /// The bodies' `[[body]]`, `[[knife_edge]]`, `[[revolute]]` and `[[spring]]` in a fork or
    /// sleigh file, refused at the first entry.
    pub(super) fn no_bodies_tables<I, F>(
        &self,
        raw: &RawScenario<I, F>,
        kind: SystemKind,
    ) -> Result<(), ScenarioError> {
        fn first<T>(list: &Option<At<Vec<At<T>>>>) -> Option<Range<usize>> {
            list.as_ref()?.get_ref().first().map(At::span)
        }
        let found = [
            ("body", first(&raw.body)),
            ("knife_edge", first(&raw.knife_edge)),
            ("revolute", first(&raw.revolute)),
            ("spring", first(&raw.spring)),
        ];
        match found
            .into_iter()
            .find_map(|(name, span)| Some((name, span?)))
        {
            Some((name, span)) => Err(self.error(
                span,
                name,
                format!("[[{name}]] in a {kind} scenario: it is a table of system = \"bodies\""),
            )),
            None => Ok(()),
        }
    }

    /// Two finite numbers.
    fn pair(&self, v: &At<[f64; 2]>, field: &str) -> Result<nalgebra::Vector2<f64>, ScenarioError> {
        let [x, y] = *v.get_ref();
        if !(x.is_finite() && y.is_finite()) {
            Err(self.error(v.span(), field, "must hold two finite numbers"))
        } else if !(in_range(x) && in_range(y)) {
            Err(self.error(v.span(), field, format!("{TOO_LARGE}, got [{x}, {y}]")))
        } else {
            Ok(nalgebra::Vector2::new(x, y))
        }
    }

    /// The whole scenario: the timing, then the system's own tables (`scene`), then what runs
    /// on them.
    fn scenario<I, F>(
        &self,
        raw: RawScenario<I, F>,
        scene: impl FnOnce(&Self, &RawScenario<I, F>) -> Result<SystemScene, ScenarioError>,
    ) -> Result<Scenario, ScenarioError> {
        let (duration, dt, sample_every) = self.timing(&raw)?;
        let system = scene(self, &raw)?;
        let methods = self.methods(raw.methods.as_ref(), &system)?;
        let reference = match &raw.reference {
            Some(name) => self.applicable(name, "reference", &system)?.name,
            None if system.friction() > 0.0 || system.has_boxes() => {
                return Err(self.no_frictional_reference(&raw));
            }
            None => default_reference(&system),
        };
        let tolerances = self.tolerances(&raw, &methods, reference, duration)?;
        let rapier = self.rapier(raw.rapier.as_ref())?;
        let stem = Path::new(self.origin.trim_matches(['<', '>']))
            .file_stem()
            .map(|s| s.to_string_lossy().replace("embedded ", ""))
            .unwrap_or_else(|| "scenario".to_string());
        Ok(Scenario {
            name: raw.name.map(|n| n.into_inner()).unwrap_or(stem),
            description: raw.description.map(|d| d.into_inner()).unwrap_or_default(),
            origin: self.origin.to_string(),
            duration,
            dt,
            sample_every,
            methods,
            reference,
            system,
            tolerances,
            rapier,
        })
    }

    /// The refusal of a scene with friction that names no reference: the default ones are
    /// frictionless. At the friction's value.
    fn no_frictional_reference<I, F>(&self, raw: &RawScenario<I, F>) -> ScenarioError {
        let friction = raw
            .contacts
            .as_ref()
            .and_then(|c| c.get_ref().friction.as_ref());
        let span = friction.map(At::span).unwrap_or(0..0);
        self.error(
            span,
            "contacts.friction",
            "the reference solvers are frictionless and model disks alone: a scene with \
             friction or a box needs `reference` to name one of its rapier methods",
        )
    }

    /// `duration`, `dt` and `sample_every`, each a whole multiple of the next.
    fn timing<I, F>(&self, raw: &RawScenario<I, F>) -> Result<(f64, f64, f64), ScenarioError> {
        let duration = self.positive(&raw.duration, "duration")?;
        let dt = self.positive(&raw.dt, "dt")?;
        let sample_every = self.positive(&raw.sample_every, "sample_every")?;
        if whole_multiple(sample_every, dt).is_none() {
            return Err(self.error(
                raw.sample_every.span(),
                "sample_every",
                format!("must be a whole multiple of dt = {dt}, got {sample_every}"),
            ));
        }
        if whole_multiple(duration, sample_every).is_none() {
            return Err(self.error(
                raw.duration.span(),
                "duration",
                format!(
                    "must be a whole multiple of sample_every = {sample_every}, got {duration}"
                ),
            ));
        }
        let steps = duration / dt;
        if steps > 1e9 {
            return Err(self.error(
                raw.dt.span(),
                "dt",
                format!("gives {steps:.3e} steps over the duration; at most 1e9 are allowed"),
            ));
        }
        Ok((duration, dt, sample_every))
    }

    /// A method named at `field` that runs on the scenario's system (and its forces).
    fn applicable(
        &self,
        name: &At<String>,
        field: &str,
        system: &SystemScene,
    ) -> Result<&'static KnownMethod, ScenarioError> {
        let m = self.method(name, field)?;
        m.check(system)
            .map_err(|e| self.error(name.span(), field, e))?;
        Ok(m)
    }

    /// `methods`, or every method that applies to the system and its forces.
    fn methods(
        &self,
        list: Option<&At<Vec<At<String>>>>,
        system: &SystemScene,
    ) -> Result<Vec<&'static str>, ScenarioError> {
        let Some(list) = list else {
            return Ok(KNOWN_METHODS
                .iter()
                .filter(|m| m.check(system).is_ok())
                .map(|m| m.name)
                .collect());
        };
        if list.get_ref().is_empty() {
            return Err(self.error(list.span(), "methods", "must name at least one method"));
        }
        let mut methods: Vec<&'static str> = Vec::new();
        for name in list.get_ref() {
            let m = self.applicable(name, "methods", system)?;
            if methods.contains(&m.name) {
                return Err(self.error(
                    name.span(),
                    "methods",
                    format!("`{}` is listed twice", m.name),
                ));
            }
            methods.push(m.name);
        }
        Ok(methods)
    }

    /// `[tolerances.<method>]`, each for a method of the scenario or its reference.
    fn tolerances<I, F>(
        &self,
        raw: &RawScenario<I, F>,
        methods: &[&'static str],
        reference: &'static str,
        duration: f64,
    ) -> Result<BTreeMap<String, Tolerances>, ScenarioError> {
        let mut tolerances = BTreeMap::new();
        for (name, t) in raw.tolerances.iter().flatten() {
            let field = format!("tolerances.{}", name.get_ref());
            let m = self.method(name, &field)?;
            if !methods.contains(&m.name) && reference != m.name {
                return Err(self.error(
                    name.span(),
                    &field,
                    format!("`{}` is not among this scenario's methods", m.name),
                ));
            }
            let check = |v: &Option<At<f64>>, key: &str| -> Result<Option<f64>, ScenarioError> {
                v.as_ref()
                    .map(|v| self.non_negative(v, &format!("{field}.{key}")))
                    .transpose()
            };
            tolerances.insert(
                m.name.to_string(),
                Tolerances {
                    max_position_error: check(&t.max_position_error, "max_position_error")?,
                    position_error_until: self.horizon(t, &field, duration)?,
                    max_constraint_violation: check(
                        &t.max_constraint_violation,
                        "max_constraint_violation",
                    )?,
                    max_energy_drift: check(&t.max_energy_drift, "max_energy_drift")?,
                },
            );
        }
        Ok(tolerances)
    }

    /// `position_error_until` of `[tolerances.<method>]` (at `field`): a time in (0, duration],
    /// and only beside the `max_position_error` it bounds.
    fn horizon(
        &self,
        t: &RawTolerances,
        field: &str,
        duration: f64,
    ) -> Result<Option<f64>, ScenarioError> {
        let Some(v) = &t.position_error_until else {
            return Ok(None);
        };
        let field = format!("{field}.position_error_until");
        let until = self.positive(v, &field)?;
        if t.max_position_error.is_none() {
            return Err(self.error(
                v.span(),
                &field,
                "is the horizon of max_position_error, which this table does not give",
            ));
        }
        if until > duration {
            return Err(self.error(
                v.span(),
                &field,
                format!("must not exceed the duration {duration} s, got {until}"),
            ));
        }
        Ok(Some(until))
    }

    fn count(&self, v: &At<i64>, field: &str) -> Result<usize, ScenarioError> {
        let n = *v.get_ref();
        if (1..=1000).contains(&n) {
            Ok(n as usize)
        } else {
            Err(self.error(
                v.span(),
                field,
                format!("must be a whole number from 1 to 1000, got {n}"),
            ))
        }
    }

    fn rapier(
        &self,
        raw: Option<&super::schema::RawRapier>,
    ) -> Result<RapierSettings, ScenarioError> {
        let mut r = RapierSettings::default();
        let Some(raw) = raw else { return Ok(r) };
        if let Some(v) = &raw.substeps {
            r.substeps = self.count(v, "rapier.substeps")?;
        }
        if let Some(v) = &raw.pgs_iterations {
            r.pgs_iterations = self.count(v, "rapier.pgs_iterations")?;
        }
        if let Some(v) = &raw.warmstart {
            let w = self.non_negative(v, "rapier.warmstart")?;
            if w > 1.0 {
                return Err(self.error(
                    v.span(),
                    "rapier.warmstart",
                    format!("must lie in [0, 1], got {w}"),
                ));
            }
            r.warmstart = w;
        }
        if let Some(v) = &raw.max_linear_velocity {
            r.max_linear_velocity = Some(self.positive(v, "rapier.max_linear_velocity")?);
        }
        if let Some(v) = &raw.length_unit {
            r.length_unit = self.positive(v, "rapier.length_unit")?;
        }
        Ok(r)
    }
}

/// The reference when the file names none: the closed form where it applies (no forces, no
/// walls), else `chaplygin`.
fn default_reference(system: &SystemScene) -> &'static str {
    ["closed-form", "chaplygin"]
        .into_iter()
        .filter_map(KnownMethod::find)
        .find(|m| m.check(system).is_ok())
        .expect("chaplygin runs every scene")
        .name
}

/// The system other than `kind` that has the key `field` (a dotted path such as `initial.xi`),
/// where `kind` has no such key.
fn other_system_of(kind: SystemKind, field: &str) -> Option<SystemKind> {
    let keys = |k: SystemKind| match k {
        SystemKind::Fork => FORK_KEYS,
        SystemKind::Sleigh => SLEIGH_KEYS,
        SystemKind::Bodies => BODIES_KEYS,
    };
    if keys(kind).contains(&field) {
        return None;
    }
    SystemKind::ALL
        .into_iter()
        .find(|&other| other != kind && keys(other).contains(&field))
}
