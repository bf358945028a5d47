//! Friction in the adaptive controller's regressor: its columns are the plant's friction, and
//! adapting them on the rapier plant (with friction the model does not know) tracks better
//! than leaving friction out. A flipped sign in the columns or in the update would not.

mod common;

use vs6d_sim::control::{ControllerSpec, FrictionVelocity, JointController};
use vs6d_sim::physics::{Plant, PlantConfig, DEFAULT_DT_S};
use vs6d_sim::robot::gravity_torque;
use vs6d_sim::robot::{coulomb_index, friction_products, model_friction, viscous_index};
use vs6d_sim::robot::{JointVector, DOF};

#[test]
fn the_friction_columns_times_the_urdf_coefficients_are_the_plants_friction() {
    let model = common::tx90();
    // A short step, holding gravity, keeps q̇ within 1e-4 rad/s of its start: the plant's
    // friction, linearised around the start and evaluated at the end, is then exact to ≈ 1e-5.
    let dt = 1e-5;
    for (config, fraction) in [
        (PlantConfig { torque_saturation: false, ..PlantConfig::default() }, None),
        (
            PlantConfig {
                torque_saturation: false,
                coulomb_fraction_of_max_torque: Some(0.01),
                friction_scale: 1.5,
                ..PlantConfig::default()
            },
            Some(0.01),
        ),
    ] {
        let mut theta = model_friction(&model) * config.friction_scale;
        if let Some(f) = fraction {
            for i in 0..DOF {
                theta[coulomb_index(i)] = config.friction_scale * f * model.joints[i].max_torque;
            }
        }
        let eps = config.coulomb_smoothing_rad_s;
        for v in [-0.3, -0.02, -0.004, 0.0015, 0.008, 0.05, 1.0] {
            let mut plant = Plant::new(&model, &config, dt).unwrap();
            let q = common::q_ref();
            let qd = JointVector::from_fn(|i, _| v * (1.0 + 0.1 * i as f64));
            plant.set_state(&q, &qd).unwrap();
            let tau = gravity_torque(&model, &q);
            plant.step(&tau);
            let plant_friction = tau - plant.applied_torque();
            let (ours, _) = friction_products(&plant.qd(), eps, &theta, &JointVector::zeros());
            for i in 0..DOF {
                let scale = theta[viscous_index(i)] * v.abs() + theta[coulomb_index(i)];
                assert!(
                    (plant_friction[i] - ours[i]).abs() < 1e-3 * scale,
                    "v {v}, joint {}: plant {} against Y_f θ_f {}",
                    i + 1,
                    plant_friction[i],
                    ours[i]
                );
            }
        }
    }
}

/// A slow joint-space trajectory around the reference configuration, reversing often, so
/// that Coulomb friction is a large share of the torque.
fn desired(t: f64) -> (JointVector, JointVector, JointVector) {
    let amp = JointVector::new(0.15, 0.1, 0.12, 0.2, 0.15, 0.25);
    let w = JointVector::new(0.7, 0.6, 0.8, 1.1, 0.9, 1.3);
    let q = common::q_ref() + amp.component_mul(&w.map(|w| (w * t).sin()));
    let qd = amp.component_mul(&w.map(|w| w * (w * t).cos()));
    let qdd = amp.component_mul(&w.map(|w| -w * w * (w * t).sin()));
    (q, qd, qdd)
}

/// Track q_d on the plant with its shipped friction, the controller knowing the true inertias
/// (Γ = 0 for them); the RMS joint position error over the last `tail` s and θ̂_f at the end.
fn track(spec: &ControllerSpec, seconds: f64, tail: f64) -> (f64, Vec<f64>) {
    let model = common::tx90();
    let mut plant = Plant::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
    plant.set_state(&desired(0.0).0, &desired(0.0).1).unwrap();
    let mut ctrl = JointController::new(spec, &model);
    let (lambda, dt) = (5.0, DEFAULT_DT_S);
    let (mut sum, mut count) = (0.0, 0);
    for k in 0..(seconds / dt) as usize {
        let t = k as f64 * dt;
        let (q_d, qd_d, qdd_d) = desired(t);
        let (q, qd) = (plant.q(), plant.qd());
        let e = q - q_d;
        let qd_r = qd_d - e * lambda;
        let qdd_r = qdd_d - (qd - qd_d) * lambda;
        if k % 4 == 0 {
            ctrl.update_gains(&model, &q);
        }
        let out = ctrl.torque(&model, &q, &qd, &qd_r, &qdd_r, dt);
        plant.step(&out.tau);
        if t > seconds - tail {
            sum += e.norm_squared();
            count += 1;
        }
    }
    ((sum / count as f64).sqrt(), ctrl.friction_hat().iter().copied().collect())
}

fn spec(friction_adaptation: bool, velocity: FrictionVelocity) -> ControllerSpec {
    ControllerSpec {
        adaptation_gain: 0.0,
        friction_adaptation,
        friction_velocity: velocity,
        ..ControllerSpec::default()
    }
}

#[test]
fn adapting_friction_removes_most_of_the_tracking_error_it_causes() {
    let (seconds, tail) = (20.0, 5.0);
    let (without, _) = track(&spec(false, FrictionVelocity::Reference), seconds, tail);
    let model = common::tx90();
    for velocity in [FrictionVelocity::Reference, FrictionVelocity::Measured] {
        let (with, theta) = track(&spec(true, velocity), seconds, tail);
        assert!(with < 0.3 * without, "{velocity:?}: with friction adaptation {with}, without {without}");
        // Joint 1's Coulomb level is learnt with the right sign and size (3 N·m in the URDF).
        let fc1 = theta[coulomb_index(0)];
        let truth = model.joints[0].coulomb;
        assert!(fc1 > 0.5 * truth && fc1 < 1.5 * truth, "{velocity:?}: F̂_c1 {fc1} against {truth}");
    }
}
