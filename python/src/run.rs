//! `run`: a scenario's batch as `vs6d-sim run` makes it (the same summary, the same
//! recordings when `out` is given), with each run's trajectory kept as arrays, and laws
//! written in Python run beside the registered ones.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use vs6d_sim::batch::{self, Batch, Observer};
use vs6d_sim::laws::registry;
use vs6d_sim::laws::ExtraLaws;
use vs6d_sim::provenance::{git_revision, Provenance};
use vs6d_sim::record::{write_atomically, write_run, RunRecordInput};
use vs6d_sim::scenario::Scenario;
use vs6d_sim::sim::run_stem;
use vs6d_sim::sim::{RunSetup, Trajectory};

use crate::arg;
use crate::arrays::RunArrays;
use crate::errors::{argument, to_py};
use crate::interrupt::{run_interruptible, StopFlag};
use crate::py_law::PyLaw;
use crate::scenario_input::{kinematic_text, load_given};

/// What the batch hands back while it runs: each run's arrays, and its recording in `out`.
struct Collect<'a> {
    scenario: &'a Scenario,
    /// The output directory, the URDF text and the source revision, when recording.
    recording: Option<(&'a Path, String, String)>,
    arrays: Vec<Mutex<Option<RunArrays>>>,
    stop: &'a StopFlag,
}

impl Observer for Collect<'_> {
    fn simulated(&self, index: usize, run: &RunSetup, traj: &Trajectory) -> vs6d_sim::Result<()> {
        if let Some((out, urdf_text, revision)) = &self.recording {
            let input = RunRecordInput::for_run(traj, run, self.scenario, urdf_text, revision);
            write_run(&out.join(format!("{}.mcap", run_stem(&run.law, &run.variant))), &input)?;
        }
        *self.arrays[index].lock().expect("one writer per index") = Some(RunArrays::of(traj));
        Ok(())
    }

    fn cancelled(&self) -> bool {
        self.stop.is_set()
    }
}

/// The laws to run: `laws` as given (registered or extra), or the scenario's own list
/// followed by the extra laws; checked as the CLI checks `--laws`.
fn law_list(scenario: &Scenario, laws: Option<Vec<String>>, extra: &ExtraLaws) -> PyResult<Vec<String>> {
    let laws = laws.unwrap_or_else(|| {
        scenario.spec.laws.iter().cloned().chain(extra.names().into_iter().map(String::from)).collect()
    });
    let mut known: Vec<&str> = registry::names();
    known.extend(extra.names());
    let known_list = known.join(", ");
    if laws.is_empty() {
        return Err(argument("laws", format!("the list is empty; name at least one of {known_list}")));
    }
    for (i, law) in laws.iter().enumerate() {
        if !known.contains(&law.as_str()) {
            return Err(argument("laws", format!("unknown law {law:?}; known: {known_list}")));
        }
        if laws[..i].contains(law) {
            return Err(argument("laws", format!("law {law:?} is listed twice; known: {known_list}")));
        }
    }
    Ok(laws)
}

/// A rayon pool of `jobs` threads (all cores for None), as the CLI's `-j`.
pub fn thread_pool(jobs: Option<usize>) -> PyResult<(rayon::ThreadPool, usize)> {
    let n = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if n == 0 {
        return Err(argument("jobs", "needs at least one worker thread"));
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().map_err(|e| argument("jobs", e))?;
    Ok((pool, n))
}

/// Make `dir` a writable output directory and remove what this batch will write there
/// (summary, its runs' recordings) and leftovers of an interrupted batch, as the CLI does.
fn prepare_output_dir(dir: &Path, runs: &[RunSetup]) -> PyResult<()> {
    let fail = |what: &str, e: std::io::Error| argument("out", format!("{}: {what}: {e}", dir.display()));
    if dir.exists() && !dir.is_dir() {
        return Err(argument("out", format!("{}: exists and is not a directory", dir.display())));
    }
    std::fs::create_dir_all(dir).map_err(|e| fail("cannot create the output directory", e))?;
    for e in std::fs::read_dir(dir).map_err(|e| fail("cannot list", e))?.flatten() {
        if e.path().extension().is_some_and(|x| x == "partial") {
            std::fs::remove_file(e.path()).ok();
        }
    }
    let names = runs.iter().map(|r| format!("{}.mcap", run_stem(&r.law, &r.variant)));
    for name in std::iter::once("summary.json".to_string()).chain(names) {
        match std::fs::remove_file(dir.join(&name)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(fail("cannot remove the earlier output", e));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Run a scenario's batch: (summary.json text, one dict of arrays per run in the summary's
/// order, None for a run that could not start). Arguments: kind, value, base, laws, out, jobs,
/// extra_laws (see `vs6d_sim.run`).
pub fn run(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let (kind, value): (String, String) = (arg(args, 0)?, arg(args, 1)?);
    let base: Option<String> = arg(args, 2)?;
    let laws: Option<Vec<String>> = arg(args, 3)?;
    let out: Option<PathBuf> = arg(args, 4)?;
    let jobs: Option<usize> = arg(args, 5)?;
    let extra_laws = args.get_item(6)?;
    let extra_laws = if extra_laws.is_none() { None } else { Some(extra_laws.cast_into::<PyDict>()?) };
    if let Some((path, text)) = kinematic_text(&kind, &value, base.as_deref()) {
        let extra = extra_laws.is_some_and(|d| !d.is_empty());
        return crate::kinematic::run(py, &path, &text, laws, out, jobs, extra);
    }
    let scenario = load_given(py, &kind, &value, base.as_deref())?;
    let stop = Arc::new(StopFlag::default());
    let mut extra = ExtraLaws::new();
    for (name, law) in extra_laws.iter().flat_map(|d| d.iter()) {
        let name: String = name.extract()?;
        let law = PyLaw::new(py, &name, law, stop.clone())?;
        extra.add(&name, Box::new(law)).map_err(to_py)?;
    }
    let selected = law_list(&scenario, laws, &extra)?;
    let planned = Batch::plan_selected(&scenario, Some(&selected)).map_err(to_py)?;
    let (pool, threads) = thread_pool(jobs)?;
    let recording = match &out {
        None => None,
        Some(dir) => {
            prepare_output_dir(dir, &planned.runs)?;
            let urdf = std::fs::read_to_string(&scenario.urdf_path).map_err(|e| {
                argument("scenario", format!("{}: cannot read the URDF: {e}", scenario.urdf_path.display()))
            })?;
            Some((dir.as_path(), urdf, git_revision()))
        }
    };
    let collect = Collect {
        scenario: &scenario,
        recording,
        arrays: planned.runs.iter().map(|_| Mutex::new(None)).collect(),
        stop: &stop,
    };
    let summary =
        run_interruptible(py, &stop, || pool.install(|| batch::run_with(&planned, &collect, &extra)))?;
    let mut summary = summary.map_err(to_py)?;
    let files = std::iter::once(&scenario.source).chain(&scenario.include);
    summary.provenance = Some(Provenance::of_this_process(
        files.map(|s| (s.path.display().to_string(), s.text.as_str())),
        threads,
    ));
    let json = summary.to_json().map_err(|e| argument("summary", e))?;
    if let Some(dir) = &out {
        let path = dir.join("summary.json");
        write_atomically(&path, json.as_bytes())
            .map_err(|e| argument("out", format!("{}: cannot write: {e}", path.display())))?;
    }
    let runs = PyList::empty(py);
    for a in collect.arrays {
        match a.into_inner().expect("no panic while holding it") {
            Some(a) => runs.append(a.into_py(py)?)?,
            None => runs.append(py.None())?,
        }
    }
    Ok((json, runs).into_pyobject(py)?.into_any().unbind())
}
