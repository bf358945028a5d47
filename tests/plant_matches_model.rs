//! The rapier plant and the project's RNEA model describe the same robot: gravity
//! compensation from the model holds the plant still, a torque step gives the model's
//! acceleration, and the real-robot effects (saturation, friction, limits) act as documented.

mod common;

use vs6d_sim::physics::{acceleration_under, Plant, PlantConfig, DEFAULT_DT_S, LIMIT_BAND_RAD};
use vs6d_sim::robot::link_poses;
use vs6d_sim::robot::{bias_torque, forward_dynamics, gravity_torque, mass_matrix};
use vs6d_sim::robot::{JointVector, RobotModel};

fn configs() -> [JointVector; 3] {
    [
        JointVector::from([0.3, -0.5, 1.2, 0.4, -0.7, 0.2]),
        JointVector::from([-1.0, 0.6, -0.4, 1.5, 1.0, -2.0]),
        JointVector::from([2.0, -1.2, 2.0, -2.5, 0.5, 1.0]),
    ]
}

fn no_friction() -> PlantConfig {
    PlantConfig { friction: false, ..PlantConfig::default() }
}

fn rel_err(a: &JointVector, b: &JointVector) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn model_gravity_torque_holds_the_plant_still_for_five_seconds() {
    let model = common::tx90();
    for (i, q0) in configs().iter().enumerate() {
        let mut plant = Plant::new(&model, &no_friction(), DEFAULT_DT_S).unwrap();
        plant.set_state(q0, &JointVector::zeros()).unwrap();
        assert!((plant.q() - q0).amax() < 1e-12, "set_state places the arm");
        let mut drift: f64 = 0.0;
        for _ in 0..5000 {
            let report = plant.step(&gravity_torque(&model, &plant.q()));
            assert!(!report.any_saturated() && !report.any_at_limit());
            drift = drift.max((plant.q() - q0).amax());
        }
        println!(
            "config {i}: max |q - q0| over 5 s = {drift:.3e} rad, final |qd| = {:.3e}",
            plant.qd().amax()
        );
        assert!(drift < 1e-3, "config {i} drifted {drift} rad");
    }
}

#[test]
fn one_step_acceleration_matches_forward_dynamics() {
    let model = common::tx90();
    let dtau = JointVector::from([40.0, -30.0, 12.0, 3.0, -2.0, 0.05]);
    let qd_moving = JointVector::from([0.5, -0.4, 0.8, -1.0, 1.2, -1.5]);
    for iterations in [4, 1] {
        let config = PlantConfig { solver_iterations: iterations, ..PlantConfig::default() };
        for (i, q) in configs().iter().enumerate() {
            for qd in [JointVector::zeros(), qd_moving] {
                let tau = gravity_torque(&model, q) + dtau;
                let physics = acceleration_under(&model, &config, q, &qd, &tau, DEFAULT_DT_S).unwrap();
                let expected = forward_dynamics(&model, q, &qd, &tau).unwrap();
                let err = rel_err(&physics, &expected);
                // The plain norm is dominated by the light wrist; in torque space, M·q̈, every
                // joint counts by the inertia it moves.
                let m = mass_matrix(&model, q);
                let err_m = rel_err(&(m * physics), &(m * expected));
                println!(
                    "iterations {iterations}, config {i}, |qd| = {:.2}: rel. error {err:.3e}, \
                     in torque space {err_m:.3e} (|qdd| = {:.2})",
                    qd.norm(),
                    expected.norm()
                );
                assert!(err < 0.01, "relative error {err}: physics {physics:?} vs model {expected:?}");
                assert!(err_m < 0.01, "torque-space relative error {err_m}");
            }
        }
    }
}

#[test]
fn zero_torque_falls_as_the_model_says() {
    // Without gravity compensation the arm must fall with the model's −M⁻¹g: catches a gravity
    // sign or CoM error that a matched pair of torques could hide.
    let model = common::tx90();
    for q in configs() {
        let tau = JointVector::zeros();
        let physics = acceleration_under(
            &model,
            &PlantConfig::default(),
            &q,
            &JointVector::zeros(),
            &tau,
            DEFAULT_DT_S,
        )
        .unwrap();
        let expected = forward_dynamics(&model, &q, &JointVector::zeros(), &tau).unwrap();
        assert!(rel_err(&physics, &expected) < 0.01, "{physics:?} vs {expected:?}");
    }
}

#[test]
fn a_huge_command_is_clipped_and_reported() {
    let model = common::tx90();
    let mut plant = Plant::new(&model, &no_friction(), DEFAULT_DT_S).unwrap();
    let q0 = configs()[0];
    plant.set_state(&q0, &JointVector::zeros()).unwrap();
    let mut command = gravity_torque(&model, &q0);
    command[1] = 1e4;
    command[4] = -1e4;
    let report = plant.step(&command);
    assert_eq!(report.saturated, [false, true, false, false, true, false]);
    let max = model.max_torques();
    let applied = plant.applied_torque();
    assert_eq!(applied[1], max[1]);
    assert_eq!(applied[4], -max[4]);
    assert_eq!(applied[0], command[0]);

    // The plant really applied the clipped value: the acceleration is the model's at the limit.
    let mut clipped = command;
    clipped[1] = max[1];
    clipped[4] = -max[4];
    let mut plant = Plant::new(&model, &no_friction(), DEFAULT_DT_S).unwrap();
    plant.set_state(&q0, &JointVector::zeros()).unwrap();
    plant.step(&command);
    let qdd = plant.qd() / 0.001;
    let expected = forward_dynamics(&model, &q0, &JointVector::zeros(), &clipped).unwrap();
    assert!(rel_err(&qdd, &expected) < 0.01, "{qdd:?} vs {expected:?}");
}

#[test]
fn friction_slows_a_spinning_joint_without_chatter() {
    const STEPS: usize = 5000;
    let model = common::tx90();
    let q0 = configs()[0];
    let spin = JointVector::from([0.0, 0.0, 0.0, 0.0, 0.0, 3.0]);
    // Limits off: a free wrist at 3 rad/s would otherwise reach its ±270° stop. With the
    // drive's 0.19 kg·m² rotor, friction (0.15 N·m + 0.075 N·m·s/rad) stops it in about 2.5 s,
    // so the run lasts 5 s.
    let run = |friction: bool| {
        let config = PlantConfig { friction, joint_limits: false, ..PlantConfig::default() };
        let mut plant = Plant::new(&model, &config, DEFAULT_DT_S).unwrap();
        plant.set_state(&q0, &spin).unwrap();
        let mut speeds = Vec::new();
        let mut applied = Vec::new();
        for _ in 0..STEPS {
            plant.step(&gravity_torque(&model, &plant.q()));
            speeds.push(plant.qd()[5]);
            applied.push(plant.applied_torque()[5]);
        }
        (speeds, applied)
    };
    let (free, _) = run(false);
    let (braked, applied) = run(true);
    let stop = braked.iter().position(|v| v.abs() < 0.01);
    println!(
        "joint 6 from 3 rad/s: below 0.01 rad/s after {stop:?} ms, {:.2e} rad/s after 5 s \
         (no friction: {:.4} rad/s after 5 s)",
        braked[STEPS - 1],
        free[STEPS - 1]
    );
    // Without friction the wrist keeps spinning; with it, it slows down monotonically and stops.
    assert!(free[STEPS - 1] > 2.9);
    assert!(braked[1] < free[1]);
    let up = braked.windows(2).position(|w| w[1].abs() > w[0].abs() + 1e-9);
    assert!(up.is_none(), "friction sped the joint up at step {up:?}: {:?}", &braked[..8]);
    // Explicit smoothed Coulomb would flip the wrist's velocity by ±dt·F_c/I ≈ 0.5 rad/s every
    // step; the linearly implicit step overshoots zero at most by a fraction of ε, once.
    let flips = braked.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    assert!(flips <= 2, "{flips} sign flips: {:?}", &braked[..8]);
    assert!(braked.iter().all(|&v| v > -1e-3));
    assert!(braked[STEPS - 1].abs() < 1e-3);
    // While it spins forwards, friction's share of the applied torque is negative.
    let g6 = gravity_torque(&model, &q0)[5];
    let coulomb = model.joints[5].coulomb;
    assert!(applied[0] < g6 - 0.5 * coulomb, "applied {} vs gravity {g6}", applied[0]);
}

#[test]
fn friction_torque_enters_the_dynamics_as_the_model_says() {
    // Velocities well above the Coulomb smoothing ε. The plant treats friction linearly
    // implicitly (slope D = f′(q̇) on the mass-matrix diagonal), and for the light wrist
    // dt·D/I is not small (viscous time constant I/b ≈ 4 ms), so the reference is the same
    // backward-Euler step, q̈ = (M + dt·D)⁻¹(τ − C·q̇ − g − f(q̇)), with one solver iteration
    // (a single step of length dt, which matches the model to 1e-15 at rest).
    let model = common::tx90();
    let config = PlantConfig { solver_iterations: 1, ..PlantConfig::default() };
    let eps = config.coulomb_smoothing_rad_s;
    let q = configs()[1];
    let qd = JointVector::from([1.0, -0.8, 0.6, -1.2, 1.5, -2.0]);
    // τ cancels the bias, so the model's acceleration is friction's alone.
    let tau = bias_torque(&model, &q, &qd);
    let friction = JointVector::from_fn(|k, _| {
        let j = &model.joints[k];
        j.viscous * qd[k] + j.coulomb * (qd[k] / eps).tanh()
    });
    let slope = JointVector::from_fn(|k, _| {
        let j = &model.joints[k];
        j.viscous + j.coulomb / eps * (1.0 - (qd[k] / eps).tanh().powi(2))
    });
    let m = mass_matrix(&model, &q) + nalgebra::Matrix6::from_diagonal(&slope) * DEFAULT_DT_S;
    let expected = m.cholesky().unwrap().solve(&(-friction));
    let explicit = forward_dynamics(&model, &q, &qd, &(tau - friction)).unwrap();

    let mut plant = Plant::new(&model, &config, DEFAULT_DT_S).unwrap();
    plant.set_state(&q, &qd).unwrap();
    let report = plant.step(&tau);
    assert!(!report.any_saturated());
    let qdd = (plant.qd() - qd) / DEFAULT_DT_S;
    let err = rel_err(&qdd, &expected);
    println!(
        "friction-only acceleration: rel. error {err:.3e} against backward Euler, {:.3e} against \
         the explicit model (|qdd| = {:.2})",
        rel_err(&qdd, &explicit),
        expected.norm()
    );
    assert!(err < 0.01, "{qdd:?} vs {expected:?}");
    // Friction decelerates every joint.
    assert!((0..6).all(|k| qdd[k] * qd[k] < 0.0), "{qdd:?}");
    // The applied torque is the command minus friction at the end-of-step velocity.
    let f1 = friction + slope.component_mul(&(plant.qd() - qd));
    let applied_err = (plant.applied_torque() - (tau - f1)).amax();
    assert!(applied_err < 1e-9, "applied torque off by {applied_err}");
}

#[test]
fn a_joint_driven_into_its_limit_stops_there_and_is_reported() {
    let model = common::tx90();
    let (_, upper) = model.limits();
    let mut q0 = configs()[0];
    q0[2] = upper[2] - 0.05;
    let push = JointVector::from([0.0, 0.0, 30.0, 0.0, 0.0, 0.0]);
    for iterations in [4, 1] {
        let mut plant =
            Plant::new(&model, &PlantConfig { solver_iterations: iterations, ..no_friction() }, DEFAULT_DT_S)
                .unwrap();
        plant.set_state(&q0, &JointVector::zeros()).unwrap();
        let mut overshoot: f64 = 0.0;
        let mut first_report = None;
        let mut impact_speed: f64 = 0.0;
        let mut report = Default::default();
        for step in 0..1000 {
            report = plant.step(&(gravity_torque(&model, &plant.q()) + push));
            overshoot = overshoot.max(plant.q()[2] - upper[2]);
            impact_speed = impact_speed.max(plant.qd()[2]);
            if report.at_limit[2] && first_report.is_none() {
                first_report = Some(step);
            }
        }
        println!(
            "{iterations} iteration(s): joint 3 pushed into its limit at up to {impact_speed:.2} rad/s: reported \
             from step {first_report:?}, max overshoot {overshoot:.2e} rad, final q3 - upper = {:.2e}, \
             q̇3 = {:.2e}",
            plant.q()[2] - upper[2],
            plant.qd()[2]
        );
        assert!(first_report.is_some());
        assert!(report.at_limit[2] && report.at_limit.iter().filter(|&&b| b).count() == 1);
        assert!(overshoot < 0.01, "overshoot {overshoot}");
        assert!((plant.q()[2] - upper[2]).abs() < LIMIT_BAND_RAD);
        assert!(plant.qd()[2].abs() < 1e-3);
    }

    // Without limits the same push carries the joint straight through.
    let mut free =
        Plant::new(&model, &PlantConfig { joint_limits: false, ..no_friction() }, DEFAULT_DT_S).unwrap();
    free.set_state(&q0, &JointVector::zeros()).unwrap();
    for _ in 0..1000 {
        let r = free.step(&(gravity_torque(&model, &free.q()) + push));
        assert!(!r.any_at_limit());
    }
    assert!(free.q()[2] > upper[2] + 0.1);
}

/// Kinetic plus potential energy from the project's model (J).
fn energy(model: &RobotModel, q: &JointVector, qd: &JointVector) -> f64 {
    let poses = link_poses(model, q);
    let potential: f64 = model
        .joints
        .iter()
        .zip(poses.iter())
        .map(|(j, pose)| {
            let com = pose * nalgebra::Point3::from(j.inertial.com);
            -j.inertial.mass * model.gravity.dot(&com.coords)
        })
        .sum();
    0.5 * qd.dot(&(mass_matrix(model, q) * qd)) + potential
}

#[test]
fn a_free_swing_keeps_its_energy_within_a_percent() {
    let model = common::tx90();
    let q0 = configs()[0];
    for iterations in [4, 1] {
        let config = PlantConfig { solver_iterations: iterations, joint_limits: false, ..no_friction() };
        let mut plant = Plant::new(&model, &config, DEFAULT_DT_S).unwrap();
        plant.set_state(&q0, &JointVector::zeros()).unwrap();
        let e0 = energy(&model, &q0, &JointVector::zeros());
        let mut kinetic_max: f64 = 0.0;
        let mut gain: f64 = 0.0;
        for _ in 0..2000 {
            plant.step(&JointVector::zeros());
            let (q, qd) = (plant.q(), plant.qd());
            kinetic_max = kinetic_max.max(0.5 * qd.dot(&(mass_matrix(&model, &q) * qd)));
            gain = gain.max(energy(&model, &q, &qd) - e0);
        }
        let loss = (e0 - energy(&model, &plant.q(), &plant.qd())) / kinetic_max;
        println!(
            "{iterations} iteration(s): 2 s free swing, peak kinetic energy {kinetic_max:.1} J, energy lost \
             {:.2} % of it, largest gain {gain:.2e} J",
            100.0 * loss
        );
        assert!(kinetic_max > 10.0, "the arm really swings");
        // rapier's integrator drifts by a fraction of a percent over a violent 2 s fall
        // (measured with the corrected inertials: −0.21 % at 4 iterations); more than 1 %
        // either way would mean a modelling error, not integration error.
        assert!(loss.abs() < 0.01, "energy drift {:.3} %", 100.0 * loss);
        assert!(gain < 0.01 * kinetic_max, "energy gain {gain} J");
    }
}

#[test]
fn set_state_rejects_positions_outside_the_limits() {
    let model = common::tx90();
    let mut plant = Plant::new(&model, &PlantConfig::default(), DEFAULT_DT_S).unwrap();
    let mut q = configs()[0];
    q[4] = 3.0;
    assert!(plant.set_state(&q, &JointVector::zeros()).is_err());
    assert!(Plant::<6>::new(&model, &PlantConfig::default(), 0.0).is_err());
}

#[test]
fn plant_is_send() {
    fn assert_send<T: Send>() {}
    assert_send::<Plant>();
}
