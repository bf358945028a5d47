//! The dynamics written linearly in the standard inertial parameters: τ = Y·θ.
//!
//! θ stacks, for each of the six links, [m, m·c, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] with the
//! inertia about the link-frame origin ([`crate::robot::Inertial::parameters`]), then the six
//! joints' armatures (reflected rotor inertias, whose column is q̈_r,i on row i). The
//! Slotine–Li regressor Y(q, q̇, q̇_r, q̈_r) gives M q̈_r + C(q, q̇) q̇_r + g(q) with the same
//! skew-consistent C as [`crate::robot::dynamics::rnea_reference`].

use nalgebra::{SMatrix, SVector};

use super::dynamics::forward_pass;
use super::model::{RobotModel, DOF};
use super::spatial::{Force, Motion, SpatialInertia};
use super::JointVector;

/// Number of dynamic parameters: 10 inertial parameters per link and one armature per joint.
pub const N_PARAMS: usize = 11 * DOF;

/// Index in θ of joint i's armature.
pub const fn armature_index(i: usize) -> usize {
    10 * DOF + i
}

/// The 6×66 regressor matrix.
pub type Regressor = SMatrix<f64, DOF, N_PARAMS>;

/// A vector of inertial parameters (or of a covector on them, such as Yᵀ·s).
pub type ParameterVector = SVector<f64, N_PARAMS>;

/// The two products of the regressor an adaptive controller needs, without Y itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressorProducts {
    /// Y·θ (N·m): the feed-forward torque for the parameters θ.
    pub y_theta: JointVector,
    /// Yᵀ·s: the adaptation direction for the joint-space vector s.
    pub yt_s: ParameterVector,
}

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
        y[(i, armature_index(i))] = qdd_ref[i];
    }
    y
}

/// Y·θ and Yᵀ·s in O(n), for the same arguments as [`regressor`].
///
/// Link i's block of Y is A_i = K(a_r + v×v_r) + v ×* K(v_r), carried to the joints by the
/// backward pass. So Y·θ is one Newton–Euler backward pass with the inertias G(θ_i), and by
/// power duality (Yᵀ s)_i = A_iᵀ u_i, where u_i is the link twist the joint rates s would
/// give (propagated outward like a velocity); with u·(v ×* f) = −(v × u)·f this is
/// K(a_r + v×v_r)ᵀ u_i − K(v_r)ᵀ (v × u_i).
pub fn regressor_products(
    model: &RobotModel,
    q: &JointVector,
    qd: &JointVector,
    qd_ref: &JointVector,
    qdd_ref: &JointVector,
    theta: &ParameterVector,
    s: &JointVector,
) -> RegressorProducts {
    let fp = forward_pass(model, q, qd, qd_ref, qdd_ref, true);
    let mut yt_s = ParameterVector::zeros();
    let mut wrench = [Force::default(); DOF];
    let mut u = Motion::default();
    for i in 0..DOF {
        let (v, v_r) = (fp.vel[i], fp.vel_ref[i]);
        let a = fp.acc_ref[i] + v.cross(&v_r);
        u = u.to_child(&fp.parent_from[i]) + Motion::angular(&model.joints[i].axis, s[i]);
        let g = SpatialInertia::from_parameters(&theta.as_slice()[10 * i..10 * i + 10]);
        wrench[i] = g.apply(&a) + v.cross_force(&g.apply(&v_r));
        let direct = SpatialInertia::parameter_power_gradient(&a, &u);
        let carried = SpatialInertia::parameter_power_gradient(&v_r, &v.cross(&u));
        for k in 0..10 {
            yt_s[10 * i + k] = direct[k] - carried[k];
        }
        yt_s[armature_index(i)] = qdd_ref[i] * s[i];
    }
    let mut y_theta = JointVector::zeros();
    let mut carried = Force::default();
    for i in (0..DOF).rev() {
        let total = wrench[i] + carried;
        y_theta[i] = model.joints[i].axis.dot(&total.n) + theta[armature_index(i)] * qdd_ref[i];
        carried = total.to_parent(&fp.parent_from[i]);
    }
    RegressorProducts { y_theta, yt_s }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::rng::Rng;
    use crate::robot::dynamics::{coriolis_matrix, gravity_torque, mass_matrix, rnea_reference};

    fn model() -> RobotModel {
        RobotModel::from_urdf_file(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/tx90.urdf")))
            .expect("the shipped URDF loads")
    }

    fn joint_vector(rng: &mut Rng, scale: f64) -> JointVector {
        JointVector::from_fn(|_, _| scale * (2.0 * rng.uniform() - 1.0))
    }

    fn relative_error<const R: usize>(got: &SVector<f64, R>, expected: &SVector<f64, R>) -> f64 {
        (got - expected).norm() / expected.norm().max(1e-300)
    }

    #[test]
    fn products_equal_the_full_regressor_times_theta_and_transposed_times_s() {
        let m = model();
        let nominal: ParameterVector = SVector::from_iterator(m.parameters().iter().copied());
        let mut rng = Rng::seeded(2024);
        for case in 0..32 {
            let (q, qd) = (joint_vector(&mut rng, 2.5), joint_vector(&mut rng, 2.0));
            let (qd_r, qdd_r, s) =
                (joint_vector(&mut rng, 2.0), joint_vector(&mut rng, 5.0), joint_vector(&mut rng, 1.0));
            // An estimate away from the truth, as θ̂ is during adaptation.
            let theta = nominal.map(|p| p * (1.0 + 0.5 * (2.0 * rng.uniform() - 1.0)));
            let y = regressor(&m, &q, &qd, &qd_r, &qdd_r);
            let got = regressor_products(&m, &q, &qd, &qd_r, &qdd_r, &theta, &s);
            let (e_theta, e_s) =
                (relative_error(&got.y_theta, &(y * theta)), relative_error(&got.yt_s, &(y.transpose() * s)));
            assert!(e_theta < 1e-10, "case {case}: Y·θ off by {e_theta:e} (relative)");
            assert!(e_s < 1e-10, "case {case}: Yᵀ·s off by {e_s:e} (relative)");
        }
    }

    #[test]
    fn y_theta_with_the_true_parameters_is_the_reference_inverse_dynamics() {
        let m = model();
        let theta: ParameterVector = SVector::from_iterator(m.parameters().iter().copied());
        let mut rng = Rng::seeded(7);
        for case in 0..20 {
            let (q, qd) = (joint_vector(&mut rng, 2.5), joint_vector(&mut rng, 2.0));
            let (qd_r, qdd_r) = (joint_vector(&mut rng, 2.0), joint_vector(&mut rng, 5.0));
            let got = regressor_products(&m, &q, &qd, &qd_r, &qdd_r, &theta, &JointVector::zeros()).y_theta;
            let rnea = rnea_reference(&m, &q, &qd, &qd_r, &qdd_r, true);
            let matrices =
                mass_matrix(&m, &q) * qdd_r + coriolis_matrix(&m, &q, &qd) * qd_r + gravity_torque(&m, &q);
            assert!(relative_error(&got, &rnea) < 1e-10, "case {case}: {got} vs RNEA {rnea}");
            assert!(
                relative_error(&got, &matrices) < 1e-9,
                "case {case}: {got} vs M q̈_r + C q̇_r + g {matrices}"
            );
        }
    }

    #[test]
    fn yt_s_is_the_power_derivative_of_y_theta() {
        // sᵀ(Y·θ) is linear in θ with gradient Yᵀ·s: a finite difference in θ, independent of
        // the duality argument, checks the sign and frame of every entry.
        let m = model();
        let theta: ParameterVector = SVector::from_iterator(m.parameters().iter().copied());
        let mut rng = Rng::seeded(99);
        let (q, qd) = (joint_vector(&mut rng, 2.5), joint_vector(&mut rng, 2.0));
        let (qd_r, qdd_r, s) =
            (joint_vector(&mut rng, 2.0), joint_vector(&mut rng, 5.0), joint_vector(&mut rng, 1.0));
        let yt_s = regressor_products(&m, &q, &qd, &qd_r, &qdd_r, &theta, &s).yt_s;
        for k in 0..N_PARAMS {
            let step = ParameterVector::ith(k, 1.0);
            let power =
                |t: &ParameterVector| s.dot(&regressor_products(&m, &q, &qd, &qd_r, &qdd_r, t, &s).y_theta);
            let fd = (power(&(theta + step)) - power(&(theta - step))) / 2.0;
            assert!((fd - yt_s[k]).abs() < 1e-9 * (1.0 + fd.abs()), "parameter {k}: {} vs {fd}", yt_s[k]);
        }
    }
}
