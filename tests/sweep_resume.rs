//! A shard killed with SIGKILL resumes: `vs6d-sim sweep` is killed at several points of one
//! shard, each rerun of the same command goes on after the samples its checkpoint holds
//! (and redoes none of them), torn last lines are dropped and redone, `merge` refuses the
//! unfinished shard, and the merged `sweep.csv` is byte-identical to an uninterrupted one.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Samples of the test sweep, and runs per sample (its base scenario's four laws).
const SAMPLES: usize = 6;

/// The smoke sweep with short runs, its base made absolute, in `dir`.
fn sweep_file(dir: &Path) -> PathBuf {
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    let text = std::fs::read_to_string("scenarios/sweeps/smoke.toml")
        .unwrap()
        .replace("../test1_large_motion.toml", &base.display().to_string())
        .replace("duration_s = 30.0", "duration_s = 6.0");
    let path = dir.join("resume.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn sweep(file: &Path, out: &Path, jobs: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"));
    c.args(["sweep", file.to_str().unwrap(), "--samples", &SAMPLES.to_string(), "--out"])
        .arg(out)
        .args(["-j", jobs])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn manifest(out: &Path) -> PathBuf {
    out.join("shard-0-of-1.manifest.partial")
}

/// Samples the manifest names as done (complete lines after the key line).
fn samples_done(out: &Path) -> usize {
    std::fs::read_to_string(manifest(out)).map_or(0, |t| t.matches('\n').count().saturating_sub(1))
}

/// Start the shard and SIGKILL it once its checkpoint holds `after` samples (0: as soon as
/// the checkpoint exists). Returns the process's stderr.
fn kill_after(file: &Path, out: &Path, jobs: &str, after: usize) -> String {
    let mut child: Child = sweep(file, out, jobs).spawn().unwrap();
    let t0 = Instant::now();
    while !manifest(out).exists() || samples_done(out) < after {
        assert!(child.try_wait().unwrap().is_none(), "the shard ended before it had {after} samples");
        assert!(t0.elapsed() < Duration::from_secs(300), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    let out = child.wait_with_output().unwrap();
    assert!(!out.status.success(), "the shard was killed, not finished");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn vs6d_ok(args: &[&str]) -> (String, String) {
    let out = common::vs6d(args);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    );
    assert!(out.status.success(), "{args:?}: {stderr}");
    (stdout, stderr)
}

/// Append half a line to `path`, as a kill in the middle of a write leaves it.
fn tear(path: &Path, text: &str) {
    use std::io::Write;
    let mut f = std::fs::OpenOptions::new().append(true).open(path).unwrap();
    f.write_all(&text.as_bytes()[..text.len() / 2]).unwrap();
}

#[test]
fn a_killed_shard_resumes_to_the_files_of_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let (whole, cut) = (tmp.path().join("whole"), tmp.path().join("cut"));
    let (stdout, _) =
        vs6d_ok(&["sweep", file.to_str().unwrap(), "--samples", "6", "--out", whole.to_str().unwrap()]);
    assert!(stdout.contains("0 samples from the checkpoint"), "{stdout}");
    vs6d_ok(&["merge", whole.to_str().unwrap()]);

    // Killed as soon as the checkpoint exists, then after 1, 2 and 4 samples (on one and on two threads); each
    // rerun starts after what the one before it left.
    let mut before = 0;
    for (after, jobs) in [(0, "1"), (1, "1"), (2, "2"), (4, "1")] {
        let stderr = kill_after(&file, &cut, jobs, after);
        if before > 0 {
            assert!(stderr.contains(&format!("resuming after {before} of {SAMPLES} samples")), "{stderr}");
        }
        before = samples_done(&cut);
        assert!(before >= after, "{before} samples after waiting for {after}");
        let out = common::vs6d(&["merge", cut.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("shard-0-of-1") && err.contains(".partial"), "{err}");
        assert!(!cut.join("sweep.csv").exists(), "a refused merge wrote sweep.csv");
    }
    assert!(before < SAMPLES, "the last kill came after the shard's end");

    // A kill in the middle of a write: half a row past the checkpoint and half a manifest
    // line. Both are dropped, and that sample is run again.
    tear(&cut.join("shard-0-of-1.csv.partial"), "3,6dvs,nominal,123,0.5,\n");
    tear(&manifest(&cut), "{\"sample\":9,\"rows\":4,\"undrawn\":false,\"recordings\":0,\"csv_bytes\":1}\n");
    let (stdout, stderr) = vs6d_ok(&[
        "sweep",
        file.to_str().unwrap(),
        "--samples",
        "6",
        "--out",
        cut.to_str().unwrap(),
        "-j",
        "2",
    ]);
    assert!(stderr.contains(&format!("resuming after {before} of {SAMPLES} samples")), "{stderr}");
    // Runs per sample: the smoke sweep's laws, read off the uninterrupted shard's rows.
    let laws =
        (std::fs::read_to_string(whole.join("shard-0-of-1.csv")).unwrap().lines().count() - 1) / SAMPLES;
    let runs_now = (SAMPLES - before) * laws;
    assert!(
        stdout.contains(&format!("{runs_now} run now"))
            && stdout.contains(&format!("{before} samples from the checkpoint")),
        "only the samples after the checkpoint were run: {stdout}"
    );
    assert!(!manifest(&cut).exists() && !cut.join("shard-0-of-1.csv.partial").exists(), "checkpoint left");
    let shard = |d: &Path| std::fs::read(d.join("shard-0-of-1.csv")).unwrap();
    assert_eq!(shard(&cut), shard(&whole), "the resumed shard's CSV differs from an uninterrupted one");
    vs6d_ok(&["merge", cut.to_str().unwrap()]);
    let merged = |d: &Path| std::fs::read(d.join("sweep.csv")).unwrap();
    assert_eq!(merged(&cut), merged(&whole), "sweep.csv differs from an uninterrupted sweep's");
    assert_eq!(String::from_utf8(merged(&cut)).unwrap().lines().count(), 1 + SAMPLES * laws);
}

#[test]
fn a_checkpoint_of_another_sample_count_is_not_resumed() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let out = tmp.path().join("out");
    kill_after(&file, &out, "1", 1);
    let other =
        common::vs6d(&["sweep", file.to_str().unwrap(), "--samples", "5", "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&other.stderr);
    assert!(!other.status.success(), "{err}");
    assert!(err.contains("manifest.partial") && err.contains("another sweep file, sample count"), "{err}");
    assert!(samples_done(&out) >= 1, "the refused rerun left the checkpoint alone");
}
