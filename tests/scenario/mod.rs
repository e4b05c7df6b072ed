mod bodies;
mod comparisons;
mod refused;
mod sleigh;
mod walls;
