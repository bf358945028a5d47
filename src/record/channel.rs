//! What a channel is and what its writer sees at each sample.

pub use crate::schema::schema_of;

use super::input::RunRecordInput;
use crate::sim::Sample;

/// One channel: its topic and the name of its schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelDef {
    /// Topic name.
    pub topic: &'static str,
    /// Schema name: its document's title, and its key in the channel table.
    pub schema: &'static str,
}

/// One recorded sample as the channels' writers see it.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// What the recording is made from.
    pub input: &'a RunRecordInput<'a>,
    /// Index of the sample in the trajectory.
    pub i: usize,
    /// The sample.
    pub sample: &'a Sample,
    /// Its time in nanoseconds (the messages' log and publish time).
    pub ns: u64,
    /// Whether the display channels (`/tf`'s robot frames, the annotations) publish now.
    pub display: bool,
    /// Whether the unchanging things (camera frames and calibrations, the scene) are
    /// repeated now.
    pub fixed: bool,
}

/// Simulated seconds → nanoseconds.
pub fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}
