//! Fixtures shared by the behaviour tests.
#![allow(dead_code)]

pub mod docs;
pub mod flipped;
pub mod mutate;
pub mod recording;
pub mod srs7;

use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use vs6d_sim::control::ControllerSpec;
use vs6d_sim::control::FeatureFilterSpec;
use vs6d_sim::laws::registry::LawSettings;
use vs6d_sim::laws::VirtualCameras;
use vs6d_sim::physics::PlantConfig;
use vs6d_sim::record::RunRecordInput;
use vs6d_sim::robot::{frame_pose, link_poses};
use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::scenario::{FaultSpec, NoiseSpec, TimingSpec};
use vs6d_sim::sim::{Goal, RunSetup, Trajectory};
use vs6d_sim::vision::{cam_from_base_looking_at, observe, Camera, Marker, PixelNoise, StereoRig};

/// The shipped TX90 model (`urdf/tx90.urdf`).
pub fn tx90() -> RobotModel {
    RobotModel::from_urdf_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/tx90.urdf"))
        .expect("the shipped URDF loads")
}

/// A reference configuration with the marker well inside the workspace.
pub fn q_ref() -> JointVector {
    JointVector::new(0.2, 0.5, 1.3, 0.3, -0.6, 0.4)
}

/// True marker pose at q.
pub fn marker_pose(m: &RobotModel, q: &JointVector) -> Isometry3<f64> {
    frame_pose(&link_poses(m, q), m.frame("marker").expect("marker frame"))
}

/// A stereo rig facing the marker at `q_ref()` from 1.2 m along its normal, baseline 0.2 m.
pub fn facing_rig(m: &RobotModel) -> StereoRig {
    let pose = marker_pose(m, &q_ref());
    let c = pose.translation.vector;
    let n = pose.rotation * Vector3::z();
    let eye = c + n * 1.2;
    let left_pose = cam_from_base_looking_at(&eye, &c, &Vector3::z());
    let right_axis = left_pose.rotation.inverse() * Vector3::x();
    let right_pose = cam_from_base_looking_at(&(eye + right_axis * 0.2), &c, &Vector3::z());
    StereoRig::stereo(
        Camera::from_pose(800.0, 800.0, 320.0, 240.0, 640, 480, &left_pose),
        Camera::from_pose(800.0, 800.0, 320.0, 240.0, 640, 480, &right_pose),
    )
}

/// A run of `law` on the facing rig from a moderate offset of `q_ref()` to it.
pub fn run_spec(law: &str, duration_s: f64) -> RunSetup {
    let model = tx90();
    let rig = facing_rig(&model);
    let marker = Marker::square(0.1);
    let goal_pose = marker_pose(&model, &q_ref());
    let obs = observe(&rig, &marker, &goal_pose, &mut PixelNoise::none());
    let goal = Goal {
        from_t: 0.0,
        name: "desired".into(),
        base_from_marker: goal_pose,
        left_px: obs.left.map(|p| p.unwrap()),
        right_px: obs.right.map(|p| p.unwrap()),
    };
    RunSetup {
        law: law.into(),
        variant: "nominal".into(),
        law_settings: LawSettings {
            virtual_cameras: VirtualCameras { lambda_m: 4.0, ..Default::default() },
            ..Default::default()
        },
        plant_model: model.clone(),
        controller_model: model,
        plant: PlantConfig { saturation_limit_s: 0.5, ..PlantConfig::default() },
        mount: Default::default(),
        true_rig: rig,
        model_rig: rig,
        marker,
        q0: q_ref() + JointVector::new(0.12, -0.08, 0.1, -0.15, 0.12, 0.2),
        goals: vec![goal],
        timing: TimingSpec { record_dt_s: 0.02, ..TimingSpec::default() },
        noise: NoiseSpec::default(),
        sensing: Default::default(),
        image_every: 0,
        faults: FaultSpec::default(),
        filter: FeatureFilterSpec::default(),
        controller: ControllerSpec::default(),
        duration_s,
        stale_frames: 3,
        early_stop: None,
        target: None,
        safety: None,
        calibration: None,
        rig_move: None,
        effects: Vec::new(),
    }
}

/// The recording input of `traj`, a run of `run`, made from `scenario_toml` and the URDF text
/// `urdf` (scenario name `test`, no include, no safety fields).
pub fn record_input<'a>(
    traj: &'a Trajectory,
    run: &'a RunSetup,
    urdf: &'a str,
    scenario_toml: &'a str,
) -> RunRecordInput<'a> {
    RunRecordInput {
        trajectory: traj,
        robot: &run.plant_model,
        rig: &run.true_rig,
        marker: &run.marker,
        scenario_name: "test",
        scenario_toml,
        include_toml: None,
        urdf_text: urdf,
        git_revision: "test",
        safety: None,
    }
}

/// Run the `vs6d-sim` binary with `args` and collect its exit status and output.
pub fn vs6d(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_vs6d-sim")).args(args).output().expect("the binary runs")
}

/// `vs6d-sim run ARGS --out OUT`: asserts that it succeeded, and returns its output and the
/// summary.json it wrote.
pub fn run_summary(args: &[&str], out: &Path) -> (std::process::Output, serde_json::Value) {
    let out_arg = out.to_str().expect("a UTF-8 output path");
    let o = vs6d(&[&["run"], args, &["--out", out_arg]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (o, read_summary(out))
}

/// The summary.json a run wrote into `out`.
pub fn read_summary(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json is written");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// A paper scenario made standalone: its own keys first, then the shared rig with the URDF
/// path made absolute, so a test can edit any table by text and write it anywhere.
pub fn standalone(paper: &str) -> String {
    let own = std::fs::read_to_string(paper).unwrap();
    let own: String = own.lines().filter(|l| !l.starts_with("include")).map(|l| format!("{l}\n")).collect();
    let urdf = std::fs::canonicalize("urdf/tx90.urdf").unwrap().display().to_string();
    let common = std::fs::read_to_string("scenarios/common.toml")
        .unwrap()
        .replace("urdf = \"../urdf/tx90.urdf\"", &format!("urdf = \"{urdf}\""));
    format!("{own}\n{common}")
}
