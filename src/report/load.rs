//! Reading a results directory: every `summary.json` (the directory's own and its
//! subdirectories'), every merged sweep, and the figure PNGs. The only I/O of the report.

use std::path::{Path, PathBuf};

use super::input::{parse_summary, parse_sweep, FigureFile, ReportInput, ScenarioResult, SweepResult};
use crate::error::{Error, Result};

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |cause| Error::Io { path: path.to_path_buf(), cause }
}

/// The entries of `dir`, sorted; none if it is not a directory.
fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> =
        std::fs::read_dir(dir).map(|rd| rd.flatten().map(|e| e.path()).collect()).unwrap_or_default();
    v.sort();
    v
}

/// The PNG files of `dir`, sorted, read.
fn pngs(dir: &Path) -> Result<Vec<FigureFile>> {
    entries(dir)
        .into_iter()
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "png"))
        .map(|p| Ok(FigureFile { bytes: std::fs::read(&p).map_err(io(&p))?, path: p }))
        .collect()
}

fn summary(dir: &Path) -> Result<Option<ScenarioResult>> {
    let path = dir.join("summary.json");
    if !path.is_file() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    let stem = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    parse_summary(&path, &stem, &text).map(Some)
}

/// Every directory under `dir` (itself included, `depth` levels down) with a
/// `sweep_summary.json`.
fn sweep_dirs(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if dir.join("sweep_summary.json").is_file() {
        out.push(dir.to_path_buf());
    }
    if depth > 0 {
        for d in entries(dir).into_iter().filter(|p| p.is_dir()) {
            sweep_dirs(&d, depth - 1, out);
        }
    }
}

fn sweep(dir: &Path) -> Result<SweepResult> {
    let path = dir.join("sweep_summary.json");
    let text = std::fs::read_to_string(&path).map_err(io(&path))?;
    let mut sweep = parse_sweep(&path, dir, &text, pngs(&dir.join("figures"))?)?;
    // Provenance is what the shards recorded; a record that does not parse is left out (merge
    // has checked them).
    sweep.shard_record = entries(dir)
        .into_iter()
        .filter(|p| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
            name.starts_with("shard-") && name.ends_with(".json")
        })
        .find_map(|p| std::fs::read_to_string(p).ok())
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v.as_object().cloned());
    Ok(sweep)
}

/// Read `results_dir`: its `summary.json` and its subdirectories' (scenario results), the
/// sweeps up to four levels down, and the PNGs of `figures/` there and in each scenario's
/// directory. An error when the directory holds no summary at all, or a summary or sweep
/// summary is not of the expected format.
pub fn load(results_dir: &Path) -> Result<ReportInput> {
    if !results_dir.is_dir() {
        return Err(Error::Report {
            path: results_dir.to_path_buf(),
            field: String::new(),
            reason: "not a directory (give the results directory `vs6d-sim run` writes into)".into(),
        });
    }
    let root = results_dir.canonicalize().map_err(io(results_dir))?;
    let mut scenarios = Vec::new();
    let mut figures = pngs(&root.join("figures"))?;
    let dirs: Vec<PathBuf> =
        std::iter::once(root.clone()).chain(entries(&root).into_iter().filter(|p| p.is_dir())).collect();
    for d in &dirs {
        if let Some(s) = summary(d)? {
            if d != &root {
                figures.extend(pngs(&d.join("figures"))?);
            }
            scenarios.push(s);
        }
    }
    if scenarios.is_empty() {
        return Err(Error::Report {
            path: results_dir.to_path_buf(),
            field: String::new(),
            reason: "no summary.json in it or in its subdirectories (run `make figures` or `vs6d-sim run \
                     SCENARIO` first)"
                .into(),
        });
    }
    scenarios.sort_by(|a, b| a.stem.cmp(&b.stem));
    let mut found = Vec::new();
    sweep_dirs(&root, 4, &mut found);
    let sweeps = found.iter().map(|d| sweep(d)).collect::<Result<Vec<_>>>()?;
    Ok(ReportInput {
        results_dir: results_dir.to_path_buf(),
        scenarios,
        sweeps,
        figures,
        made_by: Vec::new(),
    })
}
