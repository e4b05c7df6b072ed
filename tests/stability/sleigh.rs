//! The sleigh's scene scales: its extent and top speed are those of its centre of mass and its
//! blade point.

use std::time::Duration;

use nhfork::method::Sample;

use nhfork::methods::MethodName;
use nhfork::run::MethodRun;
use nhfork::sleigh::SleighState;
use nhfork::stability::SceneScale;

use crate::common::{scenario, sleigh_text};

#[test]
fn a_sleighs_extent_and_speed_are_of_its_centre_and_blade_point() {
    let s = scenario(&sleigh_text("", ""));
    let scene = *s.sleigh();
    let start = scene.initial_state();
    // Turned by π about C at rest: C stays, the blade point moves by 2|p| = 1.
    let turned = SleighState {
        theta: start.theta + std::f64::consts::PI,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        ..start
    };
    let reference = MethodRun {
        method: MethodName::find("chaplygin").unwrap(),
        samples: vec![
            Sample::sleigh(0.0, start, None),
            Sample::sleigh(1.0, turned, None),
        ],
        stop: None,
        steps: 0,
        wall: Duration::ZERO,
        impacts: Vec::new(),
    };
    let scale = SceneScale::of(&s, &reference);
    assert!((scale.extent - 1.0).abs() < 1e-15, "{scale:?}");
    // The top speed is the start's: v_P = speed along the blade = 1, v_C = (1, 0.25).
    let expected = start
        .velocity()
        .norm()
        .max(start.blade_point_velocity(&scene.params).norm());
    assert_eq!(scale.speed, expected);
    // C is the faster here, so a scale of the blade point alone fails.
    assert!(expected > 1.0);
}
