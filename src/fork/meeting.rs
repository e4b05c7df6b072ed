//! When the masses meet (ξ → 0) the equations are singular; every method stops there (see
//! [the meeting of the masses](crate::fork#the-meeting-of-the-masses)).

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

/// A lookahead that fires while ξ is still above this fraction of ξ0 is no meeting: one step
/// would carry the masses across a good part of the fork, so the method no longer resolves the
/// motion (a blow-up, or a step far too long for the speeds), and it is reported as diverged.
pub const UNRESOLVED_FRACTION: f64 = 0.1;

/// What a lookahead that fires means: the masses meet, or a step carries them across a good
/// part of the fork. The method interface turns it into its stop reason.
#[derive(Clone, Debug, PartialEq)]
pub enum MeetingAhead {
    /// The masses meet.
    Meet {
        /// ξ when the method stopped.
        xi: f64,
        /// Estimated time at which ξ reaches the meeting distance.
        t_meet: f64,
    },
    /// The step no longer resolves the motion.
    Unresolved {
        /// What was found.
        detail: String,
    },
}

/// Why a method must stop when a lookahead says the masses could meet within the next step:
/// the meeting itself, or, where ξ is still large, a motion the step no longer resolves.
pub fn meeting_or_unresolved(xi: f64, xi0: f64, t_meet: f64, speed_times_dt: f64) -> MeetingAhead {
    if xi > UNRESOLVED_FRACTION * xi0 {
        MeetingAhead::Unresolved {
            detail: format!(
                "the step no longer resolves the motion: one step moves the masses {speed_times_dt:.3e} against ξ = {xi:.3e} (ξ0 = {xi0})"
            ),
        }
    } else {
        MeetingAhead::Meet { xi, t_meet }
    }
}
