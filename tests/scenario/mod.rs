mod bodies;
mod comparisons;
mod drives;
mod refused;
mod sleigh;
mod walls;
