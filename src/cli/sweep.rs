//! `vs6d-sim sweep`: the samples of one shard of a sweep file, into `DIR/shard-K-of-N.csv`
//! and `.json` (resumable: a complete shard is skipped).

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{bail, Context};
use clap::Args;
use vs6d_sim::record::{write_run, RunRecordInput};
use vs6d_sim::sim::Status;
use vs6d_sim::sweep::load_sweep;
use vs6d_sim::sweep::merge::{read_shard, shard_samples, write_shard, Requested, ShardInfo};
use vs6d_sim::sweep::runs::Prepared;

use super::run::git_revision;

/// Which runs `--record` writes as MCAP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RecordChoice {
    /// None (the default: sweeps are about numbers).
    None,
    /// The runs that did not converge, as `DIR/recordings/sample-<i>-<law>-<variant>.mcap`.
    Failures,
}

/// Arguments of `vs6d-sim sweep`.
#[derive(Debug, Args)]
#[command(after_help = "Sample i is a pure function of (the file's seed, i): shards are independent and \
`vs6d-sim merge DIR` gives the same files however the samples were split.\n\nExamples:\n  \
vs6d-sim sweep scenarios/sweeps/smoke.toml --out /tmp/smoke\n  \
vs6d-sim sweep scenarios/sweeps/convergence_regions.toml --out results/regions --shard 3/16 -j 2\n  \
vs6d-sim merge results/regions")]
pub struct SweepArgs {
    /// The sweep file.
    pub sweep: PathBuf,
    /// Output directory (default: results/sweeps/<sweep file stem>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// This shard, K/N (0-based K): its block of the samples. Default 0/1, the whole sweep.
    #[arg(long, default_value = "0/1")]
    pub shard: String,
    /// Override the file's number of samples (for smoke runs).
    #[arg(long)]
    pub samples: Option<usize>,
    /// Worker threads (default: all cores). Results are identical whatever the number.
    #[arg(short = 'j', long)]
    pub jobs: Option<usize>,
    /// Write MCAP recordings of some runs.
    #[arg(long, value_enum, default_value = "none")]
    pub record: RecordChoice,
}

fn parse_shard(s: &str) -> anyhow::Result<(usize, usize)> {
    let parsed = s.split_once('/').and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((k, n)) if n > 0 && k < n => Ok((k, n)),
        _ => bail!("--shard {s:?}: expected K/N with 0 ≤ K < N, e.g. 0/4"),
    }
}

/// Run the subcommand.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let (k, n) = parse_shard(&args.shard)?;
    let mut sweep = load_sweep(&args.sweep)?;
    if let Some(s) = args.samples {
        if s == 0 {
            bail!("--samples: must be at least 1");
        }
        sweep.spec.samples = s;
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("results/sweeps").join(&sweep.name));
    let samples = shard_samples(sweep.spec.samples, k, n);
    if let Some((info, _)) = read_shard(&out, k, n)? {
        if info.sweep_hash == sweep.hash && info.samples == samples {
            eprintln!(
                "sweep {}: shard {k}/{n} already complete in {} ({} runs), skipped",
                sweep.name,
                out.display(),
                info.runs
            );
            return Ok(());
        }
        bail!(
            "{}: holds shard {k}/{n} of another sweep file or sample count; use another --out or delete it",
            out.display()
        );
    }
    let (pool, threads) = super::args::thread_pool(args.jobs)?;
    let prepared = Prepared::new(sweep)?;
    let per_sample = prepared.templates.len() * vs6d_sim::sweep::runs::variants(&prepared.sweep).len();
    eprintln!(
        "sweep {}: shard {k}/{n}, samples {}..{} ({} runs) on {threads} threads → {}",
        prepared.sweep.name,
        samples.first().copied().unwrap_or(0),
        samples.last().map_or(0, |s| s + 1),
        samples.len() * per_sample,
        out.display()
    );
    let bar = indicatif::ProgressBar::new(samples.len() as u64);
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let done = AtomicUsize::new(0);
    let record = args.record == RecordChoice::Failures;
    let keep = |m: &vs6d_sim::sim::metrics::Metrics| record && m.status != Status::Converged;
    let progress = || {
        done.fetch_add(1, Ordering::Relaxed);
        bar.inc(1);
    };
    let started = std::time::Instant::now();
    let ran = pool.install(|| prepared.run_samples(&samples, &keep, &progress))?;
    bar.finish_and_clear();
    for u in &ran.undrawn {
        eprintln!("sweep {}: {u}; the sample has no rows", prepared.sweep.name);
    }
    let (rows, kept) = (ran.rows, ran.kept);
    let revision = git_revision();
    if !kept.is_empty() {
        let dir = out.join("recordings");
        std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
        let urdf = std::fs::read_to_string(&prepared.sweep.base.urdf_path)
            .with_context(|| format!("{}: cannot read", prepared.sweep.base.urdf_path.display()))?;
        for r in &kept {
            let input =
                RunRecordInput::for_run(&r.trajectory, &r.setup, &prepared.sweep.base, &urdf, &revision);
            write_run(&dir.join(format!("{}.mcap", r.name)), &input)?;
        }
    }
    let info = ShardInfo {
        sweep: prepared.sweep.name.clone(),
        sweep_hash: prepared.sweep.hash.clone(),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        git_revision: revision,
        shard: k,
        shards: n,
        samples_total: prepared.sweep.spec.samples,
        samples,
        runs: rows.len(),
        undrawn: ran.undrawn.iter().map(|u| u.index).collect(),
        requested: Requested::of(&prepared.sweep.spec.poses),
    };
    write_shard(&out, &info, &rows)?;
    let secs = started.elapsed().as_secs_f64();
    let converged = rows.iter().filter(|r| r.get("status") == "converged").count();
    println!(
        "shard {k}/{n}: {} runs in {secs:.1} s ({:.1} runs/s), {converged} converged; {} recordings",
        rows.len(),
        rows.len() as f64 / secs.max(1e-9),
        kept.len()
    );
    Ok(())
}
