//! The engine's rapier world without its bodies (`src/engine/flavour/world.rs`).

use nhfork::engine::RapierSettings;
use nhfork::engine::f64::world::{Sets, insert_walls};
use nhfork::joints::f64::prelude::*;

/// A sleigh 0.01 m from a wall at 1 m/s, in the world's first step (dt = 1/60): rapier fills
/// its broad phase only in its own step, so the search for contacts must put the colliders in
/// itself, or it finds none and rapier's solver, not the joints', meets the wall (issue 22,
/// finding B, in the engine's path: without the fill the sleigh may touch nothing).
#[test]
fn the_contacts_in_reach_of_a_worlds_first_step_are_found() {
    let mut sets = Sets::new(1.0 / 60.0, &RapierSettings::default());
    let mut bodies = RigidBodySet::new();
    let sleigh = bodies.insert(RigidBodyBuilder::dynamic().linvel(Vector::new(1.0, 0.0)));
    let ball = ColliderBuilder::ball(0.5).friction(0.0);
    sets.colliders.insert_with_parent(ball, sleigh, &mut bodies);
    let wall = (nalgebra::Vector2::new(0.51, 0.0), -nalgebra::Vector2::x());
    insert_walls(&mut sets, &mut bodies, [wall], (1.0, 0.0));
    let mut joints = NonholonomicJointSet::new();
    joints.insert(KnifeEdge::new(sleigh, Blade::Fixed(Vector::X)));
    let mut solver = NonholonomicSolver::new();
    let contacts = sets.contacts_in_reach(&mut bodies, Vector::ZERO, &joints, &mut solver);
    assert!(contacts.may_touch(sleigh), "the wall is not in reach");
}
