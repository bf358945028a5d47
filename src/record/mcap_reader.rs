//! Reading a run's MCAP file back into the series the plots need.

use std::collections::BTreeMap;
use std::path::Path;

use serde::de::DeserializeOwned;

use super::mcap_writer::METADATA_NAME;
use super::messages::{
    EventMsg, FeaturesMsg, GoalMsg, JointStateMsg, LawErrorMsg, LawOutputMsg, MarkerPoseMsg,
};
use super::schemas;
use crate::error::{Error, Result};

/// One goal as recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedGoal {
    /// Time from which it holds (s).
    pub from_t: f64,
    /// Endpoint name.
    pub name: String,
    /// Goal marker position, base frame (m).
    pub position: [f64; 3],
    /// Goal marker orientation as a quaternion [x, y, z, w].
    pub orientation: [f64; 4],
    /// Desired pixels, left camera (px).
    pub left_px: [[f64; 2]; 4],
    /// Desired pixels, right camera (px).
    pub right_px: [[f64; 2]; 4],
}

/// The series of one recorded run, one entry per sample (all series have the same length).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordedRun {
    /// The `vs6d-sim` metadata record (scenario, scenario_toml, law, variant, versions).
    pub metadata: BTreeMap<String, String>,
    /// Scenario name.
    pub scenario: String,
    /// Law name.
    pub law: String,
    /// Variant name.
    pub variant: String,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Joint angles (rad).
    pub q: Vec<[f64; 6]>,
    /// Joint velocities (rad/s).
    pub qd: Vec<[f64; 6]>,
    /// Applied torques (N·m).
    pub tau: Vec<[f64; 6]>,
    /// Marker origin in the base frame (m).
    pub marker_position: Vec<[f64; 3]>,
    /// Marker orientation as a quaternion [x, y, z, w].
    pub marker_orientation: Vec<[f64; 4]>,
    /// Marker ZYX Euler angles [α, β, γ] (rad).
    pub marker_euler_zyx: Vec<[f64; 3]>,
    /// Left-camera corner pixels; None where not in the image.
    pub left_px: Vec<[Option<[f64; 2]>; 4]>,
    /// Right-camera corner pixels.
    pub right_px: Vec<[Option<[f64; 2]>; 4]>,
    /// The law's error e.
    pub e: Vec<Vec<f64>>,
    /// The joint-velocity reference q̇_r (rad/s).
    pub qd_r: Vec<[f64; 6]>,
    /// The true marker twist [v; ω] (base frame).
    pub twist: Vec<[f64; 6]>,
    /// Goals in time order.
    pub goals: Vec<RecordedGoal>,
    /// Events: time (s), kind, detail.
    pub events: Vec<(f64, String, String)>,
    /// The left camera's image size [width, height] (px), from its calibration messages.
    pub image_size_px: Option<[f64; 2]>,
}

impl RecordedRun {
    /// The goal in force at time `t` (the last one that started at or before it).
    pub fn goal_at(&self, t: f64) -> Option<&RecordedGoal> {
        self.goals.iter().rev().find(|g| g.from_t <= t + 1e-12).or(self.goals.first())
    }
}

fn decode<T: DeserializeOwned>(path: &Path, topic: &str, data: &[u8]) -> Result<T> {
    serde_json::from_slice(data)
        .map_err(|e| Error::Record { path: path.to_path_buf(), reason: format!("{topic}: bad message: {e}") })
}

fn pixels(f: &FeaturesMsg) -> [Option<[f64; 2]>; 4] {
    std::array::from_fn(|i| {
        f.points.get(i).and_then(|p| match (p.visible, p.u, p.v) {
            (true, Some(u), Some(v)) => Some([u, v]),
            _ => None,
        })
    })
}

/// Read a run's MCAP file.
pub fn read_run(path: &Path) -> Result<RecordedRun> {
    let bytes = std::fs::read(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    read_run_bytes(&bytes, path)
}

/// Read a run from MCAP bytes; `path` only names the source in errors.
pub fn read_run_bytes(bytes: &[u8], path: &Path) -> Result<RecordedRun> {
    let err = |reason: String| Error::Record { path: path.to_path_buf(), reason };
    let mut run = RecordedRun::default();
    let summary = mcap::Summary::read(bytes)
        .map_err(|e| err(format!("cannot read the summary: {e}")))?
        .ok_or_else(|| err("no summary section (the file is incomplete)".into()))?;
    for index in summary.metadata_indexes.iter().filter(|m| m.name == METADATA_NAME) {
        let m = mcap::read::metadata(bytes, index).map_err(|e| err(format!("cannot read metadata: {e}")))?;
        run.metadata = m.metadata;
    }
    let field = |k: &str| run.metadata.get(k).cloned().unwrap_or_default();
    (run.scenario, run.law, run.variant) = (field("scenario"), field("law"), field("variant"));
    let mut pose_t = Vec::new();
    for message in mcap::MessageStream::new(bytes).map_err(|e| err(format!("cannot read messages: {e}")))? {
        let message = message.map_err(|e| err(format!("cannot read a message: {e}")))?;
        let topic = message.channel.topic.as_str();
        let data = &message.data[..];
        match topic {
            t if t == schemas::JOINT_STATE.topic => {
                let m: JointStateMsg = decode(path, topic, data)?;
                run.t.push(m.t);
                run.q.push(m.q);
                run.qd.push(m.qd);
                run.tau.push(m.tau);
            }
            t if t == schemas::MARKER_POSE.topic => {
                let m: MarkerPoseMsg = decode(path, topic, data)?;
                pose_t.push(m.t);
                run.marker_position.push([m.position.x, m.position.y, m.position.z]);
                let o = m.orientation;
                run.marker_orientation.push([o.x, o.y, o.z, o.w]);
                run.marker_euler_zyx.push(m.euler_zyx);
            }
            t if t == schemas::LEFT_FEATURES.topic => run.left_px.push(pixels(&decode(path, topic, data)?)),
            t if t == schemas::RIGHT_FEATURES.topic => run.right_px.push(pixels(&decode(path, topic, data)?)),
            t if t == schemas::LAW_ERROR.topic => run.e.push(decode::<LawErrorMsg>(path, topic, data)?.e),
            t if t == schemas::LAW_OUTPUT.topic => {
                let m: LawOutputMsg = decode(path, topic, data)?;
                run.qd_r.push(m.qd_r);
                run.twist.push(m.twist);
            }
            t if t == schemas::GOAL.topic => {
                let m: GoalMsg = decode(path, topic, data)?;
                let (p, o) = (&m.pose.position, &m.pose.orientation);
                run.goals.push(RecordedGoal {
                    from_t: m.t,
                    name: m.name,
                    position: [p.x, p.y, p.z],
                    orientation: [o.x, o.y, o.z, o.w],
                    left_px: m.left_px,
                    right_px: m.right_px,
                });
            }
            t if t == schemas::LEFT_CALIBRATION.topic => {
                let c: super::foxglove::CameraCalibration = decode(path, topic, data)?;
                run.image_size_px = Some([f64::from(c.width), f64::from(c.height)]);
            }
            t if t == schemas::EVENTS.topic => {
                let m: EventMsg = decode(path, topic, data)?;
                run.events.push((m.t, m.kind, m.detail));
            }
            _ => {}
        }
    }
    let n = run.t.len();
    let lengths = [
        ("/marker/pose", run.marker_position.len()),
        ("/camera/left/features", run.left_px.len()),
        ("/camera/right/features", run.right_px.len()),
        ("/law/error", run.e.len()),
        ("/law/output", run.twist.len()),
    ];
    if let Some((topic, len)) = lengths.iter().find(|(_, len)| *len != n) {
        return Err(err(format!("{topic} has {len} messages but /joint_state has {n}")));
    }
    if pose_t != run.t {
        return Err(err("/marker/pose and /joint_state have different times".into()));
    }
    Ok(run)
}
