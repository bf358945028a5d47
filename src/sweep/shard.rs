//! One shard's files: which samples it holds, `DIR/shard-K-of-N.{csv,json}`, its `.json`
//! record ([`ShardInfo`]), and reading a finished shard back.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::axes::AxisClass;
use super::table::{header, CsvRow};
use crate::error::{Error, Result};

/// What a shard's `.json` records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardInfo {
    /// The sweep's name.
    pub sweep: String,
    /// Hash of the sweep file (shards of different files do not merge).
    pub sweep_hash: String,
    /// Crate version that ran it.
    pub crate_version: String,
    /// Git revision of the checkout that ran it.
    pub git_revision: String,
    /// This shard (0-based).
    pub shard: usize,
    /// Number of shards.
    pub shards: usize,
    /// Total samples of the sweep.
    pub samples_total: usize,
    /// The sample indices this shard ran.
    pub samples: Vec<usize>,
    /// Rows written (runs).
    pub runs: usize,
    /// Samples no draw could make (they have no rows), by index.
    #[serde(default)]
    pub undrawn: Vec<usize>,
    /// What the sweep file asks its sampler to cover (rotation-group mode), for the coverage
    /// check; None in the optical-axis mode.
    #[serde(default)]
    pub requested: Option<Requested>,
}

/// The classes and rotation range a rotation-group sweep asks for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Requested {
    /// Axis classes.
    pub axes: Vec<AxisClass>,
    /// Relative rotation range (deg).
    pub rotation_deg: [f64; 2],
}

impl Requested {
    /// What a sampler asks for (None in the optical-axis mode).
    pub fn of(p: &super::spec::PoseSampler) -> Option<Requested> {
        p.rotation_deg.map(|r| Requested { axes: p.axes.clone(), rotation_deg: r })
    }
}

/// The sample indices of shard `k` of `n`: a contiguous block.
pub fn shard_samples(samples: usize, k: usize, n: usize) -> Vec<usize> {
    (k * samples / n..(k + 1) * samples / n).collect()
}

/// `DIR/shard-K-of-N` (without extension).
pub fn shard_stem(dir: &Path, k: usize, n: usize) -> PathBuf {
    dir.join(format!("shard-{k}-of-{n}"))
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |cause| Error::Io { path: path.to_path_buf(), cause }
}

fn bad(path: &Path, reason: String) -> Error {
    Error::Record { path: path.to_path_buf(), reason }
}

/// Read a shard's info and rows, checking that they agree; None if either file is missing.
pub fn read_shard(dir: &Path, k: usize, n: usize) -> Result<Option<(ShardInfo, Vec<CsvRow>)>> {
    let stem = shard_stem(dir, k, n);
    let (json, csv) = (stem.with_extension("json"), stem.with_extension("csv"));
    if !json.exists() || !csv.exists() {
        return Ok(None);
    }
    let info: ShardInfo = serde_json::from_str(&std::fs::read_to_string(&json).map_err(io(&json))?)
        .map_err(|e| bad(&json, format!("not a shard record: {e}")))?;
    let text = std::fs::read_to_string(&csv).map_err(io(&csv))?;
    let mut lines = text.lines();
    if lines.next() != Some(header().as_str()) {
        return Err(bad(&csv, "the header is not the sweep's".into()));
    }
    let rows = lines
        .enumerate()
        .map(|(i, l)| CsvRow::parse(l).ok_or_else(|| bad(&csv, format!("line {}: malformed row", i + 2))))
        .collect::<Result<Vec<_>>>()?;
    if rows.len() != info.runs || info.shard != k || info.shards != n {
        return Err(bad(
            &csv,
            format!(
                "{} rows, its record says {} (shard {}/{})",
                rows.len(),
                info.runs,
                info.shard,
                info.shards
            ),
        ));
    }
    Ok(Some((info, rows)))
}
