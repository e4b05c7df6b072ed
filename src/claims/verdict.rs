//! Verdicts as functions of measured numbers: a row's verdict of (value, threshold, what the
//! claim predicts, printed or corrected), and a statement's verdict of its rows.

use std::fmt;

/// The one rule of every threshold: a measured value counts as zero when it is within
/// `MARGIN` times the measurement's own error bound ([`Source::error_bound`]).
pub const MARGIN: f64 = 1000.0;

/// The integrator tolerance (rtol = atol) of every motion the claims integrate: the motions'
/// (`motion::TOLERANCE`) and section 4's (`section4::TOLERANCE`) are this one.
pub const MOTION_TOLERANCE: f64 = 1e-12;

/// Where a measured quantity comes from, which sets its own error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A formula evaluated on the data themselves: its error is round-off, f64's ε.
    Formula,
    /// Along reference motions integrated at rtol = atol = [`MOTION_TOLERANCE`] (the claims'
    /// motions and section 4's): that tolerance.
    Motion,
    /// Along the engine's steps of `dt`: the round-off of a velocity difference over a step,
    /// ε / dt of the speeds.
    Engine {
        /// The step.
        dt: f64,
    },
}

impl Source {
    /// The measurement's own error bound, relative to the quantity's scale.
    pub fn error_bound(self) -> f64 {
        match self {
            Self::Formula => f64::EPSILON,
            Self::Motion => MOTION_TOLERANCE,
            Self::Engine { dt } => f64::EPSILON / dt,
        }
    }

    /// The threshold of a row measured this way: [`MARGIN`] × [`Self::error_bound`].
    pub fn threshold(self) -> f64 {
        MARGIN * self.error_bound()
    }
}

/// What a claim predicts for the measured quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expect {
    /// The quantity vanishes: value ≤ threshold (a drift, a distance, a residual).
    Vanishes,
    /// The quantity does not vanish: value > threshold (two motions part).
    Exceeds,
}

impl Expect {
    /// Whether `value` bears the prediction out against `threshold`. NaN bears out nothing.
    pub fn satisfied(self, value: f64, threshold: f64) -> bool {
        match self {
            Self::Vanishes => value <= threshold,
            Self::Exceeds => value > threshold,
        }
    }

    /// The deciding value of several data sets: the largest for `Vanishes`, the smallest for
    /// `Exceeds` (a claim about every data set), NaN if any value is NaN.
    pub fn deciding(self, values: &[f64]) -> f64 {
        if values.is_empty() || values.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        match self {
            Self::Vanishes => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Self::Exceeds => values.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }

    /// "= 0" or "≠ 0", for the table.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Vanishes => "= 0",
            Self::Exceeds => "≠ 0",
        }
    }
}

/// The form of a claim a row checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// As the paper prints it.
    Printed,
    /// After the correction stated for its statement.
    Corrected,
}

/// A verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The claim holds as printed.
    Holds,
    /// The claim holds once the stated correction is made.
    HoldsAfterCorrection,
    /// The claim does not hold.
    DoesNotHold,
    /// The claim, stated generally, holds only in the paper's stated special cases.
    HoldsOnlyInSpecialCases,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Holds => "holds",
            Self::HoldsAfterCorrection => "holds after a stated correction",
            Self::DoesNotHold => "does not hold",
            Self::HoldsOnlyInSpecialCases => "holds only in the stated special cases",
        })
    }
}

/// A row's verdict: from the measured value, the threshold, the prediction and the form.
pub fn row_verdict(value: f64, threshold: f64, expect: Expect, form: Form) -> Verdict {
    match (expect.satisfied(value, threshold), form) {
        (true, Form::Printed) => Verdict::Holds,
        (true, Form::Corrected) => Verdict::HoldsAfterCorrection,
        (false, _) => Verdict::DoesNotHold,
    }
}

/// How a set of rows of one form came out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// No row of this form.
    Absent,
    /// Every row bore its prediction out.
    All,
    /// Exactly the rows on the stated special cases did (at least one of them, and at least
    /// one row on other data did not).
    SpecialOnly,
    /// Anything else.
    Mixed,
}

/// The outcome of rows given as (satisfied, on special-case data).
pub fn outcome(rows: &[(bool, bool)]) -> Outcome {
    if rows.is_empty() {
        return Outcome::Absent;
    }
    if rows.iter().all(|&(ok, _)| ok) {
        return Outcome::All;
    }
    let exactly_special = rows.iter().all(|&(ok, special)| ok == special);
    let some_special = rows.iter().any(|&(_, special)| special);
    if exactly_special && some_special {
        Outcome::SpecialOnly
    } else {
        Outcome::Mixed
    }
}

/// A statement's verdict from the outcomes of its printed and its corrected rows: holds if every
/// printed row does; else holds after the correction if every corrected row does; else holds
/// only in the special cases if exactly the printed rows on them do; else does not hold.
pub fn statement_verdict(printed: Outcome, corrected: Outcome) -> Verdict {
    match (printed, corrected) {
        (Outcome::All, _) => Verdict::Holds,
        (_, Outcome::All) => Verdict::HoldsAfterCorrection,
        (Outcome::SpecialOnly, _) => Verdict::HoldsOnlyInSpecialCases,
        _ => Verdict::DoesNotHold,
    }
}
