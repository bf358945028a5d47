//! The `[disturbance]` table: its joint torques are the virtual work of the force (so the
//! Jacobian's rows and sign are right), a push moves the marker with the force and the arm
//! servoes back, and a bad field is named.

mod common;

use nalgebra::Vector3;
use vs6d_sim::disturbance::force::joint_torques;
use vs6d_sim::disturbance::message::DisturbanceMsg;
use vs6d_sim::disturbance::DisturbanceSpec;
use vs6d_sim::feature::FeatureSpec;
use vs6d_sim::robot::JointVector;
use vs6d_sim::scenario::spec::ConvergenceSpec;
use vs6d_sim::sim::metrics::{evaluate, pixel_error};
use vs6d_sim::sim::simulate;

/// τ_ext·δq = F·δp for small δq, δp the marker origin's displacement through FK.
#[test]
fn joint_torques_are_the_virtual_work_of_the_force() {
    let model = common::tx90();
    let frame = model.frame("marker").unwrap().clone();
    let f = Vector3::new(20.0, -7.0, 13.0);
    for (q, dq) in [
        (common::q_ref(), JointVector::new(1.0, -0.5, 0.3, 0.7, -0.9, 0.4)),
        (
            common::q_ref() + JointVector::new(0.3, -0.2, 0.1, 0.5, 0.2, -0.4),
            JointVector::new(-0.2, 0.8, 0.6, -0.1, 0.3, 1.0),
        ),
    ] {
        let tau = joint_torques(&model, &q, &frame, &f);
        let h = 1e-6;
        let p = |q: JointVector| common::marker_pose(&model, &q).translation.vector;
        let dp = (p(q + dq * h) - p(q - dq * h)) / (2.0 * h);
        let (work_joint, work_cart) = (tau.dot(&dq), f.dot(&dp));
        assert!(
            (work_joint - work_cart).abs() < 1e-6 * (1.0 + work_cart.abs()),
            "{work_joint} vs {work_cart}"
        );
    }
}

/// Converged at the goal, pushed along base +x for 0.5 s: the marker first moves with the
/// force (its displacement has a positive component along F, as the arm's mobility
/// J M⁻¹ Jᵀ is positive definite; a flipped sign would move it against F), then the arm brings
/// the image back within tolerance after the force ends. The message and the metric are the
/// feature's own.
#[test]
fn a_push_moves_the_marker_with_the_force_and_the_arm_recovers() {
    let mut run = common::run_spec("6dvs", 5.0);
    run.q0 = common::q_ref();
    let spec = DisturbanceSpec { force_n: [20.0, 0.0, 0.0], start_s: 0.5, duration_s: 0.5 };
    run.features = vec![spec.build(&run.plant_model).expect("the model has a marker frame")];
    let traj = simulate(&run).expect("runs");
    let track = &traj.features[0];
    assert_eq!((track.topic.as_str(), track.messages.len()), ("/disturbance", traj.samples.len()));
    let msgs: Vec<DisturbanceMsg> =
        track.messages.iter().map(|m| serde_json::from_value(m.clone()).unwrap()).collect();
    let onset = msgs.iter().position(|d| d.active).expect("the force acts");
    assert!((traj.samples[onset].t - 0.5).abs() < 0.011, "onset at {} s", traj.samples[onset].t);
    let last = onset + msgs[onset..].iter().position(|d| !d.active).expect("the force ends") - 1;
    let at_onset = traj.samples[onset].base_from_marker.translation.vector;
    let moved = traj.samples[last].base_from_marker.translation.vector - at_onset;
    let f = Vector3::from(spec.force_n);
    assert!(moved.dot(&f.normalize()) > 1e-4, "pushed by {moved:?} under {f:?}");
    // The message's torques are the force's virtual work at the recorded q.
    let expected =
        joint_torques(&run.plant_model, &traj.samples[onset].q, run.plant_model.frame("marker").unwrap(), &f);
    assert_eq!(msgs[onset].tau_ext_nm, <[f64; 6]>::from(expected));
    let tol = ConvergenceSpec::default().tolerance_px;
    let end = traj.samples.len() - 1;
    assert!(pixel_error(&traj, end, 0) < tol, "{} px at the end", pixel_error(&traj, end, 0));
    let m = evaluate(&traj, &ConvergenceSpec::default(), 640.0, 480.0);
    let peak = *m.features.get("disturbance_peak_error_px").expect("a run with a disturbance has the metric");
    // The same run without the push: its error over the same window is the floor.
    run.features.clear();
    let plain = simulate(&run).expect("runs");
    assert!(plain.features.is_empty());
    let plain_peak = (onset..plain.samples.len()).map(|i| pixel_error(&plain, i, 0)).fold(0.0, f64::max);
    // 20 N moves the marker about half a millimetre at ~1 m from the cameras: ~0.4 px.
    assert!(
        peak > 0.1 && plain_peak < 0.01,
        "the push must show in the image: {peak} px against {plain_peak} px"
    );
    assert!(evaluate(&plain, &ConvergenceSpec::default(), 640.0, 480.0).features.is_empty());
}

/// A bad `[disturbance]` field is one error naming the file, line and field.
#[test]
fn a_bad_disturbance_field_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::standalone("scenarios/exp3_disturbance.toml");
    let path = dir.path().join("case.toml");
    std::fs::write(&path, text.replace("duration_s = 0.5", "duration_s = -0.5")).unwrap();
    let msg = vs6d_sim::scenario::load(&path).expect_err("rejected").to_string();
    assert!(msg.contains("disturbance.duration_s"), "{msg}");
    assert!(msg.contains("case.toml:"), "{msg}");
}

/// A claim may test the feature's metric in a scenario that has the feature, and only there.
#[test]
fn a_claim_may_test_the_feature_metric_where_the_feature_is() {
    let dir = tempfile::tempdir().unwrap();
    let claim = "\n[[claims]]\ntext = \"the push shows\"\nlaw = \"6dvs\"\nmetric = \"disturbance_peak_error_px\"\nabove = 1.0\n";
    let text = common::standalone("scenarios/exp3_disturbance.toml") + claim;
    let with = dir.path().join("with.toml");
    std::fs::write(&with, &text).unwrap();
    vs6d_sim::scenario::load(&with).expect("a claim on the feature's metric is valid");
    let table = "[disturbance]\nforce_n = [20.0, 0.0, 0.0]\nstart_s = 20.0\nduration_s = 0.5\n";
    assert!(text.contains(table));
    let without = dir.path().join("without.toml");
    std::fs::write(&without, text.replace(table, "")).unwrap();
    let msg = vs6d_sim::scenario::load(&without).expect_err("no [disturbance], no metric").to_string();
    assert!(msg.contains("claims[0].metric") && msg.contains("unknown metric"), "{msg}");
}

/// The feature's channel is recorded under its schema and reads back message for message.
#[test]
fn the_disturbance_channel_is_recorded_and_reads_back() {
    use std::path::Path;
    use vs6d_sim::record::mcap_reader::read_run_bytes;
    use vs6d_sim::record::mcap_writer::{encode_run, RunRecordInput};

    let mut run = common::run_spec("6dvs", 1.0);
    run.q0 = common::q_ref();
    let spec = DisturbanceSpec { force_n: [0.0, 15.0, -5.0], start_s: 0.3, duration_s: 0.2 };
    run.features = vec![spec.build(&run.plant_model).unwrap()];
    let traj = simulate(&run).unwrap();
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let input = common::record_input(&traj, &run, &urdf, "");
    let bytes = encode_run(&input).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let ch = summary.channels.values().find(|ch| ch.topic == "/disturbance").expect("the channel is there");
    assert_eq!(ch.schema.as_ref().unwrap().name, "vs6d.Disturbance");
    let back = read_run_bytes(&bytes, Path::new("memory")).unwrap().trajectory;
    let (a, b) = (&back.features[0], &traj.features[0]);
    assert_eq!(
        (&a.topic, &a.schema_name, &a.schema, &a.messages),
        (&b.topic, &b.schema_name, &b.schema, &b.messages)
    );
    assert!(
        a.messages.iter().any(|m| m["active"] == true) && a.messages.iter().any(|m| m["active"] == false)
    );
    // Without the feature there is no such channel.
    let mut plain_run = run.clone();
    plain_run.features.clear();
    let plain = simulate(&plain_run).unwrap();
    let bytes = encode_run(&RunRecordInput { trajectory: &plain, ..input }).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(summary.channels.values().all(|ch| ch.topic != "/disturbance"));
}
