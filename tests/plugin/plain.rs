//! The fast path for plain groups (one or two bodies, one or two knife edges without a force
//! limit, no rapier joint or contact) against the general path, in each flavour: the same
//! worlds with every blade given the largest finite `max_lateral_force` take the general path
//! (a blade with a limit is not plain; an infinite one is no limit) and, the limit never
//! reached, its arithmetic is the plain knife edge's. Bit for bit over 300 steps of both integrators: a fork (two bodies, each
//! blade set by the other's position: J M⁻¹ Jᵀ diagonal, Newton's Jacobian not), a sleigh
//! with an offset blade (one body, one row, turning) and a cart of two blades on one body
//! (a full 2 × 2 Cholesky factor).

macro_rules! plain_tests {
    ($flavour:ident) => {
        mod $flavour {
            use nhfork::joints::$flavour::prelude::*;

            /// Every body's pose and velocity and every joint's impulse, as bits.
            type Trace = Vec<u64>;

            fn body(world: &mut PhysicsWorld, at: Vector, v: Vector, w: Real) -> RigidBodyHandle {
                let mass = MassProperties::new(Vector::new(0.05, -0.02), 1.3, 0.2);
                world.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(at)
                        .linvel(v)
                        .angvel(w)
                        .additional_mass_properties(mass),
                )
            }

            /// The three plain groups, each blade limited at `limit` if it is given.
            fn world(limit: Option<Real>) -> (PhysicsWorld, NonholonomicJointSet) {
                let mut world = PhysicsWorld::default();
                world.gravity = Vector::ZERO;
                let mut joints = NonholonomicJointSet::new();
                let add = |joints: &mut NonholonomicJointSet, k: KnifeEdge| {
                    joints.insert(match limit {
                        Some(f) => k.max_lateral_force(f),
                        None => k,
                    });
                };
                let m1 = body(
                    &mut world,
                    Vector::new(-0.5, -0.5),
                    Vector::new(0.7, 0.1),
                    0.0,
                );
                let m2 = body(
                    &mut world,
                    Vector::new(0.5, -0.4),
                    Vector::new(-0.2, 0.9),
                    0.0,
                );
                add(&mut joints, KnifeEdge::new(m1, Blade::AcrossLineTo(m2)));
                add(&mut joints, KnifeEdge::new(m2, Blade::AlongLineTo(m1)));
                let sleigh = body(
                    &mut world,
                    Vector::new(3.0, 0.0),
                    Vector::new(1.0, 0.3),
                    0.8,
                );
                let blade = KnifeEdge::new(sleigh, Blade::Fixed(Vector::X));
                add(&mut joints, blade.local_point(Vector::new(-0.4, 0.1)));
                world.bodies[sleigh].add_force(Vector::new(0.2, -0.1), true);
                let cart = body(
                    &mut world,
                    Vector::new(0.0, 3.0),
                    Vector::new(0.4, -0.6),
                    -0.5,
                );
                let front = KnifeEdge::new(cart, Blade::Fixed(Vector::X));
                add(&mut joints, front.local_point(Vector::new(0.5, 0.0)));
                let back = KnifeEdge::new(cart, Blade::Fixed(Vector::new(1.0, 1.0)));
                add(&mut joints, back.local_point(Vector::new(-0.5, 0.0)));
                (world, joints)
            }

            fn run(integrator: Integrator, limit: Option<Real>) -> Trace {
                let (mut world, mut joints) = world(limit);
                let mut solver = NonholonomicSolver::with_integrator(integrator);
                world.integration_parameters.dt = 1.0 / 60.0;
                let mut trace = Trace::new();
                for _ in 0..300 {
                    solver.step_world(&mut joints, &mut world, &()).unwrap();
                    for (_, b) in world.bodies.iter() {
                        let (p, v) = (b.translation(), b.linvel());
                        let r = b.rotation();
                        for x in [p.x, p.y, r.cos(), r.sin(), v.x, v.y, b.angvel()] {
                            trace.push(f64::from(x).to_bits());
                        }
                    }
                    for (_, j) in joints.iter() {
                        let i = j.impulse();
                        for x in [
                            i.linear1.x,
                            i.linear1.y,
                            i.angular1,
                            i.linear2.x,
                            i.linear2.y,
                        ] {
                            trace.push(f64::from(x).to_bits());
                        }
                    }
                }
                trace
            }

            #[test]
            fn plain_groups_step_bit_for_bit_as_the_general_path() {
                let fast = run(Integrator::Geometric, None);
                let general = run(Integrator::Geometric, Some(Real::MAX));
                assert_eq!(fast.len(), general.len());
                let first = fast.iter().zip(&general).position(|(a, b)| a != b);
                assert_eq!(first, None, "the paths part at entry {first:?}");
            }

            #[test]
            fn plain_groups_project_as_the_general_path_to_round_off() {
                // The general path projects a limited blade within its limit by its own
                // sequence (`project_within_limits`), so the projection is compared to
                // round-off, not to the bit (the old general path without limits is the fast
                // path's to the bit: the committed results records hold the scenes to it).
                // Measured 4.4e-16 of the figure (f64) and 0 (f32) at worst; bound 1e-14.
                let fast = run(Integrator::Projection, None);
                let general = run(Integrator::Projection, Some(Real::MAX));
                let worst = (fast.iter().zip(&general))
                    .map(|(a, b)| {
                        let (a, b) = (f64::from_bits(*a), f64::from_bits(*b));
                        (a - b).abs() / a.abs().max(b.abs()).max(1.0)
                    })
                    .fold(0.0f64, f64::max);
                eprintln!("projection: worst relative difference {worst:.2e}");
                assert!(worst < 1e-14, "{worst:e}");
            }

            /// A sleigh sliding almost straight across its blade, 1e-9 of its speed along
            /// it, the blade at its centre of mass: the projection takes nearly all its
            /// velocity, and its first solve's round-off, ε |v| ≈ 4e-16 m/s, is 4e-7 of the
            /// 1e-9 m/s left, beyond the second solve's share (1e-9; issue 22's near-rest
            /// fix), which the fast path must then make too. The residual after one step, as
            /// a share of the speed left.
            fn across_share() -> f64 {
                let mut world = PhysicsWorld::default();
                world.gravity = Vector::ZERO;
                world.integration_parameters.dt = 1.0 / 60.0;
                let (along, across) = (Vector::new(0.8, 0.6), Vector::new(-0.6, 0.8));
                let v = across * 1.7 + along * 1e-9;
                let sleigh = body(&mut world, Vector::ZERO, v, 0.0);
                let blade = KnifeEdge::new(sleigh, Blade::Fixed(along));
                let mut joints = NonholonomicJointSet::new();
                let h = joints.insert(blade.local_point(Vector::new(0.05, -0.02)));
                let mut solver = NonholonomicSolver::with_integrator(Integrator::Projection);
                solver.step_world(&mut joints, &mut world, &()).unwrap();
                let speed = f64::from(world.bodies[sleigh].linvel().length());
                let r = f64::from(joints.residual(&world.bodies, h).unwrap());
                r.abs() / speed
            }

            #[test]
            fn a_sleigh_across_its_blade_is_solved_twice_on_the_fast_path() {
                // f64: measured 1.0e-16 with the second solve, 3.1e-7 without it (the fast
                // path's second solve removed by hand); bound 1e-12. f32: rapier stores the
                // velocity in f32, whose rounding (measured 4.4e-8) hides the solve's: the
                // bound, 1e-6, holds only the solve's gross failures there.
                let share = across_share();
                eprintln!("across the blade: residual {share:.2e} of the speed left");
                let bound = if size_of::<Real>() == 8 { 1e-12 } else { 1e-6 };
                assert!(share < bound, "{share:e}");
            }

            #[test]
            fn the_worlds_move_and_their_blades_hold() {
                // Not a world at rest (where any two paths agree): every body moves and turns,
                // and the blades work (an impulse on every joint). Fails if the comparison
                // above is vacuous.
                for integrator in [Integrator::Projection, Integrator::Geometric] {
                    let (mut world, mut joints) = world(None);
                    let mut solver = NonholonomicSolver::with_integrator(integrator);
                    world.integration_parameters.dt = 1.0 / 60.0;
                    solver.step_world(&mut joints, &mut world, &()).unwrap();
                    for (_, j) in joints.iter() {
                        let i = j.impulse();
                        assert!(i.linear1.length() > 1e-6, "{integrator:?}: {i:?}");
                    }
                    for (h, _) in joints.iter() {
                        let r = joints.residual(&world.bodies, h).unwrap();
                        // Measured at most 4.4e-16 (f64) and 6e-8 (f32); bound 1e-5 for f32's
                        // ulp of O(1) speeds, and the f64 figure is far below it too.
                        assert!(r.abs() < 1e-5, "{integrator:?}: {r}");
                    }
                }
            }
        }
    };
}

#[cfg(feature = "f64")]
plain_tests!(f64);
#[cfg(feature = "f32")]
plain_tests!(f32);
