mod comparisons;
mod refused;
mod sleigh;
