//! Recording runs: one MCAP file per run (JSON messages with JSON-Schema schemas, plus
//! Foxglove's well-known schemas for the 3D and Image panels), reading it back for plots,
//! and small golden text trajectories for regression.
//!
//! Everything here turns a [`Trajectory`](crate::sim::Trajectory) into bytes or back; the
//! same trajectory always gives the same message payloads. Every channel is one row of the
//! channel [`TABLE`]: its schema, when a run has it, how it is written and read.

mod calibration;
mod channel;
mod display;
mod files;
mod foxglove;
mod golden;
mod image_messages;
mod input;
mod mcap_reader;
mod mcap_writer;
mod messages;
mod parts;
mod recorder;
mod recording;
mod safety_messages;
mod table;
mod target_messages;

pub use crate::base64::decode as base64_decode;
pub use calibration::{CONDITION, ESTIMATE};
pub use channel::{nanoseconds, ChannelDef};
pub use files::write_atomically;
pub use foxglove::{PoseInFrame, Time, LEFT_CAMERA_FRAME};
pub use golden::{
    compare_golden, golden_path, golden_table, golden_text, parse_golden, Divergence, GoldenTable, Tolerances,
};
pub use golden::{table_text, GOLDEN_PERIOD_S};
pub use image_messages::{png_bytes, CompressedImage};
pub use input::RunRecordInput;
pub use mcap_reader::{read_run, read_run_bytes};
pub use mcap_writer::{encode_run, write_run, METADATA_NAME};
pub use recording::{Recording, RunMetadata};
pub use table::{schema_document, Channel, CHANNELS, TABLE};
