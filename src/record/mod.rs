//! Recording runs: one MCAP file per run (JSON messages with JSON-Schema schemas, plus
//! Foxglove's well-known schemas for the 3D and Image panels), reading it back for plots,
//! and small golden text trajectories for regression.
//!
//! Everything here turns a [`Trajectory`](crate::sim::Trajectory) into bytes or back; the
//! same trajectory always gives the same message payloads. Every channel is one row of the
//! channel [`TABLE`]: its schema, when a run has it, how it is written and read.

pub mod calibration;
pub mod channel;
pub mod display;
pub mod files;
pub mod foxglove;
pub mod golden;
pub mod input;
pub mod mcap_reader;
pub mod mcap_writer;
pub mod messages;
pub mod parts;
pub mod recorder;
pub mod recording;
pub mod safety_messages;
pub mod table;
pub mod target_messages;

pub use channel::ChannelDef;
pub use files::write_atomically;
pub use golden::{
    compare_golden, golden_path, golden_table, golden_text, parse_golden, Divergence, GoldenTable, Tolerances,
};
pub use input::RunRecordInput;
pub use mcap_reader::{read_run, read_run_bytes};
pub use mcap_writer::{encode_run, write_run, METADATA_NAME};
pub use recording::{Recording, RunMetadata};
pub use table::{schema_document, Channel, CHANNELS, TABLE};
