//! nhfork's tests, laid out like src/.

mod bench;
mod bodies;
mod claims;
mod cli;
mod common;
mod engine;
mod fork;
mod house;
mod method;
mod record;
mod reference;
mod run;
mod scenario;
mod sleigh;
mod stability;
mod sweep;
