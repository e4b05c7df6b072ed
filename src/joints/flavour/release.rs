//! A held contact's normal row in the step's solve: it holds while its force pushes, and a row
//! whose force would pull is released, its force 0 and its row out of the equations, as a
//! skidding row is held at its bound (`skid.rs`); a released row that its corner would go in
//! by holds again. A row released in the step's start is left out of its end too, and the
//! contact is released after the step (`hold.rs`): its corner lifts off.
//!
//! Only where Newton found no λ without its exact Jacobian (the 2 × 3 yard's step 512, whose
//! every row holding pulls at −2.1e5 N), and in the pieces of the step after it: elsewhere a
//! point that pulls is released after the step, as before, so every step solved before is
//! solved as it was.
//!
//! The start hands its λ to the end and the solver in one number per row, so a released row's
//! λ is [`RELEASED`], −0: a holding row's λ is never exactly that (its warm start is +0, and
//! its solved force a sum of non-zero terms).

use super::group::GroupSolver;

/// How often one solve may release a row: a row released this often stays released (a box
/// wedged between two vehicles: holding, its corner pulls; released, it would go in).
const MAX_RELEASES: u8 = 2;

/// A released normal row's λ.
pub(super) const RELEASED: f64 = -0.0;

/// Whether a held contact's normal row's λ `l` is [`RELEASED`].
pub(super) fn is_released(l: f64) -> bool {
    l == 0.0 && l.is_sign_negative()
}

impl GroupSolver<'_> {
    /// Whether a normal row is released (by the warm start, [`Self::slides_of`]).
    pub(super) fn holds_released(&self) -> bool {
        (self.s.unilateral.iter().zip(&self.s.slides)).any(|(&u, &s)| u && s != 0.0)
    }

    /// Where Newton runs with its exact Jacobian (it failed without it): the holding normal
    /// row that pulls hardest released, alone (the others' λ, solved with it holding, may pull
    /// only through it), and Newton to start again from rest; true if one pulled.
    pub(super) fn release_most_pulling(&mut self) -> bool {
        let s = &mut *self.s;
        if !s.exact_friction {
            return false;
        }
        let pulling = (0..s.mu.len()).filter(|&i| s.unilateral[i] && s.slides[i] == 0.0);
        let Some(i) = pulling.min_by(|&a, &b| s.mu[a].total_cmp(&s.mu[b])) else {
            return false;
        };
        if s.mu[i] >= 0.0 {
            return false;
        }
        s.slides[i] = -1.0;
        s.releases[i] = s.releases[i].saturating_add(1);
        for (l, &slide) in s.mu.iter_mut().zip(&s.slides) {
            if slide == 0.0 {
                *l = 0.0;
            }
        }
        s.mu[i] = RELEASED;
        true
    }

    /// A round of the active set for normal row `i`, on the solved λ, where none pulls: a
    /// released row whose corner would go in (its value, in `slips`, below 0) holds again,
    /// unless it was released [`MAX_RELEASES`] times (it then stays released: its force
    /// pushes, and the corner's step into the face is taken back where the contact is met
    /// again); true if it held.
    pub(super) fn flip_normal(&mut self, i: usize) -> bool {
        let cycled = self.s.releases[i] >= MAX_RELEASES;
        if self.s.slides[i] != 0.0 && self.s.slips[i] < 0.0 && !cycled {
            self.s.slides[i] = 0.0;
            return true;
        }
        false
    }
}
