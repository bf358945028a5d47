//! `vs6d-sim sweep`: the samples of one shard of a sweep file, into `DIR/shard-K-of-N.csv`
//! and `.json`. Resumable: each finished sample is checkpointed (`sweep::checkpoint`), a
//! rerun of the same command goes on after the last one, and a complete shard is skipped.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use vs6d_sim::record::{write_run, RunRecordInput};
use vs6d_sim::sim::Status;
use vs6d_sim::sweep::variants;
use vs6d_sim::sweep::{load_sweep, SweepFile};
use vs6d_sim::sweep::{partial_files, Checkpoint, CheckpointKey};
use vs6d_sim::sweep::{read_shard, shard_samples, Requested, ShardInfo};
use vs6d_sim::sweep::{Kept, Prepared};

use super::progress::Progress;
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
    if shard_is_complete(&out, k, n, &sweep, &samples)? {
        return Ok(());
    }
    let (pool, threads) = super::args::thread_pool(args.jobs)?;
    let prepared = Prepared::new(sweep)?;
    let record = args.record == RecordChoice::Failures;
    let key = CheckpointKey {
        sweep_hash: prepared.sweep.hash.clone(),
        samples_total: prepared.sweep.spec.samples,
        shard: k,
        shards: n,
        record_failures: record,
    };
    let mut checkpoint = Checkpoint::open(&out, key)?;
    announce(&prepared, &checkpoint, &samples, (k, n), threads, &out);
    let revision = git_revision();
    let urdf = if record {
        let path = &prepared.sweep.base.urdf_path;
        Some(std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?)
    } else {
        None
    };
    let started = std::time::Instant::now();
    let recorder = urdf.as_deref().map(|urdf| FailureRecorder {
        dir: out.join("recordings"),
        scenario: &prepared.sweep.base,
        urdf,
        revision: &revision,
    });
    let ran_now = run_remaining(&prepared, &pool, &mut checkpoint, recorder.as_ref(), samples.len())?;
    let done = checkpoint.done();
    let info = ShardInfo {
        sweep: prepared.sweep.name.clone(),
        sweep_hash: prepared.sweep.hash.clone(),
        crate_version: env!("CARGO_PKG_VERSION").to_string(),
        git_revision: revision.clone(),
        shard: k,
        shards: n,
        samples_total: prepared.sweep.spec.samples,
        samples,
        runs: done.iter().map(|d| d.rows).sum(),
        undrawn: done.iter().filter(|d| d.undrawn).map(|d| d.sample).collect(),
        requested: Requested::of(&prepared.sweep.spec.poses),
    };
    let recordings: usize = done.iter().map(|d| d.recordings).sum();
    let resumed = checkpoint.resumed();
    checkpoint.finish(&info)?;
    let (_, rows) = read_shard(&out, k, n)?.context("the shard just written reads back")?;
    let secs = started.elapsed().as_secs_f64();
    let converged = rows.iter().filter(|r| r.get("status") == "converged").count();
    println!(
        "shard {k}/{n}: {} runs ({ran_now} run now in {secs:.1} s, {:.1} runs/s; {} samples from the checkpoint), \
         {converged} converged; {recordings} recordings",
        rows.len(),
        ran_now as f64 / secs.max(1e-9),
        resumed,
    );
    Ok(())
}

/// Whether `out` already holds this shard, finished (then any `.partial` left by a kill after
/// the CSV's rename is removed); an error if it holds a shard of another sweep or sample count.
fn shard_is_complete(
    out: &Path,
    k: usize,
    n: usize,
    sweep: &SweepFile,
    samples: &[usize],
) -> anyhow::Result<bool> {
    let Some((info, _)) = read_shard(out, k, n)? else {
        return Ok(false);
    };
    if info.sweep_hash == sweep.hash && info.samples == samples {
        // A kill after the CSV's rename leaves the manifest: the shard is complete.
        for p in partial_files(out, k, n) {
            std::fs::remove_file(&p).with_context(|| format!("{}: cannot remove", p.display()))?;
        }
        eprintln!(
            "sweep {}: shard {k}/{n} already complete in {} ({} runs), skipped",
            sweep.name,
            out.display(),
            info.runs
        );
        return Ok(true);
    }
    bail!(
        "{}: holds shard {k}/{n} of another sweep file or sample count; use another --out or delete it",
        out.display()
    )
}

/// Say on stderr what shard `(k, n)` runs, and what it resumes after.
fn announce(
    prepared: &Prepared,
    checkpoint: &Checkpoint,
    samples: &[usize],
    (k, n): (usize, usize),
    threads: usize,
    out: &Path,
) {
    let per_sample = prepared.templates.len() * variants(&prepared.sweep).len();
    let (todo, resumed) = (checkpoint.remaining().len(), checkpoint.resumed());
    let name = &prepared.sweep.name;
    eprintln!(
        "sweep {name}: shard {k}/{n}, samples {}..{} ({} runs) on {threads} threads → {}",
        samples.first().copied().unwrap_or(0),
        samples.last().map_or(0, |s| s + 1),
        samples.len() * per_sample,
        out.display()
    );
    if resumed > 0 {
        eprintln!(
            "sweep {name}: resuming after {resumed} of {} samples in the checkpoint; running the other {todo}",
            samples.len(),
        );
    }
}

/// Where and with what `--record failures` writes the runs that did not converge.
struct FailureRecorder<'a> {
    dir: PathBuf,
    scenario: &'a vs6d_sim::scenario::Scenario,
    urdf: &'a str,
    revision: &'a str,
}

impl FailureRecorder<'_> {
    /// Write each kept run as `DIR/recordings/<name>.mcap`.
    fn write(&self, kept: &[Kept]) -> vs6d_sim::Result<()> {
        if kept.is_empty() {
            return Ok(());
        }
        std::fs::create_dir_all(&self.dir)
            .map_err(|cause| vs6d_sim::Error::Io { path: self.dir.clone(), cause })?;
        for r in kept {
            let input =
                RunRecordInput::for_run(&r.trajectory, &r.setup, self.scenario, self.urdf, self.revision);
            write_run(&self.dir.join(format!("{}.mcap", r.name)), &input)?;
        }
        Ok(())
    }
}

/// Run the samples the checkpoint has not got, appending each (and writing its failures with
/// `recorder`) as it finishes, with a progress bar over all `total` samples; the runs made now.
fn run_remaining(
    prepared: &Prepared,
    pool: &rayon::ThreadPool,
    checkpoint: &mut Checkpoint,
    recorder: Option<&FailureRecorder>,
    total: usize,
) -> anyhow::Result<usize> {
    let name = &prepared.sweep.name;
    let keep = |m: &vs6d_sim::sim::metrics::Metrics| recorder.is_some() && m.status != Status::Converged;
    let todo = checkpoint.remaining();
    let mut progress =
        Progress::new(&format!("sweep {name}"), "samples", total as u64, checkpoint.resumed() as u64);
    let mut ran_now = 0;
    prepared.run_in_order(pool, &todo, &keep, &mut |i, ran| {
        for u in &ran.undrawn {
            eprintln!("sweep {name}: {u}; the sample has no rows");
        }
        if let Some(recorder) = recorder {
            recorder.write(&ran.kept)?;
        }
        checkpoint.append(i, &ran, ran.kept.len())?;
        ran_now += ran.rows.len();
        progress.inc();
        Ok(())
    })?;
    progress.finish();
    Ok(ran_now)
}
