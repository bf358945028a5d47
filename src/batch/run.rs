//! Planning a scenario's runs and running them all: in parallel on the caller's rayon pool,
//! results in plan order whatever the thread count.

use rayon::prelude::*;

use super::summary::Summary;
use crate::error::Result;
use crate::scenario::solve::{solve, Solved};
use crate::scenario::Scenario;
use crate::sim::claims::{evaluate_claim, RunSummary};
use crate::sim::metrics::{evaluate, Metrics};
use crate::sim::plan::plan;
use crate::sim::{simulate_observed, RunSetup, Trajectory};

/// A scenario solved and expanded into its runs: everything that can reject the scenario
/// has happened once this exists, so a caller can touch its output only afterwards.
#[derive(Debug, Clone)]
pub struct Batch<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Its endpoints, rig and robot.
    pub solved: Solved,
    /// Every run, in plan order (laws as listed, then variants).
    pub runs: Vec<RunSetup>,
}

impl<'a> Batch<'a> {
    /// Solve `scenario` and plan its runs.
    pub fn plan(scenario: &'a Scenario) -> Result<Self> {
        let solved = solve(scenario)?;
        let runs = plan(scenario, &solved)?;
        Ok(Self { scenario, solved, runs })
    }

    /// The image size [width, height] (px) the metrics judge borders against: the smaller of
    /// the two cameras' in each direction, so a corner counts as out when either loses it.
    pub fn image_size_px(&self) -> [f64; 2] {
        let (l, r) = (&self.solved.rig.left, &self.solved.rig.right);
        [l.width.min(r.width) as f64, l.height.min(r.height) as f64]
    }
}

/// What a batch tells its caller while it runs. Methods are called from the worker threads,
/// `index` being the run's place in [`Batch::runs`].
pub trait Observer: Sync {
    /// Run `index` is about to be simulated.
    fn started(&self, _index: usize, _run: &RunSetup) {}
    /// Run `index` has reached simulated time `t` (s).
    fn progress(&self, _index: usize, _t: f64) {}
    /// Run `index` was simulated (before it is evaluated): the place to record it. An error
    /// ends the batch with that error.
    fn simulated(&self, _index: usize, _run: &RunSetup, _trajectory: &Trajectory) -> Result<()> {
        Ok(())
    }
    /// Run `index` is done; `metrics` says how it went (a run that could not start is
    /// `diverged` with the reason).
    fn finished(&self, _index: usize, _run: &RunSetup, _metrics: &Metrics) {}
}

/// An observer that wants nothing.
impl Observer for () {}

/// Simulate every run of `batch` on the current rayon pool, evaluate each, and the claims
/// over them all.
pub fn run(batch: &Batch, observer: &dyn Observer) -> Result<Summary> {
    let spec = &batch.scenario.spec;
    let [width, height] = batch.image_size_px();
    let results: Vec<RunSummary> = batch
        .runs
        .par_iter()
        .enumerate()
        .map(|(i, r)| -> Result<RunSummary> {
            observer.started(i, r);
            let metrics = match simulate_observed(r, &|t| observer.progress(i, t)) {
                Ok(traj) => {
                    observer.simulated(i, r, &traj)?;
                    evaluate(&traj, &spec.convergence, width, height)
                }
                Err(e) => Metrics::failed(format!("could not start: {e}")),
            };
            observer.finished(i, r, &metrics);
            Ok(RunSummary { law: r.law.clone(), variant: r.variant.clone(), metrics })
        })
        .collect::<Result<_>>()?;
    let claims = spec.claims.iter().map(|c| evaluate_claim(c, &results)).collect();
    Ok(Summary { scenario: spec.name.clone(), runs: results, claims })
}
