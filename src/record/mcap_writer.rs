//! Writing one run to an MCAP file: JSON messages on the channels of
//! [`CHANNELS`](super::schemas::CHANNELS), a `vs6d-sim` metadata record and the URDF as
//! an attachment.
//!
//! Log and publish times are the simulated time in nanoseconds and nothing reads a clock,
//! so the same trajectory gives byte-identical files.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::Path;

use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, Compression, WriteOptions, Writer};
use serde::Serialize;

use super::calibration::{self, CALIBRATION_CHANNELS};
use super::foxglove::SceneUpdate;
use super::foxglove::{
    annotations, calibration, camera_transforms, robot_transforms, scene, FrameTransforms, Time,
    LEFT_CAMERA_FRAME, RIGHT_CAMERA_FRAME,
};
use super::messages::{self, EventMsg};
use super::safety_messages;
use super::schemas::{self, schema_document, ChannelDef, CHANNELS, TARGET_CHANNELS};
use super::target_messages::{self, taught_path};
use crate::error::{Error, Result};
use crate::robot::RobotModel;
use crate::safety::Safety;
use crate::scenario::Scenario;
use crate::sim::{EventKind, RunSetup, Trajectory};
use crate::vision::{Marker, StereoRig};

/// Name of the metadata record that describes the run.
pub const METADATA_NAME: &str = "vs6d-sim";
/// Period (s) of the display channels: robot frames in `/tf` and the image annotations.
pub const DISPLAY_PERIOD_S: f64 = 0.02;
/// Period (s) at which the unchanging things (camera frames and calibrations, the scene)
/// are repeated, so a viewer that seeks shows them within this time.
pub const STATIC_PERIOD_S: f64 = 1.0;

/// What a recording is made from, all borrowed.
#[derive(Debug, Clone, Copy)]
pub struct RunRecordInput<'a> {
    /// The run.
    pub trajectory: &'a Trajectory,
    /// The robot the plant simulated (for the link frames).
    pub robot: &'a RobotModel,
    /// The true rig that made the images.
    pub rig: &'a StereoRig,
    /// The marker.
    pub marker: &'a Marker,
    /// Scenario name.
    pub scenario_name: &'a str,
    /// The scenario file's text.
    pub scenario_toml: &'a str,
    /// The text of the file it includes, if any.
    pub include_toml: Option<&'a str>,
    /// The URDF's text (attached as `robot.urdf`).
    pub urdf_text: &'a str,
    /// The source revision the program was built from (`git rev-parse HEAD`, or `unknown`).
    pub git_revision: &'a str,
    /// The run's safety fields, whose geometry `/scene` shows; None without.
    pub safety: Option<&'a Safety>,
}

impl<'a> RunRecordInput<'a> {
    /// The recording of `trajectory`, a run of `run` planned from `scenario`.
    pub fn for_run(
        trajectory: &'a Trajectory,
        run: &'a RunSetup,
        scenario: &'a Scenario,
        urdf_text: &'a str,
        git_revision: &'a str,
    ) -> Self {
        Self {
            trajectory,
            robot: &run.plant_model,
            rig: &run.true_rig,
            marker: &run.marker,
            scenario_name: &scenario.spec.name,
            scenario_toml: &scenario.source.text,
            include_toml: scenario.include.as_ref().map(|i| i.text.as_str()),
            urdf_text,
            git_revision,
            safety: run.safety.as_ref(),
        }
    }
}

const MEMORY: &str = "<in memory>";

fn record_error(path: &Path, reason: impl std::fmt::Display) -> Error {
    Error::Record { path: path.to_path_buf(), reason: reason.to_string() }
}

/// Simulated seconds → nanoseconds.
pub fn nanoseconds(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

struct Recorder {
    writer: Writer<Cursor<Vec<u8>>>,
    /// The channels registered, in order ([`CHANNELS`], then the calibration ones if any).
    channels: Vec<ChannelDef>,
    ids: Vec<u16>,
    sequence: Vec<u32>,
    /// One message's JSON, reused from message to message.
    buf: Vec<u8>,
}

/// The channels of a recording: [`CHANNELS`], then the calibration ones for a run that
/// estimates its camera, then [`TARGET_CHANNELS`] for a run with a moving target (a channel
/// is registered only when it will carry messages).
pub fn channels_of(trajectory: &Trajectory) -> Vec<ChannelDef> {
    let mut channels = CHANNELS.to_vec();
    if !trajectory.calibration.is_empty() {
        channels.extend(CALIBRATION_CHANNELS);
    }
    if !trajectory.target.is_empty() {
        channels.extend(TARGET_CHANNELS);
    }
    if !trajectory.constraints.is_empty() {
        channels.push(schemas::CONSTRAINTS);
    }
    channels
}

impl Recorder {
    fn put<T: Serialize>(&mut self, channel: ChannelDef, ns: u64, message: &T) -> Result<()> {
        let i = self.channels.iter().position(|c| *c == channel).expect("every channel put is registered");
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, message).map_err(|e| record_error(Path::new(MEMORY), e))?;
        let header = MessageHeader {
            channel_id: self.ids[i],
            sequence: self.sequence[i],
            log_time: ns,
            publish_time: ns,
        };
        self.sequence[i] += 1;
        self.writer.write_to_known_channel(&header, &self.buf).map_err(|e| record_error(Path::new(MEMORY), e))
    }
}

fn metadata(input: &RunRecordInput) -> BTreeMap<String, String> {
    let traj = input.trajectory;
    let mut m = BTreeMap::new();
    m.insert("scenario".to_string(), input.scenario_name.to_string());
    m.insert("scenario_toml".to_string(), input.scenario_toml.to_string());
    if let Some(inc) = input.include_toml {
        m.insert("include_toml".to_string(), inc.to_string());
    }
    m.insert("law".to_string(), traj.law.clone());
    m.insert("variant".to_string(), traj.variant.clone());
    m.insert("crate_version".to_string(), env!("CARGO_PKG_VERSION").to_string());
    m.insert("git_revision".to_string(), input.git_revision.to_string());
    m.insert("diverged".to_string(), traj.stop.as_ref().map(ToString::to_string).unwrap_or_default());
    // The same stop as data (JSON `sim::Stop`, `null` when the run ran its full time), so a
    // reader gets back the value and not only its words.
    m.insert("stop".to_string(), serde_json::to_string(&traj.stop).expect("a Stop serializes"));
    m
}

/// The MCAP bytes of one run.
pub fn encode_run(input: &RunRecordInput) -> Result<Vec<u8>> {
    let err = |e: mcap::McapError| record_error(Path::new(MEMORY), e);
    // Runs are already spread over threads; one compressor thread each avoids oversubscribing.
    let options = WriteOptions::new().compression(Some(Compression::Zstd)).compression_threads(0);
    let mut writer = options.create(Cursor::new(Vec::new())).map_err(err)?;
    writer
        .write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata: metadata(input) })
        .map_err(err)?;
    writer
        .attach(&Attachment {
            log_time: 0,
            create_time: 0,
            name: "robot.urdf".to_string(),
            media_type: "application/xml".to_string(),
            data: Cow::Borrowed(input.urdf_text.as_bytes()),
        })
        .map_err(err)?;
    let mut schema_ids: BTreeMap<&str, u16> = BTreeMap::new();
    let channels = channels_of(input.trajectory);
    let mut ids = Vec::with_capacity(channels.len());
    for c in channels.iter().copied() {
        let id = match schema_ids.get(c.schema) {
            Some(id) => *id,
            None => {
                let doc = schema_document(c.schema).expect("every channel's schema is defined");
                let bytes = serde_json::to_vec(&doc).map_err(|e| record_error(Path::new(MEMORY), e))?;
                let id = writer.add_schema(c.schema, "jsonschema", &bytes).map_err(err)?;
                schema_ids.insert(c.schema, id);
                id
            }
        };
        ids.push(writer.add_channel(id, c.topic, "json", &BTreeMap::new()).map_err(err)?);
    }
    let mut rec = Recorder { writer, sequence: vec![0; ids.len()], ids, channels, buf: Vec::new() };
    write_messages(&mut rec, input)?;
    let Recorder { mut writer, .. } = rec;
    writer.finish().map_err(err)?;
    Ok(writer.into_inner().into_inner())
}

fn write_messages(rec: &mut Recorder, input: &RunRecordInput) -> Result<()> {
    let traj = input.trajectory;
    let samples = &traj.samples;
    let record_dt = if samples.len() > 1 { samples[1].t - samples[0].t } else { DISPLAY_PERIOD_S };
    let stride = |period: f64| ((period / record_dt).round() as usize).max(1);
    let (display, fixed) = (stride(DISPLAY_PERIOD_S), stride(STATIC_PERIOD_S));
    let mut events = traj.events.iter().peekable();
    let safety = input.safety;
    let mut next_goal = 0;
    for (i, s) in samples.iter().enumerate() {
        let ns = nanoseconds(s.t);
        let stamp = Time::from_ns(ns);
        while next_goal < traj.goals.len() && traj.goals[next_goal].from_t <= s.t + 1e-12 {
            let g = &traj.goals[next_goal];
            rec.put(schemas::GOAL, nanoseconds(g.from_t), &messages::goal(next_goal, g))?;
            next_goal += 1;
        }
        while let Some(e) = events.next_if(|e| e.t <= s.t) {
            let msg = EventMsg::new(e.t, e.kind, e.detail.clone());
            rec.put(schemas::EVENTS, nanoseconds(e.t), &msg)?;
        }
        rec.put(schemas::JOINT_STATE, ns, &messages::joint_state(s))?;
        rec.put(schemas::MARKER_POSE, ns, &messages::marker_pose(s))?;
        rec.put(schemas::LEFT_FEATURES, ns, &messages::features(s.t, &s.left_px))?;
        rec.put(schemas::RIGHT_FEATURES, ns, &messages::features(s.t, &s.right_px))?;
        rec.put(schemas::LAW_ERROR, ns, &messages::law_error(s))?;
        rec.put(schemas::LAW_OUTPUT, ns, &messages::law_output(s))?;
        rec.put(schemas::CONTROLLER, ns, &messages::controller(s))?;
        if let Some(c) = traj.constraints.get(i) {
            rec.put(
                schemas::CONSTRAINTS,
                ns,
                &safety_messages::constraints_msg(s.t, &traj.constraint_names, c),
            )?;
        }
        if let Some(target) = traj.target.get(i) {
            rec.put(schemas::TARGET_POSE, ns, &target_messages::held_pose(stamp, target))?;
            rec.put(schemas::TARGET_INTENDED_POSE, ns, &target_messages::intended_pose(stamp, target))?;
            rec.put(schemas::TARGET_FEATURES, ns, &target_messages::target_features(s.t, target))?;
        }
        if let Some(c) = traj.calibration.get(i) {
            rec.put(calibration::ESTIMATE, ns, &calibration::estimate_msg(stamp, c))?;
            rec.put(calibration::CONDITION, ns, &calibration::condition_msg(c))?;
        }
        if i % fixed == 0 {
            rec.put(schemas::LEFT_CALIBRATION, ns, &calibration(stamp, &input.rig.left, LEFT_CAMERA_FRAME))?;
            rec.put(
                schemas::RIGHT_CALIBRATION,
                ns,
                &calibration(stamp, &input.rig.right, RIGHT_CAMERA_FRAME),
            )?;
            let mut update = scene(stamp, input.rig, input.marker);
            if !traj.target.is_empty() {
                update.entities.push(taught_path(stamp, &traj.target));
            }
            rec.put(schemas::SCENE, ns, &update)?;
        }
        if i % display == 0 || i % fixed == 0 {
            let mut transforms = robot_transforms(stamp, input.robot, &s.q);
            if i % fixed == 0 {
                transforms.extend(camera_transforms(stamp, input.rig));
            }
            rec.put(schemas::TF, ns, &FrameTransforms { transforms })?;
            if let Some(safety) = safety {
                let update = SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![safety_messages::safety_scene(
                        stamp,
                        &safety.scene(input.robot, &s.q, s.t),
                    )],
                };
                rec.put(schemas::SCENE, ns, &update)?;
            }
            if let Some(goal) = traj.goals.get(s.goal) {
                rec.put(schemas::LEFT_ANNOTATIONS, ns, &annotations(stamp, &s.left_px, &goal.left_px))?;
                rec.put(schemas::RIGHT_ANNOTATIONS, ns, &annotations(stamp, &s.right_px, &goal.right_px))?;
            }
        }
    }
    let end = samples.last().map_or(0.0, |s| s.t);
    for e in events {
        let msg = EventMsg::new(e.t, e.kind, e.detail.clone());
        rec.put(schemas::EVENTS, nanoseconds(e.t), &msg)?;
    }
    // A closing status event, so every recording says how (and that) the run ended.
    let t = traj.events.last().map_or(end, |e| e.t.max(end));
    let detail = match &traj.stop {
        Some(reason) => format!("diverged: {reason}"),
        None => format!("ran to t = {end:.3} s"),
    };
    rec.put(schemas::EVENTS, nanoseconds(t), &EventMsg::new(t, EventKind::Status, detail))?;
    Ok(())
}

/// Write one run to `path` (through `path.partial` and a rename, so a file with the final
/// name is always complete; the partial file is removed on any error). Returns the size
/// of the file in bytes.
pub fn write_run(path: &Path, input: &RunRecordInput) -> Result<u64> {
    let bytes = encode_run(input).map_err(|e| match e {
        Error::Record { reason, .. } => record_error(path, reason),
        other => other,
    })?;
    super::files::write_atomically(path, &bytes)
        .map_err(|e| record_error(path, format!("cannot write: {e}")))?;
    Ok(bytes.len() as u64)
}
