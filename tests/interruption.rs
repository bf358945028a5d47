//! Interrupting a batch (SIGINT, SIGTERM, SIGKILL) leaves only complete, valid recordings under their final
//! names; a rerun cleans the leftovers and overwrites.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn mcaps(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|r| {
            r.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "mcap")).collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Start the whole Test 2 batch at -j 1 into `out`, and send it `signal` once a recording
/// appears.
fn interrupt_after_first_recording(out: &std::path::Path, signal: &str) {
    let spawned = std::time::SystemTime::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args(["run", "scenarios/test2_calibration_error.toml", "-j", "1", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait for the first recording, then interrupt while later runs are still going.
    let start = Instant::now();
    let fresh =
        |p: &std::path::PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).is_ok_and(|t| t >= spawned);
    while !mcaps(out).iter().any(fresh) && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(mcaps(out).iter().any(fresh), "no run finished within a minute");
    let status =
        Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let exit = child.wait().unwrap();
    assert!(!exit.success(), "interrupted before the batch ended");
}

#[test]
fn sigint_mid_batch_leaves_no_file_that_looks_complete() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t2");
    // Ctrl-C, a plain kill, and one that cannot be caught.
    for signal in ["INT", "TERM", "KILL"] {
        interrupt_after_first_recording(&out, signal);
        assert!(!out.join("summary.json").exists(), "SIG{signal}: no summary for an interrupted batch");
        let done = mcaps(&out);
        assert!(!done.is_empty() && done.len() < 9, "SIG{signal}: {done:?}");
        for f in &done {
            vs6d_sim::record::read_run(f).unwrap_or_else(|e| panic!("SIG{signal}: {}: {e}", f.display()));
        }
    }
    // A rerun removes the leftovers and writes everything anew.
    let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args([
            "run",
            "scenarios/test2_calibration_error.toml",
            "--laws",
            "pbvs",
            "--duration",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    assert!(out.join("summary.json").exists());
    // Interrupting a batch over a complete earlier one leaves neither the earlier summary nor
    // the earlier recording of a run that this batch had not finished yet.
    let earlier = std::fs::metadata(out.join("pbvs.mcap")).unwrap().modified().unwrap();
    interrupt_after_first_recording(&out, "INT");
    assert!(!out.join("summary.json").exists(), "the earlier summary does not outlive the rerun");
    let pbvs = out.join("pbvs.mcap");
    assert!(
        !pbvs.exists() || std::fs::metadata(&pbvs).unwrap().modified().unwrap() > earlier,
        "the 1 s pbvs recording of the earlier batch is gone or rewritten"
    );
    for f in &mcaps(&out) {
        let rec = vs6d_sim::record::read_run(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(
            rec.trajectory.samples.last().unwrap().t > 1.5,
            "{}: a recording of the interrupted full-length batch",
            f.display()
        );
    }
}
