//! Reading a run's MCAP file back into the [`Trajectory`](crate::sim::Trajectory) it was
//! written from, with the run's metadata: each message goes to its channel's row of the
//! channel [`TABLE`](super::table::TABLE).

use std::collections::BTreeMap;
use std::path::Path;

use super::mcap_writer::METADATA_NAME;
use super::parts::Parts;
use super::recording::{Recording, RunMetadata};
use super::table::channel_of_topic;
use crate::effect;
use crate::error::{Error, Result};
use crate::sim::Stop;

/// Read a run's MCAP file.
pub fn read_run(path: &Path) -> Result<Recording> {
    let bytes = std::fs::read(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    read_run_bytes(&bytes, path)
}

/// The `vs6d-sim` metadata record's fields (empty when there is none).
fn metadata_fields(bytes: &[u8]) -> std::result::Result<BTreeMap<String, String>, String> {
    let summary = mcap::Summary::read(bytes)
        .map_err(|e| format!("cannot read the summary: {e}"))?
        .ok_or_else(|| "no summary section (the file is incomplete)".to_string())?;
    let mut fields = BTreeMap::new();
    for index in summary.metadata_indexes.iter().filter(|m| m.name == METADATA_NAME) {
        fields =
            mcap::read::metadata(bytes, index).map_err(|e| format!("cannot read metadata: {e}"))?.metadata;
    }
    Ok(fields)
}

/// Every message of the file, each read into its channel's part: a topic the channel table
/// does not know is a world effect's channel if the writer marked it so, and skipped
/// otherwise.
fn read_parts(bytes: &[u8]) -> std::result::Result<Parts, String> {
    let mut parts = Parts::default();
    for message in mcap::MessageStream::new(bytes).map_err(|e| format!("cannot read messages: {e}"))? {
        let message = message.map_err(|e| format!("cannot read a message: {e}"))?;
        let topic = message.channel.topic.as_str();
        let channel = &message.channel;
        let read = match channel_of_topic(topic) {
            Some(row) => (row.read)(&message.data, &mut parts),
            None if effect::is_marked(&channel.metadata) && channel.message_encoding == "json" => {
                let schema = channel.schema.as_ref().map(|s| (s.name.as_str(), s.data.as_ref()));
                parts.effect_message(topic, schema, &message.data)
            }
            None => Ok(()),
        };
        read.map_err(|e| format!("{topic}: bad message: {e}"))?;
    }
    Ok(parts)
}

/// Read a run from MCAP bytes; `path` only names the source in errors.
///
/// Every sample field is recorded, so the samples, goals and `stop` are the simulated ones
/// exactly. The events are the recorded ones, which end with the writer's closing `status`
/// event; `hold_s` is not recorded and reads as 0.
pub fn read_run_bytes(bytes: &[u8], path: &Path) -> Result<Recording> {
    let err = |reason: String| Error::Record { path: path.to_path_buf(), reason };
    let fields = metadata_fields(bytes).map_err(err)?;
    let field = |k: &str| fields.get(k).cloned().unwrap_or_default();
    // Recordings made before the key existed say nothing of a stop.
    let stop: Option<Stop> = match fields.get("stop") {
        Some(text) => serde_json::from_str(text).map_err(|e| err(format!("metadata stop: {e}")))?,
        None => None,
    };
    let parts = read_parts(bytes).map_err(err)?;
    let metadata = RunMetadata {
        scenario: field("scenario"),
        scenario_toml: field("scenario_toml"),
        include_toml: fields.get("include_toml").cloned(),
        crate_version: field("crate_version"),
        git_revision: field("git_revision"),
        image_size_px: parts.image_size_px,
    };
    let trajectory = parts.trajectory(field("law"), field("variant"), stop).map_err(err)?;
    Ok(Recording { trajectory, metadata })
}
