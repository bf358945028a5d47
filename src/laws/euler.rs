//! ZYX Euler angles θ = [α, β, γ] with R = Rz(γ)·Ry(β)·Rx(α), and eqs. (15)–(17).

use nalgebra::{Matrix3, Rotation3, Vector3};

/// θ = [α, β, γ] of a rotation (β in [−π/2, π/2]).
pub fn zyx_angles(r: &Rotation3<f64>) -> Vector3<f64> {
    let (roll, pitch, yaw) = r.euler_angles();
    Vector3::new(roll, pitch, yaw)
}

/// Eq. (16): T(θ) with ω = T(θ)·θ̇.
pub fn t_matrix(theta: &Vector3<f64>) -> Matrix3<f64> {
    let (sb, cb) = theta.y.sin_cos();
    let (sg, cg) = theta.z.sin_cos();
    Matrix3::new(cg * cb, -sg, 0.0, sg * cb, cg, 0.0, -sb, 0.0, 1.0)
}

/// Eq. (17): J_ω = T(θ)⁻¹, None at the representation singularity cos β = 0.
pub fn j_omega(theta: &Vector3<f64>) -> Option<Matrix3<f64>> {
    if theta.y.cos().abs() < 1e-6 {
        return None;
    }
    t_matrix(theta).try_inverse()
}

pub use crate::robot::wrap_angle;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn t_maps_euler_rates_to_angular_velocity(a in -3.0f64..3.0, b in -1.4f64..1.4, g in -3.0f64..3.0,
                                                  da in -1.0f64..1.0, db in -1.0f64..1.0, dg in -1.0f64..1.0) {
            let theta = Vector3::new(a, b, g);
            let rate = Vector3::new(da, db, dg);
            let rot = |t: &Vector3<f64>| Rotation3::from_euler_angles(t.x, t.y, t.z);
            let h = 1e-6;
            let rel = rot(&(theta + rate * h)) * rot(&(theta - rate * h)).inverse();
            let m = rel.matrix();
            let omega = Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) * 0.5 / (2.0 * h);
            prop_assert!((t_matrix(&theta) * rate - omega).norm() < 1e-6);
            prop_assert!((zyx_angles(&rot(&theta)) - theta).norm() < 1e-9);
        }
    }
}
