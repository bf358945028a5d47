//! The plant's direct route (the multibody's own stages, issue 22) against rapier's whole
//! pipeline: bit-identical q and q̇ under a torque profile that moves every joint and under
//! ones that hold joints at their limits, at 1 and 4 solver iterations, and the same
//! closed-loop runs; the explicit Coriolis step against the model's forward dynamics.

mod common;

use std::path::Path;

use vs6d_sim::physics::{acceleration_under, Coriolis, Plant, PlantConfig, PlantRoute, DEFAULT_DT_S};
use vs6d_sim::robot::{forward_dynamics, gravity_torque};
use vs6d_sim::robot::{JointVector, RobotModel, DOF};

const Q0: [f64; DOF] = [0.3, -0.5, 1.2, 0.4, -0.7, 0.2];

/// q and q̇ after every step of `seconds` under `tau(t, q)`, and which joints ended at a limit.
fn trajectory(
    model: &RobotModel,
    config: PlantConfig,
    seconds: f64,
    tau: impl Fn(f64, &JointVector) -> JointVector,
) -> (Vec<(JointVector, JointVector)>, [bool; DOF]) {
    let mut plant = Plant::new(model, &config, DEFAULT_DT_S).unwrap();
    plant.set_state(&JointVector::from(Q0), &JointVector::zeros()).unwrap();
    let steps = (seconds / DEFAULT_DT_S).round() as usize;
    let mut out = Vec::with_capacity(steps);
    let mut at_limit = [false; DOF];
    for i in 0..steps {
        let t = i as f64 * DEFAULT_DT_S;
        at_limit = plant.step(&tau(t, &plant.q())).at_limit;
        out.push((plant.q(), plant.qd()));
    }
    (out, at_limit)
}

fn bits(v: &JointVector) -> [u64; DOF] {
    std::array::from_fn(|k| v[k].to_bits())
}

/// Steps both routes and asserts every step's q and q̇ agree to the bit.
fn assert_routes_agree(
    what: &str,
    iterations: usize,
    seconds: f64,
    tau: impl Fn(f64, &JointVector) -> JointVector,
) -> [bool; DOF] {
    let model = common::tx90();
    let config = |route| PlantConfig {
        solver_iterations: iterations,
        route,
        coriolis: Coriolis::Implicit,
        ..PlantConfig::default()
    };
    let (pipeline, at_limit) = trajectory(&model, config(PlantRoute::Pipeline), seconds, &tau);
    let (direct, _) = trajectory(&model, config(PlantRoute::Direct), seconds, &tau);
    for (i, ((qp, qdp), (qd_, qdd))) in pipeline.iter().zip(&direct).enumerate() {
        assert!(
            bits(qp) == bits(qd_) && bits(qdp) == bits(qdd),
            "{what}, {iterations} iteration(s): the routes part at step {i}: q {qp} vs {qd_}, q̇ {qdp} vs {qdd}"
        );
    }
    at_limit
}

#[test]
fn the_direct_route_is_the_pipeline_bit_for_bit_on_a_profile_moving_every_joint() {
    let model = common::tx90();
    let amplitude = [60.0, 80.0, 40.0, 10.0, 8.0, 3.0];
    let frequency_hz = [0.7, 0.45, 0.9, 1.3, 1.1, 1.7];
    let tau = |t: f64, q: &JointVector| {
        gravity_torque(&model, q)
            + JointVector::from_fn(|k, _| amplitude[k] * (std::f64::consts::TAU * frequency_hz[k] * t).sin())
    };
    for (iterations, seconds) in [(1, 10.0), (4, 2.0)] {
        assert_routes_agree("every joint moving", iterations, seconds, tau);
    }
}

#[test]
fn the_direct_route_is_the_pipeline_bit_for_bit_with_joints_held_at_their_limits() {
    let model = common::tx90();
    // Joint 5 alone, then joints 2, 3 and 5 at once (rows solved in the pipeline's order).
    let pushes = [
        ("joint 5 at its limit", [0.0, 0.0, 0.0, 0.0, 30.0, 0.0], vec![4]),
        ("joints 2, 3 and 5 at their limits", [0.0, -400.0, 300.0, 0.0, 30.0, 0.0], vec![1, 2, 4]),
    ];
    for (what, push, joints) in pushes {
        let tau = |_t: f64, q: &JointVector| gravity_torque(&model, q) + JointVector::from(push);
        for (iterations, seconds) in [(1, 2.0), (4, 2.0)] {
            let at_limit = assert_routes_agree(what, iterations, seconds, tau);
            for &k in &joints {
                assert!(at_limit[k], "{what}: joint {} is not at its limit, so no row was tested", k + 1);
            }
        }
    }
}

#[test]
fn closed_loop_runs_are_the_same_on_both_routes() {
    let scenario = vs6d_sim::scenario::load(Path::new("scenarios/test1_large_motion.toml")).unwrap();
    let solved = vs6d_sim::scenario::solve(&scenario).unwrap();
    for mut run in vs6d_sim::sim::plan(&scenario, &solved).unwrap() {
        run.duration_s = 2.0;
        run.plant.coriolis = Coriolis::Implicit;
        run.plant.route = PlantRoute::Pipeline;
        let pipeline = vs6d_sim::sim::simulate(&run).unwrap();
        run.plant.route = PlantRoute::Direct;
        let direct = vs6d_sim::sim::simulate(&run).unwrap();
        assert!(pipeline == direct, "{}: the closed-loop runs differ between the routes", run.law);
    }
}

#[test]
fn the_explicit_step_has_the_models_acceleration() {
    let model = common::tx90();
    let qd = JointVector::from([0.5, -0.4, 0.8, -1.0, 1.2, -1.5]);
    let tau = JointVector::from([40.0, -30.0, 12.0, 3.0, -2.0, 0.05]);
    for q in [JointVector::from(Q0), JointVector::from([-1.0, 0.6, -0.4, 1.5, 1.0, -2.0])] {
        let expected = forward_dynamics(&model, &q, &qd, &tau).unwrap();
        for coriolis in [Coriolis::Implicit, Coriolis::Explicit] {
            let config = PlantConfig { coriolis, ..PlantConfig::default() };
            let qdd = acceleration_under(&model, &config, &q, &qd, &tau, DEFAULT_DT_S).unwrap();
            let err = (qdd - expected).norm() / expected.norm();
            println!("{coriolis:?}: |q̈ − q̈_model| / |q̈_model| = {err:.2e}");
            if coriolis == Coriolis::Explicit {
                assert!(err < 1e-9, "explicit q̈ {qdd} vs the model's {expected}");
            }
        }
    }
}

#[test]
fn explicit_coriolis_is_refused_on_the_pipeline_route() {
    let config =
        PlantConfig { coriolis: Coriolis::Explicit, route: PlantRoute::Pipeline, ..PlantConfig::default() };
    assert!(Plant::<6>::new(&common::tx90(), &config, DEFAULT_DT_S).is_err());
}
