//! `vs6d-sim check` on the four paper scenarios, and the errors of impossible ones.

mod common;

use serde_json::Value;
use vs6d_sim::scenario::PAPER_SCENARIOS;

fn check(path: &str) -> std::process::Output {
    common::vs6d(&["check", path, "--json"])
}

#[test]
fn every_table_i_endpoint_is_reproduced_within_a_pixel_and_seen_by_both_cameras() {
    let model = common::tx90();
    for path in PAPER_SCENARIOS {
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

/// The shared rig with `edit` applied, written beside a copy of the Test 1 scenario.
fn edited_scenario(edit: impl Fn(&mut toml::Table)) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let mut common: toml::Table = std::fs::read_to_string("scenarios/common.toml").unwrap().parse().unwrap();
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    common["robot"].as_table_mut().unwrap().insert("urdf".into(), urdf.into());
    edit(&mut common);
    std::fs::write(dir.path().join("common.toml"), toml::to_string(&common).unwrap()).unwrap();
    let path = dir.path().join("t1.toml");
    std::fs::write(&path, std::fs::read_to_string(PAPER_SCENARIOS[0]).unwrap()).unwrap();
    (dir, path)
}

fn camera<'a>(t: &'a mut toml::Table, side: &str) -> &'a mut toml::Table {
    t["rig"].as_table_mut().unwrap()[side].as_table_mut().unwrap()
}

fn vec3(t: &toml::Table, key: &str) -> [f64; 3] {
    let a = t[key].as_array().unwrap();
    [0, 1, 2].map(|i| a[i].as_float().unwrap())
}

#[test]
fn a_right_camera_that_cannot_see_the_marker_names_the_endpoint_and_camera() {
    // Turn the right camera to look away (behind itself).
    let (_dir, path) = edited_scenario(|t| {
        let cam = camera(t, "right");
        let (p, l) = (vec3(cam, "position_m"), vec3(cam, "look_at_m"));
        let away: Vec<toml::Value> = (0..3).map(|i| (2.0 * p[i] - l[i]).into()).collect();
        cam.insert("look_at_m".into(), away.into());
    });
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
    // Move the whole rig 3 m away: the same pixels now need a marker far out of reach.
    let (_dir, path) = edited_scenario(|t| {
        for side in ["left", "right"] {
            let cam = camera(t, side);
            for key in ["position_m", "look_at_m"] {
                let v = vec3(cam, key);
                let moved: Vec<toml::Value> = vec![(v[0] - 3.0).into(), (v[1] - 3.0).into(), v[2].into()];
                cam.insert(key.into(), moved.into());
            }
        }
    });
    let out = check(path.to_str().unwrap());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("initial endpoint") && err.contains("out of reach"), "{err}");
}

/// `vs6d-sim scenarios` lists every shipped scenario (the shared include left out), and
/// `--describe` loads each of them.
#[test]
fn scenarios_lists_the_shipped_files_and_each_loads() {
    let out = common::vs6d(&["scenarios"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let listed: Vec<String> = String::from_utf8(out.stdout).unwrap().lines().map(String::from).collect();
    for paper in PAPER_SCENARIOS {
        assert!(listed.iter().any(|l| l == paper), "{paper} not in {listed:?}");
    }
    assert!(!listed.iter().any(|l| l.ends_with("common.toml")), "{listed:?}");
    // The kinematic scenarios too, after the arm ones.
    let kinematic =
        listed.iter().position(|l| l.ends_with("visp_ibvs_4pts.toml")).expect("visp_ibvs_4pts listed");
    assert!(listed.iter().position(|l| l.ends_with("test1_large_motion.toml")).unwrap() < kinematic);
    let out = common::vs6d(&["scenarios", "--describe"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let described = String::from_utf8(out.stdout).unwrap();
    assert_eq!(described.lines().count(), listed.len());
    assert!(described.lines().all(|l| l.split('\t').nth(1).is_some_and(|d| !d.is_empty())), "{described}");
    let missing = common::vs6d(&["scenarios", "no/such/dir"]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("no/such/dir"));
}
