//! The sweep sampler covers the whole rotation group (issue 21): half turns about the marker
//! normal and about the optical axis are drawn, `coverage` counts them per class and 10° bin,
//! and a range that draws nothing is named on stderr.

mod common;

use std::path::{Path, PathBuf};

fn sweep_file(dir: &Path, name: &str, poses: &str) -> PathBuf {
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    let text = format!(
        "base = {:?}\nseed = 3\nsamples = 12\nduration_s = 0.05\nlaws = [\"pbvs\"]\n\n[poses]\n\
         box_min_m = [0.35, -0.25, 0.65]\nbox_max_m = [0.70, 0.20, 1.00]\nstart_spin_deg = 30.0\n{poses}",
        base.display().to_string()
    );
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    file
}

fn sweep_and_merge(file: &Path, out: &Path) -> (serde_json::Value, String) {
    let run = common::vs6d(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let merge = common::vs6d(&["merge", out.to_str().unwrap()]);
    assert!(merge.status.success(), "{}", String::from_utf8_lossy(&merge.stderr));
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep_summary.json")).unwrap()).unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned() + &String::from_utf8_lossy(&merge.stderr);
    (summary, stderr)
}

fn pairs(summary: &serde_json::Value, class: &str) -> Vec<u64> {
    summary["coverage"]["pairs"][class].as_array().unwrap().iter().map(|v| v.as_u64().unwrap()).collect()
}

#[test]
fn half_turns_about_the_normal_and_the_optical_axis_are_drawn_in_every_bin() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(
        tmp.path(),
        "half_turns",
        "rotation_deg = [150.0, 180.0]\naxes = [\"marker_normal\", \"optical_axis\"]\nstart_tilt_deg = 60.0\n",
    );
    let (summary, stderr) = sweep_and_merge(&file, &tmp.path().join("out"));
    for class in ["marker_normal", "optical_axis"] {
        let p = pairs(&summary, class);
        assert_eq!(p.len(), 18);
        assert!(p[..15].iter().all(|&n| n == 0), "{class}: nothing asked below 150°: {p:?}");
        assert!(p[15..].iter().all(|&n| n == 2), "{class}: 12 samples over 2 classes × 3 bins: {p:?}");
    }
    assert_eq!(summary["coverage"]["undrawn"], 0);
    assert!(summary["coverage"]["empty_requested"].as_array().unwrap().is_empty());
    assert!(!stderr.contains("no pair"), "{stderr}");
    let csv = std::fs::read_to_string(tmp.path().join("out/sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|c| *c == name).unwrap();
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let angle: f64 = cells[at("rotation_deg")].parse().unwrap();
        assert!((150.0..=180.0).contains(&angle), "{line}");
        assert!(["marker_normal", "optical_axis"].contains(&cells[at("axis_class")]), "{line}");
    }
}

#[test]
fn the_optical_axis_mode_reaches_half_turns_too() {
    // The same rotation asked the old way (signed turn about the optical axis, a small tilt):
    // before any IK branch was accepted and the start could tilt, this drew nothing.
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(
        tmp.path(),
        "oa",
        "optical_axis_rotation_deg = [150.0, 180.0]\ntilt_deg = [0.0, 10.0]\nstart_tilt_deg = 60.0\n",
    );
    let (summary, stderr) = sweep_and_merge(&file, &tmp.path().join("out"));
    assert_eq!(summary["coverage"]["undrawn"], 0, "{stderr}");
    let drawn: u64 = ["marker_normal", "optical_axis", "other"]
        .iter()
        .map(|c| pairs(&summary, c).iter().sum::<u64>())
        .sum();
    assert_eq!(drawn, 12);
}

#[test]
fn a_range_that_draws_nothing_is_named_on_stderr() {
    // Facing both cameras within 1° is impossible for a stereo pair: nothing is drawn.
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(
        tmp.path(),
        "impossible",
        "rotation_deg = [170.0, 180.0]\naxes = [\"other\"]\nmax_view_angle_deg = 1.0\n",
    );
    let (summary, stderr) = sweep_and_merge(&file, &tmp.path().join("out"));
    assert_eq!(summary["coverage"]["undrawn"], 12);
    assert!(
        stderr.contains("sample 0: no start/goal pair turned 170–180° about the other class"),
        "{stderr}"
    );
    assert!(stderr.contains("the sweep asks for other 170–180° and no pair was drawn there"), "{stderr}");
    assert_eq!(summary["coverage"]["empty_requested"], serde_json::json!(["other 170–180°"]));
}
