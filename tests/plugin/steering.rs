//! A steered wheel: a rapier revolute whose angle a position motor sets, which the plugin
//! holds exactly as a rheonomic constraint (angle = δ, rate = the motor's target velocity).
//! A car is a chassis on a rear knife edge and a front wheel on a steered revolute with a
//! knife edge of its own: the bicycle model.

use nhfork::joints::f64::prelude::*;

/// The wheelbase, the chassis' and the wheel's mass and inertia.
const L: f64 = 1.2;

struct Car {
    world: PhysicsWorld,
    joints: NonholonomicJointSet,
    chassis: RigidBodyHandle,
    wheel: RigidBodyHandle,
    steer: ImpulseJointHandle,
}

/// A car at the origin heading along x, its rear axle at x = −L/2 moving at `speed` on a
/// circle for the steering angle `delta`, stepped at 1/`rate` s.
fn car(delta: f64, speed: f64, rate: f64) -> Car {
    let mut world = super::world::empty(Vector::ZERO, rate);
    let omega = speed * delta.tan() / L;
    let body = |x: f64, vy: f64, m: f64, i: f64| {
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, 0.0))
            .rotation(if x > 0.0 { delta } else { 0.0 })
            .additional_mass_properties(MassProperties::new(Vector::ZERO, m, i))
            .linvel(Vector::new(speed, vy))
            .angvel(omega)
            .can_sleep(false)
    };
    let chassis = world.bodies.insert(body(0.0, omega * L / 2.0, 4.0, 0.8));
    let wheel = world.bodies.insert(body(L / 2.0, omega * L, 0.2, 0.01));
    for b in [chassis, wheel] {
        world.bodies[b].recompute_mass_properties_from_colliders(&world.colliders);
    }
    let hinge = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(L / 2.0, 0.0))
        .motor_position(delta, 1e4, 0.0);
    let steer = world.impulse_joints.insert(chassis, wheel, hinge, true);
    let mut joints = NonholonomicJointSet::new();
    let rear =
        KnifeEdge::new(chassis, Blade::Fixed(Vector::X)).local_point(Vector::new(-L / 2.0, 0.0));
    joints.insert(rear);
    joints.insert(KnifeEdge::new(wheel, Blade::Fixed(Vector::X)));
    Car {
        world,
        joints,
        chassis,
        wheel,
        steer,
    }
}

impl Car {
    fn rear_axle(&self) -> Vector {
        let b = &self.world.bodies[self.chassis];
        b.position() * Vector::new(-L / 2.0, 0.0)
    }

    fn steering_angle(&self) -> f64 {
        let (c, w) = (
            &self.world.bodies[self.chassis],
            &self.world.bodies[self.wheel],
        );
        (c.rotation().inverse() * *w.rotation()).angle()
    }
}

/// At a constant δ the rear axle goes round the circle of radius L / tan δ about the point
/// L / tan δ to its left, at second order in dt.
#[test]
fn a_car_at_a_constant_steering_angle_follows_the_bicycle_models_circle() {
    let delta = 0.35;
    let radius = L / delta.tan();
    let off_circle = |rate: f64| {
        let mut car = car(delta, 2.0, rate);
        let centre = Vector::new(-L / 2.0, radius);
        let mut solver = NonholonomicSolver::new();
        let mut worst = 0.0f64;
        for _ in 0..(6.0 * rate) as usize {
            solver
                .step_world(&mut car.joints, &mut car.world, &())
                .unwrap();
            worst = worst.max(((car.rear_axle() - centre).length() - radius).abs());
            // The plugin holds the angle (imposed: the step's end solves for it).
            assert!((car.steering_angle() - delta).abs() < 1e-12);
        }
        assert!(car.joints.max_residual(&car.world.bodies) < 1e-12);
        worst
    };
    let (coarse, fine) = (off_circle(60.0), off_circle(120.0));
    // Measured: 2.91e-5 m off the 3.29 m circle over 6 s at 1/60, 7.27e-6 at 1/120, 1.82e-6
    // at 1/240 (ratios 4.00, 4.00).
    assert!(coarse < 6e-5, "{coarse:e}");
    assert!(coarse / fine > 3.8, "{coarse:e} {fine:e}");
}

/// The motor's target set each frame, δ(t) = 0.4 sin t, with its rate δ̇ as the target
/// velocity: the run converges at second order (against dt = 1/960).
#[test]
fn a_steering_schedule_set_each_frame_converges_at_second_order() {
    let run = |rate: f64| {
        let mut car = car(0.0, 2.0, rate);
        let mut solver = NonholonomicSolver::new();
        let h = 1.0 / rate;
        for n in 1..=(4.0 * rate) as usize {
            let t = n as f64 * h;
            let joint = car.world.impulse_joints.get_mut(car.steer, true).unwrap();
            joint
                .data
                .set_motor(JointAxis::AngX, 0.4 * t.sin(), 0.4 * t.cos(), 1e4, 0.0);
            solver
                .step_world(&mut car.joints, &mut car.world, &())
                .unwrap();
            assert!((car.steering_angle() - 0.4 * t.sin()).abs() < 1e-12);
            // The velocities shown steer at the target's rate (imposed by the end's projection;
            // the drift takes the step's own, so the trajectory is the same without it).
            let spin = |b: RigidBodyHandle| car.world.bodies[b].angvel();
            assert!((spin(car.wheel) - spin(car.chassis) - 0.4 * t.cos()).abs() < 1e-12);
        }
        car.rear_axle()
    };
    let truth = run(960.0);
    let errors: Vec<f64> = [60.0, 120.0, 240.0]
        .map(|r| (run(r) - truth).length())
        .to_vec();
    // Measured: 1.51e-4, 3.90e-5, 1.02e-5 m (ratios 3.86, 3.82).
    assert!(errors[0] < 3e-4, "{errors:?}");
    assert!(
        errors[0] / errors[1] > 3.5 && errors[1] / errors[2] > 3.5,
        "{errors:?}"
    );
}

fn kinetic_energy(car: &Car) -> f64 {
    let (c, w) = (&car.world.bodies[car.chassis], &car.world.bodies[car.wheel]);
    0.5 * (4.0 * c.linvel().length_squared() + 0.8 * c.angvel().powi(2))
        + 0.5 * (0.2 * w.linvel().length_squared() + 0.01 * w.angvel().powi(2))
}

/// The car coasting after the wheel turned by 0.35 rad: in one frame (a key pressed), or
/// ramped over 15 frames; the energy gained in the turn, and the relative drift over the
/// next 10 s.
fn turn_then_coast(frames: usize) -> (f64, f64) {
    let mut car = car(0.0, 2.0, 60.0);
    let mut solver = NonholonomicSolver::new();
    let before = kinetic_energy(&car);
    let ramp = if frames > 1 {
        0.35 * 60.0 / frames as f64
    } else {
        0.0
    };
    for k in 1..=frames + 1 {
        let (angle, rate) = if k <= frames {
            (0.35 * k as f64 / frames as f64, ramp)
        } else {
            (0.35, 0.0)
        };
        let joint = car.world.impulse_joints.get_mut(car.steer, true).unwrap();
        joint.data.set_motor(JointAxis::AngX, angle, rate, 1e4, 0.0);
        solver
            .step_world(&mut car.joints, &mut car.world, &())
            .unwrap();
    }
    let after = kinetic_energy(&car);
    for _ in 0..600 {
        solver
            .step_world(&mut car.joints, &mut car.world, &())
            .unwrap();
    }
    (after / before - 1.0, kinetic_energy(&car) / after - 1.0)
}

/// The turn is closed within its frames, as the wheel turning at that rate, and the steering
/// does work on the car (as on a roller racer, which steering alone propels): a turn in one
/// frame gains energy; ramped, far less. Either way the car then coasts round its circle with
/// its energy kept.
#[test]
fn a_turn_of_the_wheel_does_work_once_and_the_car_coasts_on() {
    let (sudden, coast) = turn_then_coast(1);
    let (ramped, ramped_coast) = turn_then_coast(15);
    // Measured: +8.87 % in one frame, +0.13 % over 15 frames (0.25 s); then drifts of
    // 4.2e-6 and 3.7e-6 over 10 s.
    assert!(sudden > 0.0 && ramped.abs() < 4e-3, "{sudden:e} {ramped:e}");
    assert!(
        coast.abs() < 1e-5 && ramped_coast.abs() < 1e-5,
        "{coast:e} {ramped_coast:e}"
    );
}
