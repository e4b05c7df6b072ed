mod bodies;
mod comparisons;
mod friction;
mod refused;
mod sleigh;
mod walls;
