//! `vs6d-sim sweep` and `merge`: sharding does not change the merged result, a complete
//! shard is skipped on rerun, a missing shard is named, bad sweep files name the field.

mod common;

use std::path::Path;

const SMOKE: &str = "scenarios/sweeps/smoke.toml";

fn ok(args: &[&str]) -> String {
    let out = common::vs6d(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr)
}

fn summary_without_shards(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep_summary.json")).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("shards");
    v
}

#[test]
fn four_shards_merge_to_the_files_of_one_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let (one, four) = (tmp.path().join("one"), tmp.path().join("four"));
    ok(&["sweep", SMOKE, "--samples", "4", "--out", one.to_str().unwrap(), "-j", "2"]);
    ok(&["merge", one.to_str().unwrap()]);
    for k in 0..4 {
        ok(&[
            "sweep",
            SMOKE,
            "--samples",
            "4",
            "--out",
            four.to_str().unwrap(),
            "--shard",
            &format!("{k}/4"),
            "-j",
            "1",
        ]);
    }
    ok(&["merge", four.to_str().unwrap()]);
    let csv = |d: &Path| std::fs::read(d.join("sweep.csv")).unwrap();
    assert_eq!(csv(&one), csv(&four), "sweep.csv depends on the sharding");
    // The summary records how many shards it merged; everything else is the same.
    assert_eq!(summary_without_shards(&one), summary_without_shards(&four));
    let text = String::from_utf8(csv(&one)).unwrap();
    assert_eq!(text.lines().count(), 1 + 4 * 5, "a header and 4 samples × 5 laws");
    assert!(text.lines().next().unwrap().starts_with("sample,law,variant,seed,translation_m,rotation_deg,"));
    for f in ["success_vs_rotation.png", "success_vs_optical_axis_rotation.png", "failures.png"] {
        assert!(std::fs::metadata(one.join("figures").join(f)).unwrap().len() > 1000, "{f}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("sweep_summary.json")).unwrap()).unwrap();
    for law in ["6dvs", "ibvs", "pbvs", "2.5dvs", "g6dvs"] {
        let l = &s["laws"][law];
        assert_eq!(l["runs"], 4, "{s}");
        let ci = l["success_ci95"].as_array().unwrap();
        assert!(ci[0].as_f64().unwrap() <= l["success_rate"].as_f64().unwrap());
    }
}

#[test]
fn a_complete_shard_is_skipped_and_a_missing_one_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let d = dir.to_str().unwrap();
    ok(&["sweep", SMOKE, "--samples", "2", "--out", d, "--shard", "0/2"]);
    let csv = dir.join("shard-0-of-2.csv");
    let before = std::fs::metadata(&csv).unwrap().modified().unwrap();
    let again = ok(&["sweep", SMOKE, "--samples", "2", "--out", d, "--shard", "0/2"]);
    assert!(again.contains("already complete"), "{again}");
    assert_eq!(std::fs::metadata(&csv).unwrap().modified().unwrap(), before, "a complete shard was rerun");
    let out = common::vs6d(&["merge", d]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("shard-1-of-2"), "{err}");
    assert!(!dir.join("sweep.csv").exists(), "a failed merge wrote sweep.csv");
    // A killed shard leaves only .partial files, which merge does not take for complete.
    std::fs::write(dir.join("shard-1-of-2.csv.partial"), "sample\n").unwrap();
    assert!(!common::vs6d(&["merge", d]).status.success());
}

#[test]
fn bad_sweep_files_and_shards_name_the_problem() {
    let tmp = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(SMOKE).unwrap().replace("../test1_large_motion.toml", "/work/none.toml");
    let bad_base = tmp.path().join("bad_base.toml");
    std::fs::write(&bad_base, text).unwrap();
    let out = common::vs6d(&["sweep", bad_base.to_str().unwrap(), "--out", tmp.path().to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("bad_base.toml") && err.contains("base"), "{err}");
    let typo = tmp.path().join("typo.toml");
    std::fs::write(&typo, std::fs::read_to_string(SMOKE).unwrap().replace("samples = 8", "sampels = 8"))
        .unwrap();
    let err = String::from_utf8_lossy(&common::vs6d(&["sweep", typo.to_str().unwrap()]).stderr).into_owned();
    assert!(err.contains("typo.toml") && err.contains("sampels"), "{err}");
    let err = String::from_utf8_lossy(&common::vs6d(&["sweep", SMOKE, "--shard", "4/4"]).stderr).into_owned();
    assert!(err.contains("--shard"), "{err}");
}

#[test]
fn a_sample_is_the_same_whichever_samples_are_drawn_around_it() {
    let sweep = vs6d_sim::sweep::load_sweep(Path::new(SMOKE)).unwrap();
    let p = vs6d_sim::sweep::Prepared::new(sweep).unwrap();
    let alone = p.sample(5).unwrap();
    let after: Vec<_> = (0..6).map(|i| p.sample(i).unwrap()).collect();
    assert_eq!(after[5], alone);
    assert_ne!(after[4].start.0, alone.start.0);
    assert!(alone.rotation_deg >= alone.optical_axis_rotation_deg.abs() - 1e-9);
}

#[test]
fn noise_and_latency_grids_are_variants_with_their_own_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let base = std::fs::canonicalize("scenarios/test1_large_motion.toml").unwrap();
    let text = std::fs::read_to_string(SMOKE)
        .unwrap()
        .replace("../test1_large_motion.toml", &base.display().to_string())
        + "\n[vary]\nnoise_px = [0.3]\nlatency_s = [0.0, 0.03]\n";
    let file = tmp.path().join("grid.toml");
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("out");
    ok(&["sweep", file.to_str().unwrap(), "--samples", "1", "--out", out.to_str().unwrap()]);
    let csv = std::fs::read_to_string(out.join("shard-0-of-1.csv")).unwrap();
    let rows: Vec<_> = csv.lines().skip(1).map(|l| vs6d_sim::sweep::CsvRow::parse(l).unwrap()).collect();
    assert_eq!(rows.len(), 5 * 2, "5 laws × 2 latencies");
    for r in &rows {
        assert_eq!(r.number("noise_px"), Some(0.3));
        let d = r.number("latency_s").unwrap();
        assert!(d == 0.0 || d == 0.03, "{d}");
        assert_eq!(r.get("variant"), if d == 0.0 { "n0.3-d0" } else { "n0.3-d0.03" });
    }
    let bad = tmp.path().join("bad.toml");
    std::fs::write(&bad, std::fs::read_to_string(&file).unwrap().replace("0.03]", "0.0305]")).unwrap();
    let err = String::from_utf8_lossy(&common::vs6d(&["sweep", bad.to_str().unwrap()]).stderr).into_owned();
    assert!(err.contains("vary.latency_s"), "{err}");
}
