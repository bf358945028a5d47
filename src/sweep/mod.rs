//! Convergence regions at scale: a sweep file draws many start/goal marker poses (and
//! camera errors, noise levels) around a base scenario, runs every law on each, shards the
//! samples for a cluster, and merges the shards into success rates with intervals.
//!
//! Sample i is a pure function of (sweep seed, i), so shards are independent and the merged
//! result does not depend on how the samples were split.

mod axes;
mod checkpoint;
mod figures;
mod merge;
mod runs;
mod sample;
mod shard;
mod spec;
mod stats;
mod table;
mod variant;

pub use checkpoint::{partial_files, Checkpoint, CheckpointKey};
pub use figures::figures;
pub use merge::merge;
pub use runs::{Kept, Prepared};
pub use shard::{read_shard, shard_samples, Requested, ShardInfo};
pub use spec::{load_sweep, SweepFile, SweepSpec};
pub use table::{csv_text, CsvRow};
pub use variant::variants;
