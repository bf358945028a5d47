//! The eye-in-hand TX90 (issue 32): the rig rides on the flange and the marker lies still.
//! The Jacobian the laws' twist goes through is checked by finite differences, every stereo law
//! closes the loop at the torque level (and fails with its image Jacobian's sign reversed),
//! the scenario is the same task as its free-flying twin, the recording carries cMo, and the
//! tables that need the marker on the flange are refused.

mod common;

use std::path::Path;

use common::flipped::Flipped;
use nalgebra::{Isometry3, Vector6};
use vs6d_sim::kinematic::load_kinematic;
use vs6d_sim::laws::registry::build;
use vs6d_sim::record::{encode_run, read_run_bytes, RunRecordInput};
use vs6d_sim::robot::{frame_pose, link_poses, JointVector};
use vs6d_sim::scenario::{load, load_text, solve, Scenario, Solved};
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::{plan, simulate, simulate_with, Markers, RunSetup, Status};
use vs6d_sim::vision::{pose_from_visp, RigMount};

const TX90: &str = "scenarios/eye_in_hand_tx90.toml";
const TWIN: &str = "scenarios/eye_in_hand_kinematic.toml";

fn scenario() -> (Scenario, Solved, Vec<RunSetup>) {
    let scenario = load(Path::new(TX90)).expect("loads");
    let solved = solve(&scenario).expect("solves");
    let runs = plan(&scenario, &solved).expect("plans");
    (scenario, solved, runs)
}

/// The marker in the true left camera (the rig's frame) at `q`.
fn seen(run: &RunSetup, q: &JointVector) -> Isometry3<f64> {
    let frame = run.plant_model.frame(run.mount.body_frame()).expect("the camera frame");
    run.mount.rig_from_marker(&frame_pose(&link_poses(&run.plant_model, q), frame))
}

#[test]
fn the_twist_jacobian_is_the_derivative_of_the_marker_pose_in_the_camera() {
    let (_, solved, runs) = scenario();
    let run = &runs[0];
    assert!(matches!(run.mount, RigMount::EyeInHand { .. }));
    let markers = Markers::of(run).unwrap();
    let h = 1e-6;
    for q in [solved.endpoints[0].q, solved.endpoints[1].q, solved.endpoints[1].q + JointVector::repeat(0.1)]
    {
        let j = markers.model_jacobian(run, &q);
        for i in 0..6 {
            let step = JointVector::from_fn(|k, _| if k == i { h } else { 0.0 });
            let (plus, minus) = (seen(run, &(q + step)), seen(run, &(q - step)));
            let v = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
            let w = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
            let numeric = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            let analytic: Vector6<f64> = j.column(i).into_owned();
            assert!((numeric - analytic).amax() < 1e-6, "joint {i}: {numeric} vs {analytic}");
        }
        // The marker frame's own Jacobian (the eye-to-hand one) is not it: the test can fail.
        let eye_to_hand = Markers { mount: RigMount::EyeToHand, ..markers.clone() }.model_jacobian(run, &q);
        assert!((eye_to_hand - j).amax() > 0.1);
    }
}

#[test]
fn every_stereo_law_converges_eye_in_hand_and_fails_flipped() {
    let (scenario, _, runs) = scenario();
    let laws: Vec<&str> = runs.iter().map(|r| r.law.as_str()).collect();
    assert_eq!(laws, ["6dvs", "ibvs", "pbvs", "2.5dvs", "g6dvs"]);
    for run in &runs {
        let traj = simulate(run).expect("runs");
        let m = evaluate(&traj, &scenario.spec.convergence, 640.0, 480.0);
        assert_eq!(m.status, Status::Converged, "{}: {m:?}", run.law);
        assert!(m.final_position_error_mm < 2.0 && m.final_orientation_error_deg < 0.5, "{}: {m:?}", run.law);
        // The camera, not the marker, is what moved: the marker stayed where the file puts it.
        let RigMount::EyeInHand { base_from_marker } = traj.mount else { panic!("{}: eye-in-hand", run.law) };
        assert_eq!(base_from_marker, pose_from_visp(&[0.55, 0.0, 0.0, 0.0, 0.0, 0.0]));
    }
    let short = RunSetup { duration_s: 8.0, ..runs[0].clone() };
    let flipped =
        simulate_with(&short, Box::new(Flipped(build("6dvs", &short.law_settings).unwrap()))).unwrap();
    let f = evaluate(&flipped, &scenario.spec.convergence, 640.0, 480.0);
    assert_ne!(f.status, Status::Converged, "6dvs with the sign reversed must not converge: {f:?}");
}

#[test]
fn the_torque_level_task_is_its_free_flying_twins() {
    let (_, solved, _) = scenario();
    let twin =
        load_kinematic(Path::new(TWIN), &std::fs::read_to_string(TWIN).unwrap()).expect("the twin loads");
    let task = &twin.kinematic;
    let RigMount::EyeInHand { base_from_marker } = solved.mount else { panic!("eye-in-hand") };
    for (endpoint, visp) in
        [("initial", &task.initial_camera_from_marker), ("desired", &task.desired_camera_from_marker)]
    {
        let ep = solved.endpoint(endpoint).unwrap();
        // The left camera is the rig's frame's origin: cMo is the marker seen from the camera.
        let c_m_o = ep.base_from_marker.inverse() * base_from_marker;
        let want = pose_from_visp(visp);
        assert!(
            (c_m_o.to_homogeneous() - want.to_homogeneous()).amax() < 1e-6,
            "{endpoint}: {c_m_o} vs {want}"
        );
    }
    // The same rig: the twin's right camera relative to its left one.
    let rig = twin.rig();
    assert!((rig.right.rotation - solved.rig.right.rotation).amax() < 1e-12);
    assert!((rig.right.translation - solved.rig.right.translation).amax() < 1e-12);
    assert_eq!(
        (rig.left.fx, rig.left.cx, rig.left.width),
        (solved.rig.left.fx, solved.rig.left.cx, solved.rig.left.width)
    );
}

#[test]
fn the_recording_carries_the_marker_in_the_camera_and_reads_back_eye_in_hand() {
    let (scenario, _, runs) = scenario();
    let run = RunSetup { duration_s: 1.0, ..runs[2].clone() };
    let traj = simulate(&run).unwrap();
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let input = RunRecordInput::for_run(&traj, &run, &scenario, &urdf, "test");
    let bytes = encode_run(&input).unwrap();
    let read = read_run_bytes(&bytes, Path::new("pbvs.mcap")).unwrap().trajectory;
    let RigMount::EyeInHand { base_from_marker } = read.mount else { panic!("read back eye-in-hand") };
    let RigMount::EyeInHand { base_from_marker: truth } = run.mount else { unreachable!() };
    assert!((base_from_marker.to_homogeneous() - truth.to_homogeneous()).amax() < 1e-9);
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let topics: Vec<&str> = summary.channels.values().map(|c| c.topic.as_str()).collect();
    assert!(topics.contains(&"/camera/left/marker_pose"), "{topics:?}");
}

/// The file with `from` replaced by `to`, loaded (and solved) as if it were in scenarios/.
fn error_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(TX90).unwrap();
    assert!(text.contains(from), "{from}");
    let err = load_text(Path::new(TX90), text.replace(from, to)).and_then(|s| solve(&s).map(|_| ()));
    err.expect_err("refused").to_string()
}

#[test]
fn what_needs_the_marker_on_the_flange_is_refused_by_name() {
    let pose = "base_from_marker = [0.55, 0.0, 0.0, 0.0, 0.0, 0.0]";
    let e = error_with(pose, "");
    assert!(e.contains("marker.base_from_marker") && e.contains("eye-in-hand"), "{e}");
    let e = error_with("mount = \"eye_in_hand\"", "");
    assert!(e.contains("marker.base_from_marker") && e.contains("only an eye-in-hand rig"), "{e}");
    for (table, field) in [
        ("[calibration]\nonline = true\n", "calibration.online"),
        ("[plant]\npayload_kg = 1.0\n", "plant.payload_kg"),
        (
            "[camera_error]\nfocal_scale = 1.1\nextrinsic_scale = 1.1\nvariants = [\"literal\"]\n",
            "camera_error",
        ),
    ] {
        let e = error_with("[law_settings]", &format!("{table}\n[law_settings]"));
        assert!(e.contains(field) && e.contains("eye_in_hand"), "{field}: {e}");
    }
}

#[test]
fn run_runs_the_twin_too_and_the_report_sets_them_side_by_side() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("eye_in_hand_tx90");
    let bin = env!("CARGO_BIN_EXE_vs6d-sim");
    let o = std::process::Command::new(bin)
        .args(["run", TX90, "--duration", "18", "--laws", "6dvs,ibvs", "--no-mcap", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let arm: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(arm["kinematic_twin"], "eye_in_hand_kinematic");
    let twin_path = dir.path().join("eye_in_hand_kinematic/summary.json");
    let twin: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(twin_path).unwrap()).unwrap();
    let laws = |v: &serde_json::Value| {
        v["runs"].as_array().unwrap().iter().map(|r| r["law"].clone()).collect::<Vec<_>>()
    };
    assert_eq!(laws(&arm), laws(&twin), "the twin ran the same --laws");
    for r in arm["runs"].as_array().unwrap() {
        assert!(r["peak_speed_m_s"].as_f64().unwrap() > 0.05, "{r}");
        assert_eq!(r["status"], "converged", "{r}");
    }
    let page = dir.path().join("report.md");
    let o = std::process::Command::new(bin)
        .args(["report", "--format", "markdown", "--out"])
        .arg(&page)
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&page).unwrap();
    assert!(
        text.contains("## Torque level and free-flying: eye_in_hand_tx90 and eye_in_hand_kinematic"),
        "{text}"
    );
    assert!(text.contains("2 of 2 laws end with the same status"), "{text}");
    assert!(text.contains("| 6dvs | converged | converged |"), "{text}");
}

#[test]
fn a_sweep_or_an_equilibria_search_of_an_eye_in_hand_scenario_is_refused() {
    let dir = Path::new("scenarios/sweeps");
    let tmp = tempfile::tempdir().unwrap();
    let base = std::fs::canonicalize(TX90).unwrap();
    let smoke = std::fs::read_to_string(dir.join("smoke.toml")).unwrap();
    let file = tmp.path().join("sweep.toml");
    std::fs::write(&file, smoke.replace("../test1_large_motion.toml", &base.display().to_string())).unwrap();
    let Err(e) = vs6d_sim::sweep::load_sweep(&file) else { panic!("an eye-in-hand base is refused") };
    let e = e.to_string();
    assert!(e.contains("base") && e.contains("eye-in-hand"), "{e}");
    assert!(vs6d_sim::sweep::load_sweep(&dir.join("smoke.toml")).is_ok(), "the eye-to-hand base loads");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args(["equilibria", TX90])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && stderr.contains("rig.mount") && stderr.contains("eye-in-hand"),
        "{stderr}"
    );
}
