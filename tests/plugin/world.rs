//! One call a frame (`NonholonomicSolver::step_world`): the same step as the closure form, and
//! a knife edge on a multibody's link refused before anything moves.

use nhfork::joints::f64::prelude::*;

/// An empty world under `gravity`, stepped at `rate` steps a second.
pub fn empty(gravity: Vector, rate: f64) -> PhysicsWorld {
    PhysicsWorld {
        gravity,
        integration_parameters: IntegrationParameters {
            dt: 1.0 / rate,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// One step of the plugin's closure form, [`NonholonomicSolver::step`], under the world's
/// gravity: rapier's pipeline steps inside it, solving the contacts itself.
pub fn step_by_closure(
    solver: &mut NonholonomicSolver,
    joints: &mut NonholonomicJointSet,
    world: &mut PhysicsWorld,
) -> Result<(), NonholonomicError> {
    let params = world.integration_parameters;
    let PhysicsWorld {
        gravity,
        physics_pipeline,
        islands,
        broad_phase,
        narrow_phase,
        bodies,
        colliders,
        impulse_joints,
        multibody_joints,
        soft_bodies,
        ccd_solver,
        ..
    } = world;
    let rapier_step = |bodies: &mut RigidBodySet, ij: &mut ImpulseJointSet, g| {
        physics_pipeline.step(
            g,
            &params,
            islands,
            broad_phase,
            narrow_phase,
            bodies,
            colliders,
            ij,
            multibody_joints,
            soft_bodies,
            ccd_solver,
            &(),
            &(),
        )
    };
    solver.step(
        joints,
        bodies,
        impulse_joints,
        &params,
        *gravity,
        &(),
        rapier_step,
    )
}

/// A sleigh in a world of its own, gravity along −y, hitched to a trailer by rapier's revolute.
fn world() -> (PhysicsWorld, NonholonomicJointSet, [RigidBodyHandle; 2]) {
    let mut world = PhysicsWorld {
        gravity: Vector::new(0.0, -1.0),
        integration_parameters: IntegrationParameters {
            dt: 1.0 / 60.0,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut body = |x: f64| {
        let h = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, 0.0))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.1))
                .linvel(Vector::new(1.0, 0.3))
                .can_sleep(false),
        );
        world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
        h
    };
    let (car, trailer) = (body(0.0), body(-1.0));
    let hitch = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(-0.5, 0.0))
        .local_anchor2(Vector::new(0.5, 0.0));
    world.impulse_joints.insert(car, trailer, hitch, true);
    let mut joints = NonholonomicJointSet::new();
    for b in [car, trailer] {
        joints.insert(KnifeEdge::new(b, Blade::Fixed(Vector::X)));
    }
    (world, joints, [car, trailer])
}

#[test]
fn one_call_steps_as_the_closure_form_does() {
    let (mut a, mut joints_a, bodies) = world();
    let (mut b, mut joints_b, _) = world();
    let (mut solver_a, mut solver_b) = (NonholonomicSolver::new(), NonholonomicSolver::new());
    for _ in 0..120 {
        solver_a.step_world(&mut joints_a, &mut a, &()).unwrap();
        step_by_closure(&mut solver_b, &mut joints_b, &mut b).unwrap();
    }
    for h in bodies {
        assert_eq!(a.bodies[h].translation(), b.bodies[h].translation());
        assert_eq!(a.bodies[h].linvel(), b.bodies[h].linvel());
    }
    // It moved, on its blades.
    assert!(a.bodies[bodies[0]].translation().x > 1.0);
    assert!(joints_a.max_residual(&a.bodies) < 1e-14);
}

#[test]
fn a_knife_edge_on_a_multibody_link_is_refused_before_anything_moves() {
    let (mut world, mut joints, [car, trailer]) = world();
    let ground = world.bodies.insert(RigidBodyBuilder::fixed());
    world
        .multibody_joints
        .insert(ground, trailer, RevoluteJointBuilder::new(), true)
        .unwrap();
    let before = (
        world.bodies[car].translation(),
        world.bodies[trailer].linvel(),
    );
    let mut solver = NonholonomicSolver::new();
    let err = solver.step_world(&mut joints, &mut world, &()).unwrap_err();
    let NonholonomicError::MultibodyLink { body, .. } = err else {
        panic!("{err:?}");
    };
    assert_eq!(body, trailer);
    assert!(err.to_string().contains("multibody"), "{err}");
    let after = (
        world.bodies[car].translation(),
        world.bodies[trailer].linvel(),
    );
    assert_eq!(before, after);
    // The same check, for the closure form.
    let check = solver.check_multibody_joints(&joints, &world.multibody_joints);
    assert_eq!(check, Err(err));
}

#[test]
fn a_body_given_additional_mass_steps_from_the_first_call() {
    // Rapier applies a builder's additional mass inside its first step; the closure form then
    // fails with NoMass unless the user recomputes it. One call gives the body its mass first.
    let mut world = PhysicsWorld {
        gravity: Vector::ZERO,
        ..Default::default()
    };
    let sleigh = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
            .linvel(Vector::new(1.0, 0.3))
            .angvel(1.0),
    );
    assert_eq!(world.bodies[sleigh].mass(), 0.0);
    let mut joints = NonholonomicJointSet::new();
    let knife = joints.insert(KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)));
    let mut solver = NonholonomicSolver::new();
    solver.step_world(&mut joints, &mut world, &()).unwrap();
    assert_eq!(world.bodies[sleigh].mass(), 1.0);
    assert!(joints.residual(&world.bodies, knife).unwrap().abs() < 1e-15);
}
