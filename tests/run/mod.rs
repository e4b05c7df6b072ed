mod collapse;
mod metrics;
mod mutations;
mod reactions;
mod sleigh;
