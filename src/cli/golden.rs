//! `vs6d-sim golden`: compare every run of the scenarios with its golden trajectory under
//! tests/golden over the whole run, or (`--bless`) rewrite the ones that changed.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::Args;
use vs6d_sim::batch::{compare_with_file, golden_jobs, golden_tables, orphan_files, GoldenOutcome};
use vs6d_sim::record::table_text;
use vs6d_sim::scenario::{scenario_files, SCENARIO_DIR};

/// Arguments of `vs6d-sim golden`.
#[derive(Debug, Args)]
#[command(after_help = "Every run is simulated over its whole duration and compared sample by sample \
(every 0.1 s: joints, marker pose, true corner pixels); the first divergence is named by time, \
column and values.\n\nExamples:\n  vs6d-sim golden\n  vs6d-sim golden --bless scenarios/test4_decoupling.toml")]
pub struct GoldenArgs {
    /// Scenario files (default: every scenario file in scenarios/, the shared
    /// `include` files left out).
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
    let all = args.scenarios.is_empty();
    let files = if all { scenario_files(SCENARIO_DIR.as_ref())? } else { args.scenarios.clone() };
    let jobs = golden_jobs(&files, &args.dir)?;
    let (pool, threads) = super::args::thread_pool(args.jobs)?;
    eprintln!("golden: {} runs of {} scenario files on {threads} threads", jobs.len(), files.len());
    let tables = pool.install(|| golden_tables(&jobs))?;
    let mut failures = Vec::new();
    for (job, table) in jobs.iter().zip(&tables) {
        let path = &job.path;
        if args.bless {
            let text = table_text(table);
            let existing = std::fs::read_to_string(path).ok();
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
        match compare_with_file(job, table)? {
            GoldenOutcome::Matches => println!("ok {}", path.display()),
            GoldenOutcome::Diverged(d) => failures.push(format!("{}: {d}", path.display())),
            GoldenOutcome::Missing => failures.push(format!(
                "{}: missing (write it with `vs6d-sim golden --bless {}`)",
                path.display(),
                job.scenario_file.display()
            )),
        }
    }
    if all {
        for orphan in orphan_files(&jobs, &args.dir)? {
            let what = "no run of the scenarios writes it: delete it if the run was removed on purpose";
            println!("ORPHAN {}: {what}", orphan.display());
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
