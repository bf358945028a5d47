//! The channels of a run recording and the JSON Schema of each message type.
//!
//! The project's own types are `vs6d.*`; the Foxglove ones keep Foxglove's schema names
//! (`foxglove.FrameTransforms`, …) and field names, which is what makes Foxglove's panels
//! recognise them. Every object schema lists all its properties as required, since the
//! writer always fills every field. Keys come out sorted (serde_json's map is ordered), so
//! the schema bytes are the same on every run.

use serde_json::{json, Value};

/// One channel: its topic and the name of its schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelDef {
    /// Topic name.
    pub topic: &'static str,
    /// Schema name (a key of [`schema_document`]).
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

fn num() -> Value {
    json!({ "type": "number" })
}

fn int() -> Value {
    json!({ "type": "integer", "minimum": 0 })
}

fn string() -> Value {
    json!({ "type": "string" })
}

fn boolean() -> Value {
    json!({ "type": "boolean" })
}

fn array(items: Value) -> Value {
    json!({ "type": "array", "items": items })
}

fn numbers(n: Option<usize>) -> Value {
    match n {
        Some(n) => json!({ "type": "array", "items": num(), "minItems": n, "maxItems": n }),
        None => array(num()),
    }
}

fn object(title: &str, props: &[(&str, Value)]) -> Value {
    let properties: serde_json::Map<String, Value> =
        props.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    let required: Vec<&str> = props.iter().map(|(k, _)| *k).collect();
    json!({ "title": title, "type": "object", "properties": properties, "required": required })
}

fn time() -> Value {
    object(
        "time",
        &[("sec", int()), ("nsec", json!({ "type": "integer", "minimum": 0, "maximum": 999_999_999 }))],
    )
}

fn vector3() -> Value {
    object("foxglove.Vector3", &[("x", num()), ("y", num()), ("z", num())])
}

fn quaternion() -> Value {
    object("foxglove.Quaternion", &[("x", num()), ("y", num()), ("z", num()), ("w", num())])
}

fn pose() -> Value {
    object("foxglove.Pose", &[("position", vector3()), ("orientation", quaternion())])
}

fn color() -> Value {
    object("foxglove.Color", &[("r", num()), ("g", num()), ("b", num()), ("a", num())])
}

fn point2() -> Value {
    object("foxglove.Point2", &[("x", num()), ("y", num())])
}

fn pixel_quad() -> Value {
    json!({ "type": "array", "items": numbers(Some(2)), "minItems": 4, "maxItems": 4 })
}

fn unused() -> Value {
    json!({ "type": "array", "maxItems": 0, "description": "not used by vs6d-sim (always empty)" })
}

fn with_comment(mut schema: Value, comment: &str) -> Value {
    schema["$comment"] = json!(comment);
    schema
}

const FOXGLOVE: &str = "Subset of the Foxglove schema of this name (https://github.com/foxglove/schemas)";

/// The JSON Schema document of a schema name in [`CHANNELS`]; None for an unknown name.
pub fn schema_document(name: &str) -> Option<Value> {
    let t = || ("t", num());
    let six = || numbers(Some(6));
    let schema = match name {
        "vs6d.JointState" => {
            object(name, &[t(), ("q", six()), ("qd", six()), ("tau", six()), ("tau_command", six())])
        }
        "vs6d.MarkerPose" => object(
            name,
            &[t(), ("position", vector3()), ("orientation", quaternion()), ("euler_zyx", numbers(Some(3)))],
        ),
        "vs6d.Features" => {
            let nullable = json!({ "type": ["number", "null"] });
            let point = object(
                "vs6d.FeaturePoint",
                &[("u", nullable.clone()), ("v", nullable), ("visible", boolean())],
            );
            object(
                name,
                &[t(), ("points", json!({ "type": "array", "items": point, "minItems": 4, "maxItems": 4 }))],
            )
        }
        "vs6d.LawError" => object(name, &[t(), ("s", numbers(None)), ("e", numbers(None))]),
        "vs6d.LawOutput" => {
            object(name, &[t(), ("qd_r", six()), ("xdot_r", numbers(None)), ("twist", six())])
        }
        "vs6d.Controller" => object(
            name,
            &[t(), ("s_norm", num()), ("s_q_norm", num()), ("theta_drift", num()), ("goal", int())],
        ),
        "vs6d.Event" => object(
            name,
            &[
                t(),
                ("kind", json!({ "type": "string", "enum": super::messages::EVENT_KINDS })),
                ("detail", string()),
            ],
        ),
        "vs6d.Goal" => object(
            name,
            &[
                t(),
                ("index", int()),
                ("name", string()),
                ("pose", pose()),
                ("left_px", pixel_quad()),
                ("right_px", pixel_quad()),
            ],
        ),
        "foxglove.FrameTransforms" => {
            let transform = object(
                "foxglove.FrameTransform",
                &[
                    ("timestamp", time()),
                    ("parent_frame_id", string()),
                    ("child_frame_id", string()),
                    ("translation", vector3()),
                    ("rotation", quaternion()),
                ],
            );
            with_comment(object(name, &[("transforms", array(transform))]), FOXGLOVE)
        }
        "foxglove.CameraCalibration" => with_comment(
            object(
                name,
                &[
                    ("timestamp", time()),
                    ("frame_id", string()),
                    ("width", int()),
                    ("height", int()),
                    (
                        "distortion_model",
                        json!({ "type": "string", "enum": ["plumb_bob", "rational_polynomial"] }),
                    ),
                    ("D", numbers(None)),
                    ("K", numbers(Some(9))),
                    ("R", numbers(Some(9))),
                    ("P", numbers(Some(12))),
                ],
            ),
            FOXGLOVE,
        ),
        "foxglove.ImageAnnotations" => {
            let circle = object(
                "foxglove.CircleAnnotation",
                &[
                    ("timestamp", time()),
                    ("position", point2()),
                    ("diameter", num()),
                    ("thickness", num()),
                    ("fill_color", color()),
                    ("outline_color", color()),
                ],
            );
            let points = object(
                "foxglove.PointsAnnotation",
                &[
                    ("timestamp", time()),
                    ("type", json!({ "type": "integer", "enum": [0, 1, 2, 3, 4] })),
                    ("points", array(point2())),
                    ("outline_color", color()),
                    ("outline_colors", array(color())),
                    ("fill_color", color()),
                    ("thickness", num()),
                ],
            );
            with_comment(
                object(name, &[("circles", array(circle)), ("points", array(points)), ("texts", unused())]),
                FOXGLOVE,
            )
        }
        "foxglove.SceneUpdate" => {
            let cube = object(
                "foxglove.CubePrimitive",
                &[("pose", pose()), ("size", vector3()), ("color", color())],
            );
            let line = object(
                "foxglove.LinePrimitive",
                &[
                    ("type", json!({ "type": "integer", "enum": [0, 1, 2] })),
                    ("pose", pose()),
                    ("thickness", num()),
                    ("scale_invariant", boolean()),
                    ("points", array(vector3())),
                    ("color", color()),
                    ("colors", array(color())),
                    ("indices", array(int())),
                ],
            );
            let duration = object("duration", &[("sec", json!({ "type": "integer" })), ("nsec", int())]);
            let entity = object(
                "foxglove.SceneEntity",
                &[
                    ("timestamp", time()),
                    ("frame_id", string()),
                    ("id", string()),
                    ("lifetime", duration),
                    ("frame_locked", boolean()),
                    ("metadata", unused()),
                    ("arrows", unused()),
                    ("cubes", array(cube)),
                    ("spheres", unused()),
                    ("cylinders", unused()),
                    ("lines", array(line)),
                    ("triangles", unused()),
                    ("texts", unused()),
                    ("models", unused()),
                ],
            );
            with_comment(object(name, &[("deletions", unused()), ("entities", array(entity))]), FOXGLOVE)
        }
        _ => return None,
    };
    Some(schema)
}
