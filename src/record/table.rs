//! The channel table: every channel a run recording can have, in the order the writer
//! registers them, each with its schema, when a run has it, how a sample is written to it
//! and how its messages are read back. A new channel is one row.
//!
//! The project's own types are `vs6d.*`; the Foxglove ones keep Foxglove's schema names
//! (`foxglove.FrameTransforms`, …) and field names, which is what makes Foxglove's panels
//! recognise them. Each schema is derived from the message type itself ([`schema_of`]).

use serde::de::DeserializeOwned;
use serde_json::Value;

use super::calibration::{self, CONDITION, ESTIMATE};
use super::channel::{schema_of, ChannelDef, Frame};
use super::display::{
    self, CAMERA_MARKER_POSE, LEFT_ANNOTATIONS, LEFT_CALIBRATION, RIGHT_ANNOTATIONS, RIGHT_CALIBRATION,
    SCENE, TF,
};
use super::foxglove::{CameraCalibration, FrameTransforms, ImageAnnotations, PoseInFrame, SceneUpdate};
use super::image_messages::{self as images, CompressedImage};
use super::image_messages::{LEFT_DETECTIONS, LEFT_IMAGE, RIGHT_DETECTIONS, RIGHT_IMAGE};
use super::messages::{self as m, ControllerMsg, FeaturesMsg, GoalMsg, JointStateMsg, LawErrorMsg};
use super::messages::{LawOutputMsg, MarkerPoseMsg, CONTROLLER, EVENTS, GOAL, JOINT_STATE, LAW_ERROR};
use super::messages::{LAW_OUTPUT, LEFT_FEATURES, MARKER_POSE, RIGHT_FEATURES};
use super::parts::Parts;
use super::recorder::Out;
use super::safety_messages::{self as safety, ConstraintsMsg, CONSTRAINTS};
use super::target_messages::TARGET_POSE;
use super::target_messages::{self as target, TargetFeaturesMsg, TARGET_FEATURES, TARGET_INTENDED_POSE};
use crate::calibration::EstimateSample;
use crate::error::Result;
use crate::sim::{Event, Trajectory};

/// One row of the channel table.
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    /// Topic and schema name.
    pub def: ChannelDef,
    /// The schema document (the same for every row of one schema name).
    pub schema: fn() -> Value,
    /// Whether a run's recording has the channel (it is registered only when it will carry
    /// messages).
    pub present: fn(&Trajectory) -> bool,
    /// The channel's messages at one sample (none, one or several).
    pub write: fn(&mut Out, &Frame) -> Result<()>,
    /// The channel's messages after the last sample, if it has any.
    pub close: Option<fn(&mut Out, &Trajectory) -> Result<()>>,
    /// Take one message's JSON into what is being read back.
    pub read: fn(&[u8], &mut Parts) -> serde_json::Result<()>,
}

fn always(_: &Trajectory) -> bool {
    true
}

fn push<T: DeserializeOwned>(data: &[u8], to: &mut Vec<T>) -> serde_json::Result<()> {
    to.push(serde_json::from_slice(data)?);
    Ok(())
}

fn features(data: &[u8], to: &mut Vec<[Option<nalgebra::Vector2<f64>>; 4]>) -> serde_json::Result<()> {
    let msg: FeaturesMsg = serde_json::from_slice(data)?;
    to.push(m::pixels(&msg.points));
    Ok(())
}

fn ignore(_: &[u8], _: &mut Parts) -> serde_json::Result<()> {
    Ok(())
}

/// How many rows every recording has: the first ones of [`TABLE`].
const ALWAYS_PRESENT: usize = 15;

/// The rows of [`TABLE`] (a constant, so [`CHANNELS`] can be drawn from it).
const ROWS: [Channel; 26] = [
    Channel {
        def: JOINT_STATE,
        schema: schema_of::<JointStateMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::joint_state(f.sample)),
        close: None,
        read: |data, p| push(data, &mut p.joints),
    },
    Channel {
        def: MARKER_POSE,
        schema: schema_of::<MarkerPoseMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::marker_pose(f.sample)),
        close: None,
        read: |data, p| push(data, &mut p.poses),
    },
    Channel {
        def: LEFT_FEATURES,
        schema: schema_of::<FeaturesMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::features(f.sample.t, &f.sample.left_px)),
        close: None,
        read: |data, p| features(data, &mut p.left),
    },
    Channel {
        def: RIGHT_FEATURES,
        schema: schema_of::<FeaturesMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::features(f.sample.t, &f.sample.right_px)),
        close: None,
        read: |data, p| features(data, &mut p.right),
    },
    Channel {
        def: LAW_ERROR,
        schema: schema_of::<LawErrorMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::law_error(f.sample)),
        close: None,
        read: |data, p| push(data, &mut p.errors),
    },
    Channel {
        def: LAW_OUTPUT,
        schema: schema_of::<LawOutputMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::law_output(f.sample)),
        close: None,
        read: |data, p| push(data, &mut p.outputs),
    },
    Channel {
        def: CONTROLLER,
        schema: schema_of::<ControllerMsg>,
        present: always,
        write: |out, f| out.put(f.ns, &m::controller(f.sample)),
        close: None,
        read: |data, p| push(data, &mut p.controller),
    },
    Channel {
        def: EVENTS,
        schema: schema_of::<Event>,
        present: always,
        write: m::write_events,
        close: Some(m::close_events),
        read: |data, p| push(data, &mut p.events),
    },
    Channel {
        def: GOAL,
        schema: schema_of::<GoalMsg>,
        present: always,
        write: m::write_goals,
        close: None,
        read: |data, p| {
            p.goals.push(serde_json::from_slice::<GoalMsg>(data)?.goal());
            Ok(())
        },
    },
    Channel {
        def: TF,
        schema: schema_of::<FrameTransforms>,
        present: always,
        write: display::write_tf,
        close: None,
        read: ignore,
    },
    Channel {
        def: LEFT_CALIBRATION,
        schema: schema_of::<CameraCalibration>,
        present: always,
        write: display::write_left_calibration,
        close: None,
        read: |data, p| {
            let c: CameraCalibration = serde_json::from_slice(data)?;
            p.image_size_px = Some([f64::from(c.width), f64::from(c.height)]);
            Ok(())
        },
    },
    Channel {
        def: RIGHT_CALIBRATION,
        schema: schema_of::<CameraCalibration>,
        present: always,
        write: display::write_right_calibration,
        close: None,
        read: ignore,
    },
    Channel {
        def: LEFT_ANNOTATIONS,
        schema: schema_of::<ImageAnnotations>,
        present: always,
        write: display::write_left_annotations,
        close: None,
        read: ignore,
    },
    Channel {
        def: RIGHT_ANNOTATIONS,
        schema: schema_of::<ImageAnnotations>,
        present: always,
        write: display::write_right_annotations,
        close: None,
        read: ignore,
    },
    Channel {
        def: SCENE,
        schema: schema_of::<SceneUpdate>,
        present: always,
        write: display::write_scene,
        close: None,
        read: ignore,
    },
    Channel {
        def: ESTIMATE,
        schema: schema_of::<PoseInFrame>,
        present: |t| !t.calibration.is_empty(),
        write: calibration::write_estimate,
        close: None,
        read: ignore,
    },
    Channel {
        def: CONDITION,
        schema: schema_of::<EstimateSample>,
        present: |t| !t.calibration.is_empty(),
        write: calibration::write_condition,
        close: None,
        read: |data, p| push(data, &mut p.estimates),
    },
    Channel {
        def: TARGET_POSE,
        schema: schema_of::<PoseInFrame>,
        present: |t| !t.target.is_empty(),
        write: target::write_held,
        close: None,
        read: |data, p| push(data, &mut p.held),
    },
    Channel {
        def: TARGET_INTENDED_POSE,
        schema: schema_of::<PoseInFrame>,
        present: |t| !t.target.is_empty(),
        write: target::write_intended,
        close: None,
        read: |data, p| push(data, &mut p.intended),
    },
    Channel {
        def: TARGET_FEATURES,
        schema: schema_of::<TargetFeaturesMsg>,
        present: |t| !t.target.is_empty(),
        write: target::write_features,
        close: None,
        read: |data, p| push(data, &mut p.target_features),
    },
    Channel {
        def: CONSTRAINTS,
        schema: schema_of::<ConstraintsMsg>,
        present: |t| !t.constraints.is_empty(),
        write: safety::write_constraints,
        close: None,
        read: |data, p| push(data, &mut p.constraints),
    },
    Channel {
        def: CAMERA_MARKER_POSE,
        schema: schema_of::<PoseInFrame>,
        present: |t| matches!(t.mount, crate::vision::RigMount::EyeInHand { .. }),
        write: display::write_camera_marker_pose,
        close: None,
        read: |data, p| push(data, &mut p.camera_marker),
    },
    Channel {
        def: LEFT_IMAGE,
        schema: schema_of::<CompressedImage>,
        present: |t| !t.frames.is_empty(),
        write: images::write_left_image,
        close: None,
        read: ignore,
    },
    Channel {
        def: RIGHT_IMAGE,
        schema: schema_of::<CompressedImage>,
        present: |t| !t.frames.is_empty(),
        write: images::write_right_image,
        close: None,
        read: ignore,
    },
    Channel {
        def: LEFT_DETECTIONS,
        schema: schema_of::<ImageAnnotations>,
        present: |t| !t.frames.is_empty(),
        write: images::write_left_detections,
        close: None,
        read: ignore,
    },
    Channel {
        def: RIGHT_DETECTIONS,
        schema: schema_of::<ImageAnnotations>,
        present: |t| !t.frames.is_empty(),
        write: images::write_right_detections,
        close: None,
        read: ignore,
    },
];

/// Every channel, in registration order: the [`ALWAYS_PRESENT`] ones every run has, then
/// those of online calibration, of a moving target, of safety fields, of an eye-in-hand rig
/// and of images mode.
pub static TABLE: [Channel; 26] = ROWS;

/// Every channel every run recording has, in the order the writer registers them.
pub const CHANNELS: [ChannelDef; ALWAYS_PRESENT] = {
    let mut defs = [JOINT_STATE; ALWAYS_PRESENT];
    let mut i = 0;
    while i < ALWAYS_PRESENT {
        defs[i] = ROWS[i].def;
        i += 1;
    }
    defs
};

/// The rows of a recording of `trajectory`, in registration order.
pub fn channels_of(trajectory: &Trajectory) -> Vec<&'static Channel> {
    TABLE.iter().filter(|c| (c.present)(trajectory)).collect()
}

/// The row of a topic; None for a topic this build does not record.
pub fn channel_of_topic(topic: &str) -> Option<&'static Channel> {
    TABLE.iter().find(|c| c.def.topic == topic)
}

/// The JSON Schema document of a schema name in [`TABLE`]; None for an unknown name.
pub fn schema_document(name: &str) -> Option<Value> {
    TABLE.iter().find(|c| c.def.schema == name).map(|c| (c.schema)())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::EventKind;

    #[test]
    fn every_channel_schema_is_titled_by_its_name_and_one_per_name() {
        for c in &TABLE {
            let doc = (c.schema)();
            assert_eq!(doc["title"], c.def.schema, "{}", c.def.topic);
            assert_eq!(doc["type"], "object", "{}", c.def.topic);
            assert_eq!(schema_document(c.def.schema), Some(doc), "{}", c.def.topic);
        }
        assert_eq!(schema_document("vs6d.Nothing"), None);
    }

    #[test]
    fn topics_are_unique_and_the_first_rows_are_always_present() {
        for (i, c) in TABLE.iter().enumerate() {
            assert_eq!(channel_of_topic(c.def.topic).map(|r| r.def), Some(c.def), "{}", c.def.topic);
            assert_eq!(TABLE.iter().filter(|r| r.def.topic == c.def.topic).count(), 1);
            let empty = crate::sim::Trajectory {
                law: String::new(),
                variant: String::new(),
                goals: Vec::new(),
                samples: Vec::new(),
                mount: Default::default(),
                events: Vec::new(),
                stop: None,
                hold_s: 0.0,
                theta_hat: Vec::new(),
                calibration: Vec::new(),
                target: Vec::new(),
                constraint_names: Vec::new(),
                constraints: Vec::new(),
                effects: Vec::new(),
                frames: Vec::new(),
                detector: None,
            };
            assert_eq!((c.present)(&empty), i < ALWAYS_PRESENT, "{}", c.def.topic);
        }
        assert_eq!(CHANNELS[..], TABLE[..ALWAYS_PRESENT].iter().map(|c| c.def).collect::<Vec<_>>()[..]);
    }

    #[test]
    fn event_schema_lists_every_kind() {
        let doc = schema_document(EVENTS.schema).unwrap();
        let kinds: Vec<&str> = EventKind::ALL.iter().map(|k| k.as_str()).collect();
        assert_eq!(doc["properties"]["kind"]["enum"], serde_json::json!(kinds));
        assert_eq!(doc["required"], serde_json::json!(["t", "kind", "detail"]));
    }

    #[test]
    fn foxglove_schemas_keep_their_names_inside() {
        let doc = schema_document(TF.schema).unwrap();
        let transform = &doc["properties"]["transforms"]["items"];
        assert_eq!(transform["title"], "foxglove.FrameTransform");
        assert_eq!(transform["properties"]["translation"]["title"], "foxglove.Vector3");
        assert_eq!(transform["additionalProperties"], false);
        assert!(doc["$comment"].as_str().unwrap().contains("foxglove/schemas"));
    }
}
