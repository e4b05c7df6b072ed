//! The projection's second solve (`src/joints/flavour/refine.rs`): a solve that does not hold
//! the rows fails the step, naming them, and leaves the world as it was.

use nhfork::joints::f64::prelude::*;

use crate::random_worlds::spec::insert_rapier_joint;

/// A body of `mass` (radius of gyration `gyration`) at `at`, turned by `angle`, moving at
/// `vel` (linear, then angular).
fn body(mass: f64, gyration: f64, at: [f64; 3], vel: [f64; 3]) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .translation(Vector::new(at[0], at[1]))
        .rotation(at[2])
        .linvel(Vector::new(vel[0], vel[1]))
        .angvel(vel[2])
        .additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            mass,
            mass * gyration * gyration,
        ))
}

/// Rapier's joint between `a` and `b`, as the random worlds make it.
fn joint(world: &mut PhysicsWorld, bodies: [RigidBodyHandle; 2], at: f64, revolute: bool) {
    insert_rapier_joint(world, bodies, at, revolute);
}

/// Issue 22's world A (seed 1798135421579858127, world 1,424 of 2,000, shrunk): a 31.7 kg body
/// welded to a kinematic one, a 1.5 g body welded to it on a knife edge, and a 1 kg body (on
/// a knife edge) and a 2.2 g one hinged on the light one. The two welded bodies are driven by
/// the kinematic one, and the light one's knife edge is a combination of the welds' rows; the
/// masses, 2e4 apart, hide it from the rank test (the smallest pivot was 9.3e-7, against a
/// tolerance of 1e-9). The projection's solves then left the knife edge 3.3e-2 m/s off at a
/// speed scale of 51 m/s, and the step succeeded.
fn driven_weld() -> (PhysicsWorld, NonholonomicJointSet, NonholonomicJointHandle) {
    let mut world = crate::world::empty(
        Vector::new(1.7360351440098678, -7.944399707894682),
        1.0 / 0.012160238746181475,
    );
    let hinged = world.bodies.insert(body(1.0, 0.1, [0.0; 3], [0.0; 3]));
    let light = world.bodies.insert(body(
        0.002232059542829261,
        0.1,
        [2.5, 0.0, 0.0],
        [1.362008375251616, 0.0, 0.0],
    ));
    let driver = world.bodies.insert(
        RigidBodyBuilder::kinematic_velocity_based()
            .translation(Vector::new(7.5 + 0.1994081283402291, 0.0))
            .linvel(Vector::new(0.0, -0.7192596183932685)),
    );
    let heavy = world.bodies.insert(body(
        31.656017625736713,
        0.8338406577338106,
        [7.5 + 0.31099136880512357, 5.0, 1.4080035919331486],
        [0.0, -4.698365067733633, -4.27556503574864],
    ));
    let skate = world.bodies.insert(body(
        0.0015402995535298194,
        0.39498619564877574,
        [2.5, 10.0 + 0.1958427470718622, -1.2571843576273904],
        [3.106670862297733, 4.807951840524333, 4.579664075068267],
    ));
    for h in [hinged, light, heavy, skate] {
        world.bodies[h].recompute_mass_properties_from_colliders(&world.colliders);
    }
    joint(&mut world, [skate, heavy], 0.4325827134844117, false);
    joint(&mut world, [hinged, skate], 0.862493413414964, true);
    joint(&mut world, [heavy, driver], 0.35465522335414235, false);
    joint(&mut world, [skate, light], 0.9700183651777101, true);
    let mut joints = NonholonomicJointSet::new();
    let blade = |a: f64| Blade::Fixed(Vector::new(a.cos(), a.sin()));
    let knife = joints.insert(
        KnifeEdge::new(skate, blade(-1.212583905950037))
            .local_point(Vector::new(0.0, -0.21829279308486124)),
    );
    joints.insert(
        KnifeEdge::new(hinged, blade(0.9851221711255588))
            .local_point(Vector::new(-0.1365672156453124, -0.07278090985591919)),
    );
    (world, joints, knife)
}

#[test]
fn a_knife_edge_dependent_on_welds_of_unequal_masses_fails_the_projection_named() {
    let (mut world, mut joints, knife) = driven_weld();
    let before: Vec<_> = (world.bodies.iter())
        .map(|(_, rb)| (*rb.position(), rb.linvel(), rb.angvel()))
        .collect();
    let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
    let stepped = solver.step_world(&mut joints, &mut world, &());
    let residual = joints.residual(&world.bodies, knife).unwrap();
    let Err(NonholonomicError::LostRank { joints: named, .. }) = stepped else {
        panic!("{stepped:?}: the knife edge left {residual:e} m/s");
    };
    assert!(named.contains(&knife), "{named:?}");
    let after: Vec<_> = (world.bodies.iter())
        .map(|(_, rb)| (*rb.position(), rb.linvel(), rb.angvel()))
        .collect();
    assert_eq!(before, after);
}
