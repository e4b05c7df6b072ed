mod collapse;
mod metrics;
