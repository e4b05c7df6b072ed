//! The Chaplygin sleigh as one rapier body with a knife edge, stepped by the plugin.

use nalgebra::Vector2;
use nhfork::joints::f64::prelude::*;
use nhfork::sleigh::{
    SleighForces, SleighInitial, SleighParams, SleighState, residual, total_energy,
};

/// The sleigh of the scenario schema: m = 1, I = 0.2, blade point p = (−0.5, 0), blade along x.
fn params() -> SleighParams {
    SleighParams::new(1.0, 0.2, Vector2::new(-0.5, 0.0), Vector2::new(1.0, 0.0)).unwrap()
}

/// At the origin, the blade point sliding forward at 1, turning at 0.5.
const INITIAL: SleighInitial = SleighInitial {
    x: 0.0,
    y: 0.0,
    theta: 0.0,
    speed: 1.0,
    omega: 0.5,
};

/// One sleigh body in a world of its own, its knife edge in a joint set.
struct World {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: NonholonomicJointSet,
    solver: NonholonomicSolver,
    sleigh: RigidBodyHandle,
    knife: NonholonomicJointHandle,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl World {
    fn new(p: &SleighParams, start: &SleighState, dt: f64) -> Self {
        let mut bodies = RigidBodySet::new();
        let colliders = ColliderSet::new();
        let sleigh = bodies.insert(
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::new(Vector::ZERO, p.mass, p.inertia))
                .translation(Vector::new(start.x, start.y))
                .rotation(start.theta)
                .linvel(Vector::new(start.vx, start.vy))
                .angvel(start.omega)
                .can_sleep(false),
        );
        bodies[sleigh].recompute_mass_properties_from_colliders(&colliders);
        let mut joints = NonholonomicJointSet::new();
        let point = Vector::new(p.blade_point.x, p.blade_point.y);
        let blade = Blade::Fixed(Vector::new(p.blade.x, p.blade.y));
        let knife = joints.insert(KnifeEdge::new(sleigh, blade).local_point(point));
        Self {
            bodies,
            colliders,
            joints,
            solver: NonholonomicSolver::new(),
            sleigh,
            knife,
            params: IntegrationParameters {
                dt,
                ..Default::default()
            },
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One step of rapier and the joints together.
    fn step(&mut self) -> Result<(), NonholonomicError> {
        let params = self.params;
        self.solver.step(
            &mut self.joints,
            &mut self.bodies,
            &mut self.impulse_joints,
            &params,
            Vector::ZERO,
            &(),
            |bodies, impulse_joints, gravity| {
                self.pipeline.step(
                    gravity,
                    &params,
                    &mut self.islands,
                    &mut self.broad_phase,
                    &mut self.narrow_phase,
                    bodies,
                    &mut self.colliders,
                    impulse_joints,
                    &mut self.multibody_joints,
                    &mut self.soft_bodies,
                    &mut self.ccd,
                    &(),
                    &(),
                );
            },
        )
    }

    /// The body as the sleigh model's state.
    fn state(&self) -> SleighState {
        let b = &self.bodies[self.sleigh];
        let (c, v) = (b.translation(), b.linvel());
        SleighState {
            x: c.x,
            y: c.y,
            theta: b.rotation().angle(),
            vx: v.x,
            vy: v.y,
            omega: b.angvel(),
        }
    }
}

#[test]
fn the_plugins_sleigh_keeps_its_knife_edge_and_nearly_its_energy() {
    let (p, none) = (params(), SleighForces::default());
    let start = INITIAL.to_state(&p);
    let mut world = World::new(&p, &start, 1.0 / 60.0);
    let e0 = total_energy(&p, &none, &start);
    let (mut worst_residual, mut worst_energy, mut worst_agreement) = (0.0f64, 0.0f64, 0.0f64);
    let mut u = start.forward_speed(&p);
    for _ in 0..600 {
        world.step().unwrap();
        let s = world.state();
        worst_residual = worst_residual.max(residual(&p, &s).abs());
        worst_energy = worst_energy.max((total_energy(&p, &none, &s) - e0).abs());
        // The model's residual and the plugin's are the same constraint.
        let plugin = world.joints.residual(&world.bodies, world.knife).unwrap();
        worst_agreement = worst_agreement.max((plugin - residual(&p, &s)).abs());
        // u̇ = a ω² with a = 0.5 > 0: C speeds up along the blade at every step.
        let next = s.forward_speed(&p);
        assert!(next > u, "{next} after {u}");
        u = next;
    }
    // Measured over 600 steps of 1/60: residual 1.2e-16, energy drift 4.0e-6 (E0 = 0.556: the
    // step imposes no energy, so this drift is its own), plugin against model residual 8.3e-17.
    assert!(worst_residual < 6e-16, "{worst_residual:e}");
    assert!(worst_energy < 1.2e-5, "{worst_energy:e}");
    assert!(worst_agreement < 3e-16, "{worst_agreement:e}");
}

/// The largest distance of the plugin's centre of mass from the closed form's over t ∈ [0, 10].
#[cfg(feature = "reference")]
fn max_position_error(dt: f64) -> f64 {
    use nhfork::sleigh::SleighClosedForm;
    let p = params();
    let mut exact = SleighClosedForm::new(p, SleighForces::default(), &INITIAL).unwrap();
    let mut world = World::new(&p, &INITIAL.to_state(&p), dt);
    let steps = (10.0 / dt).round() as usize;
    (1..=steps)
        .map(|k| {
            world.step().unwrap();
            (world.state().position() - exact.advance_to(k as f64 * dt).position()).norm()
        })
        .fold(0.0, f64::max)
}

#[test]
#[cfg(feature = "reference")]
fn the_plugins_sleigh_follows_the_closed_form_to_second_order() {
    let (coarse, fine) = (
        max_position_error(1.0 / 60.0),
        max_position_error(1.0 / 120.0),
    );
    let order = (coarse / fine).log2();
    // Measured: 3.94e-5 at dt = 1/60, 9.86e-6 at 1/120, order 1.9999977.
    assert!(coarse < 1.2e-4, "{coarse:e}");
    assert!(
        (order - 2.0).abs() < 1e-5,
        "order {order} ({coarse:e}, {fine:e})"
    );
}
