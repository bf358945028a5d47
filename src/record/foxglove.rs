//! Messages in Foxglove's well-known schemas (foxglove.FrameTransforms, CameraCalibration,
//! ImageAnnotations, SceneUpdate), so Foxglove's 3D and Image panels show a run with no
//! set-up: the robot's frames, both cameras with their frusta, the marker plate, and the
//! current and desired corners drawn over each camera's view.
//!
//! Field names follow the schemas at <https://github.com/foxglove/schemas>; only the
//! fields this program fills are typed, the primitive lists it never uses stay empty.
//!
//! These channels are for looking at, several per sample, so their numbers are rounded
//! (1 µm, 1e-9 in quaternions, 1e-3 px): shorter JSON that compresses several times better.
//! The data channels (`/joint_state`, `/marker/pose`, the features) keep full precision.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::robot::{frame_pose, link_poses};
use crate::robot::{JointVector, RobotModel};
use crate::vision::{Camera, Marker, StereoRig};
use crate::wire::{PoseMsg, QuaternionMsg, Vector3Msg};

/// The fixed frame everything is expressed in (the URDF's root link).
pub const BASE_FRAME: &str = "base_link";
/// The left camera's optical frame (z forward, x right, y down).
pub const LEFT_CAMERA_FRAME: &str = crate::vision::LEFT_CAMERA_FRAME;
/// The right camera's optical frame.
pub const RIGHT_CAMERA_FRAME: &str = "camera_right";
/// Depth (m) at which the camera frusta are drawn.
pub const FRUSTUM_DEPTH_M: f64 = 0.3;
/// Thickness (m) of the drawn marker plate, behind its printed face.
pub const PLATE_THICKNESS_M: f64 = 0.005;

/// What the Foxglove message schemas say of themselves (as the JSON Schema `$comment`).
pub const FOXGLOVE_SUBSET: &str =
    "Subset of the Foxglove schema of this name (https://github.com/foxglove/schemas)";

/// A time stamp (foxglove `time`): whole seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "time")]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, 0 … 999 999 999.
    #[schemars(range(max = 999_999_999))]
    pub nsec: u32,
}

impl Time {
    /// The stamp of `ns` nanoseconds.
    pub fn from_ns(ns: u64) -> Time {
        Time { sec: (ns / 1_000_000_000) as u32, nsec: (ns % 1_000_000_000) as u32 }
    }
}

/// A duration (foxglove `duration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "duration")]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, 0 … 999 999 999.
    #[schemars(range(max = 999_999_999))]
    pub nsec: u32,
}

/// An RGBA colour, components in [0, 1] (foxglove.Color).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Color")]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Alpha.
    pub a: f64,
}

/// Colour of the current corners.
pub const CURRENT_COLOR: Color = Color { r: 0.1, g: 0.9, b: 0.2, a: 1.0 };
/// Colour of the desired corners.
pub const DESIRED_COLOR: Color = Color { r: 0.95, g: 0.2, b: 0.2, a: 1.0 };
const CLEAR: Color = Color { r: 0.0, g: 0.0, b: 0.0, a: 0.0 };

/// An image point (foxglove.Point2), pixels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Point2")]
pub struct Point2 {
    /// u (px).
    pub x: f64,
    /// v (px).
    pub y: f64,
}

/// A pose in a named frame (foxglove.PoseInFrame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.PoseInFrame")]
pub struct PoseInFrame {
    /// Time stamp.
    pub timestamp: Time,
    /// The frame the pose is expressed in.
    pub frame_id: String,
    /// The pose.
    pub pose: PoseMsg,
}

impl PoseInFrame {
    /// `pose` at `ns` nanoseconds, in the base frame.
    pub fn in_base(ns: u64, pose: &Isometry3<f64>) -> PoseInFrame {
        PoseInFrame {
            timestamp: Time::from_ns(ns),
            frame_id: BASE_FRAME.to_string(),
            pose: PoseMsg::from_isometry(pose),
        }
    }
}

/// One frame's pose relative to its parent (foxglove.FrameTransform).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.FrameTransform")]
pub struct FrameTransform {
    /// Time stamp.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: String,
    /// Child frame.
    pub child_frame_id: String,
    /// Child origin in the parent frame (m).
    pub translation: Vector3Msg,
    /// Child orientation in the parent frame.
    pub rotation: QuaternionMsg,
}

/// `/tf` (foxglove.FrameTransforms).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.FrameTransforms", extend("$comment" = FOXGLOVE_SUBSET))]
pub struct FrameTransforms {
    /// The transforms.
    pub transforms: Vec<FrameTransform>,
}

/// `/camera/*/calibration` (foxglove.CameraCalibration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.CameraCalibration", extend("$comment" = FOXGLOVE_SUBSET))]
pub struct CameraCalibration {
    /// Time stamp.
    pub timestamp: Time,
    /// The camera's optical frame.
    pub frame_id: String,
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Distortion model (`plumb_bob`; the simulated cameras are ideal pinholes).
    #[schemars(extend("enum" = ["plumb_bob", "rational_polynomial"]))]
    pub distortion_model: String,
    /// Distortion coefficients (all zero).
    #[serde(rename = "D")]
    pub d: Vec<f64>,
    /// Intrinsic matrix, row-major 3×3.
    #[serde(rename = "K")]
    pub k: [f64; 9],
    /// Rectification matrix, row-major 3×3 (identity).
    #[serde(rename = "R")]
    pub r: [f64; 9],
    /// Projection matrix [K | 0], row-major 3×4.
    #[serde(rename = "P")]
    pub p: [f64; 12],
}

/// A circle drawn on an image (foxglove.CircleAnnotation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.CircleAnnotation")]
pub struct CircleAnnotation {
    /// Time stamp.
    pub timestamp: Time,
    /// Centre (px).
    pub position: Point2,
    /// Diameter (px).
    pub diameter: f64,
    /// Outline thickness (px).
    pub thickness: f64,
    /// Fill colour.
    pub fill_color: Color,
    /// Outline colour.
    pub outline_color: Color,
}

/// Points or a polyline drawn on an image (foxglove.PointsAnnotation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.PointsAnnotation")]
pub struct PointsAnnotation {
    /// Time stamp.
    pub timestamp: Time,
    /// 0 unknown, 1 points, 2 line loop, 3 line strip, 4 line list.
    #[serde(rename = "type")]
    #[schemars(extend("enum" = [0, 1, 2, 3, 4]))]
    pub kind: u8,
    /// The points (px).
    pub points: Vec<Point2>,
    /// Colour of every point or line.
    pub outline_color: Color,
    /// Per-point colours (empty: use `outline_color`).
    pub outline_colors: Vec<Color>,
    /// Fill colour (line loops).
    pub fill_color: Color,
    /// Point size or line width (px).
    pub thickness: f64,
}

/// `/camera/*/annotations` (foxglove.ImageAnnotations).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.ImageAnnotations", extend("$comment" = FOXGLOVE_SUBSET))]
pub struct ImageAnnotations {
    /// Circles (the desired corners).
    pub circles: Vec<CircleAnnotation>,
    /// Point sets (the current corners and their outline).
    pub points: Vec<PointsAnnotation>,
    /// Texts (unused, empty).
    #[schemars(length(max = 0))]
    pub texts: Vec<serde_json::Value>,
}

/// A box (foxglove.CubePrimitive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.CubePrimitive")]
pub struct CubePrimitive {
    /// Centre and orientation in the entity's frame.
    pub pose: PoseMsg,
    /// Size along each axis (m).
    pub size: Vector3Msg,
    /// Colour.
    pub color: Color,
}

/// Line segments (foxglove.LinePrimitive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.LinePrimitive")]
pub struct LinePrimitive {
    /// 0 line strip, 1 line loop, 2 line list.
    #[serde(rename = "type")]
    #[schemars(extend("enum" = [0, 1, 2]))]
    pub kind: u8,
    /// Origin of the points in the entity's frame.
    pub pose: PoseMsg,
    /// Line width (m, or px when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// Points (m).
    pub points: Vec<Vector3Msg>,
    /// Colour of every segment.
    pub color: Color,
    /// Per-point colours (empty: use `color`).
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: use them in order).
    pub indices: Vec<u32>,
}

/// One object of the 3-D scene (foxglove.SceneEntity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.SceneEntity")]
pub struct SceneEntity {
    /// Time stamp.
    pub timestamp: Time,
    /// Frame the primitives are expressed in.
    pub frame_id: String,
    /// Identifier; a later entity with the same id replaces this one.
    pub id: String,
    /// How long it shows (zero: until replaced).
    pub lifetime: Duration,
    /// Whether it follows `frame_id` as that frame moves.
    pub frame_locked: bool,
    /// Key–value pairs (unused, empty).
    #[schemars(length(max = 0))]
    pub metadata: Vec<serde_json::Value>,
    /// Arrows (unused, empty).
    #[schemars(length(max = 0))]
    pub arrows: Vec<serde_json::Value>,
    /// Boxes.
    pub cubes: Vec<CubePrimitive>,
    /// Spheres (unused, empty).
    #[schemars(length(max = 0))]
    pub spheres: Vec<serde_json::Value>,
    /// Cylinders (unused, empty).
    #[schemars(length(max = 0))]
    pub cylinders: Vec<serde_json::Value>,
    /// Lines.
    pub lines: Vec<LinePrimitive>,
    /// Triangles (unused, empty).
    #[schemars(length(max = 0))]
    pub triangles: Vec<serde_json::Value>,
    /// Texts (unused, empty).
    #[schemars(length(max = 0))]
    pub texts: Vec<serde_json::Value>,
    /// Models (unused, empty).
    #[schemars(length(max = 0))]
    pub models: Vec<serde_json::Value>,
}

/// `/scene` (foxglove.SceneUpdate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.SceneUpdate", extend("$comment" = FOXGLOVE_SUBSET))]
pub struct SceneUpdate {
    /// Deletions (unused, empty).
    #[schemars(length(max = 0))]
    pub deletions: Vec<serde_json::Value>,
    /// Entities to add or replace.
    pub entities: Vec<SceneEntity>,
}

/// Display resolution of positions (m).
pub const POSITION_STEP_M: f64 = 1e-6;
/// Display resolution of quaternion components.
pub const QUATERNION_STEP: f64 = 1e-9;
/// Display resolution of image points (px).
pub const PIXEL_STEP_PX: f64 = 1e-3;

fn round_to(x: f64, step: f64) -> f64 {
    // Dividing by the exact integer 1/step gives the double nearest the decimal, which
    // prints short; multiplying by `step` would not.
    let scale = (1.0 / step).round();
    (x * scale).round() / scale
}

/// `child`'s pose in the base frame as a `/tf` transform (rounded as every pose the recording writes).
pub fn transform(timestamp: Time, child: &str, base_from_child: &Isometry3<f64>) -> FrameTransform {
    let t = base_from_child.translation.vector.map(|x| round_to(x, POSITION_STEP_M));
    let q = base_from_child.rotation.quaternion().coords.map(|x| round_to(x, QUATERNION_STEP));
    FrameTransform {
        timestamp,
        parent_frame_id: BASE_FRAME.to_string(),
        child_frame_id: child.to_string(),
        translation: Vector3Msg::from(&t),
        rotation: QuaternionMsg { x: q.x, y: q.y, z: q.z, w: q.w },
    }
}

/// A pixel as a foxglove point, rounded as the display channels are.
pub fn point2(p: &Vector2<f64>) -> Point2 {
    Point2 { x: round_to(p.x, PIXEL_STEP_PX), y: round_to(p.y, PIXEL_STEP_PX) }
}

/// The camera's optical frame in the base frame: the inverse of X_cam = R·X_base + t, with R
/// replaced by its nearest rotation (a no-op for a real, orthonormal camera) so a
/// deliberately distorted model still gives a drawable frame.
pub fn base_from_camera(cam: &Camera) -> Isometry3<f64> {
    let cam_from_base = Rotation3::from_matrix_eps(&cam.rotation, 1e-12, 100, Rotation3::identity());
    let centre = cam.centre_in_base().unwrap_or_else(|| -(cam_from_base.inverse() * cam.translation));
    Isometry3::from_parts(
        Translation3::from(centre),
        UnitQuaternion::from_rotation_matrix(&cam_from_base.inverse()),
    )
}

/// The robot's frames (`link_1` … `link_6`, then the model's fixed frames such as
/// `flange` and `marker`) in the base frame at joint angles `q`.
pub fn robot_transforms(timestamp: Time, model: &RobotModel, q: &JointVector) -> Vec<FrameTransform> {
    let poses = link_poses(model, q);
    let mut out: Vec<FrameTransform> = model
        .joints
        .iter()
        .zip(poses.iter())
        .map(|(joint, pose)| transform(timestamp, &joint.child_link, pose))
        .collect();
    out.extend(model.frames.iter().map(|f| transform(timestamp, &f.name, &frame_pose(&poses, f))));
    out
}

/// Both cameras' optical frames in the base frame.
pub fn camera_transforms(timestamp: Time, rig: &StereoRig) -> Vec<FrameTransform> {
    vec![
        transform(timestamp, LEFT_CAMERA_FRAME, &base_from_camera(&rig.left)),
        transform(timestamp, RIGHT_CAMERA_FRAME, &base_from_camera(&rig.right)),
    ]
}

/// The calibration message of an ideal pinhole camera.
pub fn calibration(timestamp: Time, cam: &Camera, frame_id: &str) -> CameraCalibration {
    let k: Matrix3<f64> = cam.intrinsic_matrix();
    CameraCalibration {
        timestamp,
        frame_id: frame_id.to_string(),
        width: cam.width,
        height: cam.height,
        distortion_model: "plumb_bob".to_string(),
        d: {
            let l = &cam.distortion;
            vec![l.k1, l.k2, l.p1, l.p2, l.k3]
        },
        k: std::array::from_fn(|i| k[(i / 3, i % 3)]),
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p: [cam.fx, 0.0, cam.cx, 0.0, 0.0, cam.fy, cam.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
    }
}

/// The image overlay: the visible current corners as points joined in corner order, and the
/// desired corners as circles.
pub fn annotations(
    timestamp: Time,
    current: &[Option<Vector2<f64>>; 4],
    desired: &[Vector2<f64>; 4],
) -> ImageAnnotations {
    let seen: Vec<Point2> = current.iter().flatten().map(point2).collect();
    let outline = PointsAnnotation {
        timestamp,
        kind: if seen.len() == 4 { 2 } else { 3 },
        points: seen.clone(),
        outline_color: CURRENT_COLOR,
        outline_colors: Vec::new(),
        fill_color: CLEAR,
        thickness: 1.0,
    };
    let corners = PointsAnnotation { kind: 1, thickness: 6.0, ..outline.clone() };
    ImageAnnotations {
        circles: desired
            .iter()
            .map(|p| CircleAnnotation {
                timestamp,
                position: point2(p),
                diameter: 10.0,
                thickness: 2.0,
                fill_color: CLEAR,
                outline_color: DESIRED_COLOR,
            })
            .collect(),
        points: vec![corners, outline],
        texts: Vec::new(),
    }
}

fn entity(timestamp: Time, frame_id: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp,
        frame_id: frame_id.to_string(),
        id: id.to_string(),
        lifetime: Duration { sec: 0, nsec: 0 },
        frame_locked: true,
        metadata: Vec::new(),
        arrows: Vec::new(),
        cubes: Vec::new(),
        spheres: Vec::new(),
        cylinders: Vec::new(),
        lines: Vec::new(),
        triangles: Vec::new(),
        texts: Vec::new(),
        models: Vec::new(),
    }
}

/// The frustum of a camera at depth `FRUSTUM_DEPTH_M`, in its optical frame, as a line list:
/// four rays from the centre and the image rectangle.
pub fn frustum(timestamp: Time, cam: &Camera, frame_id: &str, color: Color) -> SceneEntity {
    let d = FRUSTUM_DEPTH_M;
    let (w, h) = (f64::from(cam.width), f64::from(cam.height));
    let ray = |u: f64, v: f64| Vector3::new((u - cam.cx) / cam.fx * d, (v - cam.cy) / cam.fy * d, d);
    let c = [ray(0.0, 0.0), ray(w, 0.0), ray(w, h), ray(0.0, h)];
    let mut points = Vec::with_capacity(16);
    for i in 0..4 {
        points.extend([
            Vector3Msg::from(&Vector3::zeros()),
            Vector3Msg::from(&c[i]),
            Vector3Msg::from(&c[i]),
            Vector3Msg::from(&c[(i + 1) % 4]),
        ]);
    }
    SceneEntity {
        lines: vec![LinePrimitive {
            kind: 2,
            pose: PoseMsg::from_isometry(&Isometry3::identity()),
            thickness: 2.0,
            scale_invariant: true,
            points,
            color,
            colors: Vec::new(),
            indices: Vec::new(),
        }],
        ..entity(timestamp, frame_id, &format!("{frame_id}_frustum"))
    }
}

/// The marker plate in the marker frame: a thin box behind the printed face, and the corner
/// outline in corner order (1 → 4) on the face.
pub fn marker_plate(timestamp: Time, marker: &Marker) -> SceneEntity {
    SceneEntity {
        cubes: vec![CubePrimitive {
            pose: PoseMsg::from_isometry(&Isometry3::translation(0.0, 0.0, -PLATE_THICKNESS_M / 2.0)),
            size: Vector3Msg { x: marker.side, y: marker.side, z: PLATE_THICKNESS_M },
            color: Color { r: 0.92, g: 0.92, b: 0.9, a: 1.0 },
        }],
        lines: vec![LinePrimitive {
            kind: 1,
            pose: PoseMsg::from_isometry(&Isometry3::translation(0.0, 0.0, 0.0005)),
            thickness: 3.0,
            scale_invariant: true,
            points: marker.corners.iter().map(Vector3Msg::from).collect(),
            color: Color { r: 0.1, g: 0.1, b: 0.1, a: 1.0 },
            colors: Vec::new(),
            indices: Vec::new(),
        }],
        ..entity(timestamp, "marker", "marker_plate")
    }
}

/// The whole static scene: the marker plate and both frusta.
pub fn scene(timestamp: Time, rig: &StereoRig, marker: &Marker) -> SceneUpdate {
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![
            marker_plate(timestamp, marker),
            frustum(timestamp, &rig.left, LEFT_CAMERA_FRAME, Color { r: 0.2, g: 0.5, b: 1.0, a: 1.0 }),
            frustum(timestamp, &rig.right, RIGHT_CAMERA_FRAME, Color { r: 1.0, g: 0.6, b: 0.1, a: 1.0 }),
        ],
    }
}
