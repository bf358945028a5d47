//! The project's TX90 model: check values, Jacobians by finite differences, and the
//! dynamics against an independent Lagrangian computation.

mod common;

use nalgebra::{Matrix3, Matrix6, Point3, Vector3, Vector6};
use proptest::prelude::*;
use vs6d_sim::robot::regressor;
use vs6d_sim::robot::{
    bias_torque, coriolis_matrix, forward_dynamics, gravity_torque, inverse_dynamics, mass_matrix,
    rnea_reference,
};
use vs6d_sim::robot::{frame_jacobian, frame_pose, jacobian_at, link_poses};
use vs6d_sim::robot::{JointMatrix, JointVector, RobotModel};

fn flange(m: &RobotModel, q: &JointVector) -> nalgebra::Isometry3<f64> {
    frame_pose(&link_poses(m, q), m.frame("flange").expect("flange frame"))
}

/// Joint vectors well inside the limits.
fn config() -> impl Strategy<Value = JointVector> {
    proptest::array::uniform6(-1.5f64..1.5).prop_map(JointVector::from)
}

fn vel() -> impl Strategy<Value = JointVector> {
    proptest::array::uniform6(-2.0f64..2.0).prop_map(JointVector::from)
}

#[test]
fn flange_check_values() {
    let m = common::tx90();
    let f0 = flange(&m, &JointVector::zeros());
    assert!((f0.translation.vector - Vector3::new(0.05, 0.05, 1.428)).norm() < 1e-12);
    assert!(f0.rotation.angle() < 1e-12);
    let f3 = flange(&m, &JointVector::new(0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0));
    assert!((f3.translation.vector - Vector3::new(0.575, 0.05, 0.903)).norm() < 1e-12);
    // Rotated +90° about the base y axis: the flange z axis now points along +x.
    let z = f3.rotation * Vector3::z();
    assert!((z - Vector3::x()).norm() < 1e-12);
}

#[test]
fn joint_axes_at_zero_are_z_y_y_z_y_z() {
    let m = common::tx90();
    let poses = link_poses(&m, &JointVector::zeros());
    let expected = [Vector3::z(), Vector3::y(), Vector3::y(), Vector3::z(), Vector3::y(), Vector3::z()];
    for (i, e) in expected.iter().enumerate() {
        assert!((poses[i].rotation * m.joints[i].axis.into_inner() - e).norm() < 1e-12, "joint {}", i + 1);
    }
}

#[test]
fn marker_sits_on_the_flange_axis_and_mass_is_about_111_kg() {
    let m = common::tx90();
    let q = JointVector::zeros();
    let marker = frame_pose(&link_poses(&m, &q), m.frame("marker").expect("marker frame"));
    assert!((marker.translation.vector - Vector3::new(0.05, 0.05, 1.478)).norm() < 1e-12);
    let moving: f64 = m.joints.iter().map(|j| j.inertial.mass).sum();
    // Base link 22.354 kg is fixed and not part of the chain.
    assert!((moving + 22.354436 - 111.1).abs() < 0.2, "total mass {}", moving + 22.354436);
}

/// The rotation vector of a small rotation, from its skew part (exact to O(angle³)).
fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn marker_jacobian_matches_finite_differences(q in config()) {
        let m = common::tx90();
        let frame = m.frame("marker").unwrap().clone();
        let jac = frame_jacobian(&m, &link_poses(&m, &q), &frame);
        let h = 1e-6;
        for i in 0..6 {
            let mut qp = q; qp[i] += h;
            let mut qm = q; qm[i] -= h;
            let tp = frame_pose(&link_poses(&m, &qp), &frame);
            let tm = frame_pose(&link_poses(&m, &qm), &frame);
            let dv = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
            let rel = tp.rotation.to_rotation_matrix() * tm.rotation.to_rotation_matrix().inverse();
            let dw = rotation_log(rel.matrix()) / (2.0 * h);
            let col = jac.column(i);
            prop_assert!((dv - col.fixed_rows::<3>(0)).norm() < 1e-7, "v col {}", i);
            prop_assert!((dw - col.fixed_rows::<3>(3)).norm() < 1e-7, "w col {}", i);
        }
    }

    #[test]
    fn mass_matrix_is_spd_and_equals_the_jacobian_sum(q in config()) {
        let m = common::tx90();
        let mm = mass_matrix(&m, &q);
        prop_assert!((mm - mm.transpose()).norm() < 1e-12);
        prop_assert!(mm.cholesky().is_some());
        let indep = mass_matrix_from_com_jacobians(&m, &q);
        prop_assert!((mm - indep).norm() < 1e-9 * indep.norm(), "{} vs {}", mm, indep);
    }

    #[test]
    fn inverse_dynamics_matches_the_lagrangian(q in config(), qd in vel(), qdd in vel()) {
        let m = common::tx90();
        let tau = inverse_dynamics(&m, &q, &qd, &qdd);
        let lagrange = lagrangian_torque(&m, &q, &qd, &qdd);
        prop_assert!((tau - lagrange).norm() < 1e-5 * (1.0 + lagrange.norm()), "{} vs {}", tau, lagrange);
        // The pieces add up: RNEA = M q̈ + C q̇ + g.
        let pieces = mass_matrix(&m, &q) * qdd + coriolis_matrix(&m, &q, &qd) * qd + gravity_torque(&m, &q);
        prop_assert!((tau - pieces).norm() < 1e-9 * (1.0 + tau.norm()));
        prop_assert!((bias_torque(&m, &q, &qd) - (tau - mass_matrix(&m, &q) * qdd)).norm() < 1e-9 * (1.0 + tau.norm()));
    }

    #[test]
    fn m_dot_minus_two_c_is_skew(q in config(), qd in vel()) {
        let m = common::tx90();
        let h = 1e-6;
        let m_dot = (mass_matrix(&m, &(q + qd * h)) - mass_matrix(&m, &(q - qd * h))) / (2.0 * h);
        let n = m_dot - 2.0 * coriolis_matrix(&m, &q, &qd);
        prop_assert!((n + n.transpose()).norm() < 1e-6 * (1.0 + m_dot.norm()), "N + Nᵀ = {}", n + n.transpose());
    }

    #[test]
    fn regressor_reproduces_rnea(q in config(), qd in vel(), qdr in vel(), qddr in vel()) {
        let m = common::tx90();
        let theta = m.parameters();
        let y = regressor(&m, &q, &qd, &qdr, &qddr);
        let via_y: JointVector = y * theta.fixed_rows::<{ vs6d_sim::robot::N_PARAMS }>(0);
        let direct = rnea_reference(&m, &q, &qd, &qdr, &qddr, true);
        prop_assert!((via_y - direct).norm() < 1e-9 * (1.0 + direct.norm()));
        let expected = mass_matrix(&m, &q) * qddr + coriolis_matrix(&m, &q, &qd) * qdr + gravity_torque(&m, &q);
        prop_assert!((via_y - expected).norm() < 1e-9 * (1.0 + expected.norm()));
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics(q in config(), qd in vel(), qdd in vel()) {
        let m = common::tx90();
        let tau = inverse_dynamics(&m, &q, &qd, &qdd);
        let back = forward_dynamics(&m, &q, &qd, &tau).unwrap();
        prop_assert!((back - qdd).norm() < 1e-8 * (1.0 + qdd.norm()));
    }
}

/// M = Σ m Jvᵀ Jv + Jωᵀ I Jω with the centre-of-mass Jacobians: independent of RNEA.
fn mass_matrix_from_com_jacobians(m: &RobotModel, q: &JointVector) -> JointMatrix {
    let poses = link_poses(m, q);
    let mut mm = Matrix6::zeros();
    for (i, j) in m.joints.iter().enumerate() {
        let jac = jacobian_at(m, &poses, i, &j.inertial.com);
        let jv = jac.fixed_rows::<3>(0);
        let jw = jac.fixed_rows::<3>(3);
        let r = poses[i].rotation.to_rotation_matrix();
        let i_world = r.matrix() * j.inertial.inertia * r.matrix().transpose();
        mm += jv.transpose() * jv * j.inertial.mass + jw.transpose() * i_world * jw;
    }
    // Each drive's rotor spins at N·q̇_i about its own axis: ½·J_m·N²·q̇_i² of kinetic energy
    // (the armature model of rapier and MuJoCo, which leaves out the rotors' gyroscopic terms).
    mm + Matrix6::from_diagonal(&m.armature())
}

fn potential(m: &RobotModel, q: &JointVector) -> f64 {
    let poses = link_poses(m, q);
    m.joints
        .iter()
        .enumerate()
        .map(|(i, j)| -j.inertial.mass * m.gravity.dot(&(poses[i] * Point3::from(j.inertial.com)).coords))
        .sum()
}

/// τ = M q̈ + Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q + ∂V/∂q, every derivative by central differences.
fn lagrangian_torque(m: &RobotModel, q: &JointVector, qd: &JointVector, qdd: &JointVector) -> JointVector {
    let h = 1e-5;
    let mq = mass_matrix_from_com_jacobians(m, q);
    let m_dot = (mass_matrix_from_com_jacobians(m, &(q + qd * h))
        - mass_matrix_from_com_jacobians(m, &(q - qd * h)))
        / (2.0 * h);
    let mut tau = mq * qdd + m_dot * qd;
    for i in 0..6 {
        let e = Vector6::ith(i, h);
        let kp = (qd.transpose() * mass_matrix_from_com_jacobians(m, &(q + e)) * qd)[0];
        let km = (qd.transpose() * mass_matrix_from_com_jacobians(m, &(q - e)) * qd)[0];
        let dv = (potential(m, &(q + e)) - potential(m, &(q - e))) / (2.0 * h);
        tau[i] += -0.5 * (kp - km) / (2.0 * h) + dv;
    }
    tau
}

#[test]
fn link_inertials_are_read_from_the_urdf() {
    let m = common::tx90();
    let l4 = &m.joints[3].inertial;
    assert!((l4.mass - 9.455712).abs() < 1e-9);
    assert!((l4.com - Vector3::new(-0.002488, -0.000012, 0.296156)).norm() < 1e-12, "{:?}", l4.com);
    // link_6 carries the marker plate (0.1 kg at z = 0.05) merged in.
    let l6 = &m.joints[5].inertial;
    assert!((l6.mass - 0.164522).abs() < 1e-9);
    let z = (0.064522 * -0.006293 + 0.1 * 0.05) / 0.164522;
    assert!((l6.com.z - z).abs() < 1e-9, "{:?}", l6.com);
}

#[test]
fn gravity_on_the_elbow_with_the_forearm_horizontal() {
    // q3 = +90°: the forearm points along +x from the elbow at x = 0.05; holding it takes
    // τ3 = −g Σ m·x (lever arms along x of links 3–6 about the elbow axis).
    let m = common::tx90();
    let q = JointVector::new(0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0);
    let lever_mass = 15.623298 * 0.003572
        + 9.455712 * 0.296156
        + 1.184549 * (0.425 + 0.022823)
        + 0.064522 * (0.525 - 0.006293)
        + 0.1 * 0.575;
    let g = gravity_torque(&m, &q);
    assert!((g[2] + 9.81 * lever_mass).abs() < 1e-6, "g3 = {} vs {}", g[2], -9.81 * lever_mass);
}

#[test]
fn a_massless_wrist_is_an_error_not_a_nan() {
    let mut m = common::tx90();
    m.joints[5].inertial = vs6d_sim::robot::Inertial::zero();
    m.joints[5].armature = 0.0;
    let q = JointVector::new(0.1, 0.2, 0.3, 0.4, 0.5, 0.6);
    let err = forward_dynamics(&m, &q, &JointVector::zeros(), &JointVector::zeros()).unwrap_err();
    assert!(err.to_string().contains("mass matrix"), "{err}");
}
