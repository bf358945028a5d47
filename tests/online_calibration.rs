//! Uncalibrated cameras (issue 14) in the closed loop: from a guess 20° and 0.2 m off the
//! estimate converges to the true left camera — in eq. (3)'s convention, X_Cl = R·X_b + t,
//! checked against the true rig — while the law reaches the goal; after the rig is bumped it
//! re-converges to the moved camera; the estimate is recorded and read back; the new scenario
//! fields are range-checked.

mod common;

use std::path::Path;

use nalgebra::Point3;
use vs6d_sim::calibration::FitState;
use vs6d_sim::record::{encode_run, read_run_bytes, RunRecordInput};
use vs6d_sim::record::{CONDITION, ESTIMATE};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::{simulate, RunSetup, Status, Trajectory};

use common::standalone;

fn planned(file: &str, law: &str) -> (RunSetup, vs6d_sim::scenario::Scenario) {
    let scenario = load(Path::new(file)).expect("the scenario loads");
    let solved = solve(&scenario).expect("the scenario solves");
    let run = plan(&scenario, &solved).unwrap().into_iter().find(|r| r.law == law).expect("the law runs");
    (run, scenario)
}

fn metrics(
    run: &RunSetup,
    scenario: &vs6d_sim::scenario::Scenario,
    traj: &Trajectory,
) -> vs6d_sim::sim::metrics::Metrics {
    let [w, h] = run.true_rig.common_image_size_px();
    evaluate(traj, &scenario.spec.convergence, w, h)
}

#[test]
fn from_a_coarse_guess_the_estimate_converges_in_eq_3s_convention_and_the_law_reaches_the_goal() {
    let (run, scenario) = planned("scenarios/uncalibrated_start.toml", "pbvs");
    let setup = run.calibration.as_ref().expect("online calibration is on");
    assert_ne!(setup.guess, run.true_rig, "the laws start from a guess");
    let traj = simulate(&run).unwrap();
    let est = &traj.calibration;
    assert_eq!(est.len(), traj.samples.len(), "one estimate per sample");
    assert_eq!(est[0].state, FitState::Guess);
    assert!(est[0].error_deg > 19.0 && est[0].error_mm > 190.0, "{:?}", est[0]);
    // Within 3 s of the start (during the approach) the estimate is within 2° and 20 mm.
    let at_3s = est.iter().find(|s| s.t >= 3.0).unwrap();
    assert!(at_3s.error_deg < 2.0 && at_3s.error_mm < 20.0, "{at_3s:?}");
    let last = est.last().unwrap();
    assert_eq!(last.state, FitState::Fitted);
    assert!(last.error_deg < 1.0 && last.error_mm < 10.0, "{last:?}");
    // The convention: the estimate maps the marker's true base-frame position to where the
    // true left camera sees it (an estimator returning base_from_left, or R̂ᵀ, fails here by
    // metres).
    let p_b = traj.samples.last().unwrap().base_from_marker.translation.vector;
    let seen = run.true_rig.left.to_camera(&p_b);
    let mapped = (last.left_from_base * Point3::from(p_b)).coords;
    assert!(
        (mapped - seen).norm() < 0.01,
        "estimate maps the marker to {mapped}, the camera sees it at {seen}"
    );
    let m = metrics(&run, &scenario, &traj);
    assert_eq!(m.status, Status::Converged, "{}", m.reason);
    assert_eq!(m.estimate.extrinsic_estimate_error_deg, Some(last.error_deg));
    assert!(m.estimate.extrinsic_estimate_settle_s.is_some_and(|t| t < 3.0), "{:?}", m.estimate);
}

#[test]
fn the_same_guess_without_the_estimator_steers_by_the_wrong_camera() {
    // The laws handed the guess for the whole run (what a flipped or frozen estimator would
    // leave them with): PBVS's path bends far more than with the estimate.
    let (mut run, scenario) = planned("scenarios/uncalibrated_start.toml", "pbvs");
    let estimated = metrics(&run, &scenario, &simulate(&run).unwrap());
    run.model_rig = run.calibration.take().unwrap().guess;
    let fixed = metrics(&run, &scenario, &simulate(&run).unwrap());
    assert_eq!(fixed.estimate.extrinsic_estimate_error_deg, None, "no estimate: null in the summary");
    assert!(
        fixed.max_line_deviation_mm > 3.0 * estimated.max_line_deviation_mm,
        "line deviation {} mm with the fixed guess, {} mm estimated",
        fixed.max_line_deviation_mm,
        estimated.max_line_deviation_mm
    );
}

#[test]
fn after_the_rig_is_bumped_the_estimate_follows_the_moved_camera() {
    let (run, scenario) = planned("scenarios/uncalibrated_camera_moved.toml", "6dvs");
    let bump = run.rig_move.expect("the rig moves");
    let traj = simulate(&run).unwrap();
    let est = &traj.calibration;
    let before = est.iter().rev().find(|s| s.t < bump.at_s).unwrap();
    let just_after = est.iter().find(|s| s.t >= bump.at_s).unwrap();
    assert!(before.error_deg < 1.0, "{before:?}");
    assert!(just_after.error_deg > 5.0 && just_after.error_mm > 40.0, "the bump: {just_after:?}");
    let later = est.iter().find(|s| s.t >= bump.at_s + 3.0).unwrap();
    assert!(later.error_deg < 2.0 && later.error_mm < 20.0, "3 s after the bump: {later:?}");
    let m = metrics(&run, &scenario, &traj);
    assert_eq!(m.status, Status::Converged, "{}", m.reason);
    // The goal is its pixels, seen by the moved rig: the marker ends where that rig sees them.
    assert!(m.final_position_error_mm < 2.0, "{}", m.final_position_error_mm);
    assert!(m.estimate.extrinsic_estimate_settle_s.is_some_and(|t| t > bump.at_s && t < bump.at_s + 3.0));
}

#[test]
fn the_estimate_is_recorded_and_reads_back() {
    let (mut run, scenario) = planned("scenarios/uncalibrated_start.toml", "ibvs");
    run.duration_s = 1.0;
    let traj = simulate(&run).unwrap();
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let input = common::record_input(&traj, &run, &urdf, &scenario.source.text);
    let bytes = encode_run(&input).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    for c in [ESTIMATE, CONDITION] {
        let ch = summary.channels.values().find(|ch| ch.topic == c.topic).expect("the channel is there");
        assert_eq!(ch.schema.as_ref().unwrap().name, c.schema);
    }
    assert_eq!(ESTIMATE.schema, "foxglove.PoseInFrame");
    assert_eq!(CONDITION.topic, "/calibration/condition");
    let back = read_run_bytes(&bytes, Path::new("memory")).unwrap().trajectory;
    assert_eq!(back.calibration.len(), traj.calibration.len());
    for (a, b) in back.calibration.iter().zip(&traj.calibration) {
        assert_eq!(
            (a.t, a.state, a.error_deg, a.error_mm, a.pairs),
            (b.t, b.state, b.error_deg, b.error_mm, b.pairs)
        );
        assert!(a.left_from_base.rotation.angle_to(&b.left_from_base.rotation) < 1e-12);
    }
    // A run without the estimator records no calibration channel.
    let mut plain_run = run.clone();
    plain_run.calibration = None;
    let plain = simulate(&plain_run).unwrap();
    assert!(plain.calibration.is_empty());
    let bytes = encode_run(&RunRecordInput { trajectory: &plain, ..input }).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.channels.values().all(|ch| !ch.topic.starts_with("/calibration")));
}

/// The load error of `text` (written beside nothing: `standalone` inlines the include).
fn error_of(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, text).unwrap();
    let msg = load(&path).expect_err("the scenario must be rejected").to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    msg
}

#[test]
fn calibration_and_rig_move_fields_out_of_range_are_one_line_errors() {
    let start = standalone("scenarios/uncalibrated_start.toml");
    for (from, to, field, why) in [
        ("online = true", "online = true\nwindow_s = 0.0", "calibration.window_s", "positive"),
        ("online = true", "online = true\nmin_pairs = 2", "calibration.min_pairs", "at least 3"),
        (
            "guess_rotation_deg = [8.0, -12.0, 14.0]",
            "guess_rotation_deg = [0.0, 0.0, 190.0]",
            "calibration.guess_rotation_deg",
            "180°",
        ),
        ("online = true", "online = true\npoints = \"edges\"", "calibration.points", "unknown variant"),
    ] {
        let text = start.replace(from, to);
        assert_ne!(text, start);
        let msg = error_of(&text);
        assert!(msg.contains(field) && msg.contains(why), "{field}: {why:?} in: {msg}");
    }
    let moved = standalone("scenarios/uncalibrated_camera_moved.toml");
    for at in ["0.0", "45.0", "nan"] {
        let msg = error_of(&moved.replace("at_s = 20.0", &format!("at_s = {at}")));
        assert!(msg.contains("rig_move.at_s") && msg.contains("inside the run"), "{msg}");
    }
}
