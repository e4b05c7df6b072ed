//! Walls in the engine, with the contacts in the joints' solve: the impact law of ideal
//! constraints against the fork's hand-derived reversal, the order across impacts, no
//! tunnelling at 100 m/s, and the resting-contact stop.

use nalgebra::Vector2;
use nhfork::engine::f64::fork::RapierForks;
use nhfork::engine::{RapierSettings, Scheme};
use nhfork::fork::{Forces, ForkState, Masses, Wall, Walls};
use nhfork::methods::MethodName;
use nhfork::run::{Metrics, run_method};
use nhfork::scenario::Scenario;

use crate::common::comparison;

const MASSES: Masses = Masses { m1: 1.3, m2: 0.7 };

fn world(scheme: Scheme, state: &ForkState, walls: &Walls, dt: f64) -> RapierForks {
    let free = Forces {
        gravity: Vector2::zeros(),
        spring: None,
    };
    let settings = RapierSettings::default();
    RapierForks::from_model(MASSES, free, state, &settings, Some(scheme), dt, 1).with_walls(walls)
}

/// The rod along x, M1 moving down across it at 2 m/s, M2 along it; an oblique floor below M1.
fn oblique(e: f64) -> (ForkState, Walls) {
    let state = ForkState {
        r1: Vector2::new(0.0, 0.0),
        r2: Vector2::new(1.0, 0.0),
        v1: Vector2::new(0.0, -2.0),
        v2: Vector2::new(0.5, 0.0),
    };
    let floor = Wall::new(Vector2::new(0.0, -0.3), Vector2::new(0.3, 1.0)).unwrap();
    let walls = Walls {
        radii: [0.1, 0.1],
        walls: vec![floor],
        restitution: e,
        friction: 0.0,
    };
    (state, walls)
}

/// Steps until the joints report an impact; the states around that step, and its impacts'
/// normals and times.
fn impact_step(forks: &mut RapierForks) -> (ForkState, ForkState, Vec<(f64, f64)>) {
    for _ in 0..1000 {
        let before = forks.state(0);
        forks.step().unwrap();
        let impacts: Vec<(f64, f64)> = forks.impacts().map(|(t, i)| (t, i.impulse)).collect();
        if !impacts.is_empty() {
            return (before, forks.state(0), impacts);
        }
    }
    panic!("no impact in 1000 steps");
}

#[test]
fn the_touching_mass_reverses_along_its_blade_at_e_times_its_speed() {
    // The law of ideal constraints for the fork (nhfork::fork::impact): v1⁺ = −e v1⁻ and v2
    // unchanged, whatever the wall's direction. Force-free, each mass keeps its speed between
    // impacts, so over the impact's step |v1| changes by e and |v2| not at all. A projection
    // of rapier's own bounce would give |1 − (1 + e)(n · e_φ)²| instead: 0.25 here, 0.35 from
    // e = 0.6, where the geometric step's ratios are off by 6e-16 and 1e-16 (bound 1e-12) and
    // the projection's by 7.5e-5 and 1.2e-4 (bound 1e-3: its steps' turns cost speed).
    let e = 0.6;
    for (scheme, bound) in [(Scheme::Geometric, 1e-12), (Scheme::Projection, 1e-3)] {
        let (state, walls) = oblique(e);
        let dt = 1.0 / 120.0;
        let mut forks = world(scheme, &state, &walls, dt);
        let (before, after, impacts) = impact_step(&mut forks);
        assert_eq!(impacts.len(), 1, "{scheme:?}: {impacts:?}");
        let (t, impulse) = impacts[0];
        assert!(
            t > 0.0 && t <= dt && impulse > 0.0,
            "{scheme:?}: {impacts:?}"
        );
        let ratio1 = after.v1.norm() / before.v1.norm();
        let ratio2 = after.v2.norm() / before.v2.norm();
        assert!(
            (ratio1 - e).abs() < bound,
            "{scheme:?}: |v1| ratio {ratio1}"
        );
        assert!(
            (ratio2 - 1.0).abs() < bound,
            "{scheme:?}: |v2| ratio {ratio2}"
        );
    }
}

/// The scene at step `dt`, sampled every 1/6 s.
fn at_dt(file: &str, dt: f64) -> Scenario {
    let mut s = comparison(file);
    s.dt = dt;
    s.sample_every = 1.0 / 6.0;
    s
}

/// The metrics of `method` in `file` at `dt`, once its impacts are checked one for one
/// against the reference's.
fn measure(file: &str, method: &str, dt: f64) -> Metrics {
    let s = at_dt(file, dt);
    let m = MethodName::find(method).unwrap();
    let (run, reference) = (
        run_method(&s, m),
        run_method(&s, nhfork::methods::reference_of(&s)),
    );
    assert!(
        run.stop.is_none(),
        "{method} {file} at {dt}: {:?}",
        run.stop
    );
    let pairs = run.impacts.iter().zip(&reference.impacts);
    assert!(
        run.impacts.len() == reference.impacts.len()
            && pairs
                .clone()
                .all(|(a, b)| (a.touching, a.wall) == (b.touching, b.wall)),
        "{method} {file} at {dt}: {:?} against {:?}",
        run.impacts,
        reference.impacts
    );
    Metrics::of(&s, &run, &reference)
}

fn error(file: &str, method: &str, dt: f64) -> f64 {
    measure(file, method, dt).max_position_error.unwrap()
}

#[test]
fn geometric_stays_second_order_across_impacts() {
    // Split at each time of impact, the step keeps its order, in the positions and in the
    // impact times: measured 3.99–4.00 per halving from 1/60 on all four scenes, for both.
    // Meeting the impact at a step's end instead would make the ratios 2, and a wrong law
    // would stall the error after the first oblique impact. Every impact matches the
    // reference's (the same disk on the same wall, as many).
    const DT: f64 = 1.0 / 60.0;
    for file in [
        "wall.toml",
        "wall-m2.toml",
        "box.toml",
        "wall-restitution.toml",
    ] {
        let m = "rapier-geometric-f64";
        let (coarse, fine) = (measure(file, m, DT), measure(file, m, DT / 2.0));
        let ratio = coarse.max_position_error.unwrap() / fine.max_position_error.unwrap();
        assert!(ratio >= 3.5, "{file}: position error ratio {ratio}");
        let ratio = coarse.max_impact_time_error.unwrap() / fine.max_impact_time_error.unwrap();
        assert!(ratio >= 3.5, "{file}: impact-time error ratio {ratio}");
    }
}

#[test]
fn projection_converges_at_first_order_across_the_box_impacts() {
    // Met at the end of the step where the disk has gone in, each impact is up to a step
    // late: first order. Measured in box.toml (five impacts): 1.91 and 1.91 per halving from
    // 1/120. (In the one-impact scenes the error depends on where in a step the impact
    // falls, and its ratios scatter from 1.1 to 3.1.)
    const DT: f64 = 1.0 / 120.0;
    let m = "rapier-projection-f64";
    let errors = [DT, DT / 2.0, DT / 4.0].map(|dt| error("box.toml", m, dt));
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((1.7..=2.4).contains(&ratio), "{errors:?}");
    }
}

#[test]
fn a_mass_at_100_m_per_s_bounces_off_a_wall_at_dt_one_sixtieth() {
    // The rod upright, M2 below falling along it at 100 m/s onto a floor 0.6 m below its disk:
    // it gets there in the first step. Every scheme bounces it back at 100 m/s (measured
    // 100.00000000000006). The geometric step meets the wall at the time of impact and never
    // enters it (measured depth 0); the projection meets it at the step's end, inside by the
    // rest of the step's motion, and rapier's solve (the motor) likewise: both 1.07 m, bound
    // 100 m/s × dt = 1.67 m.
    let state = ForkState {
        r1: Vector2::new(0.0, 10.0),
        r2: Vector2::new(0.0, -0.5),
        v1: Vector2::zeros(),
        v2: Vector2::new(0.0, -100.0),
    };
    let floor = Wall::new(Vector2::new(0.0, -1.2), Vector2::new(0.0, 1.0)).unwrap();
    let walls = Walls {
        radii: [0.1, 0.1],
        walls: vec![floor],
        restitution: 1.0,
        friction: 0.0,
    };
    let dt = 1.0 / 60.0;
    for (scheme, depth) in [
        (Scheme::Geometric, 1e-12),
        (Scheme::Projection, 100.0 * dt),
        (Scheme::Motor, 100.0 * dt),
    ] {
        let mut forks = world(scheme, &state, &walls, dt);
        let mut deepest = 0.0f64;
        for _ in 0..3 {
            forks.step().unwrap();
            let s = forks.state(0);
            deepest = deepest.max(-walls.walls[0].gap(s.r2, 0.1));
        }
        let v2 = forks.state(0).v2;
        assert!(v2.y > 99.0, "{scheme:?}: v2 {v2:?}");
        assert!(deepest <= depth, "{scheme:?}: {deepest} m into the floor");
    }
}

#[test]
fn geometric_comes_to_rest_on_the_floor_where_the_bounces_accumulate_and_stays() {
    // resting.toml: gravity presses M2's disk on the floor, e = 0.5. The bounces accumulate at
    // t∞ = 3.0375 (the reference stops there with a resting-contact report). The geometric
    // step follows them one by one until a bounce would land within a step, then holds the
    // contact (src/joints/flavour/resting.rs): the disk stays on the floor, at rest, to the
    // end. Measured: 11 impacts (the reference's 14 before its stop); after t = 3.04, M2
    // within 1.1e-16 m of the floor and its vertical speed 0 at every sample.
    let s = comparison("resting.toml");
    let run = run_method(&s, MethodName::find("rapier-geometric-f64").unwrap());
    assert!(run.stop.is_none(), "{:?}", run.stop);
    let floor = 0.387421875 + 0.1;
    let mut worst = (0.0f64, 0.0f64);
    for sample in run.samples.iter().filter(|x| x.t > 3.04) {
        let f = sample.state.fork().unwrap();
        worst.0 = worst.0.max((f.r2.y - floor).abs());
        worst.1 = worst.1.max(f.v2.y.abs());
    }
    assert!(run.samples.last().unwrap().t > s.duration - s.sample_every);
    assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "{worst:?}");
}
