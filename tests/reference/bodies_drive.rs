//! Drives and steering in the bodies' reference: a skate pushed along its blade against
//! v = F t / m (and a ramp of force, whose kink the integration restarts at), a car at a
//! constant steering angle on the bicycle model's circle of radius L / tan δ, and a steering
//! schedule held by the steered revolute.

use nalgebra::Vector2;
use nhfork::bodies::{BodiesState, total_energy};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;
use nhfork::scenario::Scenario;

use crate::common::scenario;
use crate::sleigh::times;

/// A car: a chassis (m = 2, I = 0.5) on a rear blade at (−L/2, 0), a front wheel (m = 0.1,
/// I = 0.01) on a revolute at (L/2, 0) with its own blade, L = 1, the wheel at the angle δ₀
/// of the first `steer` row, moving at `speed` along x (projected onto the blades).
pub struct Car<'a> {
    /// The `methods = ...` line, or "".
    pub methods: &'a str,
    /// The steering rows, as TOML.
    pub steer: &'a str,
    /// δ₀: the first steering row's angle.
    pub delta0: f64,
    /// The drive's rows on the chassis's centre, as TOML (no drive when empty).
    pub drive: &'a str,
    pub speed: f64,
    pub duration: f64,
    pub dt: f64,
    /// Extra lines after the scene (tolerances, ...).
    pub rest: &'a str,
}

impl Car<'_> {
    pub fn text(&self) -> String {
        let Self {
            methods,
            steer,
            delta0,
            drive,
            speed,
            duration,
            dt,
            rest,
        } = self;
        let drive = if drive.is_empty() {
            String::new()
        } else {
            format!("[[drive]]\nbody = \"chassis\"\nschedule = {drive}\n\n")
        };
        format!(
            "system = \"bodies\"\nduration = {duration:?}\ndt = {dt:?}\nsample_every = 0.1\n\
             {methods}\n\n\
             [[body]]\nname = \"chassis\"\nmass = 2.0\ninertia = 0.5\nposition = [0.0, 0.0]\n\
             angle = 0.0\nvelocity = [{speed:?}, 0.0]\nomega = 0.0\n\n\
             [[body]]\nname = \"wheel\"\nmass = 0.1\ninertia = 0.01\nposition = [0.5, 0.0]\n\
             angle = {delta0:?}\nvelocity = [{speed:?}, 0.0]\nomega = 0.0\n\n\
             [[knife_edge]]\nbody = \"chassis\"\npoint = [-0.5, 0.0]\nblade = [1.0, 0.0]\n\n\
             [[knife_edge]]\nbody = \"wheel\"\npoint = [0.0, 0.0]\nblade = [1.0, 0.0]\n\n\
             [[revolute]]\nbodies = [\"chassis\", \"wheel\"]\nanchors = [[0.5, 0.0], [0.0, 0.0]]\n\
             steer = {steer}\n\n{drive}{rest}"
        )
    }
}

/// The reference of `s` from its start.
fn reference(s: &Scenario) -> BodiesReference {
    let b = s.bodies();
    BodiesReference::new(b.scene.clone(), &b.start, REFERENCE_TOLERANCE)
}

fn at(r: &mut BodiesReference, t: f64) -> BodiesState {
    r.advance_to(t).unwrap_or_else(|e| panic!("{e:?}"))
}

/// A skate (m = 2) at rest, its blade along x at its centre, pushed along x by `schedule`.
fn skate(schedule: &str) -> Scenario {
    scenario(&format!(
        "system = \"bodies\"\nduration = 3.0\ndt = 0.01\nsample_every = 0.01\n\
         methods = [\"chaplygin\"]\n\n\
         [[body]]\nname = \"skate\"\nmass = 2.0\ninertia = 0.3\nposition = [0.0, 0.0]\n\
         angle = 0.0\nvelocity = [0.0, 0.0]\nomega = 0.0\n\n\
         [[knife_edge]]\nbody = \"skate\"\npoint = [0.0, 0.0]\nblade = [1.0, 0.0]\n\n\
         [[drive]]\nbody = \"skate\"\nschedule = {schedule}\n"
    ))
}

#[test]
fn a_skate_pushed_along_its_blade_speeds_up_at_f_over_m() {
    let (m, f) = (2.0, 0.8);
    let s = skate("[[0.0, 0.8, 0.0, 0.0]]");
    let mut r = reference(&s);
    let (mut worst_v, mut worst_p) = (0.0f64, 0.0f64);
    for t in times(3.0) {
        let b = at(&mut r, t).bodies[0];
        worst_v = worst_v.max((b.velocity - Vector2::new(f * t / m, 0.0)).norm());
        worst_p = worst_p.max((b.position - Vector2::new(0.5 * f * t * t / m, 0.0)).norm());
    }
    // Measured: velocity 1.1e-15, position 3.9e-15: round-off (the motion is a polynomial of
    // degree 2, which DOP853 integrates exactly); bound 2.5× the larger.
    assert!(
        worst_v < 1e-14 && worst_p < 1e-14,
        "{worst_v:e} {worst_p:e}"
    );
}

#[test]
fn a_ramp_of_force_is_integrated_exactly_on_each_side_of_its_kink() {
    // F(t) = F t for t < 1, then F: v = F t²/(2m), x = F t³/(6m) before; after,
    // v = F/(2m) + F (t − 1)/m, x = F/(6m) + F (t − 1)/(2m) + F (t − 1)²/(2m).
    let (m, f) = (2.0, 0.8);
    let s = skate("[[0.0, 0.0, 0.0, 0.0], [1.0, 0.8, 0.0, 0.0]]");
    let mut r = reference(&s);
    let (mut worst_v, mut worst_p) = (0.0f64, 0.0f64);
    for t in times(3.0) {
        let b = at(&mut r, t).bodies[0];
        let (v, x) = if t < 1.0 {
            (f * t * t / (2.0 * m), f * t.powi(3) / (6.0 * m))
        } else {
            let u = t - 1.0;
            let v = f / (2.0 * m) + f * u / m;
            (v, f / (6.0 * m) + f * u / (2.0 * m) + f * u * u / (2.0 * m))
        };
        worst_v = worst_v.max((b.velocity - Vector2::new(v, 0.0)).norm());
        worst_p = worst_p.max((b.position - Vector2::new(x, 0.0)).norm());
    }
    // Measured: velocity 1.8e-15, position 4.2e-15: round-off, the motion being a polynomial
    // on each side of the kink, where the integration restarts; bound 2.4× the larger.
    assert!(
        worst_v < 1e-14 && worst_p < 1e-14,
        "{worst_v:e} {worst_p:e}"
    );
}

/// The chassis's rear blade point.
fn rear(s: &BodiesState) -> Vector2<f64> {
    s.bodies[0].point(Vector2::new(-0.5, 0.0))
}

#[test]
fn a_car_at_a_constant_steering_angle_runs_on_the_circle_of_radius_l_over_tan_delta() {
    let delta: f64 = 0.3;
    let text = Car {
        methods: "methods = [\"chaplygin\"]",
        steer: &format!("[[0.0, {delta:?}]]"),
        delta0: delta,
        drive: "",
        speed: 1.0,
        duration: 10.0,
        dt: 0.01,
        rest: "",
    }
    .text();
    let s = scenario(&text);
    let mut r = reference(&s);
    let start = &s.bodies().start;
    let radius = 1.0 / delta.tan();
    // The rear point starts at (−0.5, 0) heading along x; the car turns left about this.
    let centre = rear(start) + Vector2::new(0.0, radius);
    let speed = start.bodies[0]
        .point_velocity(Vector2::new(-0.5, 0.0))
        .norm();
    let e0 = total_energy(&s.bodies().scene, start);
    let (mut worst_r, mut worst_w, mut worst_e) = (0.0f64, 0.0f64, 0.0f64);
    for t in times(10.0) {
        let st = at(&mut r, t);
        worst_r = worst_r.max(((rear(&st) - centre).norm() - radius).abs());
        worst_w = worst_w.max((st.bodies[0].omega - speed / radius).abs());
        worst_e = worst_e.max((total_energy(&s.bodies().scene, &st) - e0).abs());
    }
    // The circle is covered about half (ω = 0.31 rad/s over 10 s). Measured at the reference's
    // tolerance 1e-12: radius 6.7e-12, ω 5.3e-13, energy 1.3e-12 (a steering at rest does no
    // work); bounds 3× those.
    assert!(worst_r < 2e-11, "radius off by {worst_r:e}");
    assert!(
        worst_w < 2e-12 && worst_e < 4e-12,
        "{worst_w:e} {worst_e:e}"
    );
    assert!(speed > 0.9, "the projection kept the car moving: {speed}");
}

#[test]
fn a_steering_schedule_is_held_by_the_steered_revolute() {
    let steer = "[[0.0, 0.0], [1.0, 0.4], [2.0, -0.4], [3.0, 0.0]]";
    let text = Car {
        methods: "methods = [\"chaplygin\"]",
        steer,
        delta0: 0.0,
        drive: "[[0.0, 1.0, 0.0, 0.0], [2.0, 0.0, 0.0, 0.0]]",
        speed: 1.0,
        duration: 4.0,
        dt: 0.01,
        rest: "",
    }
    .text();
    let s = scenario(&text);
    let steering = s.bodies().scene.steerings()[0].clone();
    let mut r = reference(&s);
    let (mut worst_angle, mut worst_rate) = (0.0f64, 0.0f64);
    for t in times(4.0) {
        let st = at(&mut r, t);
        let [c, w] = [st.bodies[0], st.bodies[1]];
        let wanted = steering.at(t);
        worst_angle = worst_angle.max((w.angle - c.angle - wanted.angle).abs());
        worst_rate = worst_rate.max((w.omega - c.omega - wanted.rate).abs());
    }
    // The angle is held at velocity level: its error is the integration's. Measured: angle
    // 3.2e-15, rate 4.7e-15; bounds ×20.
    assert!(
        worst_angle < 1e-13 && worst_rate < 1e-13,
        "{worst_angle:e} {worst_rate:e}"
    );
    // The drive did work: the car is faster than it started (measured 1.47 from 1.0).
    let end = at(&mut r, 4.0);
    assert!(end.bodies[0].velocity.norm() > 1.4, "{:?}", end.bodies[0]);
}
