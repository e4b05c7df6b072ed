//! The engine side: the fork as rapier bodies with nonholonomic joints.

mod accuracy;
mod allocations;
mod joints;
mod plugin;
mod sleigh;
