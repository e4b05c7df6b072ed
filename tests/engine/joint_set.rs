//! The joint set as a rapier user meets it: handles, the set's operations, joint properties,
//! infinite masses, removed bodies, dependent rows and the errors' messages.

use nhfork::joints::f64::prelude::*;

/// Everything rapier needs besides the bodies, and the joints' solver.
struct Rest {
    solver: NonholonomicSolver,
    islands: IslandManager,
    broad: BroadPhaseBvh,
    narrow: NarrowPhase,
    colliders: ColliderSet,
    ij: ImpulseJointSet,
    mj: MultibodyJointSet,
    soft: SoftBodySet,
    ccd: CCDSolver,
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
}

impl Rest {
    fn new(dt: f64) -> Self {
        Self {
            solver: NonholonomicSolver::new(),
            islands: IslandManager::new(),
            broad: BroadPhaseBvh::new(),
            narrow: NarrowPhase::new(),
            colliders: ColliderSet::new(),
            ij: ImpulseJointSet::new(),
            mj: MultibodyJointSet::new(),
            soft: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            pipeline: PhysicsPipeline::new(),
            params: IntegrationParameters {
                dt,
                ..Default::default()
            },
        }
    }

    fn step(
        &mut self,
        joints: &mut NonholonomicJointSet,
        bodies: &mut RigidBodySet,
        gravity: Vector,
    ) -> Result<(), NonholonomicError> {
        let params = self.params;
        let solver = &mut self.solver;
        solver.step(
            joints,
            bodies,
            &mut self.ij,
            &params,
            gravity,
            &(),
            |bodies, ij, g| {
                self.pipeline.step(
                    g,
                    &params,
                    &mut self.islands,
                    &mut self.broad,
                    &mut self.narrow,
                    bodies,
                    &mut self.colliders,
                    ij,
                    &mut self.mj,
                    &mut self.soft,
                    &mut self.ccd,
                    &(),
                    &(),
                )
            },
        )
    }
}

fn point_mass(bodies: &mut RigidBodySet, at: Vector, v: Vector) -> RigidBodyHandle {
    let h = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(at)
            .linvel(v)
            .additional_mass(1.0)
            .can_sleep(false),
    );
    bodies[h].recompute_mass_properties_from_colliders(&ColliderSet::new());
    h
}

#[test]
fn handles_are_generational_and_the_set_is_complete() {
    let mut bodies = RigidBodySet::new();
    let a = point_mass(&mut bodies, Vector::ZERO, Vector::X);
    let mut joints = NonholonomicJointSet::new();
    assert!(joints.is_empty());
    let first = joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::new(2.0, 0.0))));
    let second = joints
        .insert(NonholonomicJoint::new(KnifeEdge::new(a, Blade::Fixed(Vector::Y))).user_data(7));
    assert_eq!(joints.len(), 2);
    assert!(joints.contains(first) && joints.contains(second));
    assert_eq!(joints.get(second).unwrap().user_data, 7);
    // The builder normalised the blade.
    let JointKind::KnifeEdge(k) = joints.get(first).unwrap().kind else {
        panic!("a knife edge")
    };
    assert_eq!(k.blade, Blade::Fixed(Vector::X));
    assert_eq!(joints.iter().count(), 2);
    let removed = joints.remove(first).expect("it was there");
    // The joint under `first`, not `second` (blade ŷ): fails if remove took the wrong slot.
    let JointKind::KnifeEdge(k) = removed.kind else {
        panic!("a knife edge")
    };
    assert_eq!(k.blade, Blade::Fixed(Vector::X));
    assert!(
        !joints.contains(first) && joints.get(first).is_none() && joints.remove(first).is_none()
    );
    // The slot is reused with a new generation: the old handle names nothing.
    let third = joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::X)));
    assert_eq!(third.into_raw_parts().0, first.into_raw_parts().0);
    assert_ne!(third, first);
    assert!(!joints.contains(first));
    joints.get_mut(third).unwrap().user_data = 9;
    assert_eq!(joints.get(third).unwrap().user_data, 9);
    assert!(!joints.contains(NonholonomicJointHandle::invalid()));
}

#[test]
fn a_removed_body_takes_its_joints_with_it_and_the_world_steps_on() {
    let mut bodies = RigidBodySet::new();
    let mut rest = Rest::new(1.0 / 60.0);
    let (a, b) = (
        point_mass(&mut bodies, Vector::ZERO, Vector::Y),
        point_mass(&mut bodies, Vector::X, Vector::X),
    );
    let mut joints = NonholonomicJointSet::new();
    let across = joints.insert(KnifeEdge::new(a, Blade::AcrossLineTo(b)));
    let along = joints.insert(KnifeEdge::new(b, Blade::AlongLineTo(a)));
    rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
    assert_eq!(joints.drain_dropped().count(), 0);
    bodies.remove(
        b,
        &mut rest.islands,
        &mut rest.colliders,
        &mut rest.ij,
        &mut rest.mj,
        &mut rest.soft,
        true,
    );
    let y = bodies[a].translation().y;
    for integrator in [Integrator::Geometric, Integrator::Projection] {
        rest.solver.set_integrator(integrator);
        rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
    }
    let mut gone: Vec<_> = joints.drain_dropped().map(|(h, _)| h).collect();
    gone.sort();
    assert_eq!(gone, vec![across, along]);
    assert_eq!(joints.drain_dropped().count(), 0, "drained once");
    assert!(joints.is_empty());
    // The body left steps on.
    assert!(
        bodies[a].translation().y > y,
        "{} {y}",
        bodies[a].translation().y
    );
    rest.solver
        .project(&mut joints, &mut bodies, &mut rest.ij)
        .unwrap();
}

#[test]
fn a_fixed_body_is_an_infinite_mass() {
    // A point mass that must move across the line to a fixed pivot runs round it: the pivot
    // takes no impulse and stays put; the geometric step keeps the radius and the speed.
    let mut bodies = RigidBodySet::new();
    let pivot = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(2.0, 1.0)));
    let mass = point_mass(&mut bodies, Vector::new(3.0, 1.0), Vector::new(0.0, 1.0));
    let mut joints = NonholonomicJointSet::new();
    let edge = joints.insert(KnifeEdge::new(mass, Blade::AcrossLineTo(pivot)));
    let mut rest = Rest::new(1.0 / 120.0);
    for _ in 0..240 {
        rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
        // Measured at most 1.1e-16 (round-off); bound the floor of O(1) values, 1e-14.
        assert!(joints.residual(&bodies, edge).unwrap().abs() < 1e-14);
    }
    let radius = (bodies[mass].translation() - bodies[pivot].translation()).length();
    // Two seconds at speed 1 on a circle of radius 1. The step imposes neither the radius
    // nor the speed; (4.18) keeps both here, as the exact motion does (measured: radius
    // 1 − 5.1e-15, speed 1 + 1.1e-15).
    assert!((radius - 1.0).abs() < 1e-12, "{radius}");
    assert!((bodies[mass].linvel().length() - 1.0).abs() < 1e-12);
    assert_eq!(bodies[pivot].translation(), Vector::new(2.0, 1.0));
    assert_eq!(joints.get(edge).unwrap().impulse().linear2, Vector::ZERO);
}

#[test]
fn a_disabled_joint_does_not_act() {
    let mut bodies = RigidBodySet::new();
    let a = point_mass(&mut bodies, Vector::ZERO, Vector::new(1.0, 1.0));
    let mut joints = NonholonomicJointSet::new();
    let h = joints
        .insert(NonholonomicJoint::new(KnifeEdge::new(a, Blade::Fixed(Vector::X))).enabled(false));
    let mut rest = Rest::new(1.0 / 60.0);
    rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
    assert_eq!(bodies[a].linvel(), Vector::new(1.0, 1.0));
    joints.get_mut(h).unwrap().enabled = true;
    rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
    // Fails if enabling the joint is not seen by the next step. Measured 0.
    assert!(bodies[a].linvel().y.abs() < 1e-15);
}

#[test]
fn dependent_rows_are_named() {
    let mut bodies = RigidBodySet::new();
    let a = point_mass(&mut bodies, Vector::ZERO, Vector::new(1.0, 0.0));
    let b = point_mass(&mut bodies, Vector::new(3.0, 0.0), Vector::new(0.0, 1.0));
    let mut joints = NonholonomicJointSet::new();
    let _independent = joints.insert(KnifeEdge::new(b, Blade::Fixed(Vector::Y)));
    let one = joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::X)));
    let twin = joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::new(-3.0, 0.0))));
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let err = solver
        .project(&mut joints, &mut bodies, &mut ImpulseJointSet::new())
        .unwrap_err();
    let NonholonomicError::LostRank {
        joints: named,
        pivot,
        ..
    } = &err
    else {
        panic!("{err:?}")
    };
    let mut named = named.clone();
    named.sort();
    // Fails if the independent row on b is blamed too, or one of a's twins is left out.
    assert_eq!(named, vec![one, twin], "{err}");
    // The rows are exactly parallel: measured pivot 0; a larger one means the rank test fired
    // on something else.
    assert!(*pivot <= 1e-9);
    assert!(err.to_string().contains("are dependent"), "{err}");
    // Nothing moved.
    assert_eq!(bodies[b].linvel(), Vector::new(0.0, 1.0));
}

#[test]
fn the_orthogonality_row_has_no_geometric_step_and_says_so() {
    let mut bodies = RigidBodySet::new();
    let a = point_mass(&mut bodies, Vector::ZERO, Vector::new(1.0, 0.2));
    let b = point_mass(&mut bodies, Vector::X, Vector::new(0.1, 1.0));
    let mut joints = NonholonomicJointSet::new();
    let o = joints.insert(Orthogonality::new(a, b));
    let mut rest = Rest::new(1.0 / 60.0);
    let err = rest
        .step(&mut joints, &mut bodies, Vector::ZERO)
        .unwrap_err();
    assert_eq!(err, NonholonomicError::Unsupported { joint: o });
    assert!(err.to_string().contains("projection"), "{err}");
    // The projection takes it: v1 · v2 as Chetayev's rule linearises it.
    rest.solver.set_integrator(Integrator::Projection);
    rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
}

#[test]
fn a_kinematic_body_moves_as_told_and_the_mass_follows_its_blade() {
    // The blade across the line to a kinematic body that moves on: the mass's velocity stays
    // across the moving line, and the kinematic body is not pushed.
    let mut bodies = RigidBodySet::new();
    let carrier =
        bodies.insert(RigidBodyBuilder::kinematic_velocity_based().linvel(Vector::new(0.5, 0.0)));
    let mass = point_mass(&mut bodies, Vector::new(0.0, 1.0), Vector::new(1.0, 0.0));
    let mut joints = NonholonomicJointSet::new();
    let edge = joints.insert(KnifeEdge::new(mass, Blade::AcrossLineTo(carrier)));
    let mut rest = Rest::new(1.0 / 120.0);
    for _ in 0..120 {
        rest.step(&mut joints, &mut bodies, Vector::ZERO).unwrap();
        // Measured at most 1.1e-16 (round-off); bound the floor of O(1) values, 1e-14.
        assert!(joints.residual(&bodies, edge).unwrap().abs() < 1e-14);
    }
    // Fails if the joint's impulse reaches the kinematic body. Measured: velocity 0, position
    // 1.4e-15 off (bound the round-off floor, 1e-14).
    assert!((bodies[carrier].linvel() - Vector::new(0.5, 0.0)).length() < 1e-15);
    assert!((bodies[carrier].translation().x - 0.5).abs() < 1e-14);
}

#[test]
fn gravity_and_user_forces_are_the_steps_own_and_come_back_after_it() {
    let mut bodies = RigidBodySet::new();
    let a = point_mass(&mut bodies, Vector::ZERO, Vector::X);
    bodies[a].set_gravity_scale(2.0, false);
    bodies[a].add_force(Vector::new(0.0, 0.25), false);
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::new(1.0, 1.0))));
    let mut rest = Rest::new(1.0 / 60.0);
    let g = Vector::new(0.0, -1.0);
    for _ in 0..60 {
        rest.step(&mut joints, &mut bodies, g).unwrap();
    }
    // Along the blade (1, 1)/√2 the force is (2 g + 0.25 ŷ) · b = −1.75/√2 per unit mass:
    // uniform acceleration from v₀ · b = 1/√2, so after 1 s the speed along it is exact.
    let b = Vector::new(1.0, 1.0).normalize();
    let expected = 1.0 / 2f64.sqrt() - 1.75 / 2f64.sqrt();
    // A lost or doubled force (gravity scale, user force) fails. Measured 2.2e-16; bound the round-off floor, 1e-14.
    assert!(
        (bodies[a].linvel().dot(b) - expected).abs() < 1e-14,
        "{:?}",
        bodies[a].linvel()
    );
    assert_eq!(bodies[a].gravity_scale(), 2.0);
    assert_eq!(bodies[a].user_force(), Vector::new(0.0, 0.25));
}

#[test]
fn a_force_field_acts_under_both_integrators() {
    // A constant field force (0.5, 0.5) on a mass whose blade lies along x: only its x part
    // acts, so after 1 s the speed along x is 1 + 0.5 under either integrator (a constant
    // force is integrated exactly by both), and nothing moves across the blade.
    let field = |_: RigidBodyHandle, _: &BodyPoses| (Vector::new(0.5, 0.5), 0.0);
    for integrator in [Integrator::Geometric, Integrator::Projection] {
        let mut bodies = RigidBodySet::new();
        let a = point_mass(&mut bodies, Vector::ZERO, Vector::X);
        let mut joints = NonholonomicJointSet::new();
        joints.insert(KnifeEdge::new(a, Blade::Fixed(Vector::X)));
        let mut rest = Rest::new(1.0 / 60.0);
        rest.solver.set_integrator(integrator);
        let params = rest.params;
        for _ in 0..60 {
            rest.solver
                .step(
                    &mut joints,
                    &mut bodies,
                    &mut rest.ij,
                    &params,
                    Vector::ZERO,
                    &field,
                    |bodies, ij, g| {
                        rest.pipeline.step(
                            g,
                            &params,
                            &mut rest.islands,
                            &mut rest.broad,
                            &mut rest.narrow,
                            bodies,
                            &mut rest.colliders,
                            ij,
                            &mut rest.mj,
                            &mut rest.soft,
                            &mut rest.ccd,
                            &(),
                            &(),
                        )
                    },
                )
                .unwrap();
        }
        let v = bodies[a].linvel();
        // Measured 1.8e-15 off 1.5 (bound the round-off floor, 1e-14) and 0 across.
        assert!((v.x - 1.5).abs() < 1e-14, "{integrator:?}: {v:?}");
        assert!(v.y.abs() < 1e-15, "{integrator:?}: {v:?}");
    }
}
