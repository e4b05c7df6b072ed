//! A verdict flips with its threshold: the same run judged with the threshold on the other side
//! of the measured value gives the other verdict, at the first sample past it.

use nhfork::stability::{Outcome, Quantity, Thresholds};

use super::{map, methods};

const DT: f64 = 1.0 / 30.0;

/// The one cell of `file` for `method` at dt = 1/30 under `thresholds`.
fn judged(file: &str, method: &str, thresholds: Thresholds) -> nhfork::stability::Cell {
    let report = map(&[file], methods(&[method]), &[DT], thresholds);
    report.scenes[0].rows[0].cells[0].clone()
}

fn loose() -> Thresholds {
    Thresholds::uniform(1e6)
}

#[test]
fn the_energy_verdict_flips_at_the_measured_drift() {
    // The projection on the paper scene loses energy steadily at dt = 1/30.
    let measured = judged("paper.toml", "rapier-projection-f64", loose());
    assert_eq!(measured.outcome, Outcome::Passed);
    let drift = measured.max_energy_drift;
    assert!(drift > 1e-3, "{drift:e}");

    let above = Thresholds {
        energy_drift: drift * 1.01,
        ..loose()
    };
    assert_eq!(
        judged("paper.toml", "rapier-projection-f64", above).outcome,
        Outcome::Passed
    );

    let below = Thresholds {
        energy_drift: drift * 0.99,
        ..loose()
    };
    let c = judged("paper.toml", "rapier-projection-f64", below);
    match &c.outcome {
        Outcome::Exceeded(e) => {
            assert_eq!(e.crossed.len(), 1);
            let (q, v, l) = e.crossed[0];
            assert_eq!(q, Quantity::EnergyDrift);
            assert!(v > l && v <= drift && l == drift * 0.99, "{e:?}");
        }
        o => panic!("{o:?}"),
    }
}

#[test]
fn the_position_verdict_flips_at_the_measured_error() {
    let measured = judged("paper.toml", "rapier-geometric-f64", loose());
    assert_eq!(measured.outcome, Outcome::Passed);
    let error = measured.max_position_error.unwrap();
    let report = map(
        &["paper.toml"],
        methods(&["rapier-geometric-f64"]),
        &[DT],
        loose(),
    );
    let extent = report.scenes[0].scale.extent;
    let fraction = error / extent;

    let above = Thresholds {
        position_fraction: fraction * 1.01,
        ..loose()
    };
    assert_eq!(
        judged("paper.toml", "rapier-geometric-f64", above).outcome,
        Outcome::Passed
    );
    let below = Thresholds {
        position_fraction: fraction * 0.99,
        ..loose()
    };
    let c = judged("paper.toml", "rapier-geometric-f64", below);
    let Outcome::Exceeded(e) = &c.outcome else {
        panic!("{:?}", c.outcome)
    };
    assert_eq!(e.crossed[0].0, Quantity::PositionError);
    // Where the geometric scheme's error grows steadily, it first passes 99 % of its max late
    // in the run, not at the start (measured t = 4.97 of 5).
    assert!(e.t > 2.5, "{e:?}");
}

#[test]
fn the_f32_near_rest_verdict_flips_between_ten_and_a_hundred_and_fifty_percent() {
    // f32 bodies that never move have the whole motion as their error: 100 % of the extent.
    let tight = judged(
        "near-rest.toml",
        "rapier-geometric-f32",
        Thresholds::default(),
    );
    assert!(matches!(tight.outcome, Outcome::Exceeded(_)), "{tight:?}");
    let wide = judged(
        "near-rest.toml",
        "rapier-geometric-f32",
        Thresholds::uniform(1.5),
    );
    assert_eq!(wide.outcome, Outcome::Passed, "{wide:?}");
    assert_eq!(wide.max_position_error, tight.max_position_error);
}
