//! The channels of a run recording and the JSON Schema of each message type.
//!
//! The project's own types are `vs6d.*`; the Foxglove ones keep Foxglove's schema names
//! (`foxglove.FrameTransforms`, …) and field names, which is what makes Foxglove's panels
//! recognise them. The schemas are derived (schemars) from the message structs themselves,
//! so they cannot drift from what serde writes. They are generated for serialisation: every
//! field is required, since the writer always fills every field (an `Option` is written as
//! `null`). Sub-schemas are inlined rather than referenced, and every object is closed
//! (`additionalProperties: false`), so a message with a field the struct lacks is invalid.
//! Keys come out sorted (serde_json's map is ordered), so the schema bytes are the same on
//! every run.

use schemars::generate::SchemaSettings;
use schemars::transform::RecursiveTransform;
use schemars::{JsonSchema, Schema};
use serde_json::Value;

use super::foxglove::{CameraCalibration, FrameTransforms, ImageAnnotations, SceneUpdate};
use super::messages::{
    ControllerMsg, EventMsg, FeaturesMsg, GoalMsg, JointStateMsg, LawErrorMsg, LawOutputMsg, MarkerPoseMsg,
};
use super::target_messages::TargetFeaturesMsg;

/// One channel: its topic and the name of its schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelDef {
    /// Topic name.
    pub topic: &'static str,
    /// Schema name (a key of [`schema_document`], and the title of its document).
    pub schema: &'static str,
}

/// `/joint_state`: q, q̇, τ, τ_command at the trajectory's sample rate.
pub const JOINT_STATE: ChannelDef = ChannelDef { topic: "/joint_state", schema: "vs6d.JointState" };
/// `/marker/pose`: the true marker pose, every sample.
pub const MARKER_POSE: ChannelDef = ChannelDef { topic: "/marker/pose", schema: "vs6d.MarkerPose" };
/// `/camera/left/features`: true corner pixels, left camera, every sample.
pub const LEFT_FEATURES: ChannelDef = ChannelDef { topic: "/camera/left/features", schema: "vs6d.Features" };
/// `/camera/right/features`: true corner pixels, right camera, every sample.
pub const RIGHT_FEATURES: ChannelDef =
    ChannelDef { topic: "/camera/right/features", schema: "vs6d.Features" };
/// `/law/error`: s and e, every sample.
pub const LAW_ERROR: ChannelDef = ChannelDef { topic: "/law/error", schema: "vs6d.LawError" };
/// `/law/output`: q̇_r, ẋ_r and the marker twist, every sample.
pub const LAW_OUTPUT: ChannelDef = ChannelDef { topic: "/law/output", schema: "vs6d.LawOutput" };
/// `/controller`: sliding-surface norms and adaptation drift, every sample.
pub const CONTROLLER: ChannelDef = ChannelDef { topic: "/controller", schema: "vs6d.Controller" };
/// `/events`: one message per event.
pub const EVENTS: ChannelDef = ChannelDef { topic: "/events", schema: "vs6d.Event" };
/// `/goal`: one message per goal, when it comes into force.
pub const GOAL: ChannelDef = ChannelDef { topic: "/goal", schema: "vs6d.Goal" };
/// `/tf`: robot frames at the display rate, camera frames at the static rate.
pub const TF: ChannelDef = ChannelDef { topic: "/tf", schema: "foxglove.FrameTransforms" };
/// `/camera/left/calibration`, at the static rate.
pub const LEFT_CALIBRATION: ChannelDef =
    ChannelDef { topic: "/camera/left/calibration", schema: "foxglove.CameraCalibration" };
/// `/camera/right/calibration`, at the static rate.
pub const RIGHT_CALIBRATION: ChannelDef =
    ChannelDef { topic: "/camera/right/calibration", schema: "foxglove.CameraCalibration" };
/// `/camera/left/annotations`: current and desired corners, at the display rate.
pub const LEFT_ANNOTATIONS: ChannelDef =
    ChannelDef { topic: "/camera/left/annotations", schema: "foxglove.ImageAnnotations" };
/// `/camera/right/annotations`, at the display rate.
pub const RIGHT_ANNOTATIONS: ChannelDef =
    ChannelDef { topic: "/camera/right/annotations", schema: "foxglove.ImageAnnotations" };
/// `/scene`: marker plate and camera frusta, at the static rate.
pub const SCENE: ChannelDef = ChannelDef { topic: "/scene", schema: "foxglove.SceneUpdate" };

/// `/target/pose`: the moving target's pose as the hand holds it (with tremor), base frame.
pub const TARGET_POSE: ChannelDef = ChannelDef { topic: "/target/pose", schema: "foxglove.PoseInFrame" };
/// `/target/intended_pose`: the pose the person means (the scripted path), base frame.
pub const TARGET_INTENDED_POSE: ChannelDef =
    ChannelDef { topic: "/target/intended_pose", schema: "foxglove.PoseInFrame" };
/// `/target/features`: the desired pixels the law was given, and the intended pose's.
pub const TARGET_FEATURES: ChannelDef =
    ChannelDef { topic: "/target/features", schema: "vs6d.TargetFeatures" };

/// `/constraints`: each safety constraint's margin and whether its field acts.
pub const CONSTRAINTS: ChannelDef = ChannelDef { topic: "/constraints", schema: "vs6d.Constraints" };

/// The channels a run with a moving target adds, after [`CHANNELS`].
pub const TARGET_CHANNELS: [ChannelDef; 3] = [TARGET_POSE, TARGET_INTENDED_POSE, TARGET_FEATURES];

/// Every channel a run recording has, in the order the writer registers them.
pub const CHANNELS: [ChannelDef; 15] = [
    JOINT_STATE,
    MARKER_POSE,
    LEFT_FEATURES,
    RIGHT_FEATURES,
    LAW_ERROR,
    LAW_OUTPUT,
    CONTROLLER,
    EVENTS,
    GOAL,
    TF,
    LEFT_CALIBRATION,
    RIGHT_CALIBRATION,
    LEFT_ANNOTATIONS,
    RIGHT_ANNOTATIONS,
    SCENE,
];

/// Closes an object schema: the message structs have exactly the fields they list.
fn close_object(schema: &mut Schema) {
    if schema.get("properties").is_some() {
        schema.insert("additionalProperties".to_string(), Value::Bool(false));
    }
}

/// The JSON Schema (draft 2020-12) of message type `T`, every sub-schema inlined.
fn document<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .with(|s| s.inline_subschemas = true)
        .with_transform(RecursiveTransform(close_object as fn(&mut Schema)))
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}

/// The JSON Schema document of a schema name in [`CHANNELS`]; None for an unknown name.
pub fn schema_document(name: &str) -> Option<Value> {
    let schema = match name {
        "vs6d.JointState" => document::<JointStateMsg>(),
        "vs6d.MarkerPose" => document::<MarkerPoseMsg>(),
        "vs6d.Features" => document::<FeaturesMsg>(),
        "vs6d.LawError" => document::<LawErrorMsg>(),
        "vs6d.LawOutput" => document::<LawOutputMsg>(),
        "vs6d.Controller" => document::<ControllerMsg>(),
        "vs6d.Event" => document::<EventMsg>(),
        "vs6d.Goal" => document::<GoalMsg>(),
        "foxglove.FrameTransforms" => document::<FrameTransforms>(),
        "foxglove.CameraCalibration" => document::<CameraCalibration>(),
        "foxglove.ImageAnnotations" => document::<ImageAnnotations>(),
        "foxglove.SceneUpdate" => document::<SceneUpdate>(),
        "foxglove.PoseInFrame" => document::<super::calibration::PoseInFrame>(),
        "vs6d.TargetFeatures" => document::<TargetFeaturesMsg>(),
        "vs6d.Constraints" => document::<super::safety_messages::ConstraintsMsg>(),
        "vs6d.CalibrationCondition" => document::<super::calibration::CalibrationConditionMsg>(),
        _ => return None,
    };
    Some(schema)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::EventKind;

    #[test]
    fn every_channel_schema_is_titled_by_its_name() {
        for c in CHANNELS.iter().chain(&TARGET_CHANNELS).chain(&[CONSTRAINTS]) {
            let doc = schema_document(c.schema).expect("every channel's schema is defined");
            assert_eq!(doc["title"], c.schema, "{}", c.topic);
            assert_eq!(doc["type"], "object", "{}", c.topic);
        }
        assert_eq!(schema_document("vs6d.Nothing"), None);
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
