//! `vs6d-sim bench-memory` (hidden): one Test 1 run of one law, recorded to MCAP in
//! memory, and this process's peak resident memory. `vs6d-sim bench` runs it as a child at
//! several durations, because a process's peak RSS only ever grows.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde::{Deserialize, Serialize};
use vs6d_sim::record::{encode_run, RunRecordInput};
use vs6d_sim::sim::{plan, simulate, Sample, Trajectory};

/// Arguments of `vs6d-sim bench-memory`.
#[derive(Debug, Args)]
pub struct BenchMemoryArgs {
    /// Simulated duration (s).
    #[arg(long)]
    pub duration: f64,
    /// The scenario whose first run of `--law` is simulated.
    #[arg(long, default_value = "scenarios/test1_large_motion.toml")]
    pub scenario: PathBuf,
    /// The law to run.
    #[arg(long, default_value = "6dvs")]
    pub law: String,
}

/// What one run kept in memory and what the process needed at its peak (one JSON line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemoryReport {
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Recorded trajectory samples.
    pub samples: usize,
    /// Bytes the trajectory's samples hold (inline size plus their vectors' heap).
    pub trajectory_bytes: u64,
    /// Bytes of the run's MCAP recording.
    pub mcap_bytes: u64,
    /// Peak resident set size (VmHWM) in bytes; None where /proc/self/status is unavailable.
    pub peak_rss_bytes: Option<u64>,
}

/// The bytes the samples of `traj` hold: the allocated sample array plus each sample's
/// heap vectors (features, error, task-space reference).
pub fn trajectory_bytes(traj: &Trajectory) -> u64 {
    let inline = traj.samples.capacity() * std::mem::size_of::<Sample>();
    let heap: usize = traj.samples.iter().map(|s| (s.s.len() + s.e.len() + s.xdot_r.len()) * 8).sum();
    (inline + heap) as u64
}

/// VmHWM, the peak resident set size, in bytes, from the text of /proc/self/status.
pub fn peak_rss_from_status(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    match words.next()? {
        "kB" => Some(value * 1024),
        _ => None,
    }
}

/// This process's peak RSS in bytes, where the OS reports it.
pub fn peak_rss_bytes() -> Option<u64> {
    peak_rss_from_status(&std::fs::read_to_string("/proc/self/status").ok()?)
}

/// Run the subcommand: print one [`MemoryReport`] as JSON.
pub fn run(args: &BenchMemoryArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.duration.is_finite() && args.duration > 0.0,
        "--duration: {} s must be positive",
        args.duration
    );
    let mut scenario = vs6d_sim::scenario::load(&args.scenario)?;
    scenario.spec.duration_s = args.duration;
    scenario.spec.laws = vec![args.law.clone()];
    let solved = vs6d_sim::scenario::solve(&scenario)?;
    let runs = plan(&scenario, &solved)?;
    let run =
        runs.first().with_context(|| format!("{}: no run of law {:?}", args.scenario.display(), args.law))?;
    let traj = simulate(run)?;
    let urdf_text = std::fs::read_to_string(&scenario.urdf_path)
        .with_context(|| format!("{}: cannot read the URDF", scenario.urdf_path.display()))?;
    let mcap = encode_run(&RunRecordInput::for_run(&traj, run, &scenario, &urdf_text, "bench-memory"))?;
    // Read the peak while the trajectory and the recording are both still held.
    let report = MemoryReport {
        duration_s: args.duration,
        samples: traj.samples.len(),
        trajectory_bytes: trajectory_bytes(&traj),
        mcap_bytes: mcap.len() as u64,
        peak_rss_bytes: peak_rss_bytes(),
    };
    println!("{}", serde_json::to_string(&report)?);
    Ok(())
}

/// Run `bench-memory` in a fresh child process (its peak RSS is this run's alone).
pub fn measure_in_child(scenario: &Path, law: &str, duration_s: f64) -> anyhow::Result<MemoryReport> {
    let exe = std::env::current_exe().context("bench: cannot find its own executable")?;
    let out = std::process::Command::new(&exe)
        .args(["bench-memory", "--duration", &duration_s.to_string(), "--law", law, "--scenario"])
        .arg(scenario)
        .output()
        .with_context(|| format!("bench: cannot run {} bench-memory", exe.display()))?;
    anyhow::ensure!(
        out.status.success(),
        "bench-memory --duration {duration_s} failed: {}",
        String::from_utf8_lossy(&out.stderr).trim()
    );
    serde_json::from_slice(&out.stdout).context("bench-memory printed no report")
}

/// Least-squares slope of y against x.
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (mx, my) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let (sxy, sxx) =
        points.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + (x - mx) * (y - my), b + (x - mx) * (x - mx)));
    sxy / sxx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_rss_is_read_in_bytes_from_the_status_text() {
        let status = "Name:\tvs6d-sim\nVmPeak:\t  300000 kB\nVmHWM:\t   12345 kB\nVmRSS:\t   10000 kB\n";
        assert_eq!(peak_rss_from_status(status), Some(12345 * 1024));
        assert_eq!(peak_rss_from_status("Name:\tx\n"), None);
        assert_eq!(peak_rss_from_status("VmHWM:\t12 MB\n"), None);
    }

    #[test]
    fn slope_of_a_line_is_its_gradient() {
        assert!((slope(&[(10.0, 7.0), (20.0, 27.0), (40.0, 67.0)]) - 2.0).abs() < 1e-12);
        assert!((slope(&[(1.0, 5.0), (2.0, 5.0)])).abs() < 1e-12);
    }
}
