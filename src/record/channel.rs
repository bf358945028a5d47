//! What a channel is and what its writer sees at each sample.

use schemars::generate::SchemaSettings;
use schemars::transform::RecursiveTransform;
use schemars::{JsonSchema, Schema};
use serde_json::Value;

use super::input::RunRecordInput;
use crate::safety::Safety;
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
    /// The run's safety fields, built once for the recording; None without.
    pub safety: Option<&'a Safety>,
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

/// Closes an object schema: the message structs have exactly the fields they list.
fn close_object(schema: &mut Schema) {
    if schema.get("properties").is_some() {
        schema.insert("additionalProperties".to_string(), Value::Bool(false));
    }
}

/// The JSON Schema (draft 2020-12) of message type `T`, derived from the type itself so it
/// cannot drift from what serde writes. It describes serialisation: every field is required
/// (the writer fills every field; an `Option` is written as `null`). Sub-schemas are inlined
/// rather than referenced, and every object is closed (`additionalProperties: false`), so a
/// message with a field the type lacks is invalid. Keys come out sorted (serde_json's map is
/// ordered), so the schema bytes are the same on every run.
pub fn schema_of<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .with(|s| s.inline_subschemas = true)
        .with_transform(RecursiveTransform(close_object as fn(&mut Schema)))
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}
