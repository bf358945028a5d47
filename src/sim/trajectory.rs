//! The plain data a run returns: samples, events and the outcome. No I/O.

use nalgebra::{DVector, Isometry3, Vector2, Vector6};
use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};

use super::stop::Stop;
use crate::calibration::EstimateSample;
use crate::effect::EffectTrack;
use crate::robot::JointVector;

/// One recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Simulated time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: JointVector,
    /// Joint velocities (rad/s).
    pub qd: JointVector,
    /// Torque applied by the plant after saturation and friction (N·m).
    pub tau: JointVector,
    /// Commanded torque (N·m).
    pub tau_command: JointVector,
    /// True marker pose in the base frame.
    pub base_from_marker: Isometry3<f64>,
    /// True (noise-free) pixels of the corners, left camera; None when out of the image.
    pub left_px: [Option<Vector2<f64>>; 4],
    /// True pixels, right camera.
    pub right_px: [Option<Vector2<f64>>; 4],
    /// The law's features s at the last law update.
    pub s: DVector<f64>,
    /// The law's error e at the last law update.
    pub e: DVector<f64>,
    /// RMS over the 16 corner pixel coordinates of what the law was handed at its last
    /// update (the filter's estimate, or the raw latest frame) against the true, noise-free
    /// pixels at that instant (px).
    pub estimate_error_px: f64,
    /// The joint-velocity reference q̇_r (rad/s).
    pub qd_r: JointVector,
    /// The commanded task-space reference ẋ_r (feature units per s).
    pub xdot_r: DVector<f64>,
    /// True twist [v; ω] of the marker centre, base frame.
    pub twist: Vector6<f64>,
    /// ‖S‖ of the sliding surface (unit-scaled).
    pub s_norm: f64,
    /// ρ = ‖J_s J_s⁺ e‖ / ‖e‖ at the last law update: how much of the error the law still
    /// commands away (1 for square laws; near 0 at a local minimum).
    pub command_ratio: f64,
    /// ‖S_q‖ = ‖q̇ − q̇_r‖ (rad/s).
    pub s_q_norm: f64,
    /// ‖θ̂ − θ̂(0)‖ / ‖θ̂(0)‖, how far adaptation moved the parameters.
    pub theta_drift: f64,
    /// Index of the goal in force.
    pub goal: usize,
}

/// What can happen during a run, besides the samples.
///
/// [`EventKind::as_str`] is the one spelling of each kind: serde writes it, and the
/// `/events` schema lists [`EventKind::ALL`] through it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A camera frame was not delivered.
    FrameLost,
    /// A corner left an image (or came back).
    CornerVisibility,
    /// The goal changed.
    SetpointChange,
    /// A joint torque hit its limit (start of a saturated stretch).
    Saturation,
    /// The law could not be evaluated; q̇_r held at zero.
    LawHold,
    /// A joint reached a position limit.
    LimitHit,
    /// The run ended with a status.
    Status,
}

impl EventKind {
    /// Every kind, in declaration order.
    pub const ALL: [EventKind; 7] = [
        EventKind::FrameLost,
        EventKind::CornerVisibility,
        EventKind::SetpointChange,
        EventKind::Saturation,
        EventKind::LawHold,
        EventKind::LimitHit,
        EventKind::Status,
    ];

    /// The snake-case name, as it appears in `/events` and in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            EventKind::FrameLost => "frame_lost",
            EventKind::CornerVisibility => "corner_visibility",
            EventKind::SetpointChange => "setpoint_change",
            EventKind::Saturation => "saturation",
            EventKind::LawHold => "law_hold",
            EventKind::LimitHit => "limit_hit",
            EventKind::Status => "status",
        }
    }

    /// The kind of an `/events` name, or None for a name this build does not know.
    pub fn from_name(name: &str) -> Option<EventKind> {
        EventKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

impl Serialize for EventKind {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for EventKind {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        EventKind::from_name(&name)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown event kind {name:?}")))
    }
}

/// The schema of an event kind: one of [`EventKind::ALL`], by [`EventKind::as_str`].
fn event_kind_schema(_: &mut SchemaGenerator) -> Schema {
    json_schema!({ "type": "string", "enum": EventKind::ALL.map(EventKind::as_str) })
}

/// `/events`: one event of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.Event")]
pub struct Event {
    /// Simulated time (s).
    pub t: f64,
    /// Kind (snake case: `frame_lost`, `corner_visibility`, `setpoint_change`, …).
    #[schemars(schema_with = "event_kind_schema")]
    pub kind: EventKind,
    /// Words for a person.
    pub detail: String,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Error below tolerance and staying there.
    Converged,
    /// Time ran out.
    NotConverged,
    /// The law's joint reference vanished while the error stayed above tolerance.
    LocalMinimum,
    /// Non-finite values, sustained torque saturation, or a limit crossed.
    Diverged,
}

impl Status {
    /// The §11 name.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::NotConverged => "not_converged",
            Status::LocalMinimum => "local_minimum",
            Status::Diverged => "diverged",
        }
    }
}

/// One goal the run servoes to.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// From this time on (s).
    pub from_t: f64,
    /// Name of the endpoint.
    pub name: String,
    /// True marker pose of the goal.
    pub base_from_marker: Isometry3<f64>,
    /// True pixels of the goal, left camera.
    pub left_px: [Vector2<f64>; 4],
    /// True pixels of the goal, right camera.
    pub right_px: [Vector2<f64>; 4],
}

/// Everything one run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Law name.
    pub law: String,
    /// Variant name (`nominal`, `literal`, `consistent`, or the law setting).
    pub variant: String,
    /// The goals, in time order.
    pub goals: Vec<Goal>,
    /// Recorded samples.
    pub samples: Vec<Sample>,
    /// Where the rig was carried: eye-to-hand (each sample's `base_from_marker` is the
    /// marker's) or eye-in-hand (it is the left camera's, and the marker stayed where this
    /// says). Read back from a recording by its `/camera/left/marker_pose` channel.
    pub mount: crate::vision::RigMount,
    /// Events in time order.
    pub events: Vec<Event>,
    /// Why the run was stopped early (status `diverged`); None when it ran its full time.
    pub stop: Option<Stop>,
    /// Law-hold time (s): how long the law could not be evaluated.
    pub hold_s: f64,
    /// The adaptive controller's parameter estimate θ̂ when the run ended (link inertials,
    /// then armatures: [`crate::robot::N_PARAMS`] values); empty when read back
    /// from a recording.
    pub theta_hat: Vec<f64>,
    /// The online camera estimate at each sample; empty when online calibration is off.
    pub calibration: Vec<EstimateSample>,
    /// With a moving target: the target at each sample (the same length as `samples`);
    /// empty otherwise.
    pub target: Vec<TargetSample>,
    /// The constraints the safety fields measure, in reading order; empty without any.
    pub constraint_names: Vec<String>,
    /// With safety fields: every constraint's margin at each sample (the same length as
    /// `samples`); empty otherwise.
    pub constraints: Vec<ConstraintSample>,
    /// Each world effect's channel and metrics ([`crate::effect`]), in the scenario's
    /// order; empty without any.
    pub effects: Vec<EffectTrack>,
    /// In images mode, every `[record] image_every`th camera frame with what the detector
    /// found in it, in time order; empty in points mode and when read back from a recording.
    pub frames: Vec<RecordedFrame>,
    /// In images mode, the detector's corners against the truth over every exposure; None in
    /// points mode and when read back from a recording.
    pub detector: Option<super::detector_tally::DetectorTally>,
}

/// One camera frame of images mode kept for the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedFrame {
    /// Its exposure's instant (s).
    pub t: f64,
    /// Both cameras' images and the corners detected in them (as the lens put them).
    pub frame: crate::imaging::ImageFrame,
}

/// The constraints at one recorded instant, in [`Trajectory::constraint_names`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintSample {
    /// Each constraint's margin (m; rad for the singularity): below zero a violation.
    pub margins: Vec<f64>,
    /// Whether each field acts (enabled and inside its influence distance).
    pub active: Vec<bool>,
}

/// A moving target at one recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSample {
    /// The pose the person means (the scripted path, no tremor), base frame.
    pub intended: Isometry3<f64>,
    /// The pose the hand really holds (with tremor), base frame.
    pub held: Isometry3<f64>,
    /// True pixels of the intended pose, left camera.
    pub intended_left_px: [Option<Vector2<f64>>; 4],
    /// True pixels of the intended pose, right camera.
    pub intended_right_px: [Option<Vector2<f64>>; 4],
    /// The desired pixels the law was given (filtered; 16 coordinates, left then right).
    pub desired_px: Vec<f64>,
    /// Whether the last exposure detected the target (false: the last detection is held).
    pub detected: bool,
    /// Whether the sample is in the window the tracking errors are reported over.
    pub in_window: bool,
}

impl Trajectory {
    /// Index of the goal in force at time `t` (s): the last one started at or before it, or
    /// the first for a time before every goal.
    pub fn goal_index_at(&self, t: f64) -> usize {
        self.goals.iter().rposition(|g| g.from_t <= t).unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_event_kind_is_listed_once_and_an_event_reads_back_from_its_json() {
        for (i, kind) in EventKind::ALL.iter().enumerate() {
            // A new variant does not compile until this match names it, and then fails here
            // until ALL lists it in its place.
            let declared = match kind {
                EventKind::FrameLost => 0,
                EventKind::CornerVisibility => 1,
                EventKind::SetpointChange => 2,
                EventKind::Saturation => 3,
                EventKind::LawHold => 4,
                EventKind::LimitHit => 5,
                EventKind::Status => 6,
            };
            assert_eq!(declared, i, "{kind:?}");
            assert_eq!(serde_json::to_value(kind).unwrap(), serde_json::json!(kind.as_str()));
            assert_eq!(serde_json::from_value::<EventKind>(serde_json::json!(kind.as_str())).unwrap(), *kind);
        }
        assert!(serde_json::from_value::<EventKind>(serde_json::json!("frame_found")).is_err());
        let event = Event { t: 0.25, kind: EventKind::LimitHit, detail: "joint 3".into() };
        let json = serde_json::to_string(&event).unwrap();
        assert_eq!(json, r#"{"t":0.25,"kind":"limit_hit","detail":"joint 3"}"#);
        assert_eq!(serde_json::from_str::<Event>(&json).unwrap(), event);
    }
}
