//! The checks of a scene: [`BodiesScene::new`] refuses what [`BodiesError`] names.

use nalgebra::Vector2;

use super::constraints::{factor, jacobian, revolute_gaps};
use super::contacts::{Contact, contact_gap, contacts, disk_gap};
use super::error::{BodiesError, Table};
use super::scene::{BodiesScene, BodiesSpec, Body, KnifeEdge, Spring};
use super::wall::Wall;

/// The largest distance between a revolute's anchors at t = 0 that the scene accepts.
pub const REVOLUTE_START_GAP: f64 = 1e-9;

/// The largest difference between a steered revolute's relative angle at t = 0 and its
/// schedule's δ(0) that the scene accepts (radians): round-off of a typed angle, as
/// [`REVOLUTE_START_GAP`] is of a typed position.
pub const STEER_START_GAP: f64 = 1e-9;

impl BodiesScene {
    /// Checks `spec` (see [`BodiesError`] for every refusal) and normalises the blades. The
    /// initial velocities are not projected: [`super::project_velocities`] does that.
    pub fn new(mut spec: BodiesSpec) -> Result<Self, BodiesError> {
        check_bodies(&spec.bodies)?;
        for (k, edge) in spec.knife_edges.iter_mut().enumerate() {
            check_knife_edge(&spec.bodies, k, edge)?;
        }
        for (j, r) in spec.revolutes.iter().enumerate() {
            check_indices(&spec.bodies, Table::Revolute, j, r.bodies, r.anchors)?;
        }
        for (s, spring) in spec.springs.iter().enumerate() {
            check_spring(&spec.bodies, s, spring)?;
        }
        check_world(&mut spec)?;
        check_schedules(&spec)?;
        let mut dofs = Vec::with_capacity(spec.bodies.len());
        let mut dynamic = Vec::new();
        for (i, body) in spec.bodies.iter().enumerate() {
            dofs.push((!body.fixed).then(|| 3 * dynamic.len()));
            if !body.fixed {
                dynamic.push(i);
            }
        }
        let scene = Self {
            spec,
            dofs,
            dynamic,
        };
        scene.check_start()?;
        Ok(scene)
    }

    /// The anchors' and disks' positions at t = 0.
    fn check_start(&self) -> Result<(), BodiesError> {
        let start = self.initial_state();
        let j = jacobian(self, &start);
        if j.nrows() > 0 {
            factor(self, &j, &self.mass_diagonal()).map_err(BodiesError::DependentRows)?;
        }
        for (j, gap) in revolute_gaps(self, &start).into_iter().enumerate() {
            if gap.is_nan() || gap > REVOLUTE_START_GAP {
                return Err(BodiesError::RevoluteGap {
                    revolute: j,
                    distance: gap,
                    allowed: REVOLUTE_START_GAP,
                });
            }
        }
        self.check_boxes_clear(&start)?;
        for (i, b) in self.bodies().iter().enumerate() {
            let Some(r) = b.radius else { continue };
            for (w, wall) in self.walls().iter().enumerate() {
                let gap = wall.gap(b.position, r);
                if gap <= 0.0 {
                    return Err(BodiesError::ColliderInWall {
                        body: i,
                        wall: w,
                        gap,
                    });
                }
            }
            for (j, other) in self.bodies().iter().enumerate().skip(i + 1) {
                let Some(r2) = other.radius else { continue };
                let gap = disk_gap(b.position, r, other.position, r2);
                if gap <= 0.0 {
                    return Err(BodiesError::CollidersOverlap {
                        bodies: [i, j],
                        gap,
                    });
                }
            }
        }
        Ok(())
    }
}

impl BodiesScene {
    /// Every contact with a box clear at t = 0 (the disks' own are checked beside it).
    fn check_boxes_clear(&self, start: &super::state::BodiesState) -> Result<(), BodiesError> {
        let boxed = |i: usize| self.bodies()[i].half_extents.is_some();
        for c in contacts(self) {
            let gap = contact_gap(self, start, c);
            match c {
                Contact::Wall { body, wall } if boxed(body) && gap <= 0.0 => {
                    return Err(BodiesError::ColliderInWall { body, wall, gap });
                }
                Contact::Pair { bodies } if bodies.into_iter().any(boxed) && gap <= 0.0 => {
                    return Err(BodiesError::CollidersOverlap { bodies, gap });
                }
                _ => {}
            }
        }
        Ok(())
    }
}

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn finite(v: Vector2<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn check_bodies(bodies: &[Body]) -> Result<(), BodiesError> {
    for (i, b) in bodies.iter().enumerate() {
        if !positive(b.mass) {
            return Err(BodiesError::Mass {
                body: i,
                value: b.mass,
            });
        }
        if !positive(b.inertia) {
            return Err(BodiesError::Inertia {
                body: i,
                value: b.inertia,
            });
        }
        let fields = [
            ("position", finite(b.position)),
            ("angle", b.angle.is_finite()),
            ("velocity", finite(b.velocity)),
            ("omega", b.omega.is_finite()),
        ];
        if let Some((field, _)) = fields.into_iter().find(|(_, ok)| !ok) {
            return Err(BodiesError::NonFinite { body: i, field });
        }
        if let Some(r) = b.radius.filter(|r| !positive(*r)) {
            return Err(BodiesError::Radius { body: i, value: r });
        }
        if let Some(first) = bodies[..i].iter().position(|o| o.name == b.name) {
            return Err(BodiesError::DuplicateName {
                body: i,
                first,
                name: b.name.clone(),
            });
        }
    }
    Ok(())
}

fn check_indices(
    bodies: &[Body],
    table: Table,
    entry: usize,
    indices: [usize; 2],
    anchors: [Vector2<f64>; 2],
) -> Result<(), BodiesError> {
    if let Some(&index) = indices.iter().find(|&&i| i >= bodies.len()) {
        return Err(BodiesError::BodyIndex {
            table,
            entry,
            index,
            bodies: bodies.len(),
        });
    }
    if !anchors.iter().all(|a| finite(*a)) {
        return Err(BodiesError::Anchor { table, entry });
    }
    Ok(())
}

fn check_knife_edge(bodies: &[Body], k: usize, edge: &mut KnifeEdge) -> Result<(), BodiesError> {
    let Some(body) = bodies.get(edge.body) else {
        return Err(BodiesError::BodyIndex {
            table: Table::KnifeEdge,
            entry: k,
            index: edge.body,
            bodies: bodies.len(),
        });
    };
    if body.fixed {
        return Err(BodiesError::KnifeEdgeOnFixedBody {
            knife_edge: k,
            body: edge.body,
        });
    }
    let norm = edge.blade.norm();
    if !(positive(norm) && finite(edge.point)) {
        return Err(BodiesError::Blade {
            knife_edge: k,
            blade: edge.blade,
        });
    }
    edge.blade /= norm;
    if let Some(value) = edge.max_lateral_force.filter(|f| !positive(*f)) {
        return Err(BodiesError::LateralForce {
            knife_edge: k,
            value,
        });
    }
    Ok(())
}

fn check_spring(bodies: &[Body], s: usize, spring: &Spring) -> Result<(), BodiesError> {
    check_indices(bodies, Table::Spring, s, spring.bodies, spring.anchors)?;
    if !positive(spring.stiffness) {
        return Err(BodiesError::Stiffness {
            spring: s,
            value: spring.stiffness,
        });
    }
    if !(spring.rest_length.is_finite() && spring.rest_length >= 0.0) {
        return Err(BodiesError::RestLength {
            spring: s,
            value: spring.rest_length,
        });
    }
    Ok(())
}

/// Gravity, restitution, friction and the walls' own values.
fn check_world(spec: &mut BodiesSpec) -> Result<(), BodiesError> {
    if !finite(spec.gravity) {
        return Err(BodiesError::Gravity(spec.gravity));
    }
    if !(0.0..=1.0).contains(&spec.restitution) {
        return Err(BodiesError::Restitution(spec.restitution));
    }
    if !(spec.friction >= 0.0 && spec.friction.is_finite()) {
        return Err(BodiesError::Friction(spec.friction));
    }
    for (w, wall) in spec.walls.iter_mut().enumerate() {
        *wall = Wall::new(wall.point, wall.normal).ok_or(BodiesError::Wall { wall: w })?;
    }
    Ok(())
}

/// Why `rows` is not a schedule: empty, not finite, or its times not 0 first and then
/// increasing.
pub fn schedule_fault<const N: usize>(rows: &[[f64; N]]) -> Option<String> {
    if rows.is_empty() {
        return Some("the schedule has no rows".into());
    }
    if let Some(k) = rows.iter().position(|r| r.iter().any(|x| !x.is_finite())) {
        return Some(format!("schedule row {k} is not finite"));
    }
    if rows[0][0] != 0.0 {
        return Some(format!(
            "the schedule's first time must be 0, got {}",
            rows[0][0]
        ));
    }
    (1..rows.len())
        .find(|&k| rows[k][0] <= rows[k - 1][0])
        .map(|k| {
            format!(
                "schedule row {k}'s time {} does not follow {}",
                rows[k][0],
                rows[k - 1][0]
            )
        })
}

/// The drives' and the steerings' checks (before the scene's indices are built).
fn check_schedules(spec: &BodiesSpec) -> Result<(), BodiesError> {
    let fault = |table, entry, reason| BodiesError::Schedule {
        table,
        entry,
        reason,
    };
    for (k, d) in spec.drives.iter().enumerate() {
        if d.body >= spec.bodies.len() {
            return Err(BodiesError::BodyIndex {
                table: Table::Drive,
                entry: k,
                index: d.body,
                bodies: spec.bodies.len(),
            });
        }
        if !(d.point.x.is_finite() && d.point.y.is_finite()) {
            return Err(fault(Table::Drive, k, "the point must be finite".into()));
        }
        if let Some(reason) = schedule_fault(&d.schedule) {
            return Err(fault(Table::Drive, k, reason));
        }
    }
    for (k, s) in spec.steerings.iter().enumerate() {
        let twice = spec.steerings[..k].iter().any(|o| o.revolute == s.revolute);
        if s.revolute >= spec.revolutes.len() || twice {
            return Err(BodiesError::SteeringRevolute {
                steering: k,
                revolute: s.revolute,
            });
        }
        if let Some(reason) = schedule_fault(&s.schedule) {
            return Err(fault(Table::Revolute, s.revolute, reason));
        }
        let [a, b] = spec.revolutes[s.revolute]
            .bodies
            .map(|i| spec.bodies[i].angle);
        let wanted = s.schedule[0][1];
        if ((b - a) - wanted).abs() > STEER_START_GAP || (b - a).is_nan() {
            return Err(BodiesError::SteerStart {
                revolute: s.revolute,
                angle: b - a,
                wanted,
                allowed: STEER_START_GAP,
            });
        }
    }
    Ok(())
}
