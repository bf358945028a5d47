//! A moving target's feed-forward: ∂e/∂t of every law, found from a second copy of the law
//! at the goal a moment earlier, matches a central difference of the law's error along a
//! moving goal; and in closed loop (Experiment 1) feed-forward cuts 6DVS's tracking error,
//! which it would not if its sign were flipped (the flipped term doubles the lag instead);
//! the target is recorded in MCAP and reads back.

mod common;

use std::path::Path;

use nalgebra::DVector;
use vs6d_sim::laws::registry::{build, names, LawSettings};
use vs6d_sim::laws::LawContext;
use vs6d_sim::moving_target::observation_of;
use vs6d_sim::record::read_run_bytes;
use vs6d_sim::record::{encode_run, RunRecordInput};
use vs6d_sim::robot::JointVector;
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::goal_rate;
use vs6d_sim::sim::metrics::evaluate;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::simulate;
use vs6d_sim::vision::{observe, Marker, PixelNoise};

fn pixels(obs: &vs6d_sim::vision::StereoObservation) -> Vec<f64> {
    obs.left.iter().chain(obs.right.iter()).flat_map(|p| [p.unwrap().x, p.unwrap().y]).collect()
}

#[test]
fn every_laws_goal_rate_matches_a_central_difference_of_its_error() {
    let model = common::tx90();
    let rig = common::facing_rig(&model);
    let marker = Marker::square(0.1);
    let ctx = LawContext { rig: &rig, marker: &marker };
    let q_now = common::q_ref() + JointVector::new(0.05, -0.04, 0.03, 0.06, -0.05, 0.08);
    let current = observe(&rig, &marker, &common::marker_pose(&model, &q_now), &mut PixelNoise::none());
    // The goal moves as the marker would along a joint-space line through q_ref.
    let dq = JointVector::new(0.10, -0.06, 0.08, -0.12, 0.09, 0.15);
    let goal_px = |t: f64| {
        let pose = common::marker_pose(&model, &(common::q_ref() + dq * t));
        pixels(&observe(&rig, &marker, &pose, &mut PixelNoise::none()))
    };
    let delta = 1e-4;
    let desired = goal_px(0.0);
    let rate: Vec<f64> =
        goal_px(delta).iter().zip(goal_px(-delta)).map(|(a, b)| (a - b) / (2.0 * delta)).collect();
    for name in names() {
        let settings = LawSettings::default();
        let mut law = build(name, &settings).unwrap();
        law.set_goal(&ctx, &observation_of(&desired)).unwrap();
        let mut earlier = law.clone_law();
        let analytic = goal_rate(law.as_ref(), earlier.as_mut(), &ctx, &current, &desired, &rate).unwrap();
        let e_at = |t: f64| -> DVector<f64> {
            let mut l = build(name, &settings).unwrap();
            l.set_goal(&ctx, &observation_of(&goal_px(t))).unwrap();
            l.evaluate(&ctx, &current).unwrap().e
        };
        let numeric = (e_at(delta) - e_at(-delta)) / (2.0 * delta);
        let scale = numeric.amax().max(1e-9);
        let worst = (&analytic - &numeric).amax() / scale;
        assert!(numeric.amax() > 1e-3, "{name}: the goal's motion must move the error");
        // The loop's step h = 4 ms is a backward difference: first-order accurate.
        assert!(worst < 2e-2, "{name}: ∂e/∂t off by {worst:.2e} of its size\n{analytic}\n{numeric}");
    }
}

#[test]
fn feed_forward_cuts_the_tracking_error_of_experiment_1() {
    let scenario = load(Path::new("scenarios/exp1_teach_execute.toml")).unwrap();
    let solved = solve(&scenario).unwrap();
    let runs: Vec<_> = plan(&scenario, &solved).unwrap().into_iter().filter(|r| r.law == "6dvs").collect();
    let variants: Vec<&str> = runs.iter().map(|r| r.variant.as_str()).collect();
    assert_eq!(variants, ["nominal", "no_feed_forward"]);
    let rms: Vec<f64> = runs
        .iter()
        .map(|r| {
            let traj = simulate(r).unwrap();
            assert!(traj.stop.is_none(), "{}: {:?}", r.variant, traj.stop);
            let [w, h] = r.true_rig.common_image_size_px();
            let m = evaluate(&traj, &scenario.spec.convergence, w, h);
            m.tracking.tracking_rms_mm.expect("a tracking run has tracking figures")
        })
        .collect();
    assert!(rms[0] < 5.0, "with feed-forward: {:.2} mm RMS", rms[0]);
    assert!(rms[0] < 0.5 * rms[1], "feed-forward {:.2} mm vs without {:.2} mm", rms[0], rms[1]);
}

#[test]
fn a_tracking_run_records_its_target_and_reads_it_back() {
    let scenario = load(Path::new("scenarios/exp1_teach_execute.toml")).unwrap();
    let solved = solve(&scenario).unwrap();
    let mut run = plan(&scenario, &solved).unwrap().remove(0);
    run.duration_s = 6.0;
    let traj = simulate(&run).unwrap();
    assert_eq!(traj.target.len(), traj.samples.len());
    let bytes = encode_run(&RunRecordInput::for_run(&traj, &run, &scenario, "<robot/>", "test")).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let topics: Vec<&str> = summary.channels.values().map(|c| c.topic.as_str()).collect();
    for topic in ["/target/pose", "/target/intended_pose", "/target/features"] {
        assert!(topics.contains(&topic), "{topic} missing from {topics:?}");
    }
    let back = read_run_bytes(&bytes, Path::new("memory.mcap")).unwrap().trajectory;
    assert_eq!(back.target, traj.target);
    // A run without a target registers none of the target's channels.
    let test1 = load(Path::new("scenarios/test1_large_motion.toml")).unwrap();
    let solved1 = solve(&test1).unwrap();
    let mut plain = plan(&test1, &solved1).unwrap().remove(0);
    plain.duration_s = 0.2;
    let traj1 = simulate(&plain).unwrap();
    let bytes1 = encode_run(&RunRecordInput::for_run(&traj1, &plain, &test1, "<robot/>", "test")).unwrap();
    let summary1 = mcap::Summary::read(&bytes1).unwrap().unwrap();
    assert!(summary1.channels.values().all(|c| !c.topic.starts_with("/target")));
}
