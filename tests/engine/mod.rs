//! The engine side: the fork as rapier bodies with nonholonomic joints.

mod accuracy;
mod joints;
mod sleigh;
