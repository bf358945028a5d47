//! A shard's checkpoint: `shard-K-of-N.csv.partial` grows by each finished sample's rows,
//! in sample order, and `shard-K-of-N.manifest.partial` gets one line per sample after its
//! rows are on disk, both flushed and synced. A rerun of the same shard command resumes
//! after the last sample the manifest names; what a kill left past it (a torn line, rows
//! without their manifest line) is cut off and redone. When every sample is in, the record
//! `.json` is written and the CSV renamed, so the finished `.csv` is byte-identical to an
//! uninterrupted shard's.
//!
//! The manifest's first line is a JSON [`CheckpointKey`]; each further line a JSON
//! [`SampleDone`]. A line counts only with its newline.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::runs::Ran;
use super::shard::{shard_samples, shard_stem, ShardInfo};
use super::table::{header, CsvRow};
use crate::error::{Error, Result};

/// What a checkpoint belongs to: a rerun resumes it only if every field matches.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CheckpointKey {
    /// Hash of the sweep file.
    pub sweep_hash: String,
    /// Total samples of the sweep (after `--samples`).
    pub samples_total: usize,
    /// This shard (0-based).
    pub shard: usize,
    /// Number of shards.
    pub shards: usize,
    /// Whether failed runs are recorded (`--record failures`).
    pub record_failures: bool,
}

/// One manifest line: a sample whose rows (and recordings) are on disk.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SampleDone {
    /// Sample index.
    pub sample: usize,
    /// Rows it appended.
    pub rows: usize,
    /// Whether no draw could make it (then it has no rows).
    pub undrawn: bool,
    /// MCAP recordings it wrote.
    pub recordings: usize,
    /// Length of the `.csv.partial` once its rows were appended (bytes).
    pub csv_bytes: u64,
}

/// An open checkpoint, ready to take the next sample.
#[derive(Debug)]
pub struct Checkpoint {
    key: CheckpointKey,
    csv_path: PathBuf,
    manifest_path: PathBuf,
    csv: File,
    manifest: File,
    csv_bytes: u64,
    done: Vec<SampleDone>,
    /// Samples found done when it was opened.
    resumed: usize,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |cause| Error::Io { path: path.to_path_buf(), cause }
}

fn bad(path: &Path, reason: String) -> Error {
    Error::Record { path: path.to_path_buf(), reason }
}

/// `path` with `.partial` after its whole name.
fn partial(path: &Path) -> PathBuf {
    let mut p = path.as_os_str().to_owned();
    p.push(".partial");
    PathBuf::from(p)
}

/// The checkpoint files of shard `k` of `n` in `dir`: the growing CSV and the manifest.
pub fn checkpoint_paths(dir: &Path, k: usize, n: usize) -> [PathBuf; 2] {
    let stem = shard_stem(dir, k, n);
    [partial(&stem.with_extension("csv")), partial(&stem.with_extension("manifest"))]
}

/// Every `.partial` file of shard `k` of `n` in `dir` that exists: a checkpoint, or what a
/// kill left of a record being written.
pub fn partial_files(dir: &Path, k: usize, n: usize) -> Vec<PathBuf> {
    let stem = shard_stem(dir, k, n);
    let [csv, manifest] = checkpoint_paths(dir, k, n);
    [csv, manifest, partial(&stem.with_extension("json"))].into_iter().filter(|p| p.exists()).collect()
}

/// The samples a manifest's text names as done, with the byte length of its valid prefix:
/// the key line and then one line per sample, in the shard's order. A torn last line (no
/// newline) and anything after the first line that is not the next sample are dropped.
/// None when even the key line is torn.
fn read_manifest(
    text: &str,
    expected: &[usize],
) -> Option<(std::result::Result<CheckpointKey, String>, Vec<SampleDone>, usize)> {
    let mut lines = text.split_inclusive('\n').filter(|l| l.ends_with('\n'));
    let first = lines.next()?;
    let key = serde_json::from_str::<CheckpointKey>(first).map_err(|e| e.to_string());
    let mut len = first.len();
    let mut done = Vec::new();
    for l in lines {
        match serde_json::from_str::<SampleDone>(l) {
            Ok(d) if expected.get(done.len()) == Some(&d.sample) => {
                done.push(d);
                len += l.len();
            }
            _ => break,
        }
    }
    Some((key, done, len))
}

impl Checkpoint {
    /// Open the checkpoint of `key`'s shard in `dir`: resume the one there, or start one
    /// (creating `dir`). Fails, naming the file, when the checkpoint there is of another
    /// sweep file, sample count or `--record`, or its CSV does not hold what its manifest
    /// says.
    pub fn open(dir: &Path, key: CheckpointKey) -> Result<Checkpoint> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let [csv_path, manifest_path] = checkpoint_paths(dir, key.shard, key.shards);
        let expected = shard_samples(key.samples_total, key.shard, key.shards);
        let found = match std::fs::read(&manifest_path) {
            Ok(bytes) => read_manifest(&String::from_utf8_lossy(&bytes), &expected),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(&manifest_path)(e)),
        };
        let Some((found_key, done, manifest_len)) = found else {
            return Self::start(key, csv_path, manifest_path);
        };
        match found_key {
            Ok(k) if k == key => {}
            Ok(k) => {
                return Err(bad(
                    &manifest_path,
                    format!(
                        "a checkpoint of another sweep file, sample count or --record ({k:?}, this run is {key:?}); \
                         use another --out or delete it"
                    ),
                ))
            }
            Err(e) => return Err(bad(&manifest_path, format!("not a checkpoint manifest: {e}"))),
        }
        let csv_bytes = done.last().map_or(header().len() as u64 + 1, |d| d.csv_bytes);
        let mut csv = OpenOptions::new().read(true).write(true).open(&csv_path).map_err(io(&csv_path))?;
        let mut text = String::new();
        csv.read_to_string(&mut text).map_err(io(&csv_path))?;
        check_prefix(&csv_path, &text, csv_bytes, &done)?;
        // Cut what the kill left past the last complete sample, then append after it.
        csv.set_len(csv_bytes).map_err(io(&csv_path))?;
        csv.seek(SeekFrom::End(0)).map_err(io(&csv_path))?;
        csv.sync_all().map_err(io(&csv_path))?;
        let mut manifest = OpenOptions::new().write(true).open(&manifest_path).map_err(io(&manifest_path))?;
        manifest.set_len(manifest_len as u64).map_err(io(&manifest_path))?;
        manifest.seek(SeekFrom::End(0)).map_err(io(&manifest_path))?;
        manifest.sync_all().map_err(io(&manifest_path))?;
        let resumed = done.len();
        Ok(Checkpoint { key, csv_path, manifest_path, csv, manifest, csv_bytes, done, resumed })
    }

    /// A new checkpoint: the CSV's header, then the manifest's key line (so a manifest
    /// never names a CSV that is not there).
    fn start(key: CheckpointKey, csv_path: PathBuf, manifest_path: PathBuf) -> Result<Checkpoint> {
        let head = header() + "\n";
        let mut csv = File::create(&csv_path).map_err(io(&csv_path))?;
        csv.write_all(head.as_bytes()).and_then(|_| csv.sync_all()).map_err(io(&csv_path))?;
        let line = serde_json::to_string(&key).expect("a checkpoint key serialises") + "\n";
        let mut manifest = File::create(&manifest_path).map_err(io(&manifest_path))?;
        manifest.write_all(line.as_bytes()).and_then(|_| manifest.sync_all()).map_err(io(&manifest_path))?;
        sync_dir(&csv_path)?;
        let csv_bytes = head.len() as u64;
        Ok(Checkpoint {
            key,
            csv_path,
            manifest_path,
            csv,
            manifest,
            csv_bytes,
            done: Vec::new(),
            resumed: 0,
        })
    }

    /// Samples found done when the checkpoint was opened.
    pub fn resumed(&self) -> usize {
        self.resumed
    }

    /// The samples done so far, in order.
    pub fn done(&self) -> &[SampleDone] {
        &self.done
    }

    /// The shard's samples not done yet, in order.
    pub fn remaining(&self) -> Vec<usize> {
        shard_samples(self.key.samples_total, self.key.shard, self.key.shards).split_off(self.done.len())
    }

    /// Append sample `sample`'s rows (in [`CsvRow::order`]) and, once they are synced, its
    /// manifest line. `recordings` is how many MCAP files it wrote (before this call).
    pub fn append(&mut self, sample: usize, ran: &Ran, recordings: usize) -> Result<()> {
        let expected = self.remaining().first().copied();
        assert_eq!(expected, Some(sample), "samples are appended in the shard's order, each once");
        let mut text = String::new();
        for r in &ran.rows {
            text.push_str(&r.line());
            text.push('\n');
        }
        self.csv.write_all(text.as_bytes()).and_then(|_| self.csv.sync_data()).map_err(io(&self.csv_path))?;
        self.csv_bytes += text.len() as u64;
        let done = SampleDone {
            sample,
            rows: ran.rows.len(),
            undrawn: !ran.undrawn.is_empty(),
            recordings,
            csv_bytes: self.csv_bytes,
        };
        let line = serde_json::to_string(&done).expect("a manifest line serialises") + "\n";
        self.manifest
            .write_all(line.as_bytes())
            .and_then(|_| self.manifest.sync_data())
            .map_err(io(&self.manifest_path))?;
        self.done.push(done);
        Ok(())
    }

    /// Finish the shard once every sample is in: write its record `info` (as `.partial`,
    /// synced, renamed), rename the CSV to `shard-K-of-N.csv`, remove the manifest. A kill
    /// in between leaves the manifest, and a rerun finishes again.
    pub fn finish(self, info: &ShardInfo) -> Result<()> {
        assert!(self.remaining().is_empty(), "a shard is finished only with every sample done");
        let csv = self.csv_path.with_extension("");
        let json = csv.with_extension("json");
        let text = serde_json::to_string_pretty(info).expect("a shard record serialises");
        let json_partial = partial(&json);
        let write = |p: &Path| -> std::io::Result<()> {
            let mut f = File::create(p)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()
        };
        write(&json_partial).map_err(io(&json_partial))?;
        std::fs::rename(&json_partial, &json).map_err(io(&json))?;
        drop(self.csv);
        std::fs::rename(&self.csv_path, &csv).map_err(io(&csv))?;
        std::fs::remove_file(&self.manifest_path).map_err(io(&self.manifest_path))?;
        sync_dir(&csv)
    }
}

/// Check that `text` (a `.csv.partial`) starts with the header and then exactly the rows
/// `done` counts, sample by sample, up to byte `len`.
fn check_prefix(path: &Path, text: &str, len: u64, done: &[SampleDone]) -> Result<()> {
    let corrupt = |why: String| {
        bad(path, format!("does not hold what its manifest says ({why}); delete the shard's .partial files"))
    };
    let Some(prefix) = text.get(..len as usize) else {
        return Err(corrupt(format!("{} bytes, the manifest says at least {len}", text.len())));
    };
    let mut lines = prefix.lines();
    if lines.next() != Some(header().as_str()) {
        return Err(corrupt("the header is not the sweep's".into()));
    }
    for d in done {
        for _ in 0..d.rows {
            let row = lines.next().and_then(CsvRow::parse);
            if row.as_ref().map(|r| r.get("sample")) != Some(d.sample.to_string().as_str()) {
                return Err(corrupt(format!("sample {}'s rows", d.sample)));
            }
        }
    }
    if lines.next().is_some() {
        return Err(corrupt("more rows than its samples".into()));
    }
    Ok(())
}

/// Sync the directory holding `path`, so its renames and new entries survive a crash.
fn sync_dir(path: &Path) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    File::open(dir).and_then(|d| d.sync_all()).map_err(io(dir))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_or_out_of_order_line_ends_the_manifest() {
        let key = CheckpointKey {
            sweep_hash: "h".into(),
            samples_total: 4,
            shard: 0,
            shards: 1,
            record_failures: false,
        };
        let line = |i: usize| {
            serde_json::to_string(&SampleDone {
                sample: i,
                rows: 1,
                undrawn: false,
                recordings: 0,
                csv_bytes: 9,
            })
            .unwrap()
                + "\n"
        };
        let head = serde_json::to_string(&key).unwrap() + "\n";
        let expected = [0, 1, 2, 3];
        let whole = format!("{head}{}{}", line(0), line(1));
        let (k, done, len) = read_manifest(&whole, &expected).unwrap();
        assert_eq!((k.unwrap(), done.len(), len), (key.clone(), 2, whole.len()));
        let torn = format!("{whole}{}", &line(2)[..10]);
        assert_eq!(read_manifest(&torn, &expected).unwrap().2, whole.len());
        let skipped = format!("{whole}{}", line(3));
        assert_eq!(read_manifest(&skipped, &expected).unwrap().1.len(), 2);
        assert!(read_manifest(&head[..head.len() - 1], &expected).is_none(), "a torn key line");
    }
}
