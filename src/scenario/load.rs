//! From text to a validated [`Scenario`]: parse with spans, then check every value.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use nalgebra::Vector2;

use super::schema::{At, RawScenario};
use super::{RapierSettings, Scenario, ScenarioError, Tolerances};
use crate::fork::{Forces, Masses, PaperCoords, Spring};
use crate::method::{MethodInfo, MethodName};

/// Reads and validates a scenario file.
pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::file(&origin, format!("cannot read the file: {e}")))?;
    parse(&text, &origin)
}

/// Validates scenario text.
pub fn parse(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario = toml::from_str(text).map_err(|e| {
        let span = e.span();
        let field = span.clone().and_then(|s| field_at(text, s.start));
        ScenarioError::at(origin, text, span, field, e.message().trim().to_string())
    })?;
    Checker { text, origin }.scenario(raw)
}

/// The dotted key written on the line of `offset` (with its `[table]` prefix), if the line is a
/// `key = value` line: toml names an unknown or missing key itself, but not the key whose value
/// has the wrong type.
fn field_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line = text[line_start..line_end].trim();
    let (key, _) = line.split_once('=')?;
    let key = key.trim().trim_matches('"');
    if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
        return None;
    }
    let table = text[..line_start].lines().rev().find_map(|l| {
        let l = l.trim();
        (l.starts_with('[') && !l.starts_with("[["))
            .then(|| l.trim_matches(['[', ']']).trim().to_string())
    });
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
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
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(v.span(), field, format!("must be a finite number, got {x}")))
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

    fn method(&self, name: &At<String>, field: &str) -> Result<&'static MethodInfo, ScenarioError> {
        MethodName::lookup(name.get_ref()).map_err(|e| self.error(name.span(), field, e))
    }

    fn scenario(&self, raw: RawScenario) -> Result<Scenario, ScenarioError> {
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

        let mut masses = Masses::default();
        if let Some(b) = &raw.bodies {
            if let Some(m) = &b.m1 {
                masses.m1 = self.positive(m, "bodies.m1")?;
            }
            if let Some(m) = &b.m2 {
                masses.m2 = self.positive(m, "bodies.m2")?;
            }
        }

        let i = &raw.initial;
        let xi = self.positive(&i.xi, "initial.xi")?;
        let phi_dot = self.finite(&i.phi_dot, "initial.phi_dot")?;
        let initial = PaperCoords {
            x1: self.finite(&i.x1, "initial.x1")?,
            y1: self.finite(&i.y1, "initial.y1")?,
            xi,
            phi: self.finite(&i.phi, "initial.phi")?,
            xi_dot: self.finite(&i.xi_dot, "initial.xi_dot")?,
            u: xi * phi_dot,
        };

        let mut forces = Forces::default();
        if let Some(f) = &raw.forces {
            if let Some(g) = &f.gravity {
                let [gx, gy] = *g.get_ref();
                if !(gx.is_finite() && gy.is_finite()) {
                    return Err(self.error(
                        g.span(),
                        "forces.gravity",
                        "must hold two finite numbers",
                    ));
                }
                forces.gravity = Vector2::new(gx, gy);
            }
            if let Some(s) = &f.spring {
                forces.spring = Some(Spring {
                    stiffness: self.non_negative(&s.stiffness, "forces.spring.stiffness")?,
                    rest_length: self.non_negative(&s.rest_length, "forces.spring.rest_length")?,
                });
            }
        }

        let methods = match &raw.methods {
            Some(list) => {
                if list.get_ref().is_empty() {
                    return Err(self.error(
                        list.span(),
                        "methods",
                        "must name at least one method",
                    ));
                }
                let mut methods: Vec<&'static MethodInfo> = Vec::new();
                for name in list.get_ref() {
                    let m = self.method(name, "methods")?;
                    if methods.iter().any(|k| k.name == m.name) {
                        return Err(self.error(
                            name.span(),
                            "methods",
                            format!("`{}` is listed twice", m.name),
                        ));
                    }
                    if m.inertial_only && !forces.is_inertial() {
                        return Err(self.inertial_only_error(name, "methods"));
                    }
                    methods.push(m);
                }
                methods
            }
            None => crate::method::all_methods()
                .iter()
                .filter(|m| !m.inertial_only || forces.is_inertial())
                .collect(),
        };

        let reference = match &raw.reference {
            Some(name) => {
                let m = self.method(name, "reference")?;
                if m.inertial_only && !forces.is_inertial() {
                    return Err(self.inertial_only_error(name, "reference"));
                }
                m
            }
            None => MethodName::find(if forces.is_inertial() {
                "closed-form"
            } else {
                "chaplygin"
            })
            .expect("the reference methods are registered"),
        };

        let mut tolerances = BTreeMap::new();
        for (name, t) in raw.tolerances.iter().flatten() {
            let field = format!("tolerances.{}", name.get_ref());
            let m = self.method(name, &field)?;
            if !methods.iter().any(|k| k.name == m.name) && reference.name != m.name {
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
                    max_constraint_violation: check(
                        &t.max_constraint_violation,
                        "max_constraint_violation",
                    )?,
                    max_energy_drift: check(&t.max_energy_drift, "max_energy_drift")?,
                },
            );
        }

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
            masses,
            initial,
            forces,
            tolerances,
            rapier,
        })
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

    fn inertial_only_error(&self, name: &At<String>, field: &str) -> ScenarioError {
        self.error(
            name.span(),
            field,
            format!(
                "`{}` is the inertial closed form and cannot run a scene with forces; use `chaplygin`",
                name.get_ref()
            ),
        )
    }
}
