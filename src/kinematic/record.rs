//! A kinematic run's MCAP: the marker's pose in the left camera at every law tick on
//! `/camera/left/marker_pose` (foxglove.PoseInFrame), the commanded twist, features and
//! errors on `/kinematic/law` (vs6d.KinematicLaw), and the scenario in the `vs6d-sim`
//! metadata record. Times are the simulated ones, so a run gives the same bytes every time.

use std::collections::BTreeMap;
use std::io::Cursor;

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::sim::KinematicRun;
use crate::error::{Error, Result};
use crate::record::{PoseInFrame, Time, LEFT_CAMERA_FRAME, METADATA_NAME};
use crate::schema::schema_of;
use crate::wire::PoseMsg;

/// The marker's pose in the left camera frame, cMo.
pub const MARKER_POSE_TOPIC: &str = "/camera/left/marker_pose";
/// The law's output at each tick.
pub const LAW_TOPIC: &str = "/kinematic/law";

/// One law tick on [`LAW_TOPIC`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.KinematicLaw")]
pub struct KinematicLawMsg {
    /// Time stamp.
    pub timestamp: Time,
    /// The iteration k.
    pub iteration: usize,
    /// The twist the law commands, the left camera's relative to the marker in its own
    /// frame [v (m/s); ω (rad/s)], before the speed limits.
    pub camera_twist: [f64; 6],
    /// The scale the speed limits applied to it (1: none).
    pub saturation: f64,
    /// The law's features s.
    pub s: Vec<f64>,
    /// Its error e = s − s*.
    pub e: Vec<f64>,
    /// The largest corner error against the goal's, over the images (px).
    pub pixel_error_px: f64,
    /// The moving body (the camera eye-in-hand, the marker eye-to-hand) in the world.
    pub world_from_body: PoseMsg,
}

fn mcap_error(e: mcap::McapError) -> Error {
    Error::Record { path: "(kinematic recording)".into(), reason: e.to_string() }
}

fn json_error(e: serde_json::Error) -> Error {
    Error::Record { path: "(kinematic recording)".into(), reason: e.to_string() }
}

/// The `vs6d-sim` metadata of a kinematic scenario's recordings (each run adds its law,
/// variant, plant and stop).
pub fn recording_metadata(
    scenario: &str,
    scenario_toml: &str,
    git_revision: &str,
) -> BTreeMap<String, String> {
    BTreeMap::from([
        ("scenario".to_string(), scenario.to_string()),
        ("scenario_toml".to_string(), scenario_toml.to_string()),
        ("crate_version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ("git_revision".to_string(), git_revision.to_string()),
    ])
}

/// The MCAP bytes of `run`, with `metadata` (scenario name, TOML, …) in the `vs6d-sim` record.
pub fn encode_kinematic(run: &KinematicRun, mut metadata: BTreeMap<String, String>) -> Result<Vec<u8>> {
    let options =
        WriteOptions::new().compression(Some(Compression::Zstd)).compression_level(1).compression_threads(0);
    let mut writer: Writer<Cursor<Vec<u8>>> = options.create(Cursor::new(Vec::new())).map_err(mcap_error)?;
    metadata.insert("law".into(), run.law.clone());
    metadata.insert("variant".into(), run.variant.clone());
    metadata.insert("plant".into(), "kinematic".into());
    metadata.insert("stop".into(), run.stop.clone().unwrap_or_default());
    writer.write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata }).map_err(mcap_error)?;
    let mut channel = |title: &str, topic: &str, schema: serde_json::Value| -> Result<u16> {
        let bytes = serde_json::to_vec(&schema).map_err(json_error)?;
        let id = writer.add_schema(title, "jsonschema", &bytes).map_err(mcap_error)?;
        writer.add_channel(id, topic, "json", &BTreeMap::new()).map_err(mcap_error)
    };
    let pose_id = channel("foxglove.PoseInFrame", MARKER_POSE_TOPIC, schema_of::<PoseInFrame>())?;
    let law_id = channel("vs6d.KinematicLaw", LAW_TOPIC, schema_of::<KinematicLawMsg>())?;
    for (k, s) in run.samples.iter().enumerate() {
        let ns = crate::record::nanoseconds(s.t);
        let timestamp = Time::from_ns(ns);
        let pose = PoseInFrame {
            timestamp,
            frame_id: LEFT_CAMERA_FRAME.to_string(),
            pose: PoseMsg::from_isometry(&s.camera_from_marker),
        };
        let law = KinematicLawMsg {
            timestamp,
            iteration: k,
            camera_twist: s.camera_twist.into(),
            saturation: s.saturation,
            s: s.s.iter().copied().collect(),
            e: s.e.iter().copied().collect(),
            pixel_error_px: s.pixel_error_px,
            world_from_body: PoseMsg::from_isometry(&s.world_from_body),
        };
        for (id, bytes) in [(pose_id, serde_json::to_vec(&pose)), (law_id, serde_json::to_vec(&law))] {
            let header = MessageHeader { channel_id: id, sequence: k as u32, log_time: ns, publish_time: ns };
            writer.write_to_known_channel(&header, &bytes.map_err(json_error)?).map_err(mcap_error)?;
        }
    }
    writer.finish().map_err(mcap_error)?;
    Ok(writer.into_inner().into_inner())
}
