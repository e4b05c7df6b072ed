mod bodies;
mod comparisons;
mod drives;
mod friction;
mod fuzz;
mod refused;
mod sleigh;
mod walls;
