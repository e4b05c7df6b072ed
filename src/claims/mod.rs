//! `nhfork claims`: the claims of Zeković (2008), listed in
//! [the fork's docs](crate::fork#the-papers-claims-and-misprints), each decided by numbers
//! measured on the paper's data, on the special cases it names and on random data from a fixed
//! seed.
//!
//! Every [`Row`] holds a measured value, a threshold and what the claim predicts for it
//! ([`Expect`]: the quantity vanishes, or it does not), as printed and, where a correction is
//! stated, as corrected. Its verdicts are [`row_verdict`] of those; a statement's verdict is
//! [`statement_verdict`] of its rows' outcomes. Nothing here names a verdict in advance.
//!
//! The motions are the Lagrange–d'Alembert equations in Cartesian coordinates
//! ([`motion`]), the closed form, the vakonomic equations of section 4
//! ([`crate::reference::vakonomic`]) and, for the reactions, the engine.

pub mod data;
mod measure;
pub mod motion;
pub mod record;
pub mod render;
pub mod section4;
pub mod verdict;

pub use measure::paper_law;
pub use section4::Detail;
pub use verdict::{
    Expect, Form, MARGIN, Outcome, Source, Verdict, outcome, row_verdict, statement_verdict,
};

/// A measured value: one number per data set of the row's family, and optionally the text to
/// show instead of the deciding number (e.g. the distances at t = 1, 2, 5).
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// One per data set.
    pub values: Vec<f64>,
    /// Shown in the table instead of the deciding value, if set.
    pub shown: Option<String>,
}

impl Value {
    /// Of these values.
    pub fn of(values: Vec<f64>) -> Self {
        Self {
            values,
            shown: None,
        }
    }

    /// With a text to show.
    pub fn shown(mut self, text: String) -> Self {
        self.shown = Some(text);
        self
    }

    /// The value that decides `expect`: the worst data set for it.
    pub fn deciding(&self, expect: Expect) -> f64 {
        expect.deciding(&self.values)
    }
}

/// One claim on one family of data.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The statement's id in [`STATEMENTS`].
    pub id: &'static str,
    /// The family of data.
    pub data: String,
    /// True when the data are the paper's stated special cases.
    pub special: bool,
    /// What is measured.
    pub quantity: &'static str,
    /// The measured value.
    pub value: Value,
    /// The threshold between "vanishes" and "does not".
    pub threshold: f64,
    /// The prediction of the claim as printed, if this row checks it.
    pub printed: Option<Expect>,
    /// The prediction of the corrected claim, if this row checks it.
    pub corrected: Option<Expect>,
}

impl Row {
    /// Whether the value bears out `expect`.
    pub fn satisfied(&self, expect: Expect) -> bool {
        expect.satisfied(self.value.deciding(expect), self.threshold)
    }

    /// The verdict on the claim as printed.
    pub fn printed_verdict(&self) -> Option<Verdict> {
        self.printed
            .map(|e| row_verdict(self.value.deciding(e), self.threshold, e, Form::Printed))
    }

    /// The verdict on the corrected claim.
    pub fn corrected_verdict(&self) -> Option<Verdict> {
        self.corrected
            .map(|e| row_verdict(self.value.deciding(e), self.threshold, e, Form::Corrected))
    }

    /// The statement this row checks.
    pub fn statement(&self) -> &'static Statement {
        statement(self.id)
    }
}

/// One of the paper's statements.
#[derive(Debug)]
pub struct Statement {
    /// Id: the claim's number in [the fork's list](crate::fork#the-papers-claims-and-misprints)
    /// and a letter.
    pub id: &'static str,
    /// The claim's number in [the fork's list](crate::fork#the-papers-claims-and-misprints)
    /// (1–6).
    pub claim: u8,
    /// Where in the paper.
    pub location: &'static str,
    /// The statement in a few words.
    pub text: &'static str,
    /// The correction the corrected rows check, if any.
    pub correction: Option<&'static str>,
}

/// Every statement checked, in order.
pub static STATEMENTS: &[Statement] = &[
    Statement {
        id: "1a",
        claim: 1,
        location: "§1, (1.1), (1.2)",
        text: "both of (1.2) give (1.1)",
        correction: Some("second of (1.2) with ẋ2 for ẋ1: ẋ2 sin φ − ẏ2 cos φ = 0"),
    },
    Statement {
        id: "1b",
        claim: 1,
        location: "§1, (1.1), (1.2)",
        text: "(1.1) with either one of (1.2) gives the other",
        correction: Some(
            "only while v1 ≠ 0 (with the first) and v2 ≠ 0 (with the second): not on the line (v1 = 0) nor the circle (v2 = 0)",
        ),
    },
    Statement {
        id: "1c",
        claim: 1,
        location: "§1",
        text: "R1·R2 = 0",
        correction: None,
    },
    Statement {
        id: "2",
        claim: 2,
        location: "§2, (2.5)",
        text: "ξ̇ = C1 and ξφ̇ = C2 are first integrals",
        correction: None,
    },
    Statement {
        id: "3a",
        claim: 3,
        location: "§2, (2.6)",
        text: "ξ = ξ̇0 t + ξ0, φ = (ξ0φ̇0/ξ̇0) ln(ξ̇0 t + ξ0) + C3 (ξ̇0 ≠ 0)",
        correction: None,
    },
    Statement {
        id: "3b",
        claim: 3,
        location: "§2, laws of motion",
        text: "the laws of motion of M1, M2 (paper's data)",
        correction: Some("(t+1) for e^(t+1)"),
    },
    Statement {
        id: "3c",
        claim: 3,
        location: "§2, laws of motion",
        text: "the laws follow from (2.2), (2.6): they keep the constraints",
        correction: Some("(t+1) for e^(t+1)"),
    },
    Statement {
        id: "4a",
        claim: 4,
        location: "§2",
        text: "ξ̇0 = 0: M2 at rest, M1 uniformly on a circle of radius ξ0",
        correction: None,
    },
    Statement {
        id: "4b",
        claim: 4,
        location: "§2",
        text: "M1 at rest: M2 uniformly along the fixed line M1M2",
        correction: None,
    },
    Statement {
        id: "5a",
        claim: 5,
        location: "§3, first linear integral",
        text: "(q3−q1)(q̇4−q̇2) + (q4−q2)(q̇3−q̇1) = const",
        correction: Some("− for +, and divided by ξ = |(q3−q1, q4−q2)| as the second is: ξφ̇"),
    },
    Statement {
        id: "5b",
        claim: 5,
        location: "§3, second linear integral",
        text: "((q3−q1)(q̇3−q̇1) + (q4−q2)(q̇4−q̇2))/ξ = const",
        correction: None,
    },
    Statement {
        id: "5c",
        claim: 5,
        location: "§3, cyclic Q4",
        text: "P4 = (Q3)²Q̇4 = ξ²φ̇ = const",
        correction: None,
    },
    Statement {
        id: "5d",
        claim: 5,
        location: "§3, cyclic Q3",
        text: "\"P4\" = Q̇3 = ξ̇ = const (P3 meant)",
        correction: None,
    },
    Statement {
        id: "5e",
        claim: 5,
        location: "§3, L*",
        text: "L* = ½(Q̇1² + Q̇2²) + ½(Q̇3Q̇4)² is T on the constraints",
        correction: Some("(Q3Q̇4)² for (Q̇3Q̇4)²"),
    },
    Statement {
        id: "6a",
        claim: 6,
        location: "§4, (4.1)–(4.6)",
        text: "the actual motion solves the vakonomic equations iff φ = const or ξ̇ = 0",
        correction: Some("iff φ = const: the circle (ξ̇ = 0, φ̇ ≠ 0) is not vakonomic for any λ"),
    },
    Statement {
        id: "6b",
        claim: 6,
        location: "§4",
        text: "some λ(0) makes the vakonomic motion the actual one iff φ = const or ξ̇ = 0",
        correction: Some("iff φ = const"),
    },
    Statement {
        id: "6c",
        claim: 6,
        location: "§4",
        text: "vakonomic from λ(0) = 0 is the actual motion iff φ = const or ξ̇ = 0",
        correction: Some("iff φ = const"),
    },
    Statement {
        id: "6d",
        claim: 6,
        location: "§4, (4.3), (4.6)",
        text: "vakonomic from λ(0) = C − p(0), C = m1v1(0), is the actual motion iff φ = const or ξ̇ = 0",
        correction: Some("iff φ = const"),
    },
];

/// The statement of an id (panics on an unknown id: the ids are this module's own).
pub fn statement(id: &str) -> &'static Statement {
    STATEMENTS
        .iter()
        .find(|s| s.id == id)
        .unwrap_or_else(|| panic!("no statement {id}"))
}

/// A statement's verdict, from its rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The statement.
    pub id: &'static str,
    /// How its printed rows came out.
    pub printed: Outcome,
    /// How its corrected rows came out.
    pub corrected: Outcome,
    /// The verdict.
    pub verdict: Verdict,
}

/// The verdict of every statement that has rows, in [`STATEMENTS`] order.
pub fn summaries(rows: &[Row]) -> Vec<Summary> {
    STATEMENTS
        .iter()
        .filter_map(|st| {
            let mine: Vec<&Row> = rows.iter().filter(|r| r.id == st.id).collect();
            if mine.is_empty() {
                return None;
            }
            let of = |pick: fn(&Row) -> Option<Expect>| {
                let v: Vec<(bool, bool)> = mine
                    .iter()
                    .filter_map(|r| pick(r).map(|e| (r.satisfied(e), r.special)))
                    .collect();
                outcome(&v)
            };
            let printed = of(|r| r.printed);
            let corrected = of(|r| r.corrected);
            Some(Summary {
                id: st.id,
                printed,
                corrected,
                verdict: statement_verdict(printed, corrected),
            })
        })
        .collect()
}

/// Everything `nhfork claims` reports.
#[derive(Clone, Debug)]
pub struct Report {
    /// One per claim and family of data.
    pub rows: Vec<Row>,
    /// Section 4 in detail, on the paper's data, the circle and the line.
    pub section4: Vec<Detail>,
    /// Early stops of the motions measured (none expected), as text.
    pub stops: Vec<String>,
}

/// Measures every claim.
pub fn evaluate() -> Report {
    let f = data::Families::new();
    let m = motion::Motions::of([&f.paper, &f.circle, &f.line, &f.random, &f.forced]);
    let mut rows = Vec::new();
    measure::claim1(&f, &m, &mut rows);
    measure::claim2(&f, &m, &mut rows);
    measure::claim3(&f, &m, &mut rows);
    measure::claim4(&f, &m, &mut rows);
    measure::claim5(&f, &m, &mut rows);
    let section4 = section4::claim6(&f, &mut rows);
    let stops = m
        .iter()
        .filter_map(|(name, mo)| mo.stop.as_ref().map(|s| format!("{name}: {s}")))
        .collect();
    Report {
        rows,
        section4,
        stops,
    }
}
