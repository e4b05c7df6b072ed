//! The stability map on the bodies' scenes: each run classified. Measured with `nhfork
//! stability` on the four bodies scenes (224 cells): every cell of the train, the trailer and
//! the roller racer passes, down to dt = 1/30; on the pendulum the motor and the projection
//! exceed the energy limit (0.1) at dt ≥ 1/120 (1.02e-1 at 1/30, t = 0.7), and pass below.

use nhfork::stability::{Outcome, Quantity, Thresholds};

use super::{map, methods};

#[test]
fn the_bodies_scenes_are_classified_the_projection_exceeding_on_the_coarse_pendulum() {
    let dts = [1.0 / 30.0, 1.0 / 240.0];
    let rows = methods(&["rapier-geometric-f64", "rapier-projection-f64"]);
    let report = map(
        &["train.toml", "pendulum.toml"],
        rows,
        &dts,
        Thresholds::default(),
    );
    let names: Vec<&str> = report.scenes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["train", "pendulum"]);
    for scene in &report.scenes {
        assert_eq!(scene.rows.len(), 2, "{}", scene.name);
        for row in &scene.rows {
            for cell in &row.cells {
                let coarse_projection = scene.name == "pendulum"
                    && row.method.name == "rapier-projection-f64"
                    && cell.dt == dts[0];
                let what = format!(
                    "{} {} dt = {}: {}",
                    scene.name,
                    row.method.name,
                    cell.dt,
                    cell.reason()
                );
                if !coarse_projection {
                    assert_eq!(cell.outcome, Outcome::Passed, "{what}");
                    continue;
                }
                let Outcome::Exceeded(e) = &cell.outcome else {
                    panic!("{what}");
                };
                assert!(
                    e.crossed
                        .iter()
                        .any(|(q, v, limit)| *q == Quantity::EnergyDrift && v > limit),
                    "{what}"
                );
            }
        }
    }
}
