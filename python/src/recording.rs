//! `read_recording`: a run's MCAP file as its channels' messages (JSON text, as recorded)
//! and its metadata records; `vs6d_sim.read_recording` makes one DataFrame per channel.

use std::collections::BTreeMap;
use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::arg;
use crate::errors::to_py;

/// One channel: topic, schema name, and each message's log time (ns) and JSON text.
type Channel = (String, String, Vec<u64>, Vec<String>);

/// Metadata records: name → key → value.
type Metadata = BTreeMap<String, BTreeMap<String, String>>;

/// Read the recording at `path`: its channels in the order first seen, and its metadata
/// records (name → key → value). A file that is not a complete recording raises the
/// library's error.
/// Read the recording at `path`: its channels in the order first seen, and its metadata
/// records (name → key → value). A file that is not a complete recording raises the
/// library's error. Arguments: path.
pub fn read_recording(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let path: String = arg(args, 0)?;
    let read = py.detach(|| read(Path::new(&path))).map_err(to_py)?;
    Ok(read.into_pyobject(py)?.into_any().unbind())
}

fn read(path: &Path) -> vs6d_sim::Result<(Vec<Channel>, Metadata)> {
    let err = |reason: String| vs6d_sim::Error::Record { path: path.to_path_buf(), reason };
    let bytes =
        std::fs::read(path).map_err(|cause| vs6d_sim::Error::Io { path: path.to_path_buf(), cause })?;
    let summary = mcap::Summary::read(&bytes)
        .map_err(|e| err(format!("cannot read the summary: {e}")))?
        .ok_or_else(|| err("no summary section (the file is incomplete)".into()))?;
    let mut metadata = BTreeMap::new();
    for index in &summary.metadata_indexes {
        let m = mcap::read::metadata(&bytes, index).map_err(|e| err(format!("cannot read metadata: {e}")))?;
        metadata.insert(m.name, m.metadata);
    }
    let mut channels: Vec<Channel> = Vec::new();
    for message in mcap::MessageStream::new(&bytes).map_err(|e| err(format!("cannot read messages: {e}")))? {
        let message = message.map_err(|e| err(format!("cannot read a message: {e}")))?;
        let topic = &message.channel.topic;
        let i = match channels.iter().position(|c| &c.0 == topic) {
            Some(i) => i,
            None => {
                let schema = message.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
                channels.push((topic.clone(), schema, Vec::new(), Vec::new()));
                channels.len() - 1
            }
        };
        let text = String::from_utf8(message.data.to_vec())
            .map_err(|_| err(format!("{topic}: a message is not UTF-8 JSON")))?;
        channels[i].2.push(message.log_time);
        channels[i].3.push(text);
    }
    Ok((channels, metadata))
}
