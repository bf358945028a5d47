//! The joint-space mass matrix by the composite-rigid-body algorithm, for the plant's explicit
//! Coriolis step: O(n²) where [`crate::robot::mass_matrix`] runs one RNEA per column.

use nalgebra::Isometry3;

use crate::robot::parent_from_link;
use crate::robot::{backward_pass, forward_pass_with};
use crate::robot::{JointMatrixN, JointVectorN, RobotModel};
use crate::robot::{Motion, SpatialInertia};

/// Each link's spatial inertia about its own frame origin (the model's 10 parameters).
pub(super) fn link_inertias<const N: usize>(model: &RobotModel) -> [SpatialInertia; N] {
    std::array::from_fn(|i| SpatialInertia::from_parameters(&model.joints[i].inertial.parameters()))
}

/// Each link's pose in its parent's frame at `q`.
#[inline]
pub(super) fn parent_transforms<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
) -> [Isometry3<f64>; N] {
    std::array::from_fn(|i| parent_from_link(model, i, q[i]))
}

/// M(q) + diag(armature) by CRBA and the bias torques C(q, q̇)q̇ + g(q) by the model's RNEA
/// at one q, sharing the link transforms and inertias: the bias torques are
/// [`crate::robot::bias_torque`]'s to the bit, for half the kinematics.
#[inline]
pub(super) fn mass_and_bias<const N: usize>(
    model: &RobotModel,
    inertias: &[SpatialInertia; N],
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
) -> (JointMatrixN<N>, JointVectorN<N>) {
    let parent_from = parent_transforms(model, q);
    let zero = JointVectorN::<N>::zeros();
    let fp = forward_pass_with(model, &parent_from, qd, qd, &zero, true);
    (mass_matrix_with(model, inertias, &parent_from), backward_pass(model, inertias, &fp, &zero))
}

/// M(q) + diag(armature): with Iᶜᵢ the composite inertia of links i..n about joint i's frame,
/// M_ii = sᵢᵀ Iᶜᵢ sᵢ + armatureᵢ and M_ji = s_jᵀ (Iᶜᵢ sᵢ carried to link j's frame), j < i
/// (Featherstone, Rigid Body Dynamics Algorithms, Sec. 6.2, for a serial chain).
/// From the link transforms `parent_from`.
#[inline]
fn mass_matrix_with<const N: usize>(
    model: &RobotModel,
    inertias: &[SpatialInertia; N],
    parent_from: &[Isometry3<f64>; N],
) -> JointMatrixN<N> {
    let mut m = JointMatrixN::<N>::zeros();
    let mut composite = inertias[N - 1];
    for i in (0..N).rev() {
        if i + 1 < N {
            composite = inertias[i] + composite.to_parent(&parent_from[i + 1]);
        }
        let s_i = model.joints[i].axis.into_inner();
        let mut force = composite.apply(&Motion::angular(&s_i, 1.0));
        m[(i, i)] = s_i.dot(&force.n) + model.joints[i].armature;
        for j in (0..i).rev() {
            force = force.to_parent(&parent_from[j + 1]);
            let m_ji = model.joints[j].axis.dot(&force.n);
            m[(j, i)] = m_ji;
            m[(i, j)] = m_ji;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::JointVector;

    #[test]
    fn crba_is_the_rnea_mass_matrix() {
        let model = RobotModel::from_urdf_file(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/urdf/tx90.urdf"
        )))
        .unwrap();
        let inertias = link_inertias(&model);
        for q in [
            JointVector::from([0.3, -0.5, 1.2, 0.4, -0.7, 0.2]),
            JointVector::from([2.0, -1.2, 2.0, -2.5, 0.5, 1.0]),
        ] {
            let (crba, rnea) = (
                mass_matrix_with(&model, &inertias, &parent_transforms(&model, &q)),
                crate::robot::mass_matrix(&model, &q),
            );
            assert!((crba - rnea).norm() < 1e-12 * rnea.norm(), "{crba} vs {rnea}");
            let qd = JointVector::from([0.5, -0.4, 0.8, -1.0, 1.2, -1.5]);
            let (m, bias) = mass_and_bias(&model, &inertias, &q, &qd);
            assert_eq!(m, crba, "the shared transforms give the same M to the bit");
            assert_eq!(bias, crate::robot::bias_torque(&model, &q, &qd), "and the same C q̇ + g");
        }
    }
}
