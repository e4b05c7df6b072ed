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
