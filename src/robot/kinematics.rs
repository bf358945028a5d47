//! Forward kinematics and geometric Jacobians in the base frame.

use nalgebra::{Isometry3, Point3, SMatrix, Translation3, UnitQuaternion, Vector3};

use super::model::{FixedFrame, RobotModel};
use super::JointVectorN;

/// A 6×N geometric Jacobian [v; ω] (for the TX90, N = 6: a `Matrix6`).
pub type FrameJacobian<const N: usize = { super::DOF }> = SMatrix<f64, 6, N>;

/// Pose of link `i`'s frame in its parent link's frame at joint angle `q_i`.
pub fn parent_from_link(model: &RobotModel, i: usize, q_i: f64) -> Isometry3<f64> {
    let j = &model.joints[i];
    j.parent_from_joint
        * Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&j.axis, q_i))
}

/// Poses of the N moving links in the base frame (`base_from_link_i`).
pub fn link_poses<const N: usize>(model: &RobotModel, q: &JointVectorN<N>) -> [Isometry3<f64>; N] {
    let mut poses = [Isometry3::identity(); N];
    let mut base_from = Isometry3::identity();
    for (i, pose) in poses.iter_mut().enumerate() {
        base_from *= parent_from_link(model, i, q[i]);
        *pose = base_from;
    }
    poses
}

/// Pose of a fixed frame in the base frame, given the link poses.
pub fn frame_pose<const N: usize>(poses: &[Isometry3<f64>; N], frame: &FixedFrame) -> Isometry3<f64> {
    poses[frame.link] * frame.link_from_frame
}

/// Geometric Jacobian [v; ω] (base frame) of the point `point_in_link` fixed to link `link`:
/// v is that point's velocity, ω the link's angular velocity.
pub fn jacobian_at<const N: usize>(
    model: &RobotModel,
    poses: &[Isometry3<f64>; N],
    link: usize,
    point_in_link: &Vector3<f64>,
) -> FrameJacobian<N> {
    let p = poses[link] * Point3::from(*point_in_link);
    let mut jac = FrameJacobian::<N>::zeros();
    for (i, pose) in poses.iter().enumerate().take(link + 1) {
        let z = pose.rotation * model.joints[i].axis.into_inner();
        let o = pose.translation.vector;
        let v = z.cross(&(p.coords - o));
        jac.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        jac.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
    }
    jac
}

/// Geometric Jacobian at the origin of a fixed frame.
pub fn frame_jacobian<const N: usize>(
    model: &RobotModel,
    poses: &[Isometry3<f64>; N],
    frame: &FixedFrame,
) -> FrameJacobian<N> {
    jacobian_at(model, poses, frame.link, &frame.link_from_frame.translation.vector)
}
