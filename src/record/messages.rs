//! The channels of a run's samples, goals and events: the project's own message types as
//! they appear in JSON, and how a sample gives them.
//!
//! A [`Sample`] is written as seven messages, each holding a part of its fields (and its
//! time); an [`Event`] is its own message. Field order is the declaration order, so
//! serialising is deterministic. Times `t` are simulated seconds; the MCAP log time carries
//! the same instant in nanoseconds.

use nalgebra::Vector2;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::channel::{nanoseconds, ChannelDef, Frame};
use super::recorder::Out;
use crate::error::Result;
use crate::laws::zyx_angles;
use crate::sim::{Event, EventKind, Goal, Sample, Trajectory};
pub use crate::wire::{PoseMsg, QuaternionMsg, Vector3Msg};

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
/// `/events`: one message per event ([`Event`] itself).
pub const EVENTS: ChannelDef = ChannelDef { topic: "/events", schema: "vs6d.Event" };
/// `/goal`: one message per goal, when it comes into force.
pub const GOAL: ChannelDef = ChannelDef { topic: "/goal", schema: "vs6d.Goal" };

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

/// The corner pixels of points written by [`features`]: a corner reads as seen only when it
/// is marked visible and has both coordinates.
pub fn pixels(points: &[FeaturePointMsg]) -> [Option<Vector2<f64>>; 4] {
    std::array::from_fn(|i| {
        points.get(i).and_then(|p| match (p.visible, p.u, p.v) {
            (true, Some(u), Some(v)) => Some(Vector2::new(u, v)),
            _ => None,
        })
    })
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

impl GoalMsg {
    /// The goal this message was written from.
    pub fn goal(self) -> Goal {
        let px = |p: [[f64; 2]; 4]| p.map(|p| Vector2::new(p[0], p[1]));
        Goal {
            from_t: self.t,
            name: self.name,
            base_from_marker: self.pose.to_isometry(),
            left_px: px(self.left_px),
            right_px: px(self.right_px),
        }
    }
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

/// `/goal` at a sample: the goals that have come into force by its time, not yet written.
pub fn write_goals(out: &mut Out, f: &Frame) -> Result<()> {
    let goals = &f.input.trajectory.goals;
    while let Some(g) = goals.get(out.count()).filter(|g| g.from_t <= f.sample.t + 1e-12) {
        out.put(nanoseconds(g.from_t), &goal(out.count(), g))?;
    }
    Ok(())
}

/// `/events` at a sample: the events up to its time, not yet written.
pub fn write_events(out: &mut Out, f: &Frame) -> Result<()> {
    let events = &f.input.trajectory.events;
    while let Some(e) = events.get(out.count()).filter(|e| e.t <= f.sample.t) {
        out.put(nanoseconds(e.t), e)?;
    }
    Ok(())
}

/// `/events` after the last sample: the events left, then a closing `status` event, so every
/// recording says how (and that) the run ended.
pub fn close_events(out: &mut Out, traj: &Trajectory) -> Result<()> {
    let written = out.count();
    for e in &traj.events[written..] {
        out.put(nanoseconds(e.t), e)?;
    }
    let end = traj.samples.last().map_or(0.0, |s| s.t);
    let t = traj.events.last().map_or(end, |e| e.t.max(end));
    let detail = match &traj.stop {
        Some(reason) => format!("diverged: {reason}"),
        None => format!("ran to t = {end:.3} s"),
    };
    out.put(nanoseconds(t), &Event { t, kind: EventKind::Status, detail })
}
