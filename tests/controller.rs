//! The joint torque controller on the rapier plant: the sliding surface and the tracking
//! error decay, and adaptation helps against a deliberately wrong model.

mod common;

use nalgebra::DVector;
use vs6d_sim::control::{ControllerMode, ControllerSpec, JointController, SlidingReference};
use vs6d_sim::physics::{Plant, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::{JointVector, RobotModel};

/// A joint-space trajectory q_d(t) around the reference configuration.
fn desired(t: f64) -> (JointVector, JointVector, JointVector) {
    let amp = JointVector::new(0.3, 0.2, 0.25, 0.4, 0.3, 0.5);
    let w = JointVector::new(1.1, 0.9, 1.3, 1.7, 1.5, 2.0);
    let q = common::q_ref() + amp.component_mul(&w.map(|w| (w * t).sin()));
    let qd = amp.component_mul(&w.map(|w| w * (w * t).cos()));
    let qdd = amp.component_mul(&w.map(|w| -w * w * (w * t).sin()));
    (q, qd, qdd)
}

/// Track q_d with q̇_r = q̇_d − Λ(q − q_d); returns the RMS position error over the last
/// `tail` seconds.
fn track(controller_model: &RobotModel, spec: &ControllerSpec, seconds: f64, tail: f64) -> f64 {
    let truth = common::tx90();
    let mut plant =
        Plant::new(&truth, &PlantConfig { friction: false, ..PlantConfig::default() }, DEFAULT_DT_S).unwrap();
    plant.set_state(&desired(0.0).0, &desired(0.0).1).unwrap();
    let mut ctrl = JointController::new(spec, controller_model);
    let lambda = 5.0;
    let dt = 0.001;
    let (mut sum, mut count) = (0.0, 0);
    for k in 0..(seconds / dt) as usize {
        let t = k as f64 * dt;
        let (qd_pos, qd_vel, qd_acc) = desired(t);
        let (q, qdot) = (plant.q(), plant.qd());
        let e = q - qd_pos;
        let qd_r = qd_vel - e * lambda;
        let qdd_r = qd_acc - (qdot - qd_vel) * lambda;
        if k % 4 == 0 {
            ctrl.update_gains(controller_model, &q);
        }
        let out = ctrl.torque(controller_model, &q, &qdot, &qd_r, &qdd_r, dt);
        plant.step(&out.tau);
        if t > seconds - tail {
            sum += e.norm_squared();
            count += 1;
        }
    }
    (sum / count as f64).sqrt()
}

fn wrong_model() -> RobotModel {
    let mut m = common::tx90();
    for j in &mut m.joints {
        j.inertial.mass *= 0.7;
        j.inertial.inertia *= 0.7;
    }
    m
}

#[test]
fn tracking_error_is_small_with_the_true_model() {
    let spec = ControllerSpec { adaptation_gain: 0.0, ..ControllerSpec::default() };
    let rms = track(&common::tx90(), &spec, 4.0, 2.0);
    assert!(rms < 2e-3, "rms {rms}");
}

#[test]
fn adaptation_reduces_the_error_of_a_wrong_model() {
    let without = track(
        &wrong_model(),
        &ControllerSpec { adaptation_gain: 0.0, ..ControllerSpec::default() },
        12.0,
        3.0,
    );
    let with = track(
        &wrong_model(),
        &ControllerSpec { adaptation_gain: 2.0, ..ControllerSpec::default() },
        12.0,
        3.0,
    );
    assert!(with < 0.7 * without, "with adaptation {with}, without {without}");
}

#[test]
fn pd_gravity_tracks_worse_than_the_full_model() {
    let pd = ControllerSpec { mode: ControllerMode::PdGravity, ..ControllerSpec::default() };
    let full = ControllerSpec { adaptation_gain: 0.0, ..ControllerSpec::default() };
    let e_pd = track(&common::tx90(), &pd, 4.0, 2.0);
    let e_full = track(&common::tx90(), &full, 4.0, 2.0);
    assert!(e_full < e_pd, "full {e_full} pd {e_pd}");
}

#[test]
fn sliding_surface_and_error_decay_under_perfect_tracking() {
    // Δx evolves as Δẋ = ẋ_r (perfect inner loop): S → 0 and Δx → 0.
    let spec = ControllerSpec::default();
    let mut r = SlidingReference::new(2);
    let units = DVector::from_vec(vec![10.0, 0.05]);
    let mut dx = DVector::from_vec(vec![120.0, 0.8]);
    let mut rate = DVector::zeros(2);
    let dt = 0.004;
    let mut s_first = None;
    let mut s_last = 0.0;
    for k in 0..(20.0 / dt) as usize {
        let out = r.update(&spec, k as f64 * dt, dt, &dx, &rate, &units);
        s_first.get_or_insert(out.s_norm);
        s_last = out.s_norm;
        rate = out.xdot_r.clone();
        dx += &out.xdot_r * dt;
    }
    assert!(dx[0].abs() < 0.1 && dx[1].abs() < 1e-3, "{dx}");
    assert!(s_last < 1e-2 * s_first.unwrap(), "S {s_last} from {s_first:?}");
    // The reversed sign of α would grow the error instead.
    let bad = ControllerSpec { alpha_per_s: -0.4, ..spec };
    let mut r = SlidingReference::new(1);
    let mut x = DVector::from_vec(vec![1.0]);
    for k in 0..1000 {
        let out = r.update(&bad, k as f64 * dt, dt, &x, &DVector::zeros(1), &DVector::from_vec(vec![1.0]));
        x += &out.xdot_r * dt;
    }
    assert!(x[0] > 1.0);
}
