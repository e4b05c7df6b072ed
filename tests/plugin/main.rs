//! The joints plugin and the models as a user with `default-features = false` has them; the
//! tests that compare with the reference solvers, or serialize, need those features.

mod fork;
#[cfg(feature = "parallel")]
mod parallel;
mod serde;
mod sleigh;
