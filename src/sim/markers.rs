//! The arm's moving frame as the controller's model has it and as the plant's has it: the
//! places the loop turns joint angles into what the rig sees. Eye-to-hand, that frame is the
//! marker's and the rig's frame is the base; eye-in-hand, it is the left camera's, which is
//! also the rig's frame, and the marker is fixed in the base ([`RigMount`]).

use nalgebra::{Isometry3, Matrix3, Matrix6};

use super::setup::RunSetup;
use crate::error::{Error, Result};
use crate::robot::FixedFrame;
use crate::robot::{frame_jacobian, frame_pose, link_poses};
use crate::robot::{JointVector, RobotModel};
use crate::vision::RigMount;

/// The moving frame in the controller's model and in the plant's.
#[derive(Debug, Clone)]
pub struct Markers {
    /// In the controller's model (what the law and the online calibration compute with).
    pub model: FixedFrame,
    /// In the plant's model (the truth: what the cameras see and the log records).
    pub plant: FixedFrame,
    /// What the rig's frame is and where the marker sits.
    pub mount: RigMount,
}

fn body_frame(model: &RobotModel, name: &str, whose: &str) -> Result<FixedFrame> {
    model
        .frame(name)
        .cloned()
        .ok_or_else(|| Error::Numerical { what: whose.into(), reason: format!("no {name} frame") })
}

impl Markers {
    /// Both moving frames of `run`; an error naming the model without one.
    pub fn of(run: &RunSetup) -> Result<Markers> {
        let name = run.mount.body_frame();
        Ok(Markers {
            model: body_frame(&run.controller_model, name, "controller model")?,
            plant: body_frame(&run.plant_model, name, "plant model")?,
            mount: run.mount,
        })
    }

    /// The true marker pose at `q` (the plant's model) in the rig's frame: the base frame
    /// (eye-to-hand) or the true left camera's (eye-in-hand).
    pub fn true_pose(&self, run: &RunSetup, q: &JointVector) -> Isometry3<f64> {
        self.mount.rig_from_marker(&frame_pose(&link_poses(&run.plant_model, q), &self.plant))
    }

    /// The controller's Jacobian of the marker's twist V = [v; ω] (its centre's velocity and
    /// its angular velocity) in the rig's frame, the twist the laws' J_img is taken against.
    /// Eye-to-hand: the marker frame's Jacobian J(q) in the base frame. Eye-in-hand: the
    /// marker is still and the camera moves, so with the camera's twist v_c = [Rᵀ ċ; Rᵀ ω_c]
    /// (R = R_b^c, c its centre; J_c(q) = ∂[ċ; ω_c]/∂q̇) and m the marker centre in the
    /// camera (as the model places it), V = −[I, −[m]×; 0, I]·v_c.
    pub fn model_jacobian(&self, run: &RunSetup, q: &JointVector) -> Matrix6<f64> {
        let model = &run.controller_model;
        let poses = link_poses(model, q);
        let jacobian = frame_jacobian(model, &poses, &self.model);
        let RigMount::EyeInHand { .. } = self.mount else { return jacobian };
        let base_from_camera = frame_pose(&poses, &self.model);
        let m = self.mount.rig_from_marker(&base_from_camera).translation.vector;
        eye_in_hand_jacobian(&base_from_camera.rotation.to_rotation_matrix().into_inner(), &m, &jacobian)
    }
}

/// V = −[I, −[m]×; 0, I]·diag(Rᵀ, Rᵀ)·J_c: the still marker's twist about its centre `m`
/// (camera frame) seen from a camera whose base-frame rotation is `r` and whose twist
/// Jacobian in the base frame is `j_c`.
pub fn eye_in_hand_jacobian(
    r: &Matrix3<f64>,
    m: &nalgebra::Vector3<f64>,
    j_c: &Matrix6<f64>,
) -> Matrix6<f64> {
    let mut to_camera = Matrix6::zeros();
    to_camera.fixed_view_mut::<3, 3>(0, 0).copy_from(&r.transpose());
    to_camera.fixed_view_mut::<3, 3>(3, 3).copy_from(&r.transpose());
    let mut lever = -Matrix6::identity();
    lever.fixed_view_mut::<3, 3>(0, 3).copy_from(&m.cross_matrix());
    lever * to_camera * j_c
}
