//! When the masses meet (ξ → 0) the equations are singular; every method stops there.

/// The masses are taken to have met once ξ ≤ `MEETING_FRACTION` · ξ0.
pub const MEETING_FRACTION: f64 = 1e-6;

/// For a fixed-step method at distance `xi` closing at `xi_dot`: `Some(t_left)`, the time left
/// until ξ reaches `xi_meet` at the current closing speed, when that is within the next step `dt`
/// (or has already happened); `None` when the next step is safe.
pub fn meeting_ahead(xi: f64, xi_dot: f64, xi_meet: f64, dt: f64) -> Option<f64> {
    if xi <= xi_meet {
        return Some(0.0);
    }
    if xi_dot < 0.0 && xi + xi_dot * dt <= xi_meet {
        return Some((xi - xi_meet) / -xi_dot);
    }
    None
}

/// For an engine method, whose positions move with the velocities as they are: `Some(t_left)`
/// when the masses could touch within the next step `dt` at their relative speed `v_rel`
/// (a swept-distance check, as continuous collision detection makes), with `t_left` the time
/// at the closing speed `xi_dot` until ξ reaches `xi_meet` (0 if it is not closing).
pub fn contact_ahead(xi: f64, xi_dot: f64, v_rel: f64, xi_meet: f64, dt: f64) -> Option<f64> {
    if xi - xi_meet <= v_rel * dt {
        return Some(if xi_dot < 0.0 {
            ((xi - xi_meet) / -xi_dot).max(0.0)
        } else {
            0.0
        });
    }
    None
}
