//! `sweep`: one shard of a sweep file's samples, as `vs6d-sim sweep` runs it, returned as
//! its CSV text (the shard's `.csv`, whose columns `vs6d_sim.sweep` reads into a DataFrame).

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::PyTuple;
use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::shard_samples;
use vs6d_sim::sweep::Prepared;
use vs6d_sim::sweep::{csv_text, CsvRow};

use crate::arg;
use crate::errors::{argument, to_py};
use crate::interrupt::{run_interruptible, StopFlag};
use crate::run::thread_pool;

/// Run shard `k` of `n` of the sweep file at `path` (its `samples` overridden when given):
/// the CSV text of its rows and the messages of the samples no draw could make. Ctrl-C is
/// noticed between blocks of `2 × jobs` samples.
/// Arguments: path, samples, (K, N), jobs.
pub fn sweep(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let path: String = arg(args, 0)?;
    let samples: Option<usize> = arg(args, 1)?;
    let (k, n): (usize, usize) = arg(args, 2)?;
    let jobs: Option<usize> = arg(args, 3)?;
    if n == 0 || k >= n {
        return Err(argument("shard", format!("({k}, {n}): expected (K, N) with 0 ≤ K < N")));
    }
    let mut file = load_sweep(Path::new(&path)).map_err(to_py)?;
    if let Some(s) = samples {
        if s == 0 {
            return Err(argument("samples", "must be at least 1"));
        }
        file.spec.samples = s;
    }
    let (pool, threads) = thread_pool(jobs)?;
    let indices = shard_samples(file.spec.samples, k, n);
    let stop = StopFlag::default();
    let ran = run_interruptible(py, &stop, || {
        pool.install(|| -> vs6d_sim::Result<(Vec<CsvRow>, Vec<String>)> {
            let prepared = Prepared::new(file)?;
            let (mut rows, mut undrawn) = (Vec::new(), Vec::new());
            for block in indices.chunks(2 * threads) {
                if stop.is_set() {
                    return Err(vs6d_sim::Error::Interrupted);
                }
                let ran = prepared.run_samples(block, &|_| false, &|| {})?;
                rows.extend(ran.rows);
                undrawn.extend(ran.undrawn.iter().map(ToString::to_string));
            }
            rows.sort_by(CsvRow::order);
            Ok((rows, undrawn))
        })
    })?;
    let (rows, undrawn) = ran.map_err(to_py)?;
    Ok((csv_text(&rows), undrawn).into_pyobject(py)?.into_any().unbind())
}
