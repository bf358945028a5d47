//! The free-flying camera plant (`[plant] kind = "kinematic"`): every law closes the loop on a mono and a stereo rig, eye-in-hand and eye-to-hand, a flipped gain diverges, 6DVS is refused on a mono rig, and the recording and summary say what a run without an arm has.

mod common;

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value;
use vs6d_sim::kinematic::{
    encode_kinematic, load_kinematic, recording_metadata, simulate_kinematic, KinematicRun,
    KinematicScenario, KinematicSummary, LAW_TOPIC, MARKER_POSE_TOPIC,
};
use vs6d_sim::laws::registry;

/// A kinematic scenario: `rig` is the `[rig]` table's body, `laws` the law list.
fn scenario(rig: &str, laws: &str) -> String {
    format!(
        r#"name = "k"
duration_s = 12.0
laws = [{laws}]
[plant]
kind = "kinematic"
[kinematic]
initial_camera_from_marker = [0.1, -0.08, 1.1, 15.0, -10.0, 40.0]
desired_camera_from_marker = [0.0, 0.0, 0.8, 0.0, 0.0, 0.0]
lambda = 0.8
period_s = 0.04
[marker]
side_m = 0.2
[rig]
{rig}
left = {{ fx_px = 800.0, fy_px = 800.0, cx_px = 640.0, cy_px = 480.0, width_px = 1280, height_px = 960 }}
"#
    )
}

const STEREO: &str = r#"right = { fx_px = 810.0, fy_px = 805.0, cx_px = 630.0, cy_px = 470.0, width_px = 1280, height_px = 960, right_from_left = [-0.12, 0.0, 0.0, 0.0, -4.0, 0.0] }"#;

fn load(text: &str) -> KinematicScenario {
    load_kinematic(Path::new("k.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

fn run_all(spec: &KinematicScenario) -> Vec<KinematicRun> {
    spec.law_runs()
        .into_iter()
        .map(|(law, variant, settings)| {
            simulate_kinematic(spec, registry::build_known(&law, &settings).unwrap(), &variant)
        })
        .collect()
}

fn assert_all_converge(spec: &KinematicScenario, what: &str) {
    for run in run_all(spec) {
        let last = run.samples.last().unwrap();
        assert_eq!(
            run.status(spec.convergence.tolerance_px),
            "converged",
            "{what}: {} {} ends at {:.3} px ({:?})",
            run.law,
            run.variant,
            last.pixel_error_px,
            run.stop
        );
        // At the goal: the pose too, not only the pixels.
        let goal = vs6d_sim::kinematic::pose_from_visp(&spec.kinematic.desired_camera_from_marker);
        let off = goal * last.camera_from_marker.inverse();
        assert!(off.translation.vector.norm() < 1e-3, "{what}: {} {} ends {off}", run.law, run.variant);
    }
}

#[test]
fn every_mono_law_converges_eye_in_hand_and_eye_to_hand() {
    for mount in ["eye_in_hand", "eye_to_hand"] {
        let spec = load(&scenario(&format!("mount = \"{mount}\""), r#""ibvs", "pbvs", "2.5dvs""#));
        assert_all_converge(&spec, mount);
    }
}

#[test]
fn every_stereo_law_converges_eye_in_hand_and_eye_to_hand() {
    for mount in ["eye_in_hand", "eye_to_hand"] {
        let rig = format!("mount = \"{mount}\"\n{STEREO}");
        let spec = load(&scenario(&rig, r#""6dvs", "ibvs", "pbvs", "2.5dvs", "g6dvs""#));
        assert_all_converge(&spec, mount);
    }
}

#[test]
fn the_two_mounts_move_the_marker_in_the_camera_alike_and_their_bodies_apart() {
    let runs: Vec<KinematicRun> = ["eye_in_hand", "eye_to_hand"]
        .iter()
        .map(|m| run_all(&load(&scenario(&format!("mount = \"{m}\""), r#""ibvs""#))).remove(0))
        .collect();
    let (a, b) = (&runs[0], &runs[1]);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.camera_from_marker, y.camera_from_marker);
        assert_eq!(x.camera_twist, y.camera_twist);
    }
    // Eye-in-hand the camera moves in the marker's world; eye-to-hand the marker in the camera's.
    let k = a.samples.len() / 2;
    let (x, y) = (&a.samples[k], &b.samples[k]);
    let start = &a.samples[0];
    assert!(
        ((x.world_from_body * x.camera_from_marker).translation.vector
            - (start.world_from_body * start.camera_from_marker).translation.vector)
            .norm()
            < 1e-9,
        "eye-in-hand: the marker stays put in the world"
    );
    assert_eq!(y.world_from_body, y.camera_from_marker, "eye-to-hand: the marker is the body");
}

#[test]
fn a_flipped_gain_drives_the_camera_away() {
    let mut spec = load(&scenario("mount = \"eye_in_hand\"", r#""ibvs""#));
    // The same law with the twist's sign flipped (check() refuses λ ≤ 0; the plant does not).
    spec.kinematic.lambda = -0.8;
    spec.duration_s = 2.0;
    let run = run_all(&spec).remove(0);
    let first = run.samples.first().unwrap().pixel_error_px;
    let worst = run.samples.iter().map(|s| s.pixel_error_px).fold(0.0, f64::max);
    assert!(run.stop.is_some() || worst > 2.0 * first, "error {first} → {worst}, stop {:?}", run.stop);
    assert_ne!(run.status(1.0), "converged");
}

#[test]
fn six_dvs_is_refused_on_a_mono_rig_in_one_line_naming_the_law_and_the_rig() {
    let text = scenario("mount = \"eye_in_hand\"", r#""ibvs", "6dvs""#);
    let err = load_kinematic(Path::new("mono.toml"), &text).unwrap_err().to_string();
    assert!(err.contains("mono.toml") && err.contains("6dvs") && err.contains("mono"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // And the CLI's check says the same, in one line.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mono.toml");
    std::fs::write(&file, &text).unwrap();
    let out = common::vs6d(&["check", file.to_str().unwrap()]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(
        lines[0].contains("laws.1") && lines[0].contains("6dvs") && lines[0].contains("mono"),
        "{stderr}"
    );
    // G6DVS too; the stereo rig takes both.
    assert!(load_kinematic(Path::new("m.toml"), &scenario("mount = \"eye_in_hand\"", r#""g6dvs""#)).is_err());
    load(&scenario(&format!("mount = \"eye_in_hand\"\n{STEREO}"), r#""6dvs", "g6dvs""#));
}

#[test]
fn the_recording_has_the_pose_and_twist_channels_valid_against_their_schemas() {
    let spec = load(&scenario("mount = \"eye_in_hand\"", r#""ibvs""#));
    let run = run_all(&spec).remove(0);
    let bytes = encode_kinematic(&run, recording_metadata("k", "text", "test")).unwrap();
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut first_pose = None;
    for m in common::recording::validated_messages(&bytes) {
        if m.topic == MARKER_POSE_TOPIC {
            assert_eq!(m.schema, "foxglove.PoseInFrame");
            assert_eq!(m.value["frame_id"], "camera_left");
            first_pose.get_or_insert(m.value.clone());
        }
        *counts.entry(m.topic).or_default() += 1;
    }
    assert_eq!(counts[MARKER_POSE_TOPIC], run.samples.len());
    assert_eq!(counts[LAW_TOPIC], run.samples.len());
    let p = &first_pose.unwrap()["pose"]["position"];
    assert_eq!(
        [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap()],
        [0.1, -0.08, 1.1]
    );
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let index = summary.metadata_indexes.iter().find(|m| m.name == "vs6d-sim").unwrap();
    let meta = mcap::read::metadata(&bytes, index).unwrap().metadata;
    assert_eq!(
        (meta["plant"].as_str(), meta["law"].as_str(), meta["variant"].as_str()),
        ("kinematic", "ibvs", "nominal")
    );
}

#[test]
fn the_summary_says_the_arm_fields_are_null_and_why() {
    let spec = load(&scenario("mount = \"eye_in_hand\"", r#""pbvs""#));
    let runs = run_all(&spec);
    let json: Value = serde_json::from_str(&KinematicSummary::of(&spec, &runs).to_json().unwrap()).unwrap();
    assert_eq!(json["plant"], "kinematic");
    assert_eq!(json["rig"], "mono");
    assert!(json["arm_fields"].as_str().unwrap().contains("no arm"));
    let run = &json["runs"][0];
    for field in ["peak_joint_speed_rad_s", "peak_torque_nm", "limit_hits"] {
        assert!(run[field].is_null(), "{field}");
    }
    assert_eq!(run["status"], "converged");
    assert!(run["convergence_time_s"].as_f64().unwrap() > 0.0);
    assert!(run["final_position_error_mm"].as_f64().unwrap() < 1.0);
}

#[test]
fn the_report_reads_a_kinematic_summary_beside_the_others() {
    let spec = load(&scenario("mount = \"eye_in_hand\"", r#""ibvs", "pbvs""#));
    let runs = run_all(&spec);
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("k")).unwrap();
    std::fs::write(dir.path().join("k/summary.json"), KinematicSummary::of(&spec, &runs).to_json().unwrap())
        .unwrap();
    let input = vs6d_sim::report::load(dir.path()).unwrap_or_else(|e| panic!("{e}"));
    let k = &input.scenarios[0];
    assert_eq!((k.scenario.as_str(), k.runs.len(), k.claims.len()), ("k", 2, 0));
    assert!(k.runs.iter().all(|r| r.status == "converged"));
}
