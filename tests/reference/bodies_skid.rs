//! Blades that skid in the bodies' reference: a skate launched sideways and a skate turning in
//! gravity against their closed forms, each change of mode located where the law puts it, and
//! the energy a skidding sleigh loses against the friction's work.

use nalgebra::{Complex, Vector2};
use nhfork::bodies::{BladeMode, BodiesState, accelerations_skidding, holding, total_energy};
use nhfork::reference::REFERENCE_TOLERANCE;
use nhfork::reference::bodies::BodiesReference;
use nhfork::reference::bounce::IMPACT_TIME_TOLERANCE;
use nhfork::scenario::Scenario;

use crate::common::scenario;
use crate::sleigh::times;

/// A bodies scene of one body `skate` at the origin heading along x, moving at `velocity`
/// and turning at `omega`, its blade along x at `point` with the limit `limit`, in `gravity`,
/// over `duration`.
pub struct Skate {
    pub mass: f64,
    pub inertia: f64,
    pub point: [f64; 2],
    pub velocity: [f64; 2],
    pub omega: f64,
    pub limit: f64,
    pub gravity: [f64; 2],
    pub duration: f64,
}

impl Default for Skate {
    /// m = 1, I = 0.2, the blade at the centre, moving at (1, 0), F = 1, no gravity, for 2 s.
    fn default() -> Self {
        Self {
            mass: 1.0,
            inertia: 0.2,
            point: [0.0, 0.0],
            velocity: [1.0, 0.0],
            omega: 0.0,
            limit: 1.0,
            gravity: [0.0, 0.0],
            duration: 2.0,
        }
    }
}

impl Skate {
    /// The scenario file (`chaplygin` alone, dt = 0.01, sampled every 0.01 s).
    pub fn text(&self) -> String {
        let Self {
            mass,
            inertia,
            point,
            velocity,
            omega,
            limit,
            gravity,
            duration,
        } = self;
        format!(
            "system = \"bodies\"\nduration = {duration:?}\ndt = 0.01\nsample_every = 0.01\n\
             methods = [\"chaplygin\"]\n\n\
             [[body]]\nname = \"skate\"\nmass = {mass:?}\ninertia = {inertia:?}\n\
             position = [0.0, 0.0]\nangle = 0.0\nvelocity = {velocity:?}\nomega = {omega:?}\n\n\
             [[knife_edge]]\nbody = \"skate\"\npoint = {point:?}\nblade = [1.0, 0.0]\n\
             max_lateral_force = {limit:?}\n\n\
             [forces]\ngravity = {gravity:?}\n"
        )
    }
}

/// The reference of `s` from its (unprojected: the blade is limited) start.
fn reference(s: &Scenario) -> BodiesReference {
    let b = s.bodies();
    BodiesReference::new(b.scene.clone(), &b.start, REFERENCE_TOLERANCE)
}

/// The skate's centre and velocity at `t`.
fn centre(r: &mut BodiesReference, t: f64) -> (Vector2<f64>, Vector2<f64>, BodiesState) {
    let s = r.advance_to(t).unwrap_or_else(|e| panic!("{e:?}"));
    (s.bodies[0].position, s.bodies[0].velocity, s)
}

/// m = 2, F = 0.5, launched at (1, 0.81) with its blade along x at its centre: across the
/// blade it slows at F/m and stops at t = m v₀/F = 3.24 s, then holds (no force asks more).
#[test]
fn a_skate_launched_sideways_slows_at_the_limit_over_its_mass_and_stops_at_m_v0_over_f() {
    let (m, f, vy0) = (2.0, 0.5, 0.81);
    let s = scenario(
        &Skate {
            mass: m,
            inertia: 0.3,
            velocity: [1.0, vy0],
            limit: f,
            duration: 5.0,
            ..Skate::default()
        }
        .text(),
    );
    // The start is not projected: the blade's slip stays, and it skids.
    assert_eq!(s.bodies().start.bodies[0].velocity, Vector2::new(1.0, vy0));
    let mut r = reference(&s);
    assert_eq!(r.blade_modes(), [BladeMode::Skidding { slip: 1.0 }]);
    let stop = m * vy0 / f;
    let (mut worst_v, mut worst_p) = (0.0f64, 0.0f64);
    for t in times(5.0) {
        let (p, v, _) = centre(&mut r, t);
        let tau = t.min(stop);
        let vy = vy0 - f / m * tau;
        let y = vy0 * tau - 0.5 * f / m * tau * tau;
        worst_v = worst_v.max((v - Vector2::new(1.0, vy)).norm());
        worst_p = worst_p.max((p - Vector2::new(t, y)).norm());
        if (t - stop).abs() > 1e-9 {
            assert_eq!(r.skidding().is_empty(), t > stop, "t = {t}");
        }
    }
    // Measured: velocity 3.5e-15, position 9.7e-15: round-off, the motion being a polynomial
    // of degree 2 on each side of the stop, which DOP853 integrates exactly.
    assert!(
        worst_v < 1e-13 && worst_p < 1e-13,
        "{worst_v:e} {worst_p:e}"
    );
    let [change] = r.blade_changes() else {
        panic!("{:?}", r.blade_changes());
    };
    assert_eq!(
        (change.from, change.to),
        (BladeMode::Skidding { slip: 1.0 }, BladeMode::Holding)
    );
    // Measured: the bracket [3.24 − 4.4e-14, 3.24 + 1.7e-14].
    let [lo, hi] = change.bracket;
    assert!(
        hi - lo <= IMPACT_TIME_TOLERANCE && (hi - stop).abs() < 1e-13,
        "{lo} {hi}"
    );
}

/// A skate whose blade sits at its centre turns at a constant ω (the blade's force has no
/// moment), heading θ = ω t, and gravity G speeds it up. In complex numbers (e = e^{iθ},
/// n = i e), holding, its speed is u = u₀ + (G_x sin ω t + G_y (1 − cos ω t))/ω and its blade
/// needs λ = m (u ω − G · n) = m (u₀ ω + 2 G_x sin ω t + G_y (1 − 2 cos ω t)); skidding from
/// t* under the force f n (f = F, the way λ pushed), m V̇ = m G + f i e^{iωt}, so
/// V = V* + G (t − t*) + f/(m ω) (e^{iωt} − e^{iωt*}).
struct TurningSkate {
    m: f64,
    omega: f64,
    u0: f64,
    gravity: Complex<f64>,
    limit: f64,
}

fn cis(x: f64) -> Complex<f64> {
    Complex::new(x.cos(), x.sin())
}

impl TurningSkate {
    /// The lateral force the blade needs while it holds.
    fn needed(&self, t: f64) -> f64 {
        let (w, g) = (self.omega, self.gravity);
        self.m * (self.u0 * w + 2.0 * g.re * (w * t).sin() + g.im * (1.0 - 2.0 * (w * t).cos()))
    }

    /// Where the force needed first reaches F, by bisection on [0, π/2ω] (it rises there).
    fn onset(&self) -> f64 {
        let (mut lo, mut hi) = (0.0, 0.5 * std::f64::consts::PI / self.omega);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if self.needed(mid) < self.limit {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    /// (position, velocity) of the centre while holding, from the origin.
    fn holding(&self, t: f64) -> (Complex<f64>, Complex<f64>) {
        let (w, i, g) = (self.omega, Complex::i(), self.gravity);
        let u = self.u0 + (g.re * (w * t).sin() + g.im * (1.0 - (w * t).cos())) / w;
        let (one, two) = (
            (cis(w * t) - 1.0) / (i * w),
            (cis(2.0 * w * t) - 1.0) / (2.0 * i * w),
        );
        let sine = (two - t) / (2.0 * i);
        let cosine = 0.5 * (two + t);
        let x = self.u0 * one + g.re / w * sine + g.im / w * (one - cosine);
        (x, u * cis(w * t))
    }

    /// (position, velocity) of the centre while skidding from the onset on.
    fn skidding(&self, t: f64) -> (Complex<f64>, Complex<f64>) {
        let (w, i, g, ts) = (self.omega, Complex::i(), self.gravity, self.onset());
        let (x0, v0) = self.holding(ts);
        let (d, k, turn) = (t - ts, self.limit / (self.m * w), cis(w * t) - cis(w * ts));
        let v = v0 + g * d + k * turn;
        let x = x0 + v0 * d + 0.5 * g * d * d + k * (turn / (i * w) - cis(w * ts) * d);
        (x, v)
    }
}

/// m = 1, ω = 1, u₀ = 1 and G of 1 along the heading the skate has at t = π/6, F = 1.5: the
/// force it needs rises to F there, where G has no part across the blade, so that the whole
/// force is m v ω (v = 1.5). It skids from there.
#[test]
fn a_skate_turning_at_rising_speed_skids_where_m_v_omega_reaches_the_limit() {
    let phi = std::f64::consts::FRAC_PI_6;
    let k = TurningSkate {
        m: 1.0,
        omega: 1.0,
        u0: 1.0,
        gravity: cis(phi),
        limit: 1.5,
    };
    let g = [k.gravity.re, k.gravity.im];
    let text = Skate {
        mass: k.m,
        velocity: [k.u0, 0.0],
        omega: k.omega,
        limit: k.limit,
        gravity: g,
        ..Skate::default()
    }
    .text();
    let s = scenario(&text);
    let mut r = reference(&s);
    let onset = k.onset();
    let (mut worst_p, mut worst_v) = (0.0f64, 0.0f64);
    for t in times(2.0) {
        let (p, v, _) = centre(&mut r, t);
        let (xp, xv) = if t < onset {
            k.holding(t)
        } else {
            k.skidding(t)
        };
        worst_p = worst_p.max((p - Vector2::new(xp.re, xp.im)).norm());
        worst_v = worst_v.max((v - Vector2::new(xv.re, xv.im)).norm());
        assert_eq!(r.skidding().is_empty(), t < onset, "t = {t}");
    }
    // Measured 1.07e-11 m and 4.7e-12 m/s over 2 s: DOP853 at rtol = atol = 1e-12.
    assert!(
        worst_p < 3.3e-11 && worst_v < 1.5e-11,
        "{worst_p:e} {worst_v:e}"
    );
    let [change] = r.blade_changes() else {
        panic!("{:?}", r.blade_changes());
    };
    let to = BladeMode::Skidding { slip: -1.0 };
    assert_eq!((change.from, change.to), (BladeMode::Holding, to));
    // Measured: the bracket's second end 4.6e-15 after the onset (π/6), the bracket 7.1e-14
    // wide; the speed there times m ω is F to 1.2e-14.
    let [lo, hi] = change.bracket;
    assert!(
        hi - lo <= IMPACT_TIME_TOLERANCE && (hi - onset).abs() < 1e-13,
        "{hi} {onset}"
    );
    let speed = change.state.bodies[0].velocity.norm();
    assert!((k.m * speed * k.omega - k.limit).abs() < 5e-14, "{speed}");
}

/// The blade's force that would hold it at `s`, every blade holding.
fn holding_force(s: &Scenario, state: &BodiesState) -> f64 {
    let scene = &s.bodies().scene;
    accelerations_skidding(scene, state, &[], &holding(scene))
        .unwrap()
        .multipliers[0]
}

/// The sleigh (blade 0.5 behind its centre, F = 0.3) launched sliding across its blade, turning:
/// its slip reaches 0 at t = 0.546 where the force that would hold it passes F, so it skids
/// the other way; the slip reaches 0 again at t = 2.698, and it holds. The energy it loses
/// is the friction's work ∫ F |w| dt all along.
#[test]
fn the_energy_a_skidding_sleigh_loses_is_the_friction_work() {
    let text = Skate {
        point: [-0.5, 0.0],
        velocity: [1.0, 1.5],
        omega: 0.8,
        limit: 0.3,
        duration: 6.0,
        ..Skate::default()
    }
    .text();
    let s = scenario(&text);
    let scene = &s.bodies().scene;
    let mut r = reference(&s);
    let e0 = total_energy(scene, &s.bodies().start);
    let (mut worst, mut held_work) = (0.0f64, None);
    for t in times(6.0) {
        let (_, _, st) = centre(&mut r, t);
        let lost = e0 - total_energy(scene, &st);
        worst = worst.max((lost - r.friction_work()).abs());
        if r.skidding().is_empty() {
            // Holding, the blade does no work: the work stays.
            let work = *held_work.get_or_insert(r.friction_work());
            assert_eq!(r.friction_work(), work, "t = {t}");
        }
    }
    // Measured: 1.9e-12 J of the 0.410 J lost (E0 = 1.689 J).
    assert!(worst < 6e-12 && r.friction_work() > 0.4, "{worst:e}");
    let [reverse, hold] = r.blade_changes() else {
        panic!("{:?}", r.blade_changes());
    };
    let (plus, minus) = (
        BladeMode::Skidding { slip: 1.0 },
        BladeMode::Skidding { slip: -1.0 },
    );
    assert_eq!((reverse.from, reverse.to), (plus, minus));
    assert_eq!((hold.from, hold.to), (minus, BladeMode::Holding));
    // At the reversal the force that would hold the blade is past F (measured 0.854 N), at the
    // hold within it (−0.284 N).
    let (f_reverse, f_hold) = (
        holding_force(&s, &reverse.state),
        holding_force(&s, &hold.state),
    );
    assert!(
        f_reverse.abs() > 0.3 && f_hold.abs() <= 0.3,
        "{f_reverse} {f_hold}"
    );
}
