//! The planar bodies' model: the scene's refusals, the rows and their derivative, the forces
//! against the energy, the projection and the impact law.

mod drive;
mod errors;
mod model;

use nalgebra::Vector2;
use nhfork::bodies::{BodiesScene, BodiesSpec, Body, KnifeEdge, Revolute, Spring, Wall};

/// A dynamic body without a disk.
pub fn body(name: &str, mass: f64, inertia: f64, position: [f64; 2], angle: f64) -> Body {
    Body {
        name: name.to_string(),
        mass,
        inertia,
        position: Vector2::from(position),
        angle,
        velocity: Vector2::zeros(),
        omega: 0.0,
        radius: None,
        half_extents: None,
        fixed: false,
    }
}

/// The same body moving at `velocity`, turning at `omega`.
pub fn moving(mut b: Body, velocity: [f64; 2], omega: f64) -> Body {
    b.velocity = Vector2::from(velocity);
    b.omega = omega;
    b
}

/// A knife edge on `body` at `point` with `blade`.
pub fn knife(body: usize, point: [f64; 2], blade: [f64; 2]) -> KnifeEdge {
    KnifeEdge {
        body,
        point: Vector2::from(point),
        blade: Vector2::from(blade),
        max_lateral_force: None,
    }
}

/// A revolute between `bodies` at `anchors`.
pub fn revolute(bodies: [usize; 2], anchors: [[f64; 2]; 2]) -> Revolute {
    Revolute {
        bodies,
        anchors: anchors.map(Vector2::from),
    }
}

/// A tractor (a knife edge in front of its centre) pulling a trailer (a knife edge at its
/// back) on a revolute, both turning, with a spring from the tractor's nose to the trailer's
/// centre and gravity across the plane (an incline): every kind of row and force. The
/// velocities are off the constraints (project them).
pub fn train() -> BodiesSpec {
    BodiesSpec {
        bodies: vec![
            moving(body("tractor", 1.0, 0.08, [0.0, 0.0], 0.3), [1.0, 0.2], 0.4),
            moving(
                body("trailer", 0.7, 0.05, [-0.85, -0.27], 0.1),
                [0.8, 0.1],
                -0.3,
            ),
        ],
        knife_edges: vec![
            knife(0, [0.2, 0.0], [1.0, 0.0]),
            knife(1, [-0.3, 0.05], [2.0, 0.1]),
        ],
        revolutes: vec![],
        springs: vec![Spring {
            bodies: [0, 1],
            anchors: [Vector2::new(0.3, 0.0), Vector2::zeros()],
            stiffness: 4.0,
            rest_length: 1.0,
        }],
        gravity: Vector2::new(0.1, -0.3),
        walls: vec![Wall::new(Vector2::new(0.0, -3.0), Vector2::new(0.0, 1.0)).unwrap()],
        restitution: 1.0,
        friction: 0.0,
        ..Default::default()
    }
}

/// [`train`] with its revolute: the trailer's front anchor placed on the tractor's back one.
pub fn joined_train() -> BodiesScene {
    let mut spec = train();
    let (front, back) = (Vector2::new(0.5, 0.0), Vector2::new(-0.4, 0.0));
    let tractor = &spec.bodies[0];
    let hitch = tractor.position + nalgebra::Rotation2::new(tractor.angle) * back;
    let trailer = &mut spec.bodies[1];
    trailer.position = hitch - nalgebra::Rotation2::new(trailer.angle) * front;
    spec.revolutes.push(Revolute {
        bodies: [0, 1],
        anchors: [back, front],
    });
    BodiesScene::new(spec).unwrap()
}
