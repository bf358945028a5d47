//! The golden regression of whole runs: every run of a set of scenario files simulated over
//! its full duration and compared with its golden table (`vs6d-sim golden` and
//! `tests/golden_regression.rs` share this, so they cannot check different things).

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::error::Result;
use crate::record::Tolerances;
use crate::record::{compare_golden, golden_path, golden_table, parse_golden, Divergence, GoldenTable};
use crate::scenario::{load, solve};
use crate::sim::simulate;
use crate::sim::RunSetup;
use crate::sim::{plan, run_stem};

/// One run to check: where its golden file is and how to make it.
#[derive(Debug, Clone)]
pub struct GoldenJob {
    /// The scenario file the run comes from.
    pub scenario_file: PathBuf,
    /// The scenario's name (written in the table's comment line).
    pub scenario_name: String,
    /// `<dir>/<scenario file stem>/<law>[-<variant>].txt`.
    pub path: PathBuf,
    /// The run.
    pub run: RunSetup,
}

/// How a run compares with its golden file.
#[derive(Debug, Clone, PartialEq)]
pub enum GoldenOutcome {
    /// Within the tolerances over the whole run.
    Matches,
    /// The first place it leaves the golden table.
    Diverged(Divergence),
    /// There is no golden file for it.
    Missing,
}

/// Every run of `files`, with its golden file under `dir`.
pub fn golden_jobs(files: &[PathBuf], dir: &Path) -> Result<Vec<GoldenJob>> {
    let mut jobs = Vec::new();
    for file in files {
        let scenario = load(file)?;
        let solved = solve(&scenario)?;
        for run in plan(&scenario, &solved)? {
            jobs.push(GoldenJob {
                scenario_file: file.clone(),
                scenario_name: scenario.spec.name.clone(),
                path: golden_path(dir, file, &run_stem(&run.law, &run.variant)),
                run,
            });
        }
    }
    Ok(jobs)
}

/// Simulate every job in parallel (on the current rayon pool), in input order.
pub fn golden_tables(jobs: &[GoldenJob]) -> Result<Vec<GoldenTable>> {
    jobs.par_iter().map(|j| Ok(golden_table(&simulate(&j.run)?, &j.scenario_name))).collect()
}

/// Compare a run's table with its golden file, if there is one.
pub fn compare_with_file(job: &GoldenJob, table: &GoldenTable) -> Result<GoldenOutcome> {
    let Ok(text) = std::fs::read_to_string(&job.path) else {
        return Ok(GoldenOutcome::Missing);
    };
    let expected = parse_golden(&text, &job.path)?;
    Ok(match compare_golden(&expected, table, &Tolerances::default()) {
        Some(d) => GoldenOutcome::Diverged(d),
        None => GoldenOutcome::Matches,
    })
}

/// The golden files under `dir` that no job writes: runs removed from a scenario, or
/// directories of scenarios that no longer exist (a removal is deleted on purpose too).
pub fn orphan_files(jobs: &[GoldenJob], dir: &Path) -> Result<Vec<PathBuf>> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |cause| crate::error::Error::Io { path, cause }
    };
    let mut orphans = Vec::new();
    if !dir.is_dir() {
        return Ok(orphans);
    }
    for sub in std::fs::read_dir(dir).map_err(io(dir))? {
        let sub = sub.map_err(io(dir))?.path();
        let files: Vec<PathBuf> = if sub.is_dir() {
            let entries = std::fs::read_dir(&sub).map_err(io(&sub))?;
            entries.map(|e| e.map(|e| e.path()).map_err(io(&sub))).collect::<Result<_>>()?
        } else {
            vec![sub]
        };
        orphans.extend(files.into_iter().filter(|f| !jobs.iter().any(|j| &j.path == f)));
    }
    orphans.sort();
    Ok(orphans)
}
