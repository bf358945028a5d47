//! The dynamics written linearly in the standard inertial parameters: τ = Y·θ.
//!
//! θ stacks, for each of the six links, [m, m·c, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] with the
//! inertia about the link-frame origin ([`crate::robot::Inertial::parameters`]). The
//! Slotine–Li regressor Y(q, q̇, q̇_r, q̈_r) gives M q̈_r + C(q, q̇) q̇_r + g(q) with the same
//! skew-consistent C as [`crate::robot::dynamics::rnea_reference`].

use nalgebra::SMatrix;

use super::dynamics::forward_pass;
use super::model::{RobotModel, DOF};
use super::spatial::{Force, SpatialInertia};
use super::JointVector;

/// Number of inertial parameters (10 per link).
pub const N_PARAMS: usize = 10 * DOF;

/// The 6×60 regressor matrix.
pub type Regressor = SMatrix<f64, DOF, N_PARAMS>;

/// Y(q, q̇, q̇_r, q̈_r) with gravity, so that Y·θ = M q̈_r + C(q, q̇) q̇_r + g(q).
pub fn regressor(
    model: &RobotModel,
    q: &JointVector,
    qd: &JointVector,
    qd_ref: &JointVector,
    qdd_ref: &JointVector,
) -> Regressor {
    let fp = forward_pass(model, q, qd, qd_ref, qdd_ref, true);
    let mut y = Regressor::zeros();
    for i in 0..DOF {
        let (v, v_r, a_r) = (fp.vel[i], fp.vel_ref[i], fp.acc_ref[i]);
        let vxv_r = v.cross(&v_r);
        for k in 0..10 {
            let mut col: Force = SpatialInertia::parameter_column(&a_r, k)
                + SpatialInertia::parameter_column(&vxv_r, k)
                + v.cross_force(&SpatialInertia::parameter_column(&v_r, k));
            for j in (0..=i).rev() {
                y[(j, 10 * i + k)] = model.joints[j].axis.dot(&col.n);
                col = col.to_parent(&fp.parent_from[j]);
            }
        }
    }
    y
}
