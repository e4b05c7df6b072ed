//! The reference with walls: impact times against the circle's closed form, the energy at
//! e = 1 and e < 1, resting contact and simultaneous impacts reported.

use nalgebra::Vector2;
use nhfork::fork::{Touching, Wall, Walls};
use nhfork::method::{Method, StopReason};
use nhfork::reference::{Adaptive, REFERENCE_TOLERANCE};
use nhfork::scenario::Scenario;

/// A fork file's text with these initial data and no forces (or gravity g along −y).
fn scene(initial: &str, gravity: f64, walls: Vec<Wall>, e: f64) -> Scenario {
    let forces = if gravity > 0.0 {
        format!("[forces]\ngravity = [0.0, {}]\n", -gravity)
    } else {
        String::new()
    };
    let text = format!(
        "duration = 12.0\ndt = 0.001\nsample_every = 0.01\nmethods = [\"chaplygin\"]\nreference = \"chaplygin\"\n[initial]\n{initial}\n{forces}"
    );
    let mut s = Scenario::parse(&text, "walls-test.toml").unwrap();
    s.fork_mut().walls = Some(Walls {
        radii: [0.1, 0.1],
        walls,
        restitution: e,
        friction: 0.0,
    });
    s
}

/// M2 at rest at the origin, M1 on the unit circle round it at unit angular speed, starting at
/// (−1, 0) going down: y1 = −sin t. A floor at y = −0.8 stops M1's disk (radius 0.1) where
/// sin φ = 0.7.
fn circle(e: f64, walls: Vec<Wall>) -> Scenario {
    scene(
        "xi = 1.0\nxi_dot = 0.0\nphi = 0.0\nphi_dot = 1.0\nx1 = -1.0\ny1 = 0.0",
        0.0,
        walls,
        e,
    )
}

fn floor(height: f64) -> Wall {
    Wall::new(Vector2::new(0.0, height), Vector2::new(0.0, 1.0)).unwrap()
}

/// Runs the reference over [0, 12] sampled every 0.01; its stop, if any.
fn run(reference: &mut Adaptive) -> Option<nhfork::method::Stop> {
    (0..=1200).find_map(|k| reference.advance_to(k as f64 * 0.01).err())
}

#[test]
fn impact_times_on_the_circle_match_its_closed_form() {
    // M1 reverses at each touch (e = 1) and runs back round the arc clear of the floor,
    // 2π − (π − 2 asin 0.7) = π + 2 asin 0.7 rad at unit speed. Measured impact-time errors
    // over the three impacts in 12 s: 6.3e-14, 1.5e-13, 1.9e-13 (the bound, 1e-10, is
    // 500x that); energy kept to 1.7e-16 (bound 1e-12).
    let s = circle(1.0, vec![floor(-0.8)]);
    let mut reference = Adaptive::new(&s, REFERENCE_TOLERANCE);
    assert!(run(&mut reference).is_none());
    let first = 0.7f64.asin();
    let period = std::f64::consts::PI + 2.0 * first;
    let impacts = reference.impacts();
    assert_eq!(impacts.len(), 3, "{impacts:?}");
    for (k, i) in impacts.iter().enumerate() {
        let exact = first + k as f64 * period;
        assert!(
            (i.t - exact).abs() < 1e-10,
            "impact {k}: {} against {exact}",
            i.t
        );
        assert_eq!((i.touching, i.wall), (Touching::M1, 0));
        // e = 1: the law keeps the kinetic energy (0.5 here).
        assert!((i.energy_after - i.energy_before).abs() < 1e-12, "{i:?}");
        assert!((i.energy_before - 0.5).abs() < 1e-10, "{i:?}");
    }
}

#[test]
fn with_restitution_the_energy_falls_by_e_squared_and_the_returns_slow_down() {
    // e = 0.6: M1's speed after the k-th impact is 0.6^k, so the k-th return takes
    // (π + 2 asin 0.7) / 0.6^k. Measured: energy ratio 0.36 to 1.1e-16 (bound 1e-12), the
    // second impact's time to 7.4e-13 (bound 1e-10).
    let e = 0.6;
    let s = circle(e, vec![floor(-0.8)]);
    let mut reference = Adaptive::new(&s, REFERENCE_TOLERANCE);
    assert!(run(&mut reference).is_none());
    let (first, period) = (0.7f64.asin(), std::f64::consts::PI + 2.0 * 0.7f64.asin());
    let impacts = reference.impacts();
    // t1 = 0.775, t2 = t1 + 4.69 / 0.6 = 8.60; the third would be at 21.6.
    assert_eq!(impacts.len(), 2, "{impacts:?}");
    assert!(
        (impacts[1].t - (first + period / e)).abs() < 1e-10,
        "{impacts:?}"
    );
    for i in impacts {
        let ratio = i.energy_after / i.energy_before;
        assert!((ratio - e * e).abs() < 1e-12, "{ratio}");
    }
}

#[test]
fn bounces_that_accumulate_stop_as_resting_contact() {
    // The rod vertical, M2 below M1 (φ = −π/2, so e_r = (0, −1) and M2 slides along it), at
    // rest 0.5 above the floor's touch in gravity 1: it drops, bounces with e = 0.5, and its
    // bounces accumulate at t∞ = t0 (1 + 2e / (1 − e)) = 3 t0 with t0 = √(2 h / g) = 1.
    // The reference stops at the first bounce lower than 1e-9 m, 1.22e-4 s before t∞
    // (bound 3x, 4e-4), and reports where they end, 3.0000000000 to its ten decimals.
    let s = scene(
        "xi = 1.0\nxi_dot = 0.0\nphi = -1.5707963267948966\nphi_dot = 0.0\nx1 = 0.0\ny1 = 2.0",
        1.0,
        vec![floor(0.4)],
        0.5,
    );
    let mut reference = Adaptive::new(&s, REFERENCE_TOLERANCE);
    let stop = run(&mut reference).expect("the bounces accumulate");
    assert!(
        matches!(stop.reason, StopReason::RestingContact { .. }),
        "{stop:?}"
    );
    assert!(stop.reason.to_string().contains("resting contact at t = "));
    assert!(stop.t < 3.0 && 3.0 - stop.t < 4e-4, "{stop:?}");
    assert!(stop.to_string().contains("end by t = 3.00000000"), "{stop}");
    // After the k-th impact the bounce rises 0.5 · 0.25^k: the 15th would rise 4.7e-10, and is
    // the stop, after 14 recorded impacts.
    assert_eq!(reference.impacts().len(), 14);
}

#[test]
fn two_walls_touched_at_once_are_reported_not_guessed() {
    // A second wall through the point where M1's disk touches the floor, across its path:
    // both gaps close at t = asin 0.7 (found to 6.3e-14).
    let t1 = 0.7f64.asin();
    let x1 = -t1.cos();
    let side = Wall::new(Vector2::new(x1 + 0.1, 0.0), Vector2::new(-1.0, 0.0)).unwrap();
    let s = circle(1.0, vec![floor(-0.8), side]);
    let mut reference = Adaptive::new(&s, REFERENCE_TOLERANCE);
    let stop = run(&mut reference).expect("two impacts at once");
    assert!(
        matches!(stop.reason, StopReason::SimultaneousImpacts { .. }),
        "{stop:?}"
    );
    assert!((stop.t - t1).abs() < 1e-10, "{stop:?}");
    assert!(reference.impacts().is_empty());
}

#[test]
fn a_run_carries_the_references_impacts_for_the_table_and_the_recording() {
    // wall.toml: M1's disk on the floor, then M2's (as `nhfork run` lists them).
    let s = crate::common::comparison("wall.toml");
    let run = nhfork::run::run_method(&s, nhfork::methods::reference_of(&s));
    let seen: Vec<_> = run.impacts.iter().map(|i| (i.touching, i.wall)).collect();
    assert_eq!(seen, [(Touching::M1, 0), (Touching::M2, 0)]);
    for i in &run.impacts {
        // The mark is where the disk meets the floor, y = −1.2, not the mass's centre.
        // Measured 5.6e-14; bound 2e-13.
        assert!((i.point.y + 1.2).abs() < 2e-13, "{i:?}");
    }
    // A run without walls has none.
    let paper = crate::common::comparison("paper.toml");
    assert!(
        nhfork::run::run_method(&paper, nhfork::methods::reference_of(&paper))
            .impacts
            .is_empty()
    );
}
