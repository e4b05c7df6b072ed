//! The engine side: the plugin's joint set, and the fork and the sleigh as rapier bodies with
//! nonholonomic joints.

mod accuracy;
mod allocations;
mod bodies;
mod contacts;
mod drive;
mod joint_set;
mod joints;
pub mod skid;
mod sleigh;
mod walls;
mod world;
