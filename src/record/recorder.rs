//! The message sink a channel's writer puts its messages into.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use mcap::Writer;
use serde::Serialize;

use crate::error::{Error, Result};

/// What errors of an in-memory recording name as their path.
pub const MEMORY: &str = "<in memory>";

/// A recording error at `path`.
pub fn record_error(path: &Path, reason: impl std::fmt::Display) -> Error {
    Error::Record { path: PathBuf::from(path), reason: reason.to_string() }
}

/// The MCAP writer with the registered channels' ids and message counts.
pub struct Recorder {
    /// The writer, into memory.
    pub writer: Writer<Cursor<Vec<u8>>>,
    /// Each registered channel's id, in registration order.
    ids: Vec<u16>,
    /// Messages written so far on each registered channel.
    sequence: Vec<u32>,
    /// One message's JSON, reused from message to message.
    buf: Vec<u8>,
}

impl Recorder {
    /// A recorder writing to `writer`, on the channels of ids `ids`.
    pub fn new(writer: Writer<Cursor<Vec<u8>>>, ids: Vec<u16>) -> Recorder {
        Recorder { writer, sequence: vec![0; ids.len()], ids, buf: Vec::new() }
    }

    /// The sink of registered channel number `slot`.
    pub fn out(&mut self, slot: usize) -> Out<'_> {
        Out { rec: self, slot }
    }
}

/// One channel's sink.
pub struct Out<'a> {
    rec: &'a mut Recorder,
    slot: usize,
}

impl Out<'_> {
    /// Write `message` as JSON at `ns` (its log and publish time).
    pub fn put<T: Serialize + ?Sized>(&mut self, ns: u64, message: &T) -> Result<()> {
        let rec = &mut *self.rec;
        rec.buf.clear();
        serde_json::to_writer(&mut rec.buf, message).map_err(|e| record_error(Path::new(MEMORY), e))?;
        let header = MessageHeader {
            channel_id: rec.ids[self.slot],
            sequence: rec.sequence[self.slot],
            log_time: ns,
            publish_time: ns,
        };
        rec.sequence[self.slot] += 1;
        rec.writer.write_to_known_channel(&header, &rec.buf).map_err(|e| record_error(Path::new(MEMORY), e))
    }

    /// How many messages this channel has had so far.
    pub fn count(&self) -> usize {
        self.rec.sequence[self.slot] as usize
    }
}
