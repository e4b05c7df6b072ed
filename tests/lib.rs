//! nhfork's tests, laid out like src/.

mod cli;
mod common;
mod fork;
mod record;
mod reference;
mod run;
mod scenario;
