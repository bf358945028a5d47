//! Test 1 with a 7 kg payload (the TX90's nominal rating) that the controller's model does
//! not know, on top of its default nominal-model errors: every law converges because θ̂
//! adapts, the payload's mass estimate moves toward the truth, and with θ̂ frozen the same
//! run fails.

use std::path::Path;

use rayon::prelude::*;
use vs6d_sim::robot::JointVector;
use vs6d_sim::robot::{regressor, ParameterVector, N_PARAMS};
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::{simulate, RunSetup, Status};

const PAYLOAD_KG: f64 = 7.0;
/// Index in θ of link 6's mass (it carries the flange, the marker and the payload).
const LINK6_MASS: usize = 50;

fn runs(adaptation_gain: Option<f64>) -> (Vec<RunSetup>, vs6d_sim::scenario::Scenario) {
    let mut scenario = load(Path::new("scenarios/test1_large_motion.toml")).unwrap();
    scenario.spec.plant.payload_kg = PAYLOAD_KG;
    if let Some(g) = adaptation_gain {
        scenario.spec.controller.adaptation_gain = g;
        // θ̂ frozen means all of it: the friction parameters too (issue 25).
        if g == 0.0 {
            scenario.spec.controller.friction_adaptation = false;
        }
    }
    let solved = solve(&scenario).unwrap();
    (plan(&scenario, &solved).unwrap(), scenario)
}

#[test]
fn an_unknown_7_kg_payload_is_learnt_and_every_law_converges() {
    let (runs, scenario) = runs(None);
    assert_eq!(runs.len(), 5, "Test 1 runs all five laws");
    let run = &runs[0];
    let truth = run.plant_model.with_payload("marker", PAYLOAD_KG).unwrap().parameters();
    let start = run.controller_model.parameters();
    assert_eq!(truth.len(), N_PARAMS);
    let results: Vec<_> = runs.par_iter().map(|r| (r, simulate(r).unwrap())).collect();
    for (r, traj) in &results {
        let [w, h] = r.true_rig.common_image_size_px();
        let m = evaluate(traj, &scenario.spec.convergence, w, h);
        assert_eq!(m.status, Status::Converged, "{}: {:?} ({})", r.law, m.status, m.reason);
        assert!(m.final_error_px < 0.5, "{}: {} px", r.law, m.final_error_px);
        // The individual parameters are not identifiable from one motion, but what they are
        // for is: the gravity torque θ̂ predicts at the goal approaches the true one.
        let q = traj.samples.last().unwrap().q;
        let z = JointVector::zeros();
        let y = regressor(&r.controller_model, &q, &z, &z, &z);
        let gravity = |theta: &[f64]| y * ParameterVector::from_column_slice(theta);
        let g_true = gravity(truth.as_slice());
        let before = (gravity(start.as_slice()) - g_true).norm();
        let after = (gravity(&traj.theta_hat) - g_true).norm();
        let (m0, m_end, m_true) = (start[LINK6_MASS], traj.theta_hat[LINK6_MASS], truth[LINK6_MASS]);
        println!(
            "{}: |ĝ − g| at the goal {before:.2} → {after:.2} N·m; link-6 mass {m0:.3} → {m_end:.3} kg (truth {m_true:.3})",
            r.law
        );
        assert!(after < 0.2 * before, "{}: |ĝ − g| {before:.2} → {after:.2} N·m", r.law);
        assert!(m_end > m0 && m_end < m_true + 1.0, "{}: link-6 mass {m0:.3} → {m_end:.3} kg", r.law);
    }
}

#[test]
fn with_theta_frozen_the_same_payload_defeats_the_controller() {
    let (frozen, scenario) = runs(Some(0.0));
    let r = frozen.iter().find(|r| r.law == "ibvs").unwrap();
    let [w, h] = r.true_rig.common_image_size_px();
    let m = evaluate(&simulate(r).unwrap(), &scenario.spec.convergence, w, h);
    assert_ne!(m.status, Status::Converged, "frozen θ̂ converged: {} px", m.final_error_px);
    assert!(m.final_error_px > 10.0, "frozen θ̂ ends {} px from the goal", m.final_error_px);
}
