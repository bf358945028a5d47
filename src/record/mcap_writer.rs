//! Writing one run to an MCAP file: JSON messages on the channels of the channel
//! [`TABLE`](super::table::TABLE), a `vs6d-sim` metadata record and the URDF as an
//! attachment.
//!
//! Log and publish times are the simulated time in nanoseconds and nothing reads a clock,
//! so the same trajectory gives byte-identical files.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use mcap::records::Metadata;
use mcap::{Attachment, Compression, WriteOptions, Writer};

pub use super::channel::nanoseconds;
use super::channel::Frame;
pub use super::input::RunRecordInput;
use super::recorder::{record_error, Recorder, MEMORY};
use super::table::{channels_of, Channel};
use crate::effect::{EffectTrack, CHANNEL_MARK};
use crate::error::{Error, Result};

/// Name of the metadata record that describes the run.
pub const METADATA_NAME: &str = "vs6d-sim";
/// Period (s) of the display channels: robot frames in `/tf` and the image annotations.
pub const DISPLAY_PERIOD_S: f64 = 0.02;
/// Period (s) at which the unchanging things (camera frames and calibrations, the scene)
/// are repeated, so a viewer that seeks shows them within this time.
pub const STATIC_PERIOD_S: f64 = 1.0;

/// The zstd level of the chunks. Compression was over half the cost of encoding a run at
/// zstd's default level 3 (its double-fast search); level 1 (the fast strategy) takes a fifth
/// fewer instructions on this JSON and gives files about 9 % smaller. Any zstd reader reads
/// either; the messages are the same.
pub const ZSTD_LEVEL: u32 = 1;

fn metadata(input: &RunRecordInput) -> BTreeMap<String, String> {
    let traj = input.trajectory;
    let mut m = BTreeMap::new();
    m.insert("scenario".to_string(), input.scenario_name.to_string());
    m.insert("scenario_toml".to_string(), input.scenario_toml.to_string());
    if let Some(inc) = input.include_toml {
        m.insert("include_toml".to_string(), inc.to_string());
    }
    m.insert("law".to_string(), traj.law.clone());
    m.insert("variant".to_string(), traj.variant.clone());
    m.insert("crate_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    m.insert("git_revision".to_string(), input.git_revision.to_string());
    m.insert("diverged".to_string(), traj.stop.as_ref().map(ToString::to_string).unwrap_or_default());
    // The same stop as data (JSON `sim::Stop`, `null` when the run ran its full time), so a
    // reader gets back the value and not only its words.
    m.insert("stop".to_string(), serde_json::to_string(&traj.stop).expect("a Stop serializes"));
    m
}

fn mcap_error(e: mcap::McapError) -> Error {
    record_error(Path::new(MEMORY), e)
}

/// Register `channels` (each schema once, under its name), then each world effect's
/// channel (marked as one in its metadata), returning their ids in that order.
fn register(
    writer: &mut Writer<Cursor<Vec<u8>>>,
    channels: &[&Channel],
    effects: &[EffectTrack],
) -> Result<Vec<u16>> {
    let mut schema_ids: BTreeMap<&str, u16> = BTreeMap::new();
    let mut ids = Vec::with_capacity(channels.len());
    for c in channels {
        let id = match schema_ids.get(c.def.schema) {
            Some(id) => *id,
            None => {
                let bytes =
                    serde_json::to_vec(&(c.schema)()).map_err(|e| record_error(Path::new(MEMORY), e))?;
                let id = writer.add_schema(c.def.schema, "jsonschema", &bytes).map_err(mcap_error)?;
                schema_ids.insert(c.def.schema, id);
                id
            }
        };
        ids.push(writer.add_channel(id, c.def.topic, "json", &BTreeMap::new()).map_err(mcap_error)?);
    }
    let mark = BTreeMap::from([(CHANNEL_MARK.to_string(), "true".to_string())]);
    for f in effects {
        let bytes = serde_json::to_vec(&f.schema).map_err(|e| record_error(Path::new(MEMORY), e))?;
        let id = writer.add_schema(&f.schema_name, "jsonschema", &bytes).map_err(mcap_error)?;
        ids.push(writer.add_channel(id, &f.topic, "json", &mark).map_err(mcap_error)?);
    }
    Ok(ids)
}

/// The MCAP bytes of one run.
pub fn encode_run(input: &RunRecordInput) -> Result<Vec<u8>> {
    // Runs are already spread over threads; one compressor thread each avoids oversubscribing.
    let options = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        .compression_threads(0);
    let mut writer = options.create(Cursor::new(Vec::new())).map_err(mcap_error)?;
    writer
        .write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata: metadata(input) })
        .map_err(mcap_error)?;
    writer
        .attach(&Attachment {
            log_time: 0,
            create_time: 0,
            name: "robot.urdf".to_string(),
            media_type: "application/xml".to_string(),
            data: Cow::Borrowed(input.urdf_text.as_bytes()),
        })
        .map_err(mcap_error)?;
    let channels = channels_of(input.trajectory);
    let ids = register(&mut writer, &channels, &input.trajectory.effects)?;
    let mut rec = Recorder::new(writer, ids);
    write_messages(&mut rec, &channels, input)?;
    let mut writer = rec.writer;
    writer.finish().map_err(mcap_error)?;
    Ok(writer.into_inner().into_inner())
}

/// Every message of the run: each sample on every channel in table order and on each world
/// effect's channel, then what the channels write after the last sample.
fn write_messages(rec: &mut Recorder, channels: &[&Channel], input: &RunRecordInput) -> Result<()> {
    let traj = input.trajectory;
    let samples = &traj.samples;
    if let Some(f) = traj.effects.iter().find(|f| f.messages.len() != samples.len()) {
        let reason = format!("{} has {} messages for {} samples", f.topic, f.messages.len(), samples.len());
        return Err(record_error(Path::new(MEMORY), reason));
    }
    let record_dt = if samples.len() > 1 { samples[1].t - samples[0].t } else { DISPLAY_PERIOD_S };
    let stride = |period: f64| ((period / record_dt).round() as usize).max(1);
    let (display, fixed) = (stride(DISPLAY_PERIOD_S), stride(STATIC_PERIOD_S));
    for (i, sample) in samples.iter().enumerate() {
        let frame = Frame {
            input,
            i,
            sample,
            ns: nanoseconds(sample.t),
            display: i % display == 0 || i % fixed == 0,
            fixed: i % fixed == 0,
        };
        for (slot, c) in channels.iter().enumerate() {
            (c.write)(&mut rec.out(slot), &frame)?;
        }
        for (j, track) in traj.effects.iter().enumerate() {
            rec.out(channels.len() + j).put(frame.ns, &track.messages[i])?;
        }
    }
    for (slot, c) in channels.iter().enumerate() {
        if let Some(close) = c.close {
            close(&mut rec.out(slot), traj)?;
        }
    }
    Ok(())
}

/// Write one run to `path` (through `path.partial` and a rename, so a file with the final
/// name is always complete; the partial file is removed on any error). Returns the size
/// of the file in bytes.
pub fn write_run(path: &Path, input: &RunRecordInput) -> Result<u64> {
    let bytes = encode_run(input).map_err(|e| match e {
        Error::Record { reason, .. } => record_error(path, reason),
        other => other,
    })?;
    super::files::write_atomically(path, &bytes)
        .map_err(|e| record_error(path, format!("cannot write: {e}")))?;
    Ok(bytes.len() as u64)
}
