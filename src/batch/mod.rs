//! A scenario's whole batch: every planned run simulated in parallel, evaluated, its claims
//! judged, and summed up as the typed `summary.json`; and the golden regression of whole
//! runs. The batch itself prints nothing and writes nothing: the caller records each run and
//! shows progress through an [`Observer`]. Only [`golden`] touches files, reading the golden
//! tables it compares with.

mod claims;
mod golden;
mod metric_values;
mod run;
mod run_summary;
mod schedule;
mod summary;

pub use golden::{compare_with_file, golden_jobs, golden_tables, orphan_files, GoldenOutcome};
pub use run::{run, run_with, Batch, Observer};
pub use schedule::longest_first;
pub use summary::{ClaimVerdict, RunSummary, Summary};
