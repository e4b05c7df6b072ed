mod collapse;
mod metrics;
mod reactions;
