//! The disturbance as a runtime object: when it acts, and the joint torques it exerts.

use std::collections::BTreeMap;

use nalgebra::Vector3;
use serde_json::Value;

use super::message::{DisturbanceMsg, SCHEMA, TOPIC};
use super::metric::{peak_error_px, METRICS};
use crate::effect::{Effect, RunView, WorldInstant};
use crate::robot::FixedFrame;
use crate::robot::{frame_jacobian, link_poses};
use crate::robot::{JointVector, RobotModel};
use crate::schema::schema_of;
use crate::wire::Vector3Msg;

/// A constant force on the marker's origin over [`start_s`, `end_s`), built once by `plan`.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    /// The force in the base frame (N).
    pub force_n: Vector3<f64>,
    /// Onset (s).
    pub start_s: f64,
    /// End, exclusive (s).
    pub end_s: f64,
    /// The marker frame in the plant's model, where the force acts.
    pub frame: FixedFrame,
}

impl Disturbance {
    /// The force `force_n` (N, base frame) over [`start_s`, `start_s + duration_s`) on the
    /// marker frame of the plant's `model`; None when the model has no marker frame.
    pub fn new(force_n: [f64; 3], start_s: f64, duration_s: f64, model: &RobotModel) -> Option<Disturbance> {
        Some(Disturbance {
            force_n: Vector3::from(force_n),
            start_s,
            end_s: start_s + duration_s,
            frame: model.frame("marker")?.clone(),
        })
    }

    /// Whether the force acts at `t`.
    pub fn active(&self, t: f64) -> bool {
        t >= self.start_s && t < self.end_s
    }

    /// The joint torques at `t` and `q` (the plant's model); None outside the window, so the
    /// plant then steps exactly as without a disturbance.
    pub fn joint_torques(&self, model: &RobotModel, q: &JointVector, t: f64) -> Option<JointVector> {
        self.active(t).then(|| joint_torques(model, q, &self.frame, &self.force_n))
    }
}

impl Effect for Disturbance {
    fn topic(&self) -> &'static str {
        TOPIC
    }

    fn schema(&self) -> (&'static str, Value) {
        (SCHEMA, schema_of::<DisturbanceMsg>())
    }

    fn joint_torques(&self, at: &WorldInstant) -> Option<JointVector> {
        Disturbance::joint_torques(self, at.model, at.q, at.t)
    }

    fn acts_until(&self) -> f64 {
        self.end_s
    }

    fn message(&self, at: &WorldInstant) -> Value {
        let tau = self.joint_torques(at.model, at.q, at.t);
        let force = if tau.is_some() { self.force_n } else { Vector3::zeros() };
        let msg = DisturbanceMsg {
            t: at.t,
            active: tau.is_some(),
            force_n: Vector3Msg::from(&force),
            tau_ext_nm: tau.unwrap_or_else(JointVector::zeros).into(),
        };
        serde_json::to_value(msg).expect("a disturbance message serializes")
    }

    fn metrics(&self, run: &RunView) -> BTreeMap<String, Option<f64>> {
        BTreeMap::from([(METRICS[0].to_string(), peak_error_px(run, self.start_s))])
    }
}

/// τ = J_p(q)ᵀ F: the generalized force of a force `f` (base frame) at the origin of `frame`,
/// J_p the translational rows (0..3, linear velocity) of the frame's geometric Jacobian — by
/// virtual work, τ·δq = F·δp.
pub fn joint_torques(
    model: &RobotModel,
    q: &JointVector,
    frame: &FixedFrame,
    f: &Vector3<f64>,
) -> JointVector {
    let j = frame_jacobian(model, &link_poses(model, q), frame);
    j.fixed_rows::<3>(0).transpose() * f
}
