//! `vs6d-sim bench-memory` at the process boundary: its report counts what a run logged,
//! and a run twice as long logs about twice as much.

use std::process::Command;

use serde_json::Value;

fn report(duration: &str) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args(["bench-memory", "--duration", duration])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("one JSON report on stdout")
}

#[test]
fn logged_bytes_grow_with_the_simulated_duration() {
    let (short, long) = (report("0.5"), report("1.0"));
    let n = |v: &Value, k: &str| v[k].as_u64().unwrap_or_else(|| panic!("{k} missing in {v}"));
    assert!(n(&short, "samples") > 10, "{short}");
    let ratio = n(&long, "samples") as f64 / n(&short, "samples") as f64;
    assert!((ratio - 2.0).abs() < 0.1, "samples {short} vs {long}");
    assert!(n(&long, "mcap_bytes") > n(&short, "mcap_bytes"), "{short} vs {long}");
    assert!(n(&long, "trajectory_bytes") > n(&short, "trajectory_bytes"), "{short} vs {long}");
    if cfg!(target_os = "linux") {
        // The peak holds at least the trajectory and its recording.
        assert!(n(&long, "peak_rss_bytes") > n(&long, "mcap_bytes") + n(&long, "trajectory_bytes"), "{long}");
    }
}

#[test]
fn bench_memory_is_hidden_and_rejects_a_bad_duration() {
    let help = Command::new(env!("CARGO_BIN_EXE_vs6d-sim")).arg("--help").output().expect("runs");
    assert!(!String::from_utf8_lossy(&help.stdout).contains("bench-memory"));
    let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args(["bench-memory", "--duration", "0"])
        .output()
        .expect("runs");
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--duration"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
