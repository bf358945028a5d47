//! The merge of a sweep's shards (each `shard-K-of-N.csv` + `.json`, written by `checkpoint`
//! and read back by `shard`): `sweep.csv`, `sweep_summary.json` and figures (`figures`) from all of them;
//! a shard with a `.partial` file left is unfinished and not merged.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::axes::{bin_of, bins_of_range, AxisClass, BINS, BIN_DEG};
use super::checkpoint::partial_files;
use super::figures::figures;
use super::shard::{read_shard, shard_stem, Requested, ShardInfo};
use super::stats::{percentile, wilson95};
use super::table::{csv_text, CsvRow};
use crate::error::{Error, Result};
use crate::record::write_atomically;

/// `sweep_summary.json`'s `coverage`: accepted start/goal pairs per 10° bin of the relative
/// rotation angle, per axis class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coverage {
    /// Bin width (deg); bin k is [10k, 10k + 10), the last one closed at 180.
    pub bin_deg: f64,
    /// Pairs per bin, by class (`marker_normal`, `optical_axis`, `other`).
    pub pairs: BTreeMap<String, Vec<usize>>,
    /// Of those, the pairs whose goal is reachable only in another IK branch than the start's.
    pub branch_change_pairs: BTreeMap<String, Vec<usize>>,
    /// Samples no draw could make.
    pub undrawn: usize,
    /// Bins the sweep file asks for that hold no pair, e.g. `other 170–180°`.
    pub empty_requested: Vec<String>,
}

/// Count the distinct samples per class and bin, and name the requested bins left empty.
pub fn coverage(rows: &[CsvRow], undrawn: usize, requested: Option<&Requested>) -> Coverage {
    let mut seen = std::collections::BTreeSet::new();
    let zeros = || -> BTreeMap<String, Vec<usize>> {
        AxisClass::ALL.iter().map(|c| (c.as_str().to_string(), vec![0; BINS])).collect()
    };
    let (mut pairs, mut branch_change_pairs) = (zeros(), zeros());
    for r in rows {
        let (Some(bin), Some(class)) =
            (r.number("rotation_deg").and_then(bin_of), AxisClass::from_name(r.get("axis_class")))
        else {
            continue;
        };
        if seen.insert(r.get("sample").to_string()) {
            pairs.get_mut(class.as_str()).expect("every class has a row")[bin] += 1;
            if r.branch_change() {
                branch_change_pairs.get_mut(class.as_str()).expect("every class has a row")[bin] += 1;
            }
        }
    }
    let mut empty_requested = Vec::new();
    if let Some(req) = requested {
        for class in &req.axes {
            for b in bins_of_range(req.rotation_deg) {
                if pairs[class.as_str()][b] == 0 {
                    empty_requested.push(format!(
                        "{} {}–{}°",
                        class.as_str(),
                        b as f64 * BIN_DEG,
                        (b + 1) as f64 * BIN_DEG
                    ));
                }
            }
        }
    }
    Coverage { bin_deg: BIN_DEG, pairs, branch_change_pairs, undrawn, empty_requested }
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |cause| Error::Io { path: path.to_path_buf(), cause }
}

fn bad(path: &Path, reason: String) -> Error {
    Error::Record { path: path.to_path_buf(), reason }
}

/// Percentiles of one measure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spread {
    /// Median.
    pub p50: Option<f64>,
    /// 90th percentile.
    pub p90: Option<f64>,
}

/// One law (and variant)'s line of `sweep_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawSummary {
    /// Runs.
    pub runs: usize,
    /// Converged runs.
    pub converged: usize,
    /// Runs that stalled in a local minimum.
    pub local_minimum: usize,
    /// Runs that ran out of time.
    pub not_converged: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// converged / runs.
    pub success_rate: f64,
    /// Wilson 95 % interval of the success rate.
    pub success_ci95: [f64; 2],
    /// Convergence time of the converged runs (s).
    pub convergence_time_s: Spread,
    /// Max Cartesian line deviation of the converged runs (mm).
    pub max_line_deviation_mm: Spread,
    /// Failed runs by mechanism (`joint_limit`, `over_speed`, …; see the CSV's `failure`).
    pub failures: BTreeMap<String, usize>,
    /// The runs whose goal has a configuration in the start's IK branch: the law's own
    /// region, apart from the arm's.
    pub same_branch: BranchSplit,
    /// The runs whose goal is reachable only in another IK branch (the CSV's
    /// `branch_change`), with their mechanisms.
    pub branch_change: BranchSplit,
}

/// The success of one side of the IK-branch split.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchSplit {
    /// Runs.
    pub runs: usize,
    /// Converged runs.
    pub converged: usize,
    /// converged / runs (None without a run).
    pub success_rate: Option<f64>,
    /// Wilson 95 % interval of the success rate.
    pub success_ci95: [f64; 2],
    /// Failed runs by mechanism.
    pub failures: BTreeMap<String, usize>,
}

impl BranchSplit {
    fn of(rows: &[&CsvRow]) -> BranchSplit {
        let runs = rows.len();
        let converged = rows.iter().filter(|r| r.get("status") == "converged").count();
        BranchSplit {
            runs,
            converged,
            success_rate: (runs > 0).then(|| converged as f64 / runs as f64),
            success_ci95: wilson95(converged, runs),
            failures: failure_counts(rows),
        }
    }
}

/// `sweep_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummary {
    /// The sweep's name.
    pub sweep: String,
    /// Samples.
    pub samples: usize,
    /// Shards merged.
    pub shards: usize,
    /// Per `law` or `law-variant`.
    pub laws: BTreeMap<String, LawSummary>,
    /// Which rotations the accepted pairs cover.
    pub coverage: Coverage,
}

/// The key of a row in the summary: `law`, or `law-variant` for a non-nominal variant.
pub fn run_key(row: &CsvRow) -> String {
    match row.get("variant") {
        "nominal" => row.get("law").to_string(),
        v => format!("{}-{v}", row.get("law")),
    }
}

fn failure_counts(rows: &[&CsvRow]) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for r in rows.iter().filter(|r| !r.get("failure").is_empty()) {
        *out.entry(r.get("failure").to_string()).or_insert(0) += 1;
    }
    out
}

/// Sum the rows up (the coverage is the caller's: it needs the shard records).
pub fn summarise(
    sweep: &str,
    samples: usize,
    shards: usize,
    rows: &[CsvRow],
    coverage: Coverage,
) -> SweepSummary {
    let mut groups: BTreeMap<String, Vec<&CsvRow>> = BTreeMap::new();
    for r in rows {
        groups.entry(run_key(r)).or_default().push(r);
    }
    let laws = groups
        .into_iter()
        .map(|(key, rs)| {
            let count = |s: &str| rs.iter().filter(|r| r.get("status") == s).count();
            let converged: Vec<&&CsvRow> = rs.iter().filter(|r| r.get("status") == "converged").collect();
            let spread = |col: &str| {
                let v: Vec<f64> = converged.iter().filter_map(|r| r.number(col)).collect();
                Spread { p50: percentile(&v, 0.5), p90: percentile(&v, 0.9) }
            };
            let all = BranchSplit::of(&rs);
            let split = |change: bool| -> Vec<&CsvRow> {
                rs.iter().copied().filter(|r| r.branch_change() == change).collect()
            };
            let summary = LawSummary {
                runs: all.runs,
                converged: all.converged,
                local_minimum: count("local_minimum"),
                not_converged: count("not_converged"),
                diverged: count("diverged"),
                success_rate: all.success_rate.unwrap_or(0.0),
                success_ci95: all.success_ci95,
                convergence_time_s: spread("convergence_time_s"),
                max_line_deviation_mm: spread("max_line_deviation_mm"),
                failures: all.failures,
                same_branch: BranchSplit::of(&split(false)),
                branch_change: BranchSplit::of(&split(true)),
            };
            (key, summary)
        })
        .collect();
    SweepSummary { sweep: sweep.to_string(), samples, shards, laws, coverage }
}

/// What `merge` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The summary.
    pub summary: SweepSummary,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Find N from the shard records in `dir`, check every shard 0..N is there and complete and
/// of one sweep, and write `sweep.csv`, `sweep_summary.json` and `figures/`.
pub fn merge(dir: &Path) -> Result<Merged> {
    let mut counts = std::collections::BTreeSet::new();
    for e in std::fs::read_dir(dir).map_err(io(dir))? {
        let name = e.map_err(io(dir))?.file_name().to_string_lossy().into_owned();
        // A checkpoint counts here, so that its shard is named as unfinished below.
        let record = [".json", ".csv.partial", ".manifest.partial", ".json.partial"]
            .iter()
            .find_map(|suffix| name.strip_prefix("shard-").and_then(|r| r.strip_suffix(suffix)));
        if let Some(rest) = record {
            if let Some((_, n)) = rest.split_once("-of-") {
                counts.insert(
                    n.parse::<usize>().map_err(|_| bad(&dir.join(&name), "not a shard name".into()))?,
                );
            }
        }
    }
    let n = match counts.len() {
        1 => *counts.iter().next().expect("one count"),
        0 => return Err(bad(dir, "no shard (shard-K-of-N.json) here".into())),
        _ => return Err(bad(dir, format!("shards of different splits: of {counts:?}"))),
    };
    let mut rows = Vec::new();
    let mut missing = Vec::new();
    let mut first: Option<ShardInfo> = None;
    let mut undrawn = 0;
    for k in 0..n {
        // A checkpoint is never a shard's data, even next to a complete one (a kill between
        // the CSV's rename and the manifest's removal): the rerun of the shard tidies it.
        let partials = partial_files(dir, k, n);
        if !partials.is_empty() {
            let names: Vec<String> = partials
                .iter()
                .filter_map(|p| p.file_name())
                .map(|f| f.to_string_lossy().into_owned())
                .collect();
            missing.push(format!(
                "shard-{k}-of-{n} (unfinished: {}; rerun its `vs6d-sim sweep … --shard {k}/{n}` to resume)",
                names.join(", ")
            ));
            continue;
        }
        match read_shard(dir, k, n)? {
            None => missing.push(format!("shard-{k}-of-{n}")),
            Some((info, r)) => {
                if let Some(f) = &first {
                    if f.sweep_hash != info.sweep_hash {
                        return Err(bad(
                            &shard_stem(dir, k, n).with_extension("json"),
                            "from another sweep file".into(),
                        ));
                    }
                }
                undrawn += info.undrawn.len();
                first.get_or_insert(info);
                rows.extend(r);
            }
        }
    }
    if !missing.is_empty() {
        return Err(bad(
            dir,
            format!("{} of {n} shards missing or incomplete: {}", missing.len(), missing.join(", ")),
        ));
    }
    let info = first.expect("n ≥ 1 shards read");
    rows.sort_by(CsvRow::order);
    let covered = coverage(&rows, undrawn, info.requested.as_ref());
    let summary = summarise(&info.sweep, info.samples_total, n, &rows, covered);
    let csv = dir.join("sweep.csv");
    write_atomically(&csv, csv_text(&rows).as_bytes()).map_err(io(&csv))?;
    let json = dir.join("sweep_summary.json");
    let text = serde_json::to_string_pretty(&summary).expect("the summary serialises") + "\n";
    write_atomically(&json, text.as_bytes()).map_err(io(&json))?;
    let mut files = vec![csv, json];
    files.extend(figures(&dir.join("figures"), &rows)?);
    Ok(Merged { summary, files })
}
