//! `vs6d-sim check` on the four paper scenarios, and the errors of impossible ones.

use std::process::Command;

use serde_json::Value;

const SCENARIOS: [&str; 4] = [
    "scenarios/test1_large_motion.toml",
    "scenarios/test2_calibration_error.toml",
    "scenarios/test3_local_minima.toml",
    "scenarios/test4_decoupling.toml",
];

fn check(path: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vs6d-sim")).args(["check", path, "--json"]).output().expect("runs")
}

#[test]
fn every_table_i_endpoint_is_reproduced_within_a_pixel_and_seen_by_both_cameras() {
    let model = vs6d_sim::robot::RobotModel::from_urdf_file(std::path::Path::new("urdf/tx90.urdf")).unwrap();
    for path in SCENARIOS {
        let out = check(path);
        assert!(out.status.success(), "{path}: {}", String::from_utf8_lossy(&out.stderr));
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        let endpoints = v["endpoints"].as_array().unwrap();
        assert!(endpoints.len() >= 2);
        for e in endpoints {
            let name = e["name"].as_str().unwrap();
            if !e["table_px"].is_null() {
                let err = e["max_reprojection_error_px"].as_f64().unwrap();
                assert!(err < 1.0, "{path} {name}: {err} px");
                // The reported left pixels are the table's within that error.
                for k in 0..4 {
                    for c in 0..2 {
                        let d = e["left_px"][k][c].as_f64().unwrap() - e["table_px"][k][c].as_f64().unwrap();
                        assert!(d.abs() <= err + 1e-9);
                    }
                }
            }
            assert!(e["min_border_margin_px"].as_f64().unwrap() > 10.0, "{path} {name}");
            let q: Vec<f64> = e["q"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            let q = vs6d_sim::robot::JointVector::from_column_slice(&q);
            assert!(model.check_limits(&q, "q").is_ok(), "{path} {name}: {q}");
            // |β| far from the Euler singularity.
            assert!(e["euler_zyx_deg"][1].as_f64().unwrap().abs() < 30.0, "{path} {name}");
        }
    }
}

#[test]
fn a_right_camera_that_cannot_see_the_marker_names_the_endpoint_and_camera() {
    let dir = tempfile::tempdir().unwrap();
    let common = std::fs::read_to_string("scenarios/common.toml")
        .unwrap()
        .replace(
            "urdf = \"../urdf/tx90.urdf\"",
            &format!("urdf = {:?}", std::fs::canonicalize("urdf/tx90.urdf").unwrap()),
        )
        .replace("look_at_m = [0.2406, -0.5919, 1.0792]", "look_at_m = [-1.0, -2.5, 1.2]");
    std::fs::write(dir.path().join("common.toml"), common).unwrap();
    let scenario = std::fs::read_to_string(SCENARIOS[0]).unwrap();
    let path = dir.path().join("t1.toml");
    std::fs::write(&path, scenario).unwrap();
    let out = check(path.to_str().unwrap());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("initial endpoint") && err.contains("right camera") && err.contains("table_px.initial"),
        "{err}"
    );
}

#[test]
fn an_unreachable_endpoint_is_an_error_not_a_nearest_solution() {
    let dir = tempfile::tempdir().unwrap();
    // Move the rig 3 m away: the same pixels now need a marker far out of the arm's reach.
    let common = std::fs::read_to_string("scenarios/common.toml")
        .unwrap()
        .replace(
            "urdf = \"../urdf/tx90.urdf\"",
            &format!("urdf = {:?}", std::fs::canonicalize("urdf/tx90.urdf").unwrap()),
        )
        .replace("position_m = [-0.52, -1.22, 1.20]", "position_m = [-3.52, -4.22, 1.20]")
        .replace("look_at_m = [0.1988, -0.5355, 1.0781]", "look_at_m = [-2.8012, -3.5355, 1.0781]");
    std::fs::write(dir.path().join("common.toml"), common).unwrap();
    let path = dir.path().join("t1.toml");
    std::fs::write(&path, std::fs::read_to_string(SCENARIOS[0]).unwrap()).unwrap();
    let out = check(path.to_str().unwrap());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("initial endpoint") && err.contains("out of reach"), "{err}");
}
