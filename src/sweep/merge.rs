//! The merge of a sweep's shards (each `shard-K-of-N.csv` + `.json`, written by `checkpoint`
//! and read back by `shard`): `sweep.csv`, `sweep_summary.json` and figures from all of them;
//! a shard with a `.partial` file left is unfinished and not merged.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::axes::{bin_of, bins_of_range, AxisClass, BINS, BIN_DEG};
use super::checkpoint::partial_files;
use super::shard::{read_shard, shard_stem, Requested, ShardInfo};
use super::stats::{percentile, wilson95};
use super::table::{csv_text, CsvRow};
use crate::error::{Error, Result};
use crate::laws::registry;
use crate::plot::{draw_failure_map, draw_rate_chart, FailedRuns, RateBin, RateCurve};
use crate::plot::{law_look, run_label, run_look};
use crate::record::write_atomically;

/// `sweep_summary.json`'s `coverage`: accepted start/goal pairs per 10° bin of the relative
/// rotation angle, per axis class.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coverage {
    /// Bin width (deg); bin k is [10k, 10k + 10), the last one closed at 180.
    pub bin_deg: f64,
    /// Pairs per bin, by class (`marker_normal`, `optical_axis`, `other`).
    pub pairs: BTreeMap<String, Vec<usize>>,
    /// Samples no draw could make.
    pub undrawn: usize,
    /// Bins the sweep file asks for that hold no pair, e.g. `other 170–180°`.
    pub empty_requested: Vec<String>,
}

/// Count the distinct samples per class and bin, and name the requested bins left empty.
pub fn coverage(rows: &[CsvRow], undrawn: usize, requested: Option<&Requested>) -> Coverage {
    let mut seen = std::collections::BTreeSet::new();
    let mut pairs: BTreeMap<String, Vec<usize>> =
        AxisClass::ALL.iter().map(|c| (c.as_str().to_string(), vec![0; BINS])).collect();
    for r in rows {
        let (Some(bin), Some(class)) =
            (r.number("rotation_deg").and_then(bin_of), AxisClass::from_name(r.get("axis_class")))
        else {
            continue;
        };
        if seen.insert(r.get("sample").to_string()) {
            pairs.get_mut(class.as_str()).expect("every class has a row")[bin] += 1;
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
    Coverage { bin_deg: BIN_DEG, pairs, undrawn, empty_requested }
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
            let n = rs.len();
            let summary = LawSummary {
                runs: n,
                converged: converged.len(),
                local_minimum: count("local_minimum"),
                not_converged: count("not_converged"),
                diverged: count("diverged"),
                success_rate: if n == 0 { 0.0 } else { converged.len() as f64 / n as f64 },
                success_ci95: wilson95(converged.len(), n),
                convergence_time_s: spread("convergence_time_s"),
                max_line_deviation_mm: spread("max_line_deviation_mm"),
                failures: failure_counts(&rs),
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

/// Success rate per law (or law-variant, by [`run_key`]) in the bins with `edges` of a
/// column, each with its Wilson 95 % interval; None for a bin with no run of the law.
fn success_by(rows: &[CsvRow], column: &str, edges: &[f64]) -> BTreeMap<String, Vec<Option<RateBin>>> {
    let mut out: BTreeMap<String, Vec<(usize, usize)>> = BTreeMap::new();
    for r in rows {
        let Some(x) = r.number(column) else { continue };
        let Some(bin) = edges.windows(2).position(|w| x >= w[0] && x <= w[1]) else { continue };
        let e = out.entry(run_key(r)).or_insert_with(|| vec![(0, 0); edges.len() - 1]);
        e[bin].1 += 1;
        if r.get("status") == "converged" {
            e[bin].0 += 1;
        }
    }
    out.into_iter()
        .map(|(key, counts)| {
            let bins = counts
                .iter()
                .zip(edges.windows(2))
                .map(|(&(converged, runs), w)| {
                    (runs > 0).then(|| RateBin {
                        x: 0.5 * (w[0] + w[1]),
                        runs,
                        converged,
                        rate: converged as f64 / runs as f64,
                        ci95: wilson95(converged, runs),
                    })
                })
                .collect();
            (key, bins)
        })
        .collect()
}

/// The law and variant of a summary key (`law` or `law-variant`).
fn split_key(key: &str) -> (&str, &str) {
    key.split_once('-').unwrap_or((key, "nominal"))
}

fn rate_chart(
    file: &Path,
    title: &str,
    x_label: &str,
    edges: &[f64],
    rates: &BTreeMap<String, Vec<Option<RateBin>>>,
) -> Result<()> {
    // In the registry's order (the paper's laws first), as every figure lists them.
    let mut keys: Vec<&String> = rates.keys().collect();
    keys.sort_by_key(|k| {
        (
            registry::LAWS.iter().position(|l| l.name == split_key(k).0).unwrap_or(usize::MAX),
            split_key(k).1 != "nominal",
        )
    });
    let curves: Vec<RateCurve> = keys
        .into_iter()
        .map(|k| (k, &rates[k]))
        .map(|(key, bins)| {
            let (law, variant) = split_key(key);
            let runs: usize = bins.iter().flatten().map(|b| b.runs).sum();
            RateCurve {
                label: format!("{} (n = {runs})", run_label(law, variant)),
                look: run_look(law, variant),
                bins: bins.clone(),
            }
        })
        .collect();
    draw_rate_chart(file, title, x_label, edges, &curves)
}

fn failure_map(file: &Path, rows: &[CsvRow]) -> Result<()> {
    let point = |r: &CsvRow| Some((r.number("rotation_deg")?, r.number("optical_axis_rotation_deg")?));
    let converged: Vec<(f64, f64)> =
        rows.iter().filter(|r| r.get("status") == "converged").filter_map(point).collect();
    let mut by_law: BTreeMap<&str, Vec<(f64, f64)>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.get("status") != "converged") {
        if let Some(p) = point(r) {
            by_law.entry(r.get("law")).or_default().push(p);
        }
    }
    let mut by_law: Vec<(&str, Vec<(f64, f64)>)> = by_law.into_iter().collect();
    by_law.sort_by_key(|(law, _)| registry::LAWS.iter().position(|l| l.name == *law).unwrap_or(usize::MAX));
    let failed: Vec<FailedRuns> = by_law
        .into_iter()
        .map(|(law, points)| FailedRuns { label: run_label(law, "nominal"), look: law_look(law), points })
        .collect();
    draw_failure_map(
        file,
        "Where runs fail: relative rotation vs rotation about the optical axis",
        &converged,
        &failed,
    )
}

/// The sweep's figures: success rate against the relative rotation and against the rotation
/// about the optical axis, per law; and where the failures sit.
pub fn figures(dir: &Path, rows: &[CsvRow]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let rot: Vec<f64> = (0..=12).map(|i| 15.0 * i as f64).collect();
    let oa: Vec<f64> = (0..=12).map(|i| -180.0 + 30.0 * i as f64).collect();
    let a = dir.join("success_vs_rotation.png");
    rate_chart(
        &a,
        "Success rate vs relative rotation",
        "relative rotation (deg)",
        &rot,
        &success_by(rows, "rotation_deg", &rot),
    )?;
    let b = dir.join("success_vs_optical_axis_rotation.png");
    rate_chart(
        &b,
        "Success rate vs rotation about the optical axis",
        "rotation about the optical axis (deg)",
        &oa,
        &success_by(rows, "optical_axis_rotation_deg", &oa),
    )?;
    let c = dir.join("failures.png");
    failure_map(&c, rows)?;
    let mut files = vec![a, b, c];
    // Per axis class, in 10° bins (only the classes the sweep drew).
    let bins: Vec<f64> = (0..=BINS).map(|i| BIN_DEG * i as f64).collect();
    for class in AxisClass::ALL {
        let of_class: Vec<CsvRow> =
            rows.iter().filter(|r| r.get("axis_class") == class.as_str()).cloned().collect();
        if of_class.is_empty() {
            continue;
        }
        let file = dir.join(format!("success_vs_rotation_{}.png", class.as_str()));
        rate_chart(
            &file,
            &format!("Success rate vs relative rotation, axis class {}", class.as_str()),
            "relative rotation (deg)",
            &bins,
            &success_by(&of_class, "rotation_deg", &bins),
        )?;
        files.push(file);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::super::table::COLUMNS;
    use super::*;

    fn row(sample: usize, law: &str, rotation_deg: f64, status: &str) -> CsvRow {
        let mut cells = vec![String::new(); COLUMNS.len()];
        let mut set = |c: &str, v: String| cells[COLUMNS.iter().position(|k| *k == c).unwrap()] = v;
        set("sample", sample.to_string());
        set("law", law.into());
        set("variant", "nominal".into());
        set("rotation_deg", format!("{rotation_deg:.6}"));
        set("status", status.into());
        CsvRow { cells }
    }

    #[test]
    fn each_bin_has_its_rate_inside_its_wilson_interval() {
        // Bin 0–90°: 5 of 10 converge; bin 90–180°: 10 of 10; pbvs only in the first.
        let mut rows = Vec::new();
        for i in 0..10 {
            rows.push(row(i, "6dvs", 10.0 + i as f64, if i < 5 { "converged" } else { "local_minimum" }));
            rows.push(row(10 + i, "6dvs", 100.0 + i as f64, "converged"));
            rows.push(row(20 + i, "pbvs", 20.0, "converged"));
        }
        let bins = success_by(&rows, "rotation_deg", &[0.0, 90.0, 180.0]);
        let half = bins["6dvs"][0].expect("runs in 0–90°");
        assert_eq!((half.x, half.runs, half.converged, half.rate), (45.0, 10, 5, 0.5));
        // By hand, z = 1.96: p = 0.5, z²/n = 0.38416, centre = 0.5, half-width
        // = 1.96 √(0.025 + 0.009604) / 1.38416 = 0.26341.
        assert!((half.ci95[0] - 0.23659).abs() < 2e-4 && (half.ci95[1] - 0.76341).abs() < 2e-4, "{half:?}");
        let all = bins["6dvs"][1].expect("runs in 90–180°");
        assert_eq!(all.rate, 1.0);
        assert!(all.ci95[0] < 0.75 && all.ci95[1] == 1.0, "10 of 10 is not certainty: {all:?}");
        assert_eq!(bins["pbvs"][1], None, "no pbvs run in 90–180°");
        for b in bins.values().flatten().flatten() {
            assert!(b.ci95[0] <= b.rate && b.rate <= b.ci95[1], "{b:?}");
            assert_eq!(b.ci95, wilson95(b.converged, b.runs));
        }
    }

    #[test]
    fn the_sweep_figures_draw_from_rows() {
        let rows: Vec<CsvRow> = (0..12)
            .flat_map(|i| {
                let s = if i % 3 == 0 { "diverged" } else { "converged" };
                [row(i, "6dvs", 15.0 * i as f64, s), row(i, "g6dvs", 15.0 * i as f64, "converged")]
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let files = figures(dir.path(), &rows).unwrap();
        let names: Vec<String> =
            files.iter().map(|f| f.file_name().unwrap().to_string_lossy().into()).collect();
        assert!(names.contains(&"success_vs_rotation.png".to_string()), "{names:?}");
        for f in &files {
            assert!(std::fs::read(f).unwrap().starts_with(b"\x89PNG"), "{}", f.display());
        }
    }
}
