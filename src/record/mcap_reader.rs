//! Reading a run's MCAP file back into the [`Trajectory`] it was written from, with the
//! run's metadata.

use std::path::Path;

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion, Vector2, Vector6};
use serde::de::DeserializeOwned;

use super::mcap_writer::METADATA_NAME;
use super::messages::{
    ControllerMsg, EventMsg, FeaturesMsg, GoalMsg, JointStateMsg, LawErrorMsg, LawOutputMsg, MarkerPoseMsg,
    PoseMsg,
};
use super::recording::{Recording, RunMetadata};
use super::safety_messages::ConstraintsMsg;
use super::schemas;
use super::target_messages::{PoseInFrame, TargetFeaturesMsg};
use crate::error::{Error, Result};
use crate::robot::JointVector;
use crate::sim::trajectory::{ConstraintSample, TargetSample};
use crate::sim::{Event, EventKind, Goal, Sample, Stop, Trajectory};

fn decode<T: DeserializeOwned>(path: &Path, topic: &str, data: &[u8]) -> Result<T> {
    serde_json::from_slice(data)
        .map_err(|e| Error::Record { path: path.to_path_buf(), reason: format!("{topic}: bad message: {e}") })
}

fn pixels(f: &FeaturesMsg) -> [Option<Vector2<f64>>; 4] {
    std::array::from_fn(|i| {
        f.points.get(i).and_then(|p| match (p.visible, p.u, p.v) {
            (true, Some(u), Some(v)) => Some(Vector2::new(u, v)),
            _ => None,
        })
    })
}

/// The pose a message was made from. The quaternion is taken as written (not normalised
/// again), so a pose reads back bit for bit.
fn isometry(position: [f64; 3], o: [f64; 4]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        UnitQuaternion::new_unchecked(Quaternion::new(o[3], o[0], o[1], o[2])),
    )
}

/// The target samples of a recording with a moving target (its three channels, one message
/// per sample each); none for a recording without.
fn target_samples(
    path: &Path,
    n: usize,
    held: Vec<PoseInFrame>,
    intended: Vec<PoseInFrame>,
    features: Vec<TargetFeaturesMsg>,
) -> Result<Vec<TargetSample>> {
    if held.is_empty() && intended.is_empty() && features.is_empty() {
        return Ok(Vec::new());
    }
    if held.len() != n || intended.len() != n || features.len() != n {
        return Err(Error::Record {
            path: path.to_path_buf(),
            reason: format!(
                "/target/* have {}, {} and {} messages but /joint_state has {n}",
                held.len(),
                intended.len(),
                features.len()
            ),
        });
    }
    let px = |t: f64, points: &[super::messages::FeaturePointMsg]| {
        pixels(&FeaturesMsg { t, points: points.to_vec() })
    };
    Ok(held
        .iter()
        .zip(&intended)
        .zip(&features)
        .map(|((h, i), f)| {
            let (dl, dr) = (px(f.t, &f.desired_left), px(f.t, &f.desired_right));
            TargetSample {
                intended: pose(&i.pose),
                held: pose(&h.pose),
                intended_left_px: px(f.t, &f.intended_left),
                intended_right_px: px(f.t, &f.intended_right),
                desired_px: dl
                    .iter()
                    .chain(&dr)
                    .flat_map(|p| p.map_or([f64::NAN; 2], |p| [p.x, p.y]))
                    .collect(),
                detected: f.detected,
                in_window: f.in_window,
            }
        })
        .collect())
}

fn pose(p: &PoseMsg) -> Isometry3<f64> {
    let (t, o) = (&p.position, &p.orientation);
    isometry([t.x, t.y, t.z], [o.x, o.y, o.z, o.w])
}

/// Read a run's MCAP file.
pub fn read_run(path: &Path) -> Result<Recording> {
    let bytes = std::fs::read(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    read_run_bytes(&bytes, path)
}

/// Read a run from MCAP bytes; `path` only names the source in errors.
///
/// Every sample field is recorded, so the samples, goals and `stop` are the simulated ones
/// exactly. The events are the recorded ones, which end with the writer's closing `status`
/// event; `hold_s` is not recorded and reads as 0.
pub fn read_run_bytes(bytes: &[u8], path: &Path) -> Result<Recording> {
    let err = |reason: String| Error::Record { path: path.to_path_buf(), reason };
    let summary = mcap::Summary::read(bytes)
        .map_err(|e| err(format!("cannot read the summary: {e}")))?
        .ok_or_else(|| err("no summary section (the file is incomplete)".into()))?;
    let mut fields = std::collections::BTreeMap::new();
    for index in summary.metadata_indexes.iter().filter(|m| m.name == METADATA_NAME) {
        let m = mcap::read::metadata(bytes, index).map_err(|e| err(format!("cannot read metadata: {e}")))?;
        fields = m.metadata;
    }
    let field = |k: &str| fields.get(k).cloned().unwrap_or_default();
    // Recordings made before the key existed say nothing of a stop.
    let stop: Option<Stop> = match fields.get("stop") {
        Some(text) => serde_json::from_str(text).map_err(|e| err(format!("metadata stop: {e}")))?,
        None => None,
    };
    let mut metadata = RunMetadata {
        scenario: field("scenario"),
        scenario_toml: field("scenario_toml"),
        include_toml: fields.get("include_toml").cloned(),
        crate_version: field("crate_version"),
        git_revision: field("git_revision"),
        image_size_px: None,
    };
    let mut joints: Vec<JointStateMsg> = Vec::new();
    let mut poses: Vec<MarkerPoseMsg> = Vec::new();
    let (mut left, mut right) = (Vec::new(), Vec::new());
    let mut errors: Vec<LawErrorMsg> = Vec::new();
    let mut outputs: Vec<LawOutputMsg> = Vec::new();
    let mut controller: Vec<ControllerMsg> = Vec::new();
    let mut goals = Vec::new();
    let mut events = Vec::new();
    let (mut held, mut intended, mut target_px): (
        Vec<PoseInFrame>,
        Vec<PoseInFrame>,
        Vec<TargetFeaturesMsg>,
    ) = (Vec::new(), Vec::new(), Vec::new());
    let mut estimates = Vec::new();
    let mut constraints: Vec<ConstraintsMsg> = Vec::new();
    for message in mcap::MessageStream::new(bytes).map_err(|e| err(format!("cannot read messages: {e}")))? {
        let message = message.map_err(|e| err(format!("cannot read a message: {e}")))?;
        let topic = message.channel.topic.as_str();
        let data = &message.data[..];
        match topic {
            t if t == schemas::JOINT_STATE.topic => joints.push(decode(path, topic, data)?),
            t if t == schemas::MARKER_POSE.topic => poses.push(decode(path, topic, data)?),
            t if t == schemas::LEFT_FEATURES.topic => left.push(pixels(&decode(path, topic, data)?)),
            t if t == schemas::RIGHT_FEATURES.topic => right.push(pixels(&decode(path, topic, data)?)),
            t if t == schemas::LAW_ERROR.topic => errors.push(decode(path, topic, data)?),
            t if t == schemas::LAW_OUTPUT.topic => outputs.push(decode(path, topic, data)?),
            t if t == schemas::CONTROLLER.topic => controller.push(decode(path, topic, data)?),
            t if t == schemas::TARGET_POSE.topic => held.push(decode(path, topic, data)?),
            t if t == schemas::CONSTRAINTS.topic => constraints.push(decode(path, topic, data)?),
            t if t == schemas::TARGET_INTENDED_POSE.topic => intended.push(decode(path, topic, data)?),
            t if t == schemas::TARGET_FEATURES.topic => target_px.push(decode(path, topic, data)?),
            t if t == schemas::GOAL.topic => {
                let m: GoalMsg = decode(path, topic, data)?;
                let px = |p: [[f64; 2]; 4]| p.map(|p| Vector2::new(p[0], p[1]));
                goals.push(Goal {
                    from_t: m.t,
                    name: m.name,
                    base_from_marker: pose(&m.pose),
                    left_px: px(m.left_px),
                    right_px: px(m.right_px),
                });
            }
            t if t == schemas::LEFT_CALIBRATION.topic => {
                let c: super::foxglove::CameraCalibration = decode(path, topic, data)?;
                metadata.image_size_px = Some([f64::from(c.width), f64::from(c.height)]);
            }
            t if t == super::calibration::CONDITION.topic => {
                let m: super::calibration::CalibrationConditionMsg = decode(path, topic, data)?;
                let sample = super::calibration::sample_of(&m, pose(&m.left_from_base))
                    .ok_or_else(|| err(format!("{topic}: unknown state {:?}", m.state)))?;
                estimates.push(sample);
            }
            t if t == schemas::EVENTS.topic => {
                let m: EventMsg = decode(path, topic, data)?;
                let kind = EventKind::from_name(&m.kind)
                    .ok_or_else(|| err(format!("{topic}: unknown kind {:?}", m.kind)))?;
                events.push(Event { t: m.t, kind, detail: m.detail });
            }
            _ => {}
        }
    }
    let n = joints.len();
    let lengths = [
        ("/marker/pose", poses.len()),
        ("/camera/left/features", left.len()),
        ("/camera/right/features", right.len()),
        ("/law/error", errors.len()),
        ("/law/output", outputs.len()),
        ("/controller", controller.len()),
    ];
    if let Some((topic, len)) = lengths.iter().find(|(_, len)| *len != n) {
        return Err(err(format!("{topic} has {len} messages but /joint_state has {n}")));
    }
    if poses.iter().zip(&joints).any(|(p, j)| p.t != j.t) {
        return Err(err("/marker/pose and /joint_state have different times".into()));
    }
    let samples = joints
        .into_iter()
        .zip(poses)
        .zip(left.into_iter().zip(right))
        .zip(errors.into_iter().zip(outputs).zip(controller))
        .map(|(((j, p), (left_px, right_px)), ((le, lo), c))| {
            let o = p.orientation;
            Sample {
                t: j.t,
                q: JointVector::from(j.q),
                qd: JointVector::from(j.qd),
                tau: JointVector::from(j.tau),
                tau_command: JointVector::from(j.tau_command),
                base_from_marker: isometry([p.position.x, p.position.y, p.position.z], [o.x, o.y, o.z, o.w]),
                left_px,
                right_px,
                s: DVector::from_vec(le.s),
                e: DVector::from_vec(le.e),
                estimate_error_px: le.estimate_error_px,
                qd_r: JointVector::from(lo.qd_r),
                xdot_r: DVector::from_vec(lo.xdot_r),
                twist: Vector6::from(lo.twist),
                s_norm: c.s_norm,
                command_ratio: lo.command_ratio,
                s_q_norm: c.s_q_norm,
                theta_drift: c.theta_drift,
                goal: c.goal,
            }
        })
        .collect::<Vec<Sample>>();
    let target = target_samples(path, samples.len(), held, intended, target_px)?;
    let trajectory = Trajectory {
        law: field("law"),
        variant: field("variant"),
        goals,
        samples,
        events,
        stop,
        hold_s: 0.0,
        theta_hat: Vec::new(),
        target,
        constraint_names: constraints
            .first()
            .map(|c| c.constraints.iter().map(|x| x.name.clone()).collect())
            .unwrap_or_default(),
        constraints: constraints
            .iter()
            .map(|c| ConstraintSample {
                margins: c.constraints.iter().map(|x| x.margin).collect(),
                active: c.constraints.iter().map(|x| x.active).collect(),
            })
            .collect(),
        calibration: estimates,
    };
    Ok(Recording { trajectory, metadata })
}
