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
