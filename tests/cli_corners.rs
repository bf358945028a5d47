//! `vs6d-sim corners`: the detector study writes its figure, CSV and JSON, measures the
//! sharp, near, fronto-parallel tag within a tenth of a pixel, and refuses a points-mode
//! scenario by name.

mod common;

use common::vs6d;

#[test]
fn the_study_writes_its_files_and_measures_the_near_tag_finely() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = vs6d(&["corners", "--draws", "3", "--json", "--out", out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("--json prints the study");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("corner_noise.json")).unwrap())
            .unwrap();
    assert_eq!(json, written);
    for f in ["corner_error.png", "corner_error.csv"] {
        assert!(std::fs::metadata(dir.path().join(f)).unwrap().len() > 0, "{f}");
    }
    let cells = json["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 5 * 8, "five distances × eight slants");
    let near = cells.iter().find(|c| c["distance_m"] == 0.6 && c["slant_deg"] == 0.0).unwrap();
    assert_eq!(near["detected"], 3);
    assert!(near["rms_px"].as_f64().unwrap() < 0.1, "{near}");
    assert!(json["detection_rate"].as_f64().unwrap() > 0.5, "{json}");
    assert_eq!(json["points_sigma_px"], 0.3);
    let csv = std::fs::read_to_string(dir.path().join("corner_error.csv")).unwrap();
    let detected: u64 = cells.iter().map(|c| c["detected"].as_u64().unwrap()).sum();
    assert_eq!(csv.lines().count() as u64, 1 + 4 * detected, "a row per detected corner");
}

#[test]
fn a_points_mode_scenario_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let o = vs6d(&["corners", "scenarios/test1_large_motion.toml", "--out", dir.path().to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("test1_large_motion.toml") && err.contains("images"), "{err}");
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none(), "nothing written");
}
