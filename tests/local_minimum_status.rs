//! An honest `local_minimum` (issue 21): a run is one only when the law has stopped commanding
//! motion (ρ = ‖J_s J_s⁺ e‖/‖e‖ small) and the error no longer decreases; a slow approach that
//! runs out of time is `not_converged`, with its decay rate; a law at the goal it sees with
//! true error left (an unmodelled lens) is `not_converged` as a biased equilibrium, not as a
//! run out of time.

use std::path::Path;

use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::metrics::Failure;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::turn_about_normal;
use vs6d_sim::sim::{simulate, Status};

#[test]
fn a_slow_approach_that_runs_out_of_time_is_not_a_local_minimum() {
    // Test 1's desired pose, the goal turned 160° about the marker normal: IBVS's joints are
    // nearly still at 40 s with about 1.2 px left (the old "joints still" label called this a
    // local minimum), yet the law still commands nearly all of its error away and the error
    // still shrinks; given 120 s the same run converges.
    let scenario = load(Path::new("scenarios/test1_large_motion.toml")).unwrap();
    let solved = solve(&scenario).unwrap();
    let desired = solved.endpoint("desired").unwrap();
    let mut run = plan(&scenario, &solved).unwrap().into_iter().find(|r| r.law == "ibvs").unwrap();
    turn_about_normal(&mut run, desired.q, &desired.base_from_marker, 160.0).unwrap();
    run.duration_s = 40.0;
    let [w, h] = solved.rig.common_image_size_px();
    let spec = &scenario.spec.convergence;
    let m = evaluate(&simulate(&run).unwrap(), spec, w, h);
    assert_eq!(m.status, Status::NotConverged, "{}", m.reason);
    assert!(m.final_error_px > spec.tolerance_px, "{}", m.final_error_px);
    let decay = m.error_decay_per_s.expect("a decay rate");
    assert!(decay > spec.local_minimum_decay_per_s, "still decreasing: {decay}");
    assert!(m.final_command_ratio > 0.9, "the law still commands motion: ρ = {}", m.final_command_ratio);
    assert!(m.reason.contains("still decreasing") && !m.reason.contains("biased"), "{}", m.reason);
    assert_eq!(m.failure, Some(Failure::TimeOut));
}

#[test]
fn a_run_started_at_a_found_attractive_minimum_is_one() {
    // The start of scenarios/test3_found_local_minimum.toml is 10 mm / 10° from an attractive
    // equilibrium of IBVS's flow (vs6d-sim equilibria finds it).
    let scenario = load(Path::new("scenarios/test3_found_local_minimum.toml")).unwrap();
    let solved = solve(&scenario).unwrap();
    let run = plan(&scenario, &solved)
        .unwrap()
        .into_iter()
        .find(|r| r.law == "ibvs" && r.variant == "nominal")
        .unwrap();
    let [w, h] = solved.rig.common_image_size_px();
    let spec = &scenario.spec.convergence;
    let m = evaluate(&simulate(&run).unwrap(), spec, w, h);
    assert_eq!(m.status, Status::LocalMinimum, "{}", m.reason);
    assert!(m.final_command_ratio < spec.local_minimum_command_ratio, "ρ = {}", m.final_command_ratio);
    assert!(m.error_decay_per_s.is_some_and(|d| d.abs() < spec.local_minimum_decay_per_s));
    assert_eq!(m.failure, Some(Failure::LocalMinimum));
}

#[test]
fn a_law_at_the_goal_it_sees_through_an_unmodelled_lens_is_a_biased_equilibrium() {
    // scenarios/test1_lens_unmodelled.toml: a barrel lens on both cameras the controller does
    // not model. 6DVS zeroes its own error about 4.5 px from the true goal; with the lens in
    // the controller's model the same run converges.
    let scenario = load(Path::new("scenarios/test1_lens_unmodelled.toml")).unwrap();
    let solved = solve(&scenario).unwrap();
    let mut run = plan(&scenario, &solved).unwrap().into_iter().find(|r| r.law == "6dvs").unwrap();
    let [w, h] = solved.rig.common_image_size_px();
    let spec = &scenario.spec.convergence;
    let traj = simulate(&run).unwrap();
    let m = evaluate(&traj, spec, w, h);
    assert_eq!(m.status, Status::NotConverged, "{}", m.reason);
    assert!(m.final_error_px > 2.0 * spec.tolerance_px, "{}", m.final_error_px);
    assert!(m.reason.contains("biased equilibrium") && !m.reason.contains("time ran out"), "{}", m.reason);
    let ratio = vs6d_sim::sim::metrics::own_error_ratio(&traj).unwrap();
    assert!(ratio < vs6d_sim::sim::metrics::OWN_GOAL_ERROR_RATIO, "own error ratio {ratio}");
    assert!(m.error_decay_per_s.is_some_and(|d| d.abs() < spec.local_minimum_decay_per_s));

    run.model_rig.left.distortion = run.true_rig.left.distortion;
    run.model_rig.right.distortion = run.true_rig.right.distortion;
    let modelled = evaluate(&simulate(&run).unwrap(), spec, w, h);
    assert_eq!(modelled.status, Status::Converged, "{}", modelled.reason);
}
