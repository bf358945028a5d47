//! Fixtures shared by the behaviour tests.
#![allow(dead_code)]

use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use vs6d_sim::robot::kinematics::{frame_pose, link_poses};
use vs6d_sim::robot::{JointVector, RobotModel};
use vs6d_sim::vision::{cam_from_base_looking_at, Camera, StereoRig};

/// The shipped TX90 model.
pub fn model() -> RobotModel {
    RobotModel::from_urdf_file(Path::new("urdf/tx90.urdf")).expect("the shipped URDF loads")
}

/// A reference configuration with the marker well inside the workspace.
pub fn q_ref() -> JointVector {
    JointVector::new(0.2, 0.5, 1.3, 0.3, -0.6, 0.4)
}

/// True marker pose at q.
pub fn marker_pose(m: &RobotModel, q: &JointVector) -> Isometry3<f64> {
    frame_pose(&link_poses(m, q), m.frame("marker").expect("marker frame"))
}

/// A stereo rig facing the marker at `q_ref()` from 1.2 m along its normal, baseline 0.2 m.
pub fn facing_rig(m: &RobotModel) -> StereoRig {
    let pose = marker_pose(m, &q_ref());
    let c = pose.translation.vector;
    let n = pose.rotation * Vector3::z();
    let eye = c + n * 1.2;
    let left_pose = cam_from_base_looking_at(&eye, &c, &Vector3::z());
    let right_axis = left_pose.rotation.inverse() * Vector3::x();
    let right_pose = cam_from_base_looking_at(&(eye + right_axis * 0.2), &c, &Vector3::z());
    StereoRig {
        left: Camera::from_pose(800.0, 800.0, 320.0, 240.0, 640, 480, &left_pose),
        right: Camera::from_pose(800.0, 800.0, 320.0, 240.0, 640, 480, &right_pose),
    }
}
