//! Convergence regions at scale: a sweep file draws many start/goal marker poses (and
//! camera errors, noise levels) around a base scenario, runs every law on each, shards the
//! samples for a cluster, and merges the shards into success rates with intervals.
//!
//! Sample i is a pure function of (sweep seed, i), so shards are independent and the merged
//! result does not depend on how the samples were split.

pub mod axes;
pub mod checkpoint;
pub mod merge;
pub mod runs;
pub mod sample;
pub mod shard;
pub mod spec;
pub mod stats;
pub mod table;
pub mod variant;

pub use spec::{load_sweep, SweepFile, SweepSpec};
