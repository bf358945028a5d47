//! Recording runs: one MCAP file per run (JSON messages with JSON-Schema schemas, plus
//! Foxglove's well-known schemas for the 3D and Image panels), reading it back for plots,
//! and small golden text trajectories for regression.
//!
//! Everything here turns a [`Trajectory`](crate::sim::Trajectory) into bytes or back; the
//! same trajectory always gives the same message payloads.

pub mod calibration;
pub mod files;
pub mod foxglove;
pub mod golden;
pub mod mcap_reader;
pub mod mcap_writer;
pub mod messages;
pub mod recording;
pub mod safety_messages;
pub mod schemas;
pub mod target_messages;

pub use files::write_atomically;
pub use golden::{
    compare_golden, golden_path, golden_table, golden_text, parse_golden, Divergence, GoldenTable, Tolerances,
};
pub use mcap_reader::{read_run, read_run_bytes};
pub use mcap_writer::{encode_run, write_run, RunRecordInput, METADATA_NAME};
pub use recording::{Recording, RunMetadata};
pub use schemas::{schema_document, ChannelDef, CHANNELS};
