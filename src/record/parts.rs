//! A recording's messages as they are read, channel by channel, and the trajectory they make.

use nalgebra::{DVector, Vector2, Vector6};

use super::foxglove::PoseInFrame;
use super::messages::{ControllerMsg, JointStateMsg, LawErrorMsg, LawOutputMsg, MarkerPoseMsg};
use super::safety_messages::ConstraintsMsg;
use super::target_messages::{target_sample, TargetFeaturesMsg};
use crate::calibration::EstimateSample;
use crate::effect::EffectTrack;
use crate::robot::JointVector;
use crate::sim::TargetSample;
use crate::sim::{Event, Goal, Sample, Stop, Trajectory};

/// The messages read so far, in file order per channel.
#[derive(Debug, Default)]
pub struct Parts {
    /// `/joint_state`.
    pub joints: Vec<JointStateMsg>,
    /// `/marker/pose`.
    pub poses: Vec<MarkerPoseMsg>,
    /// `/camera/left/features`, as pixels.
    pub left: Vec<[Option<Vector2<f64>>; 4]>,
    /// `/camera/right/features`, as pixels.
    pub right: Vec<[Option<Vector2<f64>>; 4]>,
    /// `/law/error`.
    pub errors: Vec<LawErrorMsg>,
    /// `/law/output`.
    pub outputs: Vec<LawOutputMsg>,
    /// `/controller`.
    pub controller: Vec<ControllerMsg>,
    /// `/goal`, as goals.
    pub goals: Vec<Goal>,
    /// `/events`.
    pub events: Vec<Event>,
    /// `/target/pose`.
    pub held: Vec<PoseInFrame>,
    /// `/target/intended_pose`.
    pub intended: Vec<PoseInFrame>,
    /// `/target/features`.
    pub target_features: Vec<TargetFeaturesMsg>,
    /// `/calibration/condition`.
    pub estimates: Vec<EstimateSample>,
    /// `/constraints`.
    pub constraints: Vec<ConstraintsMsg>,
    /// `/camera/left/marker_pose` (eye-in-hand runs).
    pub camera_marker: Vec<PoseInFrame>,
    /// Each world effect's channel (a topic the channel table does not know, marked as a
    /// effect's by the writer), in the order its first message came.
    pub effects: Vec<EffectTrack>,
    /// The left camera's image size [width, height] (px), from its last calibration message.
    pub image_size_px: Option<[f64; 2]>,
}

impl Parts {
    /// Take one message of a world effect's channel `topic` (schema `schema_name`,
    /// document `schema`).
    pub fn effect_message(
        &mut self,
        topic: &str,
        schema: Option<(&str, &[u8])>,
        data: &[u8],
    ) -> serde_json::Result<()> {
        let message: serde_json::Value = serde_json::from_slice(data)?;
        let i = match self.effects.iter().position(|f| f.topic == topic) {
            Some(i) => i,
            None => {
                let (name, doc) = schema.unwrap_or(("", b"null"));
                let schema = serde_json::from_slice(doc)?;
                let track = EffectTrack {
                    topic: topic.to_string(),
                    schema_name: name.to_string(),
                    schema,
                    ..EffectTrack::default()
                };
                self.effects.push(track);
                self.effects.len() - 1
            }
        };
        self.effects[i].messages.push(message);
        Ok(())
    }

    /// The trajectory the messages were written from, named `law` and `variant`, stopped by
    /// `stop`; Err with the reason when the channels disagree.
    pub fn trajectory(self, law: String, variant: String, stop: Option<Stop>) -> Result<Trajectory, String> {
        let samples = self.samples()?;
        let target = target_samples(samples.len(), &self.held, &self.intended, &self.target_features)?;
        Ok(Trajectory {
            law,
            variant,
            goals: self.goals,
            mount: mount_of(&samples, &self.camera_marker),
            samples,
            events: self.events,
            stop,
            hold_s: 0.0,
            theta_hat: Vec::new(),
            target,
            constraint_names: self
                .constraints
                .first()
                .map(|c| c.constraints.iter().map(|x| x.name.clone()).collect())
                .unwrap_or_default(),
            constraints: self.constraints.iter().map(ConstraintsMsg::sample).collect(),
            calibration: self.estimates,
            effects: self.effects,
            frames: Vec::new(),
            detector: None,
        })
    }

    /// The samples of the seven per-sample channels, which must have one message per sample
    /// each, as must every world effect's channel.
    fn samples(&self) -> Result<Vec<Sample>, String> {
        let n = self.joints.len();
        let lengths = [
            ("/marker/pose", self.poses.len()),
            ("/camera/left/features", self.left.len()),
            ("/camera/right/features", self.right.len()),
            ("/law/error", self.errors.len()),
            ("/law/output", self.outputs.len()),
            ("/controller", self.controller.len()),
        ];
        let effects = self.effects.iter().map(|f| (f.topic.as_str(), f.messages.len()));
        if let Some((topic, len)) = lengths.into_iter().chain(effects).find(|(_, len)| *len != n) {
            return Err(format!("{topic} has {len} messages but /joint_state has {n}"));
        }
        if self.poses.iter().zip(&self.joints).any(|(p, j)| p.t != j.t) {
            return Err("/marker/pose and /joint_state have different times".into());
        }
        Ok((0..n).map(|k| self.sample(k)).collect())
    }

    /// Sample number `k`, from its seven messages.
    fn sample(&self, k: usize) -> Sample {
        let (j, p, le, lo, c) =
            (&self.joints[k], &self.poses[k], &self.errors[k], &self.outputs[k], &self.controller[k]);
        let o = p.orientation;
        let pose = super::messages::PoseMsg { position: p.position, orientation: o };
        Sample {
            t: j.t,
            q: JointVector::from(j.q),
            qd: JointVector::from(j.qd),
            tau: JointVector::from(j.tau),
            tau_command: JointVector::from(j.tau_command),
            base_from_marker: pose.to_isometry(),
            left_px: self.left[k],
            right_px: self.right[k],
            s: DVector::from_vec(le.s.clone()),
            e: DVector::from_vec(le.e.clone()),
            estimate_error_px: le.estimate_error_px,
            qd_r: JointVector::from(lo.qd_r),
            xdot_r: DVector::from_vec(lo.xdot_r.clone()),
            twist: Vector6::from(lo.twist),
            s_norm: c.s_norm,
            command_ratio: lo.command_ratio,
            s_q_norm: c.s_q_norm,
            theta_drift: c.theta_drift,
            goal: c.goal,
        }
    }
}

/// The target samples of a recording with a moving target (its three channels, one message
/// per sample each); none for a recording without.
fn target_samples(
    n: usize,
    held: &[PoseInFrame],
    intended: &[PoseInFrame],
    features: &[TargetFeaturesMsg],
) -> Result<Vec<TargetSample>, String> {
    if held.is_empty() && intended.is_empty() && features.is_empty() {
        return Ok(Vec::new());
    }
    if held.len() != n || intended.len() != n || features.len() != n {
        return Err(format!(
            "/target/* have {}, {} and {} messages but /joint_state has {n}",
            held.len(),
            intended.len(),
            features.len()
        ));
    }
    Ok(held.iter().zip(intended).zip(features).map(|((h, i), f)| target_sample(h, i, f)).collect())
}

/// The mount a recording was made with: eye-in-hand when it has the left camera's view of the
/// marker, the marker then fixed where the first sample's camera saw it (the rig's frame is
/// the left camera's: base_from_marker = base_from_camera · cMo).
fn mount_of(samples: &[Sample], camera_marker: &[PoseInFrame]) -> crate::vision::RigMount {
    match (samples.first(), camera_marker.first()) {
        (Some(s), Some(c)) => {
            crate::vision::RigMount::EyeInHand { base_from_marker: s.base_from_marker * c.pose.to_isometry() }
        }
        _ => crate::vision::RigMount::EyeToHand,
    }
}
