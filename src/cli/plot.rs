//! `vs6d-sim plot`: the paper figure of a scenario as PNG panels.
//!
//! For now the runs come from simulating the scenario given with `--scenario`; reading
//! the recorded MCAP files of RESULTS_DIR will replace that.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;
use rayon::prelude::*;
use vs6d_sim::plot::{draw_all, wants, PlotRun};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve::solve;
use vs6d_sim::sim::plan::plan;
use vs6d_sim::sim::simulate;

use super::run::prepare_output_dir;

/// Arguments of `vs6d-sim plot`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  vs6d-sim plot results/test3_local_minima --scenario scenarios/test3_local_minima.toml\n  \
                        vs6d-sim plot --scenario scenarios/test1_large_motion.toml --out results/figures"
)]
pub struct PlotArgs {
    /// Results directory of a `run` (default output: RESULTS_DIR/figures).
    pub results_dir: Option<PathBuf>,
    /// Simulate this scenario to get the runs (until recorded runs can be read back).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output directory (default: RESULTS_DIR/figures, or results/figures).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads for the simulations (default: all cores).
    #[arg(short = 'j', long)]
    pub jobs: Option<usize>,
}

/// Run the subcommand.
pub fn run(args: &PlotArgs) -> anyhow::Result<()> {
    let Some(scenario_path) = &args.scenario else {
        bail!("--scenario FILE is required for now: reading the recorded runs of RESULTS_DIR is not implemented yet");
    };
    let out = args.out.clone().unwrap_or_else(|| match &args.results_dir {
        Some(dir) => dir.join("figures"),
        None => PathBuf::from("results").join("figures"),
    });
    prepare_output_dir(&out)?;
    let scenario = load(scenario_path)?;
    let solved = solve(&scenario)?;
    let name = &scenario.spec.name;
    let specs: Vec<_> =
        plan(&scenario, &solved)?.into_iter().filter(|s| wants(name, &s.law, &s.variant)).collect();
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        bail!("-j: needs at least one worker thread");
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build()?;
    eprintln!("{}: simulating {} runs for the figure", scenario.spec.name, specs.len());
    let runs: Vec<PlotRun> = pool.install(|| {
        specs.par_iter().map(|s| simulate(s).map(|t| PlotRun::from_trajectory(&t))).collect::<Result<_, _>>()
    })?;
    let size = [solved.rig.left.width as f64, solved.rig.left.height as f64];
    let runs: Vec<PlotRun> = runs.into_iter().map(|r| PlotRun { image_size_px: size, ..r }).collect();
    let files = draw_all(&scenario.spec.name, &runs, &out)
        .with_context(|| format!("{}: figures", scenario.spec.name))?;
    for f in &files {
        println!("{}", f.display());
    }
    Ok(())
}
