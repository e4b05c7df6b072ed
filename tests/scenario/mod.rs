mod comparisons;
mod refused;
