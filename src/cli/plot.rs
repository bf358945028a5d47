//! `vs6d-sim plot`: the paper figure of a scenario as PNG panels.
//!
//! The runs are read back from the MCAP recordings in RESULTS_DIR (so the figures show
//! what was recorded); with `--scenario` they are simulated afresh instead.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;
use rayon::prelude::*;
use vs6d_sim::plot::{draw_all, wants};
use vs6d_sim::record::{Recording, RunMetadata};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::simulate;

use super::run::{git_revision, prepare_output_dir};

/// Arguments of `vs6d-sim plot`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  vs6d-sim plot results/test3_local_minima --scenario scenarios/test3_local_minima.toml\n  \
                        vs6d-sim plot --scenario scenarios/test1_large_motion.toml --out results/figures"
)]
pub struct PlotArgs {
    /// Results directory of a `run` (default output: RESULTS_DIR/figures).
    pub results_dir: Option<PathBuf>,
    /// Simulate this scenario instead of reading RESULTS_DIR's recordings.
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
    let out = args.out.clone().unwrap_or_else(|| match &args.results_dir {
        Some(dir) => dir.join("figures"),
        None => PathBuf::from("results").join("figures"),
    });
    let Some(scenario_path) = &args.scenario else {
        let Some(dir) = &args.results_dir else {
            bail!("give a RESULTS_DIR written by `vs6d-sim run`, or --scenario FILE to simulate");
        };
        return plot_recorded(dir, &out);
    };
    prepare_output_dir(&out)?;
    let scenario = load(scenario_path)?;
    let solved = solve(&scenario)?;
    let name = &scenario.spec.name;
    let specs: Vec<_> =
        plan(&scenario, &solved)?.into_iter().filter(|s| wants(name, &s.law, &s.variant)).collect();
    let (pool, _) = super::args::thread_pool(args.jobs)?;
    eprintln!("{}: simulating {} runs for the figure", scenario.spec.name, specs.len());
    let metadata = RunMetadata::of_run(&scenario, &solved.rig, &git_revision());
    let runs: Vec<Recording> = pool.install(|| {
        specs
            .par_iter()
            .map(|s| simulate(s).map(|trajectory| Recording { trajectory, metadata: metadata.clone() }))
            .collect::<Result<_, _>>()
    })?;
    let files = draw_all(&scenario.spec.name, &runs, &out)
        .with_context(|| format!("{}: figures", scenario.spec.name))?;
    for f in &files {
        println!("{}", f.display());
    }
    Ok(())
}

/// Draw the figure of a results directory from its MCAP recordings.
fn plot_recorded(dir: &std::path::Path, out: &std::path::Path) -> anyhow::Result<()> {
    if !dir.is_dir() {
        bail!("{}: not a results directory (run `vs6d-sim run SCENARIO` first)", dir.display());
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot list", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!(
            "{}: no .mcap recordings (summary.json alone is not enough; rerun `vs6d-sim run` without --no-mcap)",
            dir.display()
        );
    }
    let recorded: Vec<Recording> = files
        .par_iter()
        .map(|f| vs6d_sim::record::read_run(f).map_err(anyhow::Error::from))
        .collect::<anyhow::Result<_>>()?;
    let scenario = recorded[0].metadata.scenario.clone();
    let runs: Vec<Recording> = recorded
        .into_iter()
        .filter(|r| {
            let t = &r.trajectory;
            r.metadata.scenario == scenario && wants(&scenario, &t.law, &t.variant)
        })
        .collect();
    if runs.is_empty() {
        bail!("{}: none of the recordings is a run the figure of {scenario} draws", dir.display());
    }
    prepare_output_dir(out)?;
    let files = draw_all(&scenario, &runs, out).with_context(|| format!("{scenario}: figures"))?;
    for f in &files {
        println!("{}", f.display());
    }
    Ok(())
}
