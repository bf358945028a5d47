//! `vs6d-sim golden`: compare every run of the paper's scenarios with its golden
//! trajectory under tests/golden, or (`--bless`) rewrite the ones that changed.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;
use rayon::prelude::*;
use vs6d_sim::record::golden::{compare_golden, golden_path, golden_table, parse_golden, table_text, Extent};
use vs6d_sim::record::Tolerances;
use vs6d_sim::scenario::solve::solve;
use vs6d_sim::scenario::{load, PAPER_SCENARIOS};
use vs6d_sim::sim::plan::{plan, run_stem};
use vs6d_sim::sim::simulate;

/// Arguments of `vs6d-sim golden`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  vs6d-sim golden\n  vs6d-sim golden --bless scenarios/test4_decoupling.toml"
)]
pub struct GoldenArgs {
    /// Scenario files (default: the four paper tests).
    pub scenarios: Vec<PathBuf>,
    /// Rewrite the golden files whose content changed, instead of comparing.
    #[arg(long)]
    pub bless: bool,
    /// Directory of the golden files.
    #[arg(long, default_value = "tests/golden")]
    pub dir: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(short = 'j', long)]
    pub jobs: Option<usize>,
}

/// Run the subcommand.
pub fn run(args: &GoldenArgs) -> anyhow::Result<()> {
    let files: Vec<PathBuf> = if args.scenarios.is_empty() {
        PAPER_SCENARIOS.iter().map(PathBuf::from).collect()
    } else {
        args.scenarios.clone()
    };
    let mut jobs = Vec::new();
    for file in &files {
        let scenario = load(file)?;
        let solved = solve(&scenario)?;
        for r in plan(&scenario, &solved)? {
            let path = golden_path(&args.dir, file, &run_stem(&r.law, &r.variant));
            jobs.push((scenario.spec.name.clone(), path, r));
        }
    }
    let (pool, threads) = super::args::thread_pool(args.jobs)?;
    eprintln!("golden: {} runs of {} scenario files on {threads} threads", jobs.len(), files.len());
    let tables = pool.install(|| {
        jobs.par_iter()
            .map(|(name, path, r)| {
                let traj =
                    simulate(r).with_context(|| format!("{}: the run cannot start", path.display()))?;
                Ok(golden_table(&traj, name))
            })
            .collect::<anyhow::Result<Vec<_>>>()
    })?;
    let mut failures = Vec::new();
    for ((_, path, _), table) in jobs.iter().zip(&tables) {
        let existing = std::fs::read_to_string(path).ok();
        if args.bless {
            let text = table_text(table);
            if existing.as_deref() != Some(text.as_str()) {
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir)
                        .with_context(|| format!("{}: cannot create", dir.display()))?;
                }
                std::fs::write(path, &text).with_context(|| format!("{}: cannot write", path.display()))?;
                println!("{} {}", if existing.is_some() { "updated" } else { "new" }, path.display());
            }
            continue;
        }
        let Some(existing) = existing else {
            failures.push(format!("{}: missing (run `vs6d-sim golden --bless`)", path.display()));
            continue;
        };
        let expected = parse_golden(&existing, path)?;
        match compare_golden(&expected, table, &Tolerances::default(), Extent::Full) {
            Some(d) => failures.push(format!("{}: {d}", path.display())),
            None => println!("ok {}", path.display()),
        }
    }
    if args.bless {
        println!("golden files up to date in {}", args.dir.display());
        return Ok(());
    }
    for f in &failures {
        println!("DIVERGED {f}");
    }
    if let Some(first) = failures.first() {
        bail!("{} of {} runs left their golden trajectory; first: {first}", failures.len(), jobs.len());
    }
    println!("all {} runs match their golden trajectories", jobs.len());
    Ok(())
}
