//! The house rules, read from the sources: imports flow one way, functions fit on a screen.

mod functions;
mod layers;
