//! Outputs made from a run's samples: the summary table, the CSV and the Rerun recording.
//! Every file is written beside its final path and renamed into place when complete, so an
//! output is either whole or absent.

pub mod csv;
mod output;
pub mod rrd;
pub mod table;

pub use output::OutputFile;
