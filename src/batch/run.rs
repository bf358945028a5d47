//! Planning a scenario's runs and running them all: in parallel on the caller's rayon pool,
//! results in plan order whatever the thread count.

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::claims::evaluate_claim;
use super::run_summary::RunSummary;
use super::schedule::longest_first;
use super::summary::Summary;
use crate::error::{Error, Result};
use crate::laws::registry;
use crate::laws::ExtraLaws;
use crate::scenario::Scenario;
use crate::scenario::{solve, Solved};
use crate::sim::metrics::{evaluate, Metrics};
use crate::sim::metrics::{path_shift, PathShift, RunPaths};
use crate::sim::{camera_error_references, plan, plan_laws, RunId};
use crate::sim::{simulate_cancellable, RunSetup, Trajectory};

/// A scenario solved and expanded into its runs: everything that can reject the scenario
/// has happened once this exists, so a caller can touch its output only afterwards.
#[derive(Debug, Clone)]
pub struct Batch<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Its endpoints, rig and robot.
    pub solved: Solved,
    /// Every run the scenario file plans (its own law list): the runs its claims are about,
    /// whichever of them this batch makes.
    pub scenario_runs: Vec<RunId>,
    /// The runs to make, in plan order (laws as listed or selected, then variants).
    pub runs: Vec<RunSetup>,
}

impl<'a> Batch<'a> {
    /// Solve `scenario` and plan its runs.
    pub fn plan(scenario: &'a Scenario) -> Result<Self> {
        Self::plan_selected(scenario, None)
    }

    /// Solve `scenario` and plan the runs of `laws` (in that order; every law of the file for
    /// None), which may differ from the file's own list (`run --laws`).
    pub fn plan_selected(scenario: &'a Scenario, laws: Option<&[String]>) -> Result<Self> {
        let solved = solve(scenario)?;
        let all = plan(scenario, &solved)?;
        let scenario_runs = all.iter().map(RunId::of).collect();
        let runs = match laws {
            None => all,
            Some(laws) => plan_laws(scenario, &solved, laws)?,
        };
        Ok(Self { scenario, solved, scenario_runs, runs })
    }

    /// The image size [width, height] (px) the metrics judge borders against: the smaller of
    /// the two cameras' in each direction, so a corner counts as out when either loses it.
    pub fn image_size_px(&self) -> [f64; 2] {
        self.solved.rig.common_image_size_px()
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
    /// Whether the caller wants the batch stopped: checked before each run and at each
    /// progress tick, it ends the batch with [`Error::Interrupted`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// An observer that wants nothing.
impl Observer for () {}

/// Simulate every run of `batch` on the current rayon pool, evaluate each, the shift of each
/// run's paths from its law's run without camera error, and the claims over them all.
pub fn run(batch: &Batch, observer: &dyn Observer) -> Result<Summary> {
    run_with(batch, observer, &ExtraLaws::new())
}

/// [`run`], building a run's law from `extra` when it names one of its laws, else from the
/// registry.
pub fn run_with(batch: &Batch, observer: &dyn Observer, extra: &ExtraLaws) -> Result<Summary> {
    let spec = &batch.scenario.spec;
    let [width, height] = batch.image_size_px();
    // A run that could not start has its effects' metrics too, null.
    let no_effect_values: BTreeMap<String, Option<f64>> =
        spec.effect_metric_names().into_iter().map(|n| (n.to_string(), None)).collect();
    let results: Vec<(Metrics, Option<RunPaths>)> = longest_first(
        &batch.runs,
        |r| r.duration_s,
        |i, r| -> Result<(Metrics, Option<RunPaths>)> {
            if observer.cancelled() {
                return Err(Error::Interrupted);
            }
            observer.started(i, r);
            let law = extra.build(&r.law).map_or_else(|| registry::build_known(&r.law, &r.law_settings), Ok);
            let simulated = law.and_then(|law| {
                simulate_cancellable(r, law, &|t| observer.progress(i, t), &|| observer.cancelled())
            });
            let (metrics, paths) = match simulated {
                Err(Error::Interrupted) => return Err(Error::Interrupted),
                Ok(traj) => {
                    observer.simulated(i, r, &traj)?;
                    (evaluate(&traj, &spec.convergence, width, height), Some(RunPaths::of(&traj)))
                }
                Err(e) => {
                    let mut m = Metrics::failed(format!("could not start: {e}"));
                    m.effects = no_effect_values.clone();
                    (m, None)
                }
            };
            observer.finished(i, r, &metrics);
            Ok((metrics, paths))
        },
    )?;
    let references = camera_error_references(&batch.runs);
    let shifts: Vec<PathShift> = references
        .par_iter()
        .enumerate()
        .map(|(i, reference)| match (&results[i].1, reference.and_then(|j| results[j].1.as_ref())) {
            (Some(run), Some(nominal)) => path_shift(run, nominal),
            _ => PathShift::default(),
        })
        .collect();
    let runs: Vec<RunSummary> = batch
        .runs
        .iter()
        .zip(results)
        .zip(shifts)
        .map(|((r, (metrics, _)), shift)| RunSummary {
            law: r.law.clone(),
            variant: r.variant.clone(),
            metrics,
            shift,
        })
        .collect();
    let claims = spec.claims.iter().map(|c| evaluate_claim(c, &batch.scenario_runs, &runs)).collect();
    Ok(Summary { scenario: spec.name.clone(), runs, claims, provenance: None, kinematic_twin: None })
}
