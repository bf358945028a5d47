//! A scenario's whole batch: every planned run simulated in parallel, evaluated, and summed
//! up as the typed `summary.json`. No printing and no files: the caller records each run
//! and shows progress through an [`Observer`].

pub mod golden;
pub mod run;
pub mod summary;

pub use run::{run, run_with, Batch, Observer};
pub use summary::{ClaimVerdict, RunSummary, Summary};
