//! The impact law of the projection integrator (`impact.rs`): where the projection settles
//! the poses onto rapier's joints, the impact after it holds the knife edges there.

use nhfork::joints::f64::prelude::*;
use rapier2d_f64::na::Unit;

use crate::world_contacts::top_down;

/// The speed scale of a body: |v| + |ω| · `extent`.
fn speed(world: &PhysicsWorld, body: RigidBodyHandle, extent: f64) -> f64 {
    let b = &world.bodies[body];
    b.linvel().length() + b.angvel().abs() * extent
}

/// A light shapeless skate on a knife edge across the line to a disk, pinned by rapier's
/// revolute to a heavier shapeless body and spun, so that rapier's step leaves the pin open
/// and the projection settles the skate's pose; the disk falls onto a floor in the same step.
/// The impact at the floor solves the joints with the contact: at the settled poses, or the
/// skate's knife edge is left off where the step puts it (issue 22, finding D: 1.1 m/s at a
/// speed scale of 181 m/s in world 360 of the random worlds' seed 1).
#[test]
fn an_impact_after_the_projection_settled_a_pin_holds_the_knife_edge_where_it_settled() {
    let mut world = top_down(0.1);
    let dynamic = |x: f64, y: f64| RigidBodyBuilder::dynamic().translation(Vector::new(x, y));
    let skate = world.bodies.insert(
        dynamic(0.0, 0.0)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 0.002, 1e-4))
            .linvel(Vector::new(3.0, 1.0))
            .angvel(6.0),
    );
    let anchor = world.bodies.insert(
        dynamic(0.5, 0.0)
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.1))
            .linvel(Vector::new(-1.0, 2.0)),
    );
    let (disk, _) = world.insert(
        dynamic(-2.0, -1.7).linvel(Vector::new(0.0, -6.0)),
        ColliderBuilder::ball(0.2),
    );
    let (_, _) = world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, -2.0)),
        ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)),
    );
    for b in [skate, anchor] {
        world.bodies[b].recompute_mass_properties_from_colliders(&world.colliders);
    }
    let pin = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(0.25, 0.0))
        .local_anchor2(Vector::new(-0.25, 0.0));
    world.impulse_joints.insert(skate, anchor, pin, true);
    let mut joints = NonholonomicJointSet::new();
    let knife = joints.insert(KnifeEdge::new(skate, Blade::AcrossLineTo(disk)));
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let mut impacts = 0;
    for step in 0..5 {
        solver
            .step_world(&mut joints, &mut world, &())
            .unwrap_or_else(|e| panic!("step {step}: {e}"));
        impacts += solver.impacts().len();
        let r = joints.residual(&world.bodies, knife).unwrap().abs();
        let scale = speed(&world, skate, 0.25) + speed(&world, anchor, 0.25);
        // Measured: at most 2.2e-16 m/s at a speed scale of 5.1 m/s (the impact's step; at
        // the rows of the unsettled poses, 0.28 m/s at 4.4 m/s), 4e-17 of it; bound at 1e-9,
        // the random worlds'.
        assert!(
            r <= 1e-9 * scale,
            "step {step}: the knife edge left {r:e} m/s at a speed scale of {scale:e} m/s"
        );
    }
    assert!(impacts > 0, "the disk never hit the floor");
}

/// Every body's pose and velocities, to compare a world before and after a failed step.
fn bodies_state(world: &PhysicsWorld) -> Vec<[f64; 6]> {
    (world.bodies.iter())
        .map(|(_, b)| {
            let (p, v) = (b.position(), b.linvel());
            let a = p.rotation.angle();
            [p.translation.x, p.translation.y, a, v.x, v.y, b.angvel()]
        })
        .collect()
}

/// A 10 g skate on a knife edge, pinned by rapier's revolute to a kinematic body that drives
/// it down at 3 m/s, and a 520 kg box welded to it: the joints leave the pair no freedom, so
/// the box is driven into the floor and no impulse can stop it. The impact law must not take
/// such a step. It took it: the box's contact, a combination of the joints' rows, either took
/// an impulse that only round-off bounded (7e10 N·s against a closing speed of 2.9 m/s) and
/// was not stopped, or was passed as one the joints hold, and the box went on through the
/// floor, its knife edge left with the impulse's round-off (issue 22, world 8,944 of seed
/// 1798160123620216391: 3.8e-9 m/s at 3.7 m/s, and the box 0.17 m into the floor). Now the
/// step fails with the group's lost rank and leaves the world as it was.
#[test]
fn a_group_a_kinematic_body_drives_into_the_floor_fails_its_impact_and_is_put_back() {
    for integrator in [Integrator::Projection, Integrator::Geometric] {
        let mut world = top_down(1.0 / 60.0);
        let driver = world.bodies.insert(
            RigidBodyBuilder::kinematic_velocity_based()
                .translation(Vector::new(0.0, 1.0))
                .linvel(Vector::new(0.0, -3.0)),
        );
        let skate = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 0.5))
                .additional_mass_properties(MassProperties::new(Vector::ZERO, 0.01, 1e-4))
                .linvel(Vector::new(0.0, -3.0)),
        );
        let (cuboid, _) = world.insert(
            RigidBodyBuilder::dynamic().linvel(Vector::new(0.0, -3.0)),
            ColliderBuilder::cuboid(0.5, 0.3).density(1040.0),
        );
        world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(0.0, -1.0)),
            ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y)),
        );
        world.bodies[skate].recompute_mass_properties_from_colliders(&world.colliders);
        let pin = RevoluteJointBuilder::new().local_anchor1(Vector::new(0.0, -0.5));
        world.impulse_joints.insert(driver, skate, pin, true);
        let weld = FixedJointBuilder::new().local_anchor1(Vector::new(0.0, -0.5));
        world.impulse_joints.insert(skate, cuboid, weld, true);
        let mut joints = NonholonomicJointSet::new();
        // Across x, along the drive: the knife edge holds the pair from turning about the pin.
        let knife = joints.insert(
            KnifeEdge::new(skate, Blade::Fixed(Vector::Y)).local_point(Vector::new(0.0, 0.2)),
        );
        let mut solver = NonholonomicSolver::with_integrator(integrator);
        let mut failed = None;
        for step in 0..40 {
            let before = bodies_state(&world);
            match solver.step_world(&mut joints, &mut world, &()) {
                Ok(()) => {
                    // The box's bottom, 0.3 m below its centre, stays above the floor's
                    // touch tolerance until the step that meets it.
                    let bottom = world.bodies[cuboid].translation().y - 0.3;
                    assert!(bottom > -1.0 - 1e-3, "{integrator:?} step {step}: {bottom}");
                }
                Err(e) => {
                    assert_eq!(bodies_state(&world), before, "{integrator:?} step {step}");
                    failed = Some((step, e));
                    break;
                }
            }
        }
        let Some((
            step,
            NonholonomicError::LostRank {
                joints: named,
                bodies,
                ..
            },
        )) = failed
        else {
            panic!("{integrator:?}: the driven box's impact ended {failed:?}");
        };
        // The box's bottom is 0.7 m above the floor at 3 m/s: it meets it in step 14.
        assert!(
            (13..=15).contains(&step),
            "{integrator:?} failed in step {step}"
        );
        assert!(named.contains(&knife), "{integrator:?}: {named:?}");
        assert!(bodies.contains(&cuboid), "{integrator:?}: {bodies:?}");
    }
}
