//! The marker frame as the controller's model has it and as the plant's has it: the two
//! places the loop turns joint angles into a marker pose.

use nalgebra::{Isometry3, Matrix6};

use super::setup::RunSetup;
use crate::error::{Error, Result};
use crate::robot::FixedFrame;
use crate::robot::{frame_jacobian, frame_pose, link_poses};
use crate::robot::{JointVector, RobotModel};

/// The marker frame in the controller's model and in the plant's.
#[derive(Debug, Clone)]
pub struct Markers {
    /// In the controller's model (what the law and the online calibration compute with).
    pub model: FixedFrame,
    /// In the plant's model (the truth: what the cameras see and the log records).
    pub plant: FixedFrame,
}

fn marker_frame(model: &RobotModel, whose: &str) -> Result<FixedFrame> {
    model
        .frame("marker")
        .cloned()
        .ok_or_else(|| Error::Numerical { what: whose.into(), reason: "no marker frame".into() })
}

impl Markers {
    /// Both marker frames of `run`; an error naming the model without one.
    pub fn of(run: &RunSetup) -> Result<Markers> {
        Ok(Markers {
            model: marker_frame(&run.controller_model, "controller model")?,
            plant: marker_frame(&run.plant_model, "plant model")?,
        })
    }

    /// The true marker pose at `q` (the plant's model), base frame.
    pub fn true_pose(&self, run: &RunSetup, q: &JointVector) -> Isometry3<f64> {
        frame_pose(&link_poses(&run.plant_model, q), &self.plant)
    }

    /// The controller's marker Jacobian J(q), [v; ω] of the marker centre in the base frame.
    pub fn model_jacobian(&self, run: &RunSetup, q: &JointVector) -> Matrix6<f64> {
        let model = &run.controller_model;
        frame_jacobian(model, &link_poses(model, q), &self.model)
    }
}
