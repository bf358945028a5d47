//! Joint friction written linearly in its parameters, the Slotine–Li regressor's friction
//! columns: τ_f = Y_f(v)·θ_f with
//!
//! ```text
//! θ_f    = [b_1 … b_6, F_c1 … F_c6]
//! Y_f(v) = [diag(v) | diag(tanh(v/ε))]
//! ```
//!
//! b the viscous coefficients (N·m·s/rad), F_c the Coulomb levels (N·m), ε the smoothing
//! velocity; the same smoothed Coulomb term as the plant's ([`smoothed_sign`]). Y_f is
//! diagonal per column block, so Y_f·θ and Y_fᵀ·s are O(n) and Y_f itself is only built for
//! tests.

use nalgebra::SVector;

use super::model::{RobotModel, DOF};
use super::JointVector;

/// Number of friction parameters: a viscous coefficient and a Coulomb level per joint.
pub const N_FRICTION: usize = 2 * DOF;

/// A vector of friction parameters θ_f (or a covector on them, such as Y_fᵀ·s).
pub type FrictionParameters = SVector<f64, N_FRICTION>;

/// Index in θ_f of joint i's viscous coefficient.
pub const fn viscous_index(i: usize) -> usize {
    i
}

/// Index in θ_f of joint i's Coulomb level.
pub const fn coulomb_index(i: usize) -> usize {
    DOF + i
}

/// tanh(v/ε), the smoothed sign of a joint velocity that multiplies the Coulomb level, here
/// and in the plant.
pub fn smoothed_sign(v: f64, smoothing: f64) -> f64 {
    (v / smoothing).tanh()
}

/// Y_f(v)·θ_f (N·m) and Y_f(v)ᵀ·s, without Y_f.
pub fn friction_products(
    v: &JointVector,
    smoothing: f64,
    theta: &FrictionParameters,
    s: &JointVector,
) -> (JointVector, FrictionParameters) {
    let mut y_theta = JointVector::zeros();
    let mut yt_s = FrictionParameters::zeros();
    for i in 0..DOF {
        let sign = smoothed_sign(v[i], smoothing);
        y_theta[i] = theta[viscous_index(i)] * v[i] + theta[coulomb_index(i)] * sign;
        yt_s[viscous_index(i)] = v[i] * s[i];
        yt_s[coulomb_index(i)] = sign * s[i];
    }
    (y_theta, yt_s)
}

/// The friction parameters `model` reads from its URDF (`<dynamics damping friction>`).
pub fn model_friction(model: &RobotModel) -> FrictionParameters {
    FrictionParameters::from_fn(
        |k, _| {
            if k < DOF {
                model.joints[k].viscous
            } else {
                model.joints[k - DOF].coulomb
            }
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 6×12 friction regressor, built whole: the reference the products are checked by.
    type FrictionRegressor = nalgebra::SMatrix<f64, DOF, N_FRICTION>;

    /// Y_f(v) for joint velocities `v` and smoothing velocity `smoothing` (rad/s).
    fn friction_regressor(v: &JointVector, smoothing: f64) -> FrictionRegressor {
        let mut y = FrictionRegressor::zeros();
        for i in 0..DOF {
            y[(i, viscous_index(i))] = v[i];
            y[(i, coulomb_index(i))] = smoothed_sign(v[i], smoothing);
        }
        y
    }
    use crate::rng::Rng;

    fn joint_vector(rng: &mut Rng, scale: f64) -> JointVector {
        JointVector::from_fn(|_, _| scale * (2.0 * rng.uniform() - 1.0))
    }

    #[test]
    fn products_equal_the_regressor_times_theta_and_transposed_times_s() {
        let mut rng = Rng::seeded(35);
        for case in 0..32 {
            let v = joint_vector(&mut rng, 0.05);
            let s = joint_vector(&mut rng, 1.0);
            let theta = FrictionParameters::from_fn(|_, _| 5.0 * rng.uniform());
            let y = friction_regressor(&v, 0.01);
            let (y_theta, yt_s) = friction_products(&v, 0.01, &theta, &s);
            assert!((y_theta - y * theta).amax() < 1e-12, "case {case}");
            assert!((yt_s - y.transpose() * s).amax() < 1e-12, "case {case}");
        }
    }

    #[test]
    fn yt_s_is_the_power_derivative_of_y_theta() {
        // A finite difference in θ_f checks the sign and the joint of every column.
        let mut rng = Rng::seeded(36);
        let (v, s) = (joint_vector(&mut rng, 0.03), joint_vector(&mut rng, 1.0));
        let theta = FrictionParameters::from_fn(|_, _| rng.uniform());
        let (_, yt_s) = friction_products(&v, 0.01, &theta, &s);
        let power = |t: &FrictionParameters| s.dot(&friction_products(&v, 0.01, t, &s).0);
        for k in 0..N_FRICTION {
            let step = FrictionParameters::ith(k, 1e-3);
            let fd = (power(&(theta + step)) - power(&(theta - step))) / 2e-3;
            assert!((fd - yt_s[k]).abs() < 1e-9, "parameter {k}: {} vs {fd}", yt_s[k]);
        }
    }

    #[test]
    fn friction_opposes_motion_and_its_slope_at_rest_is_b_plus_fc_over_eps() {
        // τ_f is the torque friction takes from the drive: the same sign as v, and near rest
        // the smoothed Coulomb term is a damper of F_c/ε.
        let theta = FrictionParameters::from_fn(|k, _| if k < DOF { 0.5 } else { 2.0 });
        let eps = 0.01;
        for v in [1e-4, 0.004, 0.2, 3.0] {
            let (plus, _) = friction_products(&JointVector::repeat(v), eps, &theta, &JointVector::zeros());
            let (minus, _) = friction_products(&JointVector::repeat(-v), eps, &theta, &JointVector::zeros());
            assert!(plus.iter().all(|t| *t > 0.0) && (plus + minus).amax() < 1e-12);
        }
        let h = 1e-7;
        let (up, _) = friction_products(&JointVector::repeat(h), eps, &theta, &JointVector::zeros());
        let slope = up[0] / h;
        assert!((slope - (0.5 + 2.0 / eps)).abs() < 1e-3, "slope {slope}");
    }
}
