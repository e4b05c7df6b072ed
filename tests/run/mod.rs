mod collapse;
mod metrics;
mod reactions;
mod sleigh;
