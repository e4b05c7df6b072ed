//! The joints plugin and the models as a user with `default-features = false` has them; the
//! tests that compare with the reference solvers, or serialize, need those features. Each
//! precision's build (`--features f64` or `--features f32` alone) tests its own flavour.

#[cfg(feature = "f64")]
mod dense;
#[cfg(feature = "f64")]
mod drive;
mod flavours;
#[cfg(feature = "f64")]
mod fork;
#[cfg(feature = "f64")]
mod friction;
#[cfg(feature = "f64")]
mod hitch;
#[cfg(feature = "f64")]
mod impact;
#[cfg(feature = "f64")]
mod kinematic;
#[cfg(all(feature = "f64", feature = "parallel"))]
mod parallel;
mod plain;
#[cfg(feature = "f64")]
mod plain_bodies;
mod prelude;
#[cfg(feature = "f64")]
mod pushing;
#[cfg(feature = "f64")]
mod random_worlds;
#[cfg(feature = "f64")]
mod refine;
#[cfg(feature = "f64")]
mod resting;
#[cfg(feature = "serde")]
mod resume;
#[cfg(feature = "f64")]
mod serde;
#[cfg(feature = "f64")]
mod skid;
#[cfg(feature = "f64")]
mod sleep;
#[cfg(feature = "f64")]
mod sleigh;
#[cfg(feature = "f64")]
mod sliding;
#[cfg(feature = "f64")]
mod steering;
#[cfg(feature = "f64")]
mod transaction;
#[cfg(feature = "f64")]
mod world;
#[cfg(feature = "f64")]
mod world_contacts;
