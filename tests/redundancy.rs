//! A seven-joint arm's redundancy (issue 33): the task-priority mapping q̇ = J⁺ẋ + (I − J⁺J)q̇₀
//! tracks the task exactly, and its secondary task moves the joints without moving the frame.
//!
//! The arm is a seven-joint S-R-S chain (`tests/common/srs7.rs`) (axes z y z y z y z, as a KUKA iiwa's or a
//! Panda's), so the test needs nothing downloaded; the Panda from `scripts/robots.sh` is checked
//! the same way when its URDF is in the cache (required under `VS6D_REQUIRE_ROBOTS=1`).

mod common;

use std::path::Path;

use nalgebra::{Isometry3, SMatrix, Vector6};
use vs6d_sim::robot::{frame_jacobian, frame_pose, link_poses, task_priority};
use vs6d_sim::robot::{null_space_projector, right_pseudo_inverse};
use vs6d_sim::robot::{FixedFrame, JointVectorN, RobotModel, SecondaryTask};

type Q7 = JointVectorN<7>;

/// The arms under test: the S-R-S arm (its flange) and, when cached, the Panda (its hand).
fn arms() -> Vec<(RobotModel, FixedFrame, Q7)> {
    let srs = RobotModel::from_urdf_str(&common::srs7::urdf(), Path::new("srs7.urdf"))
        .expect("the S-R-S arm loads");
    let flange = srs.chain_frame("flange").expect("flange");
    let mut out = vec![(srs, flange, Q7::from([0.3, 0.6, -0.4, 1.2, 0.5, -0.7, 0.2]))];
    let panda = vs6d_sim::robot::robots_cache().join("panda.urdf");
    if panda.exists() {
        let model = RobotModel::from_urdf_file(&panda).expect("the Panda loads");
        let hand = model.chain_frame("panda_hand").expect("panda_hand");
        out.push((model, hand, Q7::from([0.2, -0.5, 0.3, -2.0, 0.4, 1.8, 0.6])));
    } else if std::env::var_os("VS6D_REQUIRE_ROBOTS").is_some_and(|v| v == "1") {
        panic!("{}: missing; run scripts/robots.sh VENV", panda.display());
    } else {
        eprintln!("note: {} missing (scripts/robots.sh VENV): the Panda is not checked", panda.display());
    }
    out
}

fn jacobian(model: &RobotModel, frame: &FixedFrame, q: &Q7) -> SMatrix<f64, 6, 7> {
    frame_jacobian(model, &link_poses(model, q), frame)
}

fn pose(model: &RobotModel, frame: &FixedFrame, q: &Q7) -> Isometry3<f64> {
    frame_pose(&link_poses(model, q), frame)
}

/// One RK4 step of q̇ = f(q).
fn rk4(q: &Q7, dt: f64, f: &dyn Fn(&Q7) -> Q7) -> Q7 {
    let k1 = f(q);
    let k2 = f(&(q + 0.5 * dt * k1));
    let k3 = f(&(q + 0.5 * dt * k2));
    let k4 = f(&(q + dt * k3));
    q + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
}

/// Integrate q̇ = f(q) for 2 s; the frame's drift (m, rad) and how far the joints went (rad).
fn drift(model: &RobotModel, frame: &FixedFrame, q0: &Q7, f: &dyn Fn(&Q7) -> Q7) -> (f64, f64, f64) {
    let start = pose(model, frame, q0);
    let mut q = *q0;
    for _ in 0..2000 {
        q = rk4(&q, 1e-3, f);
    }
    let end = pose(model, frame, &q);
    let delta = start.inverse() * end;
    (delta.translation.vector.norm(), delta.rotation.angle(), (q - q0).norm())
}

#[test]
fn the_frame_jacobian_of_a_seven_joint_arm_is_the_finite_difference_of_its_pose() {
    for (model, frame, q) in arms() {
        let j = jacobian(&model, &frame, &q);
        let h = 1e-6;
        for k in 0..7 {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let (p, m) = (pose(&model, &frame, &qp), pose(&model, &frame, &qm));
            let v = (p.translation.vector - m.translation.vector) / (2.0 * h);
            let w = (p.rotation * m.rotation.inverse()).scaled_axis() / (2.0 * h);
            let fd = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            let err = (j.column(k) - fd).amax();
            assert!(err < 1e-7, "{}: column {k} differs from its finite difference by {err:e}", model.name);
        }
    }
}

#[test]
fn the_null_space_task_moves_the_joints_without_moving_the_frame() {
    for (model, frame, q0) in arms() {
        // A rest posture 0.4 rad away on every joint plus 0.6 rad along the self-motion (the
        // null space is one-dimensional): the projected pull moves the joints a long way, the
        // unprojected one moves the frame too.
        let j0 = jacobian(&model, &frame, &q0);
        let self_motion =
            (null_space_projector(&j0, &right_pseudo_inverse(&j0).unwrap()) * Q7::repeat(1.0)).normalize();
        let rest = q0 + Q7::repeat(0.4) + 0.6 * self_motion;
        let task = SecondaryTask::RestPosture { rest, gain: 1.0 };
        let projected =
            |q: &Q7| task_priority(&jacobian(&model, &frame, q), &Vector6::zeros(), q, &task).unwrap();
        let (dp, dr, moved) = drift(&model, &frame, &q0, &projected);
        eprintln!("{}: joints moved {moved:.3} rad, frame drift {dp:.2e} m, {dr:.2e} rad", model.name);
        assert!(moved > 0.3, "{}: the secondary task moved the joints only {moved} rad", model.name);
        assert!(
            dp < 1e-7 && dr < 1e-7,
            "{}: the null-space motion moved the frame {dp:e} m, {dr:e} rad",
            model.name
        );
        // The same pull without the projector (it leaks into the task space) moves the frame:
        // the assertion above would catch a missing or wrong projector.
        let leaking = |q: &Q7| -(q - rest);
        let (dp, dr, _) = drift(&model, &frame, &q0, &leaking);
        assert!(
            dp > 1e-2 || dr > 1e-2,
            "{}: the unprojected pull barely moves the frame ({dp}, {dr})",
            model.name
        );
    }
}

#[test]
fn the_primary_task_is_tracked_exactly_and_the_secondary_only_helps() {
    for (model, frame, q) in arms() {
        let j = jacobian(&model, &frame, &q);
        let xdot = Vector6::new(0.05, -0.02, 0.03, 0.1, -0.2, 0.15);
        let rest = q + Q7::from([0.5, -0.3, 0.2, 0.1, -0.4, 0.3, -0.2]);
        let task = SecondaryTask::RestPosture { rest, gain: 2.0 };
        let qd = task_priority(&j, &xdot, &q, &task).unwrap();
        let err = (j * qd - xdot).amax();
        assert!(err < 1e-12, "{}: J q̇ − ẋ = {err:e}", model.name);
        let minimum_norm = task_priority(&j, &xdot, &q, &SecondaryTask::None).unwrap();
        let j_pinv = right_pseudo_inverse(&j).unwrap();
        assert!((j * j_pinv - nalgebra::Matrix6::identity()).amax() < 1e-12, "J J⁺ = I");
        assert!((minimum_norm - j_pinv * xdot).amax() < 1e-15);
        // The secondary part points towards the rest posture: (q − rest)ᵀ(q̇ − J⁺ẋ) < 0.
        let secondary = qd - minimum_norm;
        assert!(secondary.norm() > 1e-3 && (q - rest).dot(&secondary) < 0.0, "{}: {secondary}", model.name);
        let p = null_space_projector(&j, &j_pinv);
        assert!((p * p - p).amax() < 1e-12, "I − J⁺J is a projector");
    }
}

#[test]
fn joint_limit_avoidance_pushes_a_joint_near_a_limit_away_from_it() {
    let (model, frame, _) = arms().remove(0);
    let (lower, upper) = (Q7::repeat(-2.9), Q7::repeat(2.9));
    let task = SecondaryTask::JointLimitAvoidance { lower, upper, rho: 0.1, rho1: 0.3, lambda_tune: 0.7 };
    let xdot = Vector6::new(0.005, 0.0, -0.003, 0.0, 0.01, 0.0);
    // Joint 1 (the base's z axis, the self-motion's largest part here) at `q1`: the secondary
    // part of q̇, and that it is the task's own output, already in the null space.
    let push_at = |q1: f64| {
        let q = Q7::from([q1, 0.6, -0.4, 1.2, 0.5, -0.7, 0.2]);
        let j = jacobian(&model, &frame, &q);
        let j_pinv = right_pseudo_inverse(&j).unwrap();
        let p = null_space_projector(&j, &j_pinv);
        let q0 = task.velocity(&q, &(j_pinv * xdot), &p);
        assert!((j * q0).amax() < 1e-12 * q0.norm().max(1.0), "q1 = {q1}: J q̇₀ = {}", j * q0);
        let qd = task_priority(&j, &xdot, &q, &task).unwrap();
        assert!((j * qd - xdot).amax() < 1e-12, "the push stays in the null space");
        ((qd - j_pinv * xdot)[0], (j_pinv * xdot)[0].abs())
    };
    // Beyond the band on either side: the push cancels (1 + λ_tune) times joint 1's primary
    // speed, away from the limit (P g₁'s first entry is P₁₁ > 0, so −(1 + λ)·b·P₁₁ = −1.7|q̇₁|).
    let ((up, up_speed), (down, down_speed)) = (push_at(2.85), push_at(-2.85));
    assert!(up_speed > 1e-4 && (up + 1.7 * up_speed).abs() < 1e-12, "push {up}, primary speed {up_speed}");
    assert!((down - 1.7 * down_speed).abs() < 1e-12, "push {down}, primary speed {down_speed}");
    // In the transition band (2.32 to 2.494): ViSP's sigmoid weight on the same push.
    let (band, band_speed) = push_at(2.40);
    let (l0, l1) = (2.9 - 0.1 * 5.8, 2.9 - 0.1 * 5.8 + 0.1 * 0.3 * 5.8);
    let weight = 1.0 / (1.0 + (-12.0 * (2.40 - l0) / (l1 - l0) + 6.0f64).exp());
    assert!(weight > 0.1 && weight < 0.9, "{weight}");
    assert!((band + weight * 1.7 * band_speed).abs() < 1e-12, "band push {band}, weight {weight}");
    assert_eq!(push_at(2.30).0, 0.0, "inside the safe band (below 2.32)");
    // Joint 3 near its limit at a posture where it barely takes part in the self-motion: its
    // primary speed is several times what the projected push gives per unit (ViSP's b ≥ 1), so
    // the released ViSP does not push.
    let q = Q7::from([0.3, 0.6, 2.85, 1.2, 0.5, -0.7, 0.2]);
    let j = jacobian(&model, &frame, &q);
    let (j_pinv, primary) = (right_pseudo_inverse(&j).unwrap(), right_pseudo_inverse(&j).unwrap() * xdot);
    let b = primary[2].abs() / null_space_projector(&j, &j_pinv)[(2, 2)];
    assert!(b > 1.0, "b = {b}");
    assert_eq!(
        task_priority(&j, &xdot, &q, &task).unwrap(),
        task_priority(&j, &xdot, &q, &SecondaryTask::None).unwrap()
    );
    // Every joint inside its safe band: no push at all.
    let q = Q7::from([0.3, 0.6, -0.4, 1.2, 0.5, -0.7, 0.2]);
    let j = jacobian(&model, &frame, &q);
    let none = task_priority(&j, &xdot, &q, &SecondaryTask::None).unwrap();
    assert_eq!(task_priority(&j, &xdot, &q, &task).unwrap(), none);
}

#[test]
fn a_singular_task_jacobian_is_an_error_not_a_huge_velocity() {
    let (model, frame, _) = arms().remove(0);
    // Stretched straight up: every z axis on one line, the task Jacobian loses rank.
    let j = jacobian(&model, &frame, &Q7::zeros());
    let err = right_pseudo_inverse(&j).expect_err("J at the stretched posture is singular");
    assert!(err.to_string().contains("singular"), "{err}");
    assert!(task_priority(&j, &Vector6::repeat(0.1), &Q7::zeros(), &SecondaryTask::None).is_err());
}
