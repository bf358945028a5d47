//! A scenario's whole batch: every planned run simulated in parallel, evaluated, its claims
//! judged, and summed up as the typed `summary.json`; and the golden regression of whole
//! runs. The batch itself prints nothing and writes nothing: the caller records each run and
//! shows progress through an [`Observer`]. Only [`golden`] touches files, reading the golden
//! tables it compares with.

pub mod claims;
pub mod golden;
pub mod metric_values;
pub mod run;
pub mod run_summary;
pub mod schedule;
pub mod summary;

pub use run::{run, run_with, Batch, Observer};
pub use summary::{ClaimVerdict, RunSummary, Summary};
