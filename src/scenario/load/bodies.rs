//! The bodies' tables: `[[body]]`, `[[knife_edge]]`, `[[revolute]]`, `[[spring]]`, their
//! `[forces]`, `[[walls]]` and `[contacts]`; the fork's and the sleigh's tables are refused.

use std::ops::Range;

use nalgebra::Vector2;

use super::Checker;
use crate::bodies::{
    BodiesError, BodiesScene, BodiesSpec, Body, ConstraintRow, KnifeEdge, Revolute, Spring, Table,
    Wall, project_velocities, rotate,
};
use crate::scenario::schema::{
    At, RawBodiesInitial, RawBody, RawBodySpring, RawKnifeEdge, RawRevolute, RawScenario,
    RawSleighForces,
};
use crate::scenario::{PlanarScene, ScenarioError};

type Raw = RawScenario<RawBodiesInitial, RawSleighForces>;

/// Where each entry of each table is, for the refusals the scene itself finds.
struct Places {
    body: Vec<Range<usize>>,
    knife_edge: Vec<Range<usize>>,
    revolute: Vec<Range<usize>>,
    spring: Vec<Range<usize>>,
    walls: Vec<Range<usize>>,
    drive: Vec<Range<usize>>,
}

fn entries<T>(list: &Option<At<Vec<At<T>>>>) -> &[At<T>] {
    list.as_ref().map_or(&[], |l| l.get_ref().as_slice())
}

impl Checker<'_> {
    /// The bodies of a bodies file, their velocities projected onto the constraints.
    pub(super) fn bodies_scene(&self, raw: &Raw) -> Result<PlanarScene, ScenarioError> {
        self.no_fork_or_sleigh_tables(raw)?;
        let bodies = entries(&raw.body);
        if bodies.is_empty() {
            let span = raw.system.as_ref().map(|s| s.span()).unwrap_or(0..0);
            return Err(self.error(
                span,
                "body",
                "a bodies scenario needs at least one [[body]]",
            ));
        }
        let bodies = (bodies.iter().enumerate())
            .map(|(k, b)| self.body(b.get_ref(), k))
            .collect::<Result<Vec<_>, _>>()?;
        self.unique_names(entries(&raw.body))?;
        let spec = BodiesSpec {
            knife_edges: self.knife_edges(raw, &bodies)?,
            revolutes: self.revolutes(raw, &bodies)?,
            springs: self.springs(raw, &bodies)?,
            gravity: match raw.forces.as_ref().and_then(|f| f.gravity.as_ref()) {
                Some(g) => self.pair(g, "forces.gravity")?,
                None => Vector2::zeros(),
            },
            walls: self.body_walls(raw)?,
            restitution: self.restitution(raw.contacts.as_ref())?,
            friction: self.friction(raw.contacts.as_ref())?,
            drives: (entries(&raw.drive).iter().enumerate())
                .map(|(k, d)| self.drive(d.get_ref(), k, &bodies))
                .collect::<Result<_, _>>()?,
            steerings: (entries(&raw.revolute).iter().enumerate())
                .filter_map(|(k, r)| self.steering(r.get_ref(), k).transpose())
                .collect::<Result<_, _>>()?,
            bodies,
        };
        let places = Places {
            body: entries(&raw.body).iter().map(At::span).collect(),
            knife_edge: entries(&raw.knife_edge).iter().map(At::span).collect(),
            revolute: entries(&raw.revolute).iter().map(At::span).collect(),
            spring: entries(&raw.spring).iter().map(At::span).collect(),
            walls: entries(&raw.walls).iter().map(At::span).collect(),
            drive: entries(&raw.drive).iter().map(At::span).collect(),
        };
        let scene = BodiesScene::new(spec).map_err(|e| self.scene_error(&e, raw, &places))?;
        let projection = project_velocities(&scene, &scene.initial_state())
            .map_err(|loss| self.scene_error(&BodiesError::DependentRows(loss), raw, &places))?;
        Ok(PlanarScene {
            scene,
            start: projection.state,
            moved: projection.moved,
        })
    }

    /// The fork's `[bodies]` and `[initial]` and the sleigh's `[sleigh]`, refused at their
    /// headers.
    fn no_fork_or_sleigh_tables(&self, raw: &Raw) -> Result<(), ScenarioError> {
        self.foreign_table(
            &raw.bodies,
            "bodies",
            "the fork's [bodies] in a bodies scenario: each body is a [[body]] table",
        )?;
        self.foreign_table(
            &raw.sleigh,
            "sleigh",
            "a [sleigh] table in a bodies scenario: a sleigh is a [[body]] with a [[knife_edge]]",
        )?;
        self.foreign_table(
            &raw.initial,
            "initial",
            "[initial] in a bodies scenario: each [[body]] gives its own position, angle, \
             velocity and omega",
        )
    }

    /// The `k`-th `[[body]]` (from 0).
    fn body(&self, b: &RawBody, k: usize) -> Result<Body, ScenarioError> {
        let field = |key: &str| format!("body[{k}].{key}");
        let fixed = b.fixed.as_ref().is_some_and(|f| *f.get_ref());
        Ok(Body {
            name: b.name.get_ref().clone(),
            mass: self.positive(&b.mass, &field("mass"))?,
            inertia: self.positive(&b.inertia, &field("inertia"))?,
            position: self.pair(&b.position, &field("position"))?,
            angle: self.finite(&b.angle, &field("angle"))?,
            velocity: self.pair(&b.velocity, &field("velocity"))?,
            omega: self.finite(&b.omega, &field("omega"))?,
            radius: (b.radius.as_ref())
                .map(|r| self.positive(r, &field("radius")))
                .transpose()?,
            half_extents: self.half_extents(b, &field("half_extents"))?,
            fixed,
        })
    }

    /// A body's box: two positive half-extents, and no disk beside it.
    fn half_extents(
        &self,
        b: &RawBody,
        field: &str,
    ) -> Result<Option<Vector2<f64>>, ScenarioError> {
        let Some(e) = b.half_extents.as_ref() else {
            return Ok(None);
        };
        if b.radius.is_some() {
            return Err(self.error(
                e.span(),
                field,
                "a body has a disk (`radius`) or a box (`half_extents`), not both",
            ));
        }
        let [x, y] = *e.get_ref();
        if !(x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0) {
            return Err(self.error(
                e.span(),
                field,
                format!("a box's half-extents must be finite and positive, got [{x}, {y}]"),
            ));
        }
        Ok(Some(Vector2::new(x, y)))
    }

    /// Each body's name unique and not blank.
    fn unique_names(&self, bodies: &[At<RawBody>]) -> Result<(), ScenarioError> {
        for (k, b) in bodies.iter().enumerate() {
            let name = &b.get_ref().name;
            let field = format!("body[{k}].name");
            if name.get_ref().trim().is_empty() {
                return Err(self.error(name.span(), &field, "a body's name must not be blank"));
            }
            if let Some(first) = bodies[..k]
                .iter()
                .position(|o| o.get_ref().name.get_ref() == name.get_ref())
            {
                return Err(self.error(
                    name.span(),
                    &field,
                    format!("`{}` is already the name of body[{first}]", name.get_ref()),
                ));
            }
        }
        Ok(())
    }

    /// The index of the body a table names.
    pub(super) fn body_named(
        &self,
        name: &At<String>,
        field: &str,
        bodies: &[Body],
    ) -> Result<usize, ScenarioError> {
        bodies
            .iter()
            .position(|b| &b.name == name.get_ref())
            .ok_or_else(|| {
                let names: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                self.error(
                    name.span(),
                    field,
                    format!(
                        "no [[body]] is named `{}`; the bodies are: {}",
                        name.get_ref(),
                        names.join(", ")
                    ),
                )
            })
    }

    fn knife_edges(&self, raw: &Raw, bodies: &[Body]) -> Result<Vec<KnifeEdge>, ScenarioError> {
        let edge = |k: usize, e: &RawKnifeEdge| -> Result<KnifeEdge, ScenarioError> {
            let field = |key: &str| format!("knife_edge[{k}].{key}");
            let body = self.body_named(&e.body, &field("body"), bodies)?;
            if bodies[body].fixed {
                return Err(self.error(
                    e.body.span(),
                    &field("body"),
                    format!(
                        "`{}` is fixed: a knife edge needs a body that moves",
                        bodies[body].name
                    ),
                ));
            }
            let blade = self.pair(&e.blade, &field("blade"))?;
            if blade.norm() == 0.0 {
                return Err(self.error(
                    e.blade.span(),
                    &field("blade"),
                    "must be a non-zero direction (the blade's, in the body frame), got [0, 0]",
                ));
            }
            let point = self.pair(&e.point, &field("point"))?;
            let max_lateral_force = (e.max_lateral_force.as_ref())
                .map(|f| self.lateral_limit(f, &field("max_lateral_force")))
                .transpose()?;
            Ok(KnifeEdge {
                body,
                point,
                blade,
                max_lateral_force,
            })
        };
        (entries(&raw.knife_edge).iter().enumerate())
            .map(|(k, e)| edge(k, e.get_ref()))
            .collect()
    }

    /// A knife edge's `max_lateral_force`: positive and finite (no key is no limit).
    fn lateral_limit(&self, f: &At<f64>, field: &str) -> Result<f64, ScenarioError> {
        let x = *f.get_ref();
        if x.is_finite() && x > 0.0 {
            return Ok(x);
        }
        Err(self.error(
            f.span(),
            field,
            format!(
                "must be a positive, finite force (the most the blade holds across itself, in \
                 N; leave the key out for no limit), got {x}"
            ),
        ))
    }

    /// The two bodies and anchors of a revolute or a spring.
    fn pair_of_bodies(
        &self,
        names: &At<[At<String>; 2]>,
        anchors: &At<[[f64; 2]; 2]>,
        field: &str,
        bodies: &[Body],
    ) -> Result<([usize; 2], [Vector2<f64>; 2]), ScenarioError> {
        let [a, b] = names.get_ref();
        let i = self.body_named(a, &format!("{field}.bodies"), bodies)?;
        let j = self.body_named(b, &format!("{field}.bodies"), bodies)?;
        if i == j {
            return Err(self.error(
                names.span(),
                &format!("{field}.bodies"),
                format!(
                    "joins `{}` to itself: name two different bodies",
                    bodies[i].name
                ),
            ));
        }
        let [p, q] = *anchors.get_ref();
        let why = if !p.iter().chain(&q).all(|x| x.is_finite()) {
            Some("must hold two points of two finite numbers")
        } else if !p.iter().chain(&q).all(|&x| super::in_range(x)) {
            Some(super::TOO_LARGE)
        } else {
            None
        };
        if let Some(why) = why {
            return Err(self.error(anchors.span(), &format!("{field}.anchors"), why));
        }
        Ok(([i, j], [Vector2::from(p), Vector2::from(q)]))
    }

    fn revolutes(&self, raw: &Raw, bodies: &[Body]) -> Result<Vec<Revolute>, ScenarioError> {
        let joint = |k: usize, r: &RawRevolute| -> Result<Revolute, ScenarioError> {
            let field = format!("revolute[{k}]");
            let (bodies, anchors) = self.pair_of_bodies(&r.bodies, &r.anchors, &field, bodies)?;
            Ok(Revolute { bodies, anchors })
        };
        (entries(&raw.revolute).iter().enumerate())
            .map(|(k, r)| joint(k, r.get_ref()))
            .collect()
    }

    fn springs(&self, raw: &Raw, bodies: &[Body]) -> Result<Vec<Spring>, ScenarioError> {
        let spring = |k: usize, s: &RawBodySpring| -> Result<Spring, ScenarioError> {
            let field = format!("spring[{k}]");
            let (bodies, anchors) = self.pair_of_bodies(&s.bodies, &s.anchors, &field, bodies)?;
            Ok(Spring {
                bodies,
                anchors,
                stiffness: self.positive(&s.stiffness, &format!("{field}.stiffness"))?,
                rest_length: self.non_negative(&s.rest_length, &format!("{field}.rest_length"))?,
            })
        };
        (entries(&raw.spring).iter().enumerate())
            .map(|(k, s)| spring(k, s.get_ref()))
            .collect()
    }

    /// The walls, as the fork's are read ([`Checker::wall`]).
    fn body_walls(&self, raw: &Raw) -> Result<Vec<Wall>, ScenarioError> {
        (entries(&raw.walls).iter().enumerate())
            .map(|(k, w)| {
                let w = self.wall(w.get_ref(), k)?;
                Ok(Wall {
                    point: w.point,
                    normal: w.normal,
                })
            })
            .collect()
    }

    /// A refusal of the scene itself at what the user must change: a revolute's anchors, the
    /// wall a disk starts in, the first dependent row's entry, else the entry the error names
    /// (or the `system` key for the scene-wide ones).
    fn scene_error(&self, e: &BodiesError, raw: &Raw, places: &Places) -> ScenarioError {
        let entry = |table: Table, k: usize| {
            let list = match table {
                Table::Body => &places.body,
                Table::KnifeEdge => &places.knife_edge,
                Table::Revolute => &places.revolute,
                Table::Spring => &places.spring,
                Table::Walls => &places.walls,
                Table::Drive => &places.drive,
            };
            let span = list.get(k).cloned().unwrap_or(0..0);
            (format!("{}[{k}]", table.name()), span)
        };
        let (field, span) = match e {
            BodiesError::RevoluteGap { revolute: k, .. } => entries(&raw.revolute)
                .get(*k)
                .map(|r| (format!("revolute[{k}].anchors"), r.get_ref().anchors.span()))
                .unwrap_or_else(|| entry(Table::Revolute, *k)),
            BodiesError::ColliderInWall { wall, .. } => entry(Table::Walls, *wall),
            BodiesError::SteerStart { revolute: k, .. } => (entries(&raw.revolute).get(*k))
                .and_then(|r| r.get_ref().steer.as_ref())
                .map(|s| (format!("revolute[{k}].steer"), s.span()))
                .unwrap_or_else(|| entry(Table::Revolute, *k)),
            BodiesError::DependentRows(loss) => match loss.rows.first() {
                Some(ConstraintRow::KnifeEdge(k)) => entry(Table::KnifeEdge, *k),
                Some(ConstraintRow::Revolute { revolute, .. }) => entry(Table::Revolute, *revolute),
                Some(ConstraintRow::Steering(k)) => {
                    let revolute = spec_revolute(raw, *k);
                    entry(Table::Revolute, revolute)
                }
                // The start's projection has no contact rows.
                Some(ConstraintRow::Contact(_)) | None => self.system_place(raw),
            },
            _ => match e.entry() {
                Some((table, k)) => entry(table, k),
                None => self.system_place(raw),
            },
        };
        self.error(span, &field, self.named(e, raw))
    }

    /// The `system` key, where the scene-wide refusals point.
    fn system_place(&self, raw: &Raw) -> (String, Range<usize>) {
        let span = raw.system.as_ref().map(|s| s.span()).unwrap_or(0..0);
        ("body".to_string(), span)
    }

    /// The scene's message with the bodies' names for their indices, and the places at t = 0
    /// that the user must move apart or together.
    fn named(&self, e: &BodiesError, raw: &Raw) -> String {
        let body = |i: usize| entries(&raw.body).get(i).map(At::get_ref);
        let name = |i: usize| body(i).map_or(format!("{i}"), |b| format!("`{}`", b.name.get_ref()));
        match e {
            BodiesError::ColliderInWall { body: i, wall, gap } => format!(
                "the {} of body {} ({} at {}) starts {:.3e} inside walls[{wall}]: every \
                 collider must start clear of every wall",
                if body(*i).is_some_and(|b| b.half_extents.is_some()) {
                    "box"
                } else {
                    "disk"
                },
                name(*i),
                collider_size(body(*i)),
                body(*i).map_or("?".into(), |b| point(Vector2::from(*b.position.get_ref()))),
                -gap
            ),
            BodiesError::CollidersOverlap { bodies, gap } => format!(
                "the colliders of bodies {} and {} start overlapping by {:.3e}",
                name(bodies[0]),
                name(bodies[1]),
                -gap
            ),
            BodiesError::RevoluteGap {
                revolute,
                distance,
                allowed,
            } => format!(
                "the anchors are {distance:.3e} apart at t = 0 ({}; at most {allowed:e} \
                 allowed): place the bodies so that the joint is closed",
                anchors_at_start(raw, *revolute)
            ),
            other => other.to_string(),
        }
    }
}

/// The revolute of the `k`-th steering: the `k`-th `[[revolute]]` with a `steer`.
fn spec_revolute(raw: &Raw, k: usize) -> usize {
    (entries(&raw.revolute).iter().enumerate())
        .filter(|(_, r)| r.get_ref().steer.is_some())
        .nth(k)
        .map_or(0, |(j, _)| j)
}

/// `(x, y)`, each number as short as reads back the same.
fn point(p: Vector2<f64>) -> String {
    format!("({}, {})", p.x, p.y)
}

/// Where revolute `k`'s anchors are at t = 0, as the file places its bodies:
/// "`a`'s at (x, y), `b`'s at (x, y)".
fn anchors_at_start(raw: &Raw, k: usize) -> String {
    let Some(joint) = entries(&raw.revolute).get(k).map(At::get_ref) else {
        return String::new();
    };
    let at = |side: usize| {
        let name = joint.bodies.get_ref()[side].get_ref();
        let anchor = Vector2::from(joint.anchors.get_ref()[side]);
        let body = entries(&raw.body)
            .iter()
            .map(At::get_ref)
            .find(|b| b.name.get_ref() == name);
        let world = body.map_or("?".into(), |b| {
            let centre = Vector2::from(*b.position.get_ref());
            point(centre + rotate(*b.angle.get_ref(), anchor))
        });
        format!("`{name}`'s at {world}")
    };
    format!("{}, {}", at(0), at(1))
}

/// A body's collider's size as the file gives it: `radius 0.2`, or `half-extents [0.2, 0.1]`.
fn collider_size(body: Option<&RawBody>) -> String {
    let half = body
        .and_then(|b| b.half_extents.as_ref())
        .map(|e| *e.get_ref());
    let radius = body.and_then(|b| b.radius.as_ref()).map(|r| *r.get_ref());
    match (radius, half) {
        (Some(r), _) => format!("radius {r}"),
        (None, Some([x, y])) => format!("half-extents [{x}, {y}]"),
        (None, None) => "no collider".into(),
    }
}
