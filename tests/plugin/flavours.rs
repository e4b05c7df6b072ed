//! The same plugin worlds in each flavour, from one source: a sleigh on a knife edge in
//! rapier's pipeline, a skate hitting a wall with the contacts in the joints' solve, and one
//! gripping it by friction. Each bound is measured in its flavour's precision.

/// The tests of one flavour: `$flavour` names `nhfork::joints::$flavour` and `$rapier` its
/// rapier crate; the bounds are that precision's (see each use).
macro_rules! flavour_tests {
    ($flavour:ident, $rapier:ident, sleigh: $sleigh_bound:expr, skate: $skate_bound:expr, grip: $grip_bound:expr) => {
        mod $flavour {
            use nhfork::joints::$flavour::prelude::*;

            /// Everything rapier's pipeline needs besides the bodies and the colliders.
            struct Pipeline {
                params: IntegrationParameters,
                islands: IslandManager,
                broad: BroadPhaseBvh,
                narrow: NarrowPhase,
                multibody_joints: MultibodyJointSet,
                soft: SoftBodySet,
                ccd: CCDSolver,
                pipeline: PhysicsPipeline,
            }

            impl Pipeline {
                fn new(dt: Real) -> Self {
                    Self {
                        params: IntegrationParameters {
                            dt,
                            ..Default::default()
                        },
                        islands: IslandManager::new(),
                        broad: BroadPhaseBvh::new(),
                        narrow: NarrowPhase::new(),
                        multibody_joints: MultibodyJointSet::new(),
                        soft: SoftBodySet::new(),
                        ccd: CCDSolver::new(),
                        pipeline: PhysicsPipeline::new(),
                    }
                }

                fn step(
                    &mut self,
                    bodies: &mut RigidBodySet,
                    impulse_joints: &mut ImpulseJointSet,
                    colliders: &mut ColliderSet,
                    g: Vector,
                ) {
                    self.pipeline.step(
                        g,
                        &self.params,
                        &mut self.islands,
                        &mut self.broad,
                        &mut self.narrow,
                        bodies,
                        colliders,
                        impulse_joints,
                        &mut self.multibody_joints,
                        &mut self.soft,
                        &mut self.ccd,
                        &(),
                        &(),
                    );
                }
            }

            #[test]
            fn a_sleigh_on_a_knife_edge_keeps_it_to_its_precisions_round_off() {
                let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
                let sleigh = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, 0.2))
                        .linvel(Vector::new(1.0, 0.25))
                        .angvel(0.5)
                        .can_sleep(false),
                );
                bodies[sleigh].recompute_mass_properties_from_colliders(&colliders);
                let mut joints = NonholonomicJointSet::new();
                let blade = KnifeEdge::new(sleigh, Blade::Fixed(Vector::X))
                    .local_point(Vector::new(-0.5, 0.0));
                let knife = joints.insert(blade);
                let mut solver = NonholonomicSolver::new();
                let mut rapier = Pipeline::new(1.0 / 60.0);
                let params = rapier.params;
                let gravity = Vector::new(0.0, -1.0);
                let mut worst: Real = 0.0;
                for _ in 0..600 {
                    solver
                        .step(
                            &mut joints,
                            &mut bodies,
                            &mut ImpulseJointSet::new(),
                            &params,
                            gravity,
                            &(),
                            |bodies, ij, g| rapier.step(bodies, ij, &mut colliders, g),
                        )
                        .unwrap();
                    worst = worst.max(joints.residual(&bodies, knife).unwrap().abs());
                }
                // The sleigh turned and slid downhill: the joint had something to hold.
                assert!(bodies[sleigh].rotation().angle().abs() > 0.1);
                assert!(bodies[sleigh].translation().y < -1.0);
                assert!(worst < $sleigh_bound, "{worst:e}");
            }

            #[test]
            fn a_skate_hitting_a_wall_goes_back_along_its_blade() {
                let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
                let skate = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .linvel(Vector::new(2.0, 0.0))
                        .can_sleep(false),
                );
                let disk = ColliderBuilder::ball(0.1)
                    .restitution(0.5)
                    .friction(0.0)
                    .solver_groups(InteractionGroups::none());
                let disk = colliders.insert_with_parent(disk, skate, &mut bodies);
                bodies[skate].recompute_mass_properties_from_colliders(&colliders);
                let post =
                    bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(1.0, 0.0)));
                let facing = $rapier::na::Unit::new_unchecked(Vector::new(-1.0, 1.0).normalize());
                let wall = ColliderBuilder::halfspace(facing)
                    .restitution(0.5)
                    .friction(0.0);
                let wall = colliders.insert_with_parent(wall, post, &mut bodies);
                let mut joints = NonholonomicJointSet::new();
                joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
                let contacts = ColliderContacts::new(&colliders, [disk], [wall]);
                let mut solver = NonholonomicSolver::new();
                let mut rapier = Pipeline::new(1.0 / 60.0);
                let params = rapier.params;
                let mut impacts = Vec::new();
                for step in 0..60 {
                    solver
                        .step_with_contacts(
                            &mut joints,
                            &mut bodies,
                            &mut ImpulseJointSet::new(),
                            &params,
                            Vector::ZERO,
                            &(),
                            &contacts,
                            |bodies, ij, g| rapier.step(bodies, ij, &mut colliders, g),
                        )
                        .unwrap();
                    let start = step as Real * params.dt;
                    impacts.extend(solver.impacts().map(|i| start + i.time));
                }
                // One impact, at 0.607 m / 1.414 m/s = 0.429 s; then back along the blade at
                // e = 0.5 of the speed, where a bounce off the wall would go along y.
                assert_eq!(impacts.len(), 1, "{impacts:?}");
                assert!((impacts[0] - 0.4293).abs() < 1e-3, "{impacts:?}");
                let v = bodies[skate].linvel();
                let off = (v - Vector::new(-1.0, 0.0)).length();
                assert!(off < $skate_bound, "{v:?}");
            }

            #[test]
            fn a_skate_gripping_a_wall_ends_its_impact_without_slip() {
                // The skate's disk (radius 0.1) touches a wall at 45° at 2 m/s along its blade,
                // friction 10: its blade couples the contact's normal and tangent, and the
                // contact sticks through both phases.
                let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
                let skate =
                    bodies.insert(RigidBodyBuilder::dynamic().linvel(Vector::new(2.0, 0.0)));
                let disk = ColliderBuilder::ball(0.1).restitution(0.5).friction(10.0);
                let disk = colliders.insert_with_parent(disk, skate, &mut bodies);
                bodies[skate].recompute_mass_properties_from_colliders(&colliders);
                let facing = Vector::new(-1.0, 1.0).normalize();
                let post = bodies.insert(RigidBodyBuilder::fixed().translation(-facing * 0.1));
                let wall = ColliderBuilder::halfspace($rapier::na::Unit::new_unchecked(facing));
                let wall = wall.restitution(0.5).friction(10.0);
                let wall = colliders.insert_with_parent(wall, post, &mut bodies);
                let mut joints = NonholonomicJointSet::new();
                let knife = joints.insert(KnifeEdge::new(skate, Blade::Fixed(Vector::X)));
                let contacts = ColliderContacts::new(&colliders, [disk], [wall]);
                let mut solver = NonholonomicSolver::new();
                solver
                    .project_with_contacts(
                        &mut joints,
                        &mut bodies,
                        &mut ImpulseJointSet::new(),
                        &contacts,
                    )
                    .unwrap();
                let impact = solver.impacts().next().expect("an impact");
                let b = &bodies[skate];
                let point = impact.point - b.center_of_mass();
                let at = b.linvel() + Vector::new(-point.y, point.x) * b.angvel();
                let slip = at.dot(Vector::new(-facing.y, facing.x));
                assert!(
                    impact.tangent_impulse.abs() > 0.05 * impact.impulse,
                    "{impact:?}"
                );
                assert!(impact.energy_change < 0.0, "{impact:?}");
                assert!(slip.abs() < $grip_bound, "slip {slip:e}");
                assert!(joints.residual(&bodies, knife).unwrap().abs() < $grip_bound);
            }
        }
    };
}

// f64: measured a residual of 2.8e-16 at worst over 600 steps, and the velocity after the
// impact 1.0e-14 off; bounds at about 4× and 10× of those. The gripping skate slips at
// 5.6e-17 m/s after its impact; bound 1e-15, round-off of its 2 m/s.
#[cfg(feature = "f64")]
flavour_tests!(f64, rapier2d_f64, sleigh: 1e-15, skate: 1e-13, grip: 1e-15);

// f32: measured a residual of 6.9e-8 (f32's round-off of O(1) speeds is 6e-8) and the velocity
// after the impact 1.25e-5 off (across the blade, from the contact's f32 geometry); bounds at
// about 15× and 8× of those. The gripping skate: measured 0 slip after its impact; bound 1e-6,
// f32's round-off of its 2 m/s.
#[cfg(feature = "f32")]
flavour_tests!(f32, rapier2d, sleigh: 1e-6, skate: 1e-4, grip: 1e-6);
