//! The step's transaction (`transaction.rs`): each input of a body that rapier's step reads,
//! made NaN or infinite on a body in no group, is refused before anything moves, naming the
//! body, under either integrator; a disabled body's inputs are not read.

use nhfork::joints::f64::prelude::*;

/// One way to make a body's input non-finite: its name, and the change with the bad value.
type Poison = (&'static str, fn(&mut RigidBody, f64));

/// Every input of a dynamic body that the transaction checks and a user can set.
fn poisons() -> [Poison; 9] {
    [
        ("translation", |rb, x| {
            rb.set_translation(Vector::new(x, 0.0), false)
        }),
        ("linear velocity", |rb, x| {
            rb.set_linvel(Vector::new(0.0, x), false)
        }),
        ("angular velocity", |rb, x| rb.set_angvel(x, false)),
        ("user force", |rb, x| {
            rb.add_force(Vector::new(x, 0.0), false)
        }),
        ("user torque", |rb, x| rb.add_torque(x, false)),
        ("gravity scale", |rb, x| rb.set_gravity_scale(x, false)),
        ("additional mass", |rb, x| rb.set_additional_mass(x, false)),
        ("additional centre of mass", |rb, x| {
            let props = MassProperties::new(Vector::new(x, 0.0), 1.0, 0.1);
            rb.set_additional_mass_properties(props, false);
        }),
        ("kinematic target", |rb, x| {
            rb.set_body_type(RigidBodyType::KinematicPositionBased, false);
            rb.set_next_kinematic_translation(Vector::new(x, 0.0));
        }),
    ]
}

/// A skate moving along its knife edge, and a box in no group moving beside it.
fn world() -> (PhysicsWorld, NonholonomicJointSet, RigidBodyHandle) {
    let mut world = super::world::empty(Vector::new(0.0, -9.81), 60.0);
    let (skate, _) = world.insert(
        RigidBodyBuilder::dynamic().linvel(Vector::new(1.0, 0.0)),
        ColliderBuilder::ball(0.25),
    );
    let (loose, _) = world.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(5.0, 0.0))
            .linvel(Vector::new(0.0, 1.0)),
        ColliderBuilder::cuboid(0.2, 0.2),
    );
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
    (world, joints, loose)
}

/// Every body as the step may leave it, NaN included (as text, so that NaN equals NaN).
fn state(world: &PhysicsWorld) -> Vec<String> {
    let each = |(h, rb): (RigidBodyHandle, &RigidBody)| {
        let values = (rb.position(), rb.next_position(), rb.linvel(), rb.angvel());
        let forces = (rb.user_force(), rb.user_torque(), rb.gravity_scale());
        format!("{h:?} {values:?} {forces:?} {:?}", rb.body_type())
    };
    world.bodies.iter().map(each).collect()
}

#[test]
fn a_non_finite_input_of_a_body_in_no_group_is_refused_before_anything_moves() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        for (name, poison) in poisons() {
            for bad in [f64::NAN, f64::INFINITY] {
                let (mut world, mut joints, loose) = world();
                poison(&mut world.bodies[loose], bad);
                let before = state(&world);
                let mut solver = NonholonomicSolver::with_integrator(integrator);
                let stepped = super::world::step_by_closure(&mut solver, &mut joints, &mut world);
                assert_eq!(
                    stepped,
                    Err(NonholonomicError::NonFinite { body: loose }),
                    "{integrator:?}, {name} {bad}"
                );
                assert_eq!(state(&world), before, "{integrator:?}, {name} {bad}");
            }
        }
    }
}

#[test]
fn a_disabled_bodys_non_finite_inputs_are_not_read() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        let (mut world, mut joints, loose) = world();
        let rb = &mut world.bodies[loose];
        rb.set_linvel(Vector::new(f64::NAN, 0.0), false);
        rb.set_enabled(false);
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        let stepped = super::world::step_by_closure(&mut solver, &mut joints, &mut world);
        assert_eq!(stepped, Ok(()), "{integrator:?}");
    }
}
