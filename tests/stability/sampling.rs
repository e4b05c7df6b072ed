//! One sampling interval per scene that every dt divides, or a refusal that says why.

use nhfork::stability::{common_sample_every, default_dts};

use crate::common::{PAPER, comparison, scenario, text};

#[test]
fn the_default_dts_are_one_thirtieth_halved_seven_times() {
    let dts = default_dts();
    assert_eq!(dts.len(), 8);
    assert_eq!(dts[0], 1.0 / 30.0);
    assert_eq!(dts[7], 1.0 / 3840.0);
}

#[test]
fn a_scene_keeps_its_own_interval_when_every_dt_divides_it() {
    assert_eq!(
        common_sample_every(&comparison("long.toml"), &default_dts()),
        Ok(1.0)
    );
}

#[test]
fn else_the_smallest_multiple_of_the_largest_dt_that_fits() {
    // paper.toml samples every 0.01, which 1/30 does not divide.
    assert_eq!(
        common_sample_every(&comparison("paper.toml"), &default_dts()),
        Ok(1.0 / 30.0)
    );
    // 0.004 does not divide 0.01; 0.02 = 2 · 0.01 is the first multiple both divide.
    let every = common_sample_every(&comparison("paper.toml"), &[0.01, 0.004]).unwrap();
    assert!((every - 0.02).abs() < 1e-15, "{every}");
}

#[test]
fn a_duration_that_no_common_interval_divides_is_refused_by_name() {
    let s = scenario(&text(
        PAPER,
        "name = \"odd\"\nduration = 1.05\ndt = 0.05\nsample_every = 0.05",
        "",
    ));
    let e = common_sample_every(&s, &[1.0 / 30.0]).unwrap_err();
    assert!(e.contains("odd") && e.contains("1.05"), "{e}");
    assert!(common_sample_every(&s, &[]).is_err());
    assert!(common_sample_every(&s, &[0.0]).is_err());
}
