mod bodies;
mod boxes;
mod comparisons;
mod drives;
mod friction;
mod refused;
mod sleigh;
mod walls;
