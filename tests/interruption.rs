//! Interrupting a batch (SIGINT) leaves only complete, valid recordings under their final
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

#[test]
fn sigint_mid_batch_leaves_no_file_that_looks_complete() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t2");
    let mut child = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args(["run", "scenarios/test2_calibration_error.toml", "-j", "1", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait for the first recording, then interrupt while later runs are still going.
    let start = Instant::now();
    while mcaps(&out).is_empty() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(!mcaps(&out).is_empty(), "no run finished within a minute");
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(status.success());
    let exit = child.wait().unwrap();
    assert!(!exit.success(), "interrupted before the batch ended");
    assert!(!out.join("summary.json").exists(), "no summary for an interrupted batch");
    let done = mcaps(&out);
    assert!(!done.is_empty() && done.len() < 9, "{done:?}");
    for f in &done {
        vs6d_sim::record::read_run(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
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
}
