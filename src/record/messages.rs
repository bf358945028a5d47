//! The project's own message types, one per channel, as they appear in JSON.
//!
//! Field order is the declaration order, so serialising is deterministic. Times `t` are
//! simulated seconds; the MCAP log time carries the same instant in nanoseconds.

use nalgebra::{Isometry3, Vector2};
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};

use crate::laws::euler::zyx_angles;
use crate::sim::{EventKind, Goal, Sample};

/// A point or vector in 3-D, as Foxglove spells it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Vector3")]
pub struct Vector3Msg {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m).
    pub z: f64,
}

/// A unit quaternion, as Foxglove spells it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Quaternion")]
pub struct QuaternionMsg {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w (scalar part).
    pub w: f64,
}

/// A rigid pose: position and orientation (foxglove.Pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.Pose")]
pub struct PoseMsg {
    /// Position (m).
    pub position: Vector3Msg,
    /// Orientation.
    pub orientation: QuaternionMsg,
}

impl PoseMsg {
    /// The message form of an isometry.
    pub fn from_isometry(pose: &Isometry3<f64>) -> PoseMsg {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        PoseMsg {
            position: Vector3Msg { x: t.x, y: t.y, z: t.z },
            orientation: QuaternionMsg { x: q.i, y: q.j, z: q.k, w: q.w },
        }
    }
}

/// `/joint_state`: the plant's joint state and torques.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.JointState")]
pub struct JointStateMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: [f64; 6],
    /// Joint velocities (rad/s).
    pub qd: [f64; 6],
    /// Applied torque after saturation and friction (N·m).
    pub tau: [f64; 6],
    /// Commanded torque (N·m).
    pub tau_command: [f64; 6],
}

/// `/marker/pose`: the true marker pose in the base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.MarkerPose")]
pub struct MarkerPoseMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Marker origin in the base frame (m).
    pub position: Vector3Msg,
    /// Marker orientation in the base frame.
    pub orientation: QuaternionMsg,
    /// ZYX Euler angles [α, β, γ] (rad) with R = Rz(γ)·Ry(β)·Rx(α).
    pub euler_zyx: [f64; 3],
}

/// One marker corner in one image.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.FeaturePoint")]
pub struct FeaturePointMsg {
    /// u (px), null when the corner is not in the image.
    pub u: Option<f64>,
    /// v (px), null when the corner is not in the image.
    pub v: Option<f64>,
    /// Whether the corner is in the image.
    pub visible: bool,
}

/// `/camera/{left,right}/features`: the true (noise-free) corner pixels, corners 1–4.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Features")]
pub struct FeaturesMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Corners 1–4.
    #[schemars(length(equal = 4))]
    pub points: Vec<FeaturePointMsg>,
}

/// `/law/error`: the law's features s and error e at its last update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.LawError")]
pub struct LawErrorMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Features s (the law's units).
    pub s: Vec<f64>,
    /// Error e = s − s* (the law's units).
    pub e: Vec<f64>,
    /// RMS over the 16 corner pixel coordinates of the law's input (the filter's estimate)
    /// against the true, noise-free pixels at that update (px); 0 in recordings made before
    /// the field existed.
    #[serde(default)]
    pub estimate_error_px: f64,
}

/// `/law/output`: what the law asks of the robot, and what the marker does.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.LawOutput")]
pub struct LawOutputMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Joint-velocity reference q̇_r (rad/s).
    pub qd_r: [f64; 6],
    /// Task-space reference ẋ_r (feature units per s).
    pub xdot_r: Vec<f64>,
    /// True marker twist [v; ω] in the base frame (m/s, rad/s).
    pub twist: [f64; 6],
    /// ρ = ‖J_s J_s⁺ e‖ / ‖e‖ at the last law update (1 in recordings made before the field
    /// existed): the share of its error the law still commands away.
    #[serde(default = "one")]
    pub command_ratio: f64,
}

fn one() -> f64 {
    1.0
}

/// `/controller`: the sliding-mode controller's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Controller")]
pub struct ControllerMsg {
    /// Simulated time (s).
    pub t: f64,
    /// ‖S‖ of the task-space sliding surface (unit-scaled).
    pub s_norm: f64,
    /// ‖S_q‖ = ‖q̇ − q̇_r‖ (rad/s).
    pub s_q_norm: f64,
    /// ‖θ̂ − θ̂(0)‖ / ‖θ̂(0)‖.
    pub theta_drift: f64,
    /// Index of the goal in force.
    pub goal: usize,
}

/// `/events`: one event of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Event")]
pub struct EventMsg {
    /// Simulated time (s).
    pub t: f64,
    /// Kind (snake case: `frame_lost`, `corner_visibility`, `setpoint_change`, …).
    #[schemars(schema_with = "event_kind_schema")]
    pub kind: String,
    /// Words for a person.
    pub detail: String,
}

/// The schema of `EventMsg::kind`: one of [`EventKind::ALL`], by [`EventKind::as_str`].
fn event_kind_schema(_: &mut SchemaGenerator) -> Schema {
    json_schema!({ "type": "string", "enum": EventKind::ALL.map(EventKind::as_str) })
}

impl EventMsg {
    /// The message of one event.
    pub fn new(t: f64, kind: EventKind, detail: String) -> EventMsg {
        EventMsg { t, kind: kind.as_str().to_string(), detail }
    }
}

/// `/goal`: the goal the run servoes to, published when it changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Goal")]
pub struct GoalMsg {
    /// Simulated time (s) from which the goal holds.
    pub t: f64,
    /// Index of the goal.
    pub index: usize,
    /// Endpoint name.
    pub name: String,
    /// True marker pose of the goal, base frame.
    pub pose: PoseMsg,
    /// Desired pixels, left camera, corners 1–4 (px).
    pub left_px: [[f64; 2]; 4],
    /// Desired pixels, right camera (px).
    pub right_px: [[f64; 2]; 4],
}

fn arr6(v: &crate::robot::JointVector) -> [f64; 6] {
    std::array::from_fn(|i| v[i])
}

/// The `/joint_state` message of a sample.
pub fn joint_state(s: &Sample) -> JointStateMsg {
    JointStateMsg {
        t: s.t,
        q: arr6(&s.q),
        qd: arr6(&s.qd),
        tau: arr6(&s.tau),
        tau_command: arr6(&s.tau_command),
    }
}

/// The `/marker/pose` message of a sample.
pub fn marker_pose(s: &Sample) -> MarkerPoseMsg {
    let pose = PoseMsg::from_isometry(&s.base_from_marker);
    let theta = zyx_angles(&s.base_from_marker.rotation.to_rotation_matrix());
    MarkerPoseMsg {
        t: s.t,
        position: pose.position,
        orientation: pose.orientation,
        euler_zyx: [theta.x, theta.y, theta.z],
    }
}

/// The features message of one camera's corner pixels.
pub fn features(t: f64, px: &[Option<Vector2<f64>>; 4]) -> FeaturesMsg {
    FeaturesMsg {
        t,
        points: px
            .iter()
            .map(|p| FeaturePointMsg { u: p.map(|p| p.x), v: p.map(|p| p.y), visible: p.is_some() })
            .collect(),
    }
}

/// The `/law/error` message of a sample.
pub fn law_error(s: &Sample) -> LawErrorMsg {
    LawErrorMsg {
        t: s.t,
        s: s.s.iter().copied().collect(),
        e: s.e.iter().copied().collect(),
        estimate_error_px: s.estimate_error_px,
    }
}

/// The `/law/output` message of a sample.
pub fn law_output(s: &Sample) -> LawOutputMsg {
    LawOutputMsg {
        t: s.t,
        qd_r: arr6(&s.qd_r),
        xdot_r: s.xdot_r.iter().copied().collect(),
        twist: std::array::from_fn(|i| s.twist[i]),
        command_ratio: s.command_ratio,
    }
}

/// The `/controller` message of a sample.
pub fn controller(s: &Sample) -> ControllerMsg {
    ControllerMsg { t: s.t, s_norm: s.s_norm, s_q_norm: s.s_q_norm, theta_drift: s.theta_drift, goal: s.goal }
}

/// The `/goal` message of goal number `index`.
pub fn goal(index: usize, g: &Goal) -> GoalMsg {
    let px = |p: &[Vector2<f64>; 4]| p.map(|p| [p.x, p.y]);
    GoalMsg {
        t: g.from_t,
        index,
        name: g.name.clone(),
        pose: PoseMsg::from_isometry(&g.base_from_marker),
        left_px: px(&g.left_px),
        right_px: px(&g.right_px),
    }
}
