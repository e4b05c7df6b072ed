//! The loop of a reference that integrates between impacts: step on to the next touch, resolve
//! it there, and keep a stop for the sample where it falls. The fork's walls and the bodies'
//! contacts both run it.

use crate::method::Stop;

/// How closely an impact's time is located: the bisection stops when its bracket is this wide.
pub const IMPACT_TIME_TOLERANCE: f64 = 1e-13;

/// A reference integrating between impacts, as [`cover`] drives it.
pub(crate) trait BetweenImpacts {
    /// What touches: a pair of the fork's mass and wall, or a bodies' contact.
    type Contact: Copy;
    /// The touch that the last step found, with its time.
    fn touch(&mut self) -> &mut Option<(Self::Contact, f64)>;
    /// A stop found past the last sample asked for.
    fn pending(&mut self) -> &mut Option<Stop>;
    /// The time the integration reached.
    fn time(&self) -> f64;
    /// The impact law at the touch, and the integration restarted after it.
    fn bounce(&mut self, contact: Self::Contact, at: f64) -> Result<(), Stop>;
    /// One integration step, which looks for the next touch.
    fn step(&mut self) -> Result<(), Stop>;
}

/// Integrates `r` up to `t` (or to a stop, which is kept for the sample where it falls).
pub(crate) fn cover<R: BetweenImpacts>(r: &mut R, t: f64) -> Result<(), Stop> {
    loop {
        if let Some((contact, at)) = *r.touch() {
            if t <= at {
                return Ok(());
            }
            *r.touch() = None;
            r.bounce(contact, at).or_else(|stop| keep(r, stop, t))?;
            if r.pending().is_some() {
                return Ok(());
            }
            continue;
        }
        if r.time() >= t {
            return Ok(());
        }
        if let Err(stop) = r.step() {
            return keep(r, stop, t);
        }
    }
}

/// A stop: now if it falls by `t`, else kept for the sample where it falls.
fn keep<R: BetweenImpacts>(r: &mut R, stop: Stop, t: f64) -> Result<(), Stop> {
    if stop.t <= t {
        return Err(stop);
    }
    *r.pending() = Some(stop);
    Ok(())
}

/// The last time in [`lo`, `hi`] at which `gap` is still positive (the clear side of a
/// touch), by bisection down to [`IMPACT_TIME_TOLERANCE`]; `lo` must be clear.
pub(crate) fn last_clear(lo: f64, hi: f64, gap: impl Fn(f64) -> f64) -> f64 {
    clear_bracket(lo, hi, gap).0
}

/// The bracket of [`last_clear`]: `gap` positive at its first end, not at its second, at most
/// [`IMPACT_TIME_TOLERANCE`] apart.
pub(crate) fn clear_bracket(mut lo: f64, mut hi: f64, gap: impl Fn(f64) -> f64) -> (f64, f64) {
    while hi - lo > IMPACT_TIME_TOLERANCE {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}
