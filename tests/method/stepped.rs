//! [`Stepped`]: a fixed-step solver driven through the sample times, and its stop.

use nalgebra::Vector2;
use nhfork::method::{Method, Sample, Stepped, Stepper, StopReason};
use nhfork::sleigh::SleighState;

/// Slides at unit speed along x, one step of `dt` at a time, and fails at step `fail_at`.
struct Slide {
    x: f64,
    dt: f64,
    steps: u32,
    fail_at: u32,
}

impl Stepper for Slide {
    type Error = u32;

    fn step(&mut self) -> Result<(), u32> {
        if self.steps + 1 == self.fail_at {
            return Err(self.fail_at);
        }
        self.steps += 1;
        self.x += self.dt;
        Ok(())
    }

    fn sample(&self, t: f64) -> Sample {
        let state = SleighState::from_array([self.x, 0.0, 0.0, 1.0, 0.0, 0.0]);
        Sample::sleigh(t, state, (self.steps > 0).then(Vector2::zeros))
    }

    fn stop_reason(&self, error: u32, t: f64) -> StopReason {
        StopReason::Integrator {
            detail: format!("step {error} failed after t = {t}"),
        }
    }
}

#[test]
fn a_stepper_advances_by_whole_steps_and_stops_at_its_first_failure() {
    let dt = 0.25;
    let mut m = Stepped::new(
        Slide {
            x: 0.0,
            dt,
            steps: 0,
            fail_at: 7,
        },
        dt,
    );
    let first = m.advance_to(0.0).unwrap();
    assert_eq!((first.t, m.steps()), (0.0, 0));
    assert!(first.sleigh_reaction().is_none());
    let s = m.advance_to(1.0).unwrap();
    assert_eq!((s.t, m.steps()), (1.0, 4));
    assert_eq!(s.sleigh_state().unwrap().x, 1.0);
    assert!(s.sleigh_reaction().is_some());
    // The 7th step fails: the last valid state is at 6 dt.
    let stop = m.advance_to(2.0).unwrap_err();
    assert_eq!(stop.t, 1.5);
    assert_eq!(m.steps(), 6);
    assert_eq!(
        stop.reason,
        StopReason::Integrator {
            detail: "step 7 failed after t = 1.5".into()
        }
    );
    assert_eq!(m.stepper().steps, 6);
}
