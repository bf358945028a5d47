//! Recursive Newton–Euler dynamics in link (body) frames.
//!
//! One routine, [`rnea_reference`], computes M(q)·q̈_r + C(q, q̇)·q̇_r + g(q) for a reference
//! velocity q̇_r and acceleration q̈_r distinct from the actual q̇ (Slotine–Li form). Its C
//! is the factorisation with Ṁ − 2C skew-symmetric: each body contributes
//! Jᵀ(G·J̇ + (G·ad_V − ad_Vᵀ·G)·J). With q̇_r = q̇ it is the ordinary inverse dynamics.

use nalgebra::{Isometry3, Vector3};

use super::kinematics::parent_from_link;
use super::model::RobotModel;
use super::spatial::{Force, Motion, SpatialInertia};
use super::{JointMatrixN, JointVectorN};
use crate::error::{Error, Result};

/// Per-link quantities of one forward pass, shared by the dynamics and the regressor.
#[derive(Debug, Clone)]
pub struct ForwardPass<const N: usize> {
    /// parent_from_link for each link.
    pub parent_from: [Isometry3<f64>; N],
    /// Actual link velocity V_i (link frame).
    pub vel: [Motion; N],
    /// Reference link velocity V_r,i (link frame).
    pub vel_ref: [Motion; N],
    /// Reference link acceleration A_r,i including the gravity offset (link frame).
    pub acc_ref: [Motion; N],
}

/// The forward (base → tip) pass: link velocities and reference accelerations.
/// With `gravity` the base is given the acceleration −g, which adds g(q) to the torques.
pub fn forward_pass<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    qd_ref: &JointVectorN<N>,
    qdd_ref: &JointVectorN<N>,
    gravity: bool,
) -> ForwardPass<N> {
    let parent_from = std::array::from_fn(|i| parent_from_link(model, i, q[i]));
    forward_pass_with(model, &parent_from, qd, qd_ref, qdd_ref, gravity)
}

/// [`forward_pass`] with each link's `parent_from_link` already computed (the plant shares
/// them between M(q) and the bias torques).
pub fn forward_pass_with<const N: usize>(
    model: &RobotModel,
    parent_from: &[Isometry3<f64>; N],
    qd: &JointVectorN<N>,
    qd_ref: &JointVectorN<N>,
    qdd_ref: &JointVectorN<N>,
    gravity: bool,
) -> ForwardPass<N> {
    let mut out = ForwardPass {
        parent_from: *parent_from,
        vel: [Motion::default(); N],
        vel_ref: [Motion::default(); N],
        acc_ref: [Motion::default(); N],
    };
    let g = if gravity { -model.gravity } else { Vector3::zeros() };
    let (mut v, mut v_r, mut a_r) =
        (Motion::default(), Motion::default(), Motion { v: g, w: Vector3::zeros() });
    for (i, &x) in parent_from.iter().enumerate() {
        let s = model.joints[i].axis.into_inner();
        v = v.to_child(&x) + Motion::angular(&s, qd[i]);
        v_r = v_r.to_child(&x) + Motion::angular(&s, qd_ref[i]);
        a_r = a_r.to_child(&x) + Motion::angular(&s, qdd_ref[i]) + v_r.cross(&Motion::angular(&s, qd[i]));
        out.vel[i] = v;
        out.vel_ref[i] = v_r;
        out.acc_ref[i] = a_r;
    }
    out
}

/// M(q)·q̈_r + C(q, q̇)·q̇_r (+ g(q) with `gravity`), with the skew-consistent C.
pub fn rnea_reference<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    qd_ref: &JointVectorN<N>,
    qdd_ref: &JointVectorN<N>,
    gravity: bool,
) -> JointVectorN<N> {
    let fp = forward_pass(model, q, qd, qd_ref, qdd_ref, gravity);
    let inertias =
        std::array::from_fn(|i| SpatialInertia::from_parameters(&model.joints[i].inertial.parameters()));
    backward_pass(model, &inertias, &fp, qdd_ref)
}

/// The backward (tip → base) pass of [`rnea_reference`] after its forward pass `fp`, with
/// each link's spatial inertia about its frame origin in `inertias`.
pub fn backward_pass<const N: usize>(
    model: &RobotModel,
    inertias: &[SpatialInertia; N],
    fp: &ForwardPass<N>,
    qdd_ref: &JointVectorN<N>,
) -> JointVectorN<N> {
    let mut tau = JointVectorN::<N>::zeros();
    let mut carried = Force::default();
    for i in (0..N).rev() {
        let g = inertias[i];
        let (v, v_r) = (fp.vel[i], fp.vel_ref[i]);
        let wrench = g.apply(&fp.acc_ref[i]) + g.apply(&v.cross(&v_r)) + v.cross_force(&g.apply(&v_r));
        let total = wrench + carried;
        tau[i] = model.joints[i].axis.dot(&total.n) + model.joints[i].armature * qdd_ref[i];
        carried = total.to_parent(&fp.parent_from[i]);
    }
    tau
}

/// The j-th unit joint vector.
fn unit<const N: usize>(j: usize) -> JointVectorN<N> {
    let mut e = JointVectorN::<N>::zeros();
    e[j] = 1.0;
    e
}

/// Inverse dynamics τ = M(q)q̈ + C(q, q̇)q̇ + g(q).
pub fn inverse_dynamics<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    qdd: &JointVectorN<N>,
) -> JointVectorN<N> {
    rnea_reference(model, q, qd, qd, qdd, true)
}

/// Gravity torques g(q).
pub fn gravity_torque<const N: usize>(model: &RobotModel, q: &JointVectorN<N>) -> JointVectorN<N> {
    let z = JointVectorN::<N>::zeros();
    rnea_reference(model, q, &z, &z, &z, true)
}

/// Bias torques C(q, q̇)q̇ + g(q).
pub fn bias_torque<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
) -> JointVectorN<N> {
    rnea_reference(model, q, qd, qd, &JointVectorN::<N>::zeros(), true)
}

/// The joint-space mass matrix M(q), column by column from RNEA.
pub fn mass_matrix<const N: usize>(model: &RobotModel, q: &JointVectorN<N>) -> JointMatrixN<N> {
    let z = JointVectorN::<N>::zeros();
    let mut m = JointMatrixN::<N>::zeros();
    for j in 0..N {
        let col = rnea_reference(model, q, &z, &z, &unit::<N>(j), false);
        m.set_column(j, &col);
    }
    // RNEA columns are symmetric to rounding; make it exact.
    (m + m.transpose()) * 0.5
}

/// The diagonal of M(q) in O(n): M_jj = s_jᵀ I^c_j s_j with the composite inertia I^c_j of
/// links j..n about joint j (composite-rigid-body recursion), without the rest of M.
pub fn mass_matrix_diagonal<const N: usize>(model: &RobotModel, q: &JointVectorN<N>) -> JointVectorN<N> {
    let mut diag = JointVectorN::<N>::zeros();
    let mut composite: Option<SpatialInertia> = None;
    for i in (0..N).rev() {
        let own = SpatialInertia::from_parameters(&model.joints[i].inertial.parameters());
        let c = match composite {
            Some(outer) => own + outer.to_parent(&parent_from_link(model, i + 1, q[i + 1])),
            None => own,
        };
        let s = model.joints[i].axis.into_inner();
        diag[i] = s.dot(&(c.i_o * s)) + model.joints[i].armature;
        composite = Some(c);
    }
    diag
}

/// The Coriolis/centrifugal matrix C(q, q̇) of the skew-consistent factorisation.
pub fn coriolis_matrix<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
) -> JointMatrixN<N> {
    let z = JointVectorN::<N>::zeros();
    let mut c = JointMatrixN::<N>::zeros();
    for j in 0..N {
        c.set_column(j, &rnea_reference(model, q, qd, &unit::<N>(j), &z, false));
    }
    c
}

/// Forward dynamics q̈ = M(q)⁻¹(τ − C(q, q̇)q̇ − g(q)); an error when M is not positive definite.
pub fn forward_dynamics<const N: usize>(
    model: &RobotModel,
    q: &JointVectorN<N>,
    qd: &JointVectorN<N>,
    tau: &JointVectorN<N>,
) -> Result<JointVectorN<N>> {
    let m = mass_matrix(model, q);
    let chol = m.cholesky().ok_or_else(|| Error::Singular {
        what: "mass matrix M(q)".into(),
        detail: format!(" at q = {:?}", q.as_slice()),
    })?;
    let qdd = chol.solve(&(tau - bias_torque(model, q, qd)));
    if qdd.iter().all(|x| x.is_finite()) {
        Ok(qdd)
    } else {
        Err(Error::Numerical { what: "forward dynamics".into(), reason: "non-finite acceleration".into() })
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::rng::Rng;
    use crate::robot::JointVector;

    #[test]
    fn mass_matrix_diagonal_is_the_diagonal_of_the_mass_matrix() {
        let model =
            RobotModel::from_urdf_file(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/tx90.urdf")))
                .expect("the shipped URDF loads");
        let mut rng = Rng::seeded(5);
        for case in 0..20 {
            let q = JointVector::from_fn(|_, _| 3.0 * (2.0 * rng.uniform() - 1.0));
            let (got, expected) = (mass_matrix_diagonal(&model, &q), mass_matrix(&model, &q).diagonal());
            for j in 0..crate::robot::DOF {
                let err = (got[j] - expected[j]).abs() / expected[j].abs();
                assert!(
                    err < 1e-12,
                    "case {case}, joint {j}: {} vs {} (relative {err:e})",
                    got[j],
                    expected[j]
                );
            }
        }
    }
}
