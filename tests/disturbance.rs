//! The `[disturbance]` table: its joint torques are the virtual work of the force (so the
//! Jacobian's rows and sign are right), a push moves the marker with the force and the arm
//! servoes back, and a bad field is named.

mod common;

use nalgebra::Vector3;
use vs6d_sim::disturbance::joint_torques;
use vs6d_sim::disturbance::DisturbanceMsg;
use vs6d_sim::disturbance::DisturbanceSpec;
use vs6d_sim::effect::EffectSpec;
use vs6d_sim::robot::JointVector;
use vs6d_sim::scenario::ConvergenceSpec;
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
/// effect's own.
#[test]
fn a_push_moves_the_marker_with_the_force_and_the_arm_recovers() {
    let mut run = common::run_spec("6dvs", 5.0);
    run.q0 = common::q_ref();
    let spec = DisturbanceSpec { force_n: [20.0, 0.0, 0.0], start_s: 0.5, duration_s: 0.5 };
    run.effects = vec![spec.build(&run.plant_model).expect("the model has a marker frame")];
    let traj = simulate(&run).expect("runs");
    let track = &traj.effects[0];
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
    let peak = m.effects["disturbance_peak_error_px"].expect("the run went past the onset");
    // The same run without the push: its error over the same window is the floor.
    run.effects.clear();
    let plain = simulate(&run).expect("runs");
    let plain_peak = (onset..plain.samples.len()).map(|i| pixel_error(&plain, i, 0)).fold(0.0, f64::max);
    // 20 N moves the marker about half a millimetre at ~1 m from the cameras: ~0.4 px.
    assert!(
        peak > 0.1 && plain_peak < 0.01,
        "the push must show in the image: {peak} px against {plain_peak} px"
    );
    // A run that ends before the onset has the metric, without a value.
    let mut short = common::run_spec("6dvs", 0.3);
    short.effects = vec![spec.build(&short.plant_model).unwrap()];
    let m = evaluate(&simulate(&short).unwrap(), &ConvergenceSpec::default(), 640.0, 480.0);
    assert_eq!(m.effects.get("disturbance_peak_error_px"), Some(&None));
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

/// A claim may test the effect's metric in a scenario that has the effect, and only there.
#[test]
fn a_claim_may_test_the_effect_metric_where_the_effect_is() {
    let dir = tempfile::tempdir().unwrap();
    let claim = "\n[[claims]]\ntext = \"the push shows\"\nlaw = \"6dvs\"\nmetric = \"disturbance_peak_error_px\"\nabove = 1.0\n";
    let text = common::standalone("scenarios/exp3_disturbance.toml") + claim;
    let with = dir.path().join("with.toml");
    std::fs::write(&with, &text).unwrap();
    vs6d_sim::scenario::load(&with).expect("a claim on the effect's metric is valid");
    let table = "[disturbance]\nforce_n = [20.0, 0.0, 0.0]\nstart_s = 20.0\nduration_s = 0.5\n";
    assert!(text.contains(table));
    let without = dir.path().join("without.toml");
    std::fs::write(&without, text.replace(table, "")).unwrap();
    let msg = vs6d_sim::scenario::load(&without).expect_err("no [disturbance], no metric").to_string();
    assert!(msg.contains("claims[0].metric") && msg.contains("unknown metric"), "{msg}");
}

/// The effect's channel is recorded under its schema and reads back message for message.
#[test]
fn the_disturbance_channel_is_recorded_and_reads_back() {
    use std::path::Path;
    use vs6d_sim::record::read_run_bytes;
    use vs6d_sim::record::{encode_run, RunRecordInput};

    let mut run = common::run_spec("6dvs", 1.0);
    run.q0 = common::q_ref();
    let spec = DisturbanceSpec { force_n: [0.0, 15.0, -5.0], start_s: 0.3, duration_s: 0.2 };
    run.effects = vec![spec.build(&run.plant_model).unwrap()];
    let traj = simulate(&run).unwrap();
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let input = common::record_input(&traj, &run, &urdf, "");
    let bytes = encode_run(&input).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let ch = summary.channels.values().find(|ch| ch.topic == "/disturbance").expect("the channel is there");
    assert_eq!(ch.schema.as_ref().unwrap().name, "vs6d.Disturbance");
    assert_eq!(ch.metadata.get("vs6d.effect").map(String::as_str), Some("true"));
    // Every message is valid under the schema the channel declares.
    let doc: serde_json::Value = serde_json::from_slice(&ch.schema.as_ref().unwrap().data).unwrap();
    jsonschema::meta::validate(&doc).expect("a valid JSON Schema");
    let validator = jsonschema::validator_for(&doc).unwrap();
    let mut seen = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/disturbance" {
            let value: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            assert!(validator.validate(&value).is_ok(), "{value}");
            seen += 1;
        }
    }
    assert_eq!(seen, traj.samples.len());
    let back = read_run_bytes(&bytes, Path::new("memory")).unwrap().trajectory;
    let (a, b) = (&back.effects[0], &traj.effects[0]);
    assert_eq!(
        (&a.topic, &a.schema_name, &a.schema, &a.messages),
        (&b.topic, &b.schema_name, &b.schema, &b.messages)
    );
    assert!(
        a.messages.iter().any(|m| m["active"] == true) && a.messages.iter().any(|m| m["active"] == false)
    );
    // A track whose messages do not match the samples is refused, not written short.
    let mut short = traj.clone();
    short.effects[0].messages.pop();
    let err = encode_run(&RunRecordInput { trajectory: &short, ..input }).unwrap_err().to_string();
    assert!(err.contains("/disturbance has"), "{err}");
}

/// `bytes`' messages copied (no metadata) with `extra` messages on one more channel `topic`
/// (message encoding `encoding`, channel metadata `mark`), each at a sample's time.
fn with_extra_channel(
    bytes: &[u8],
    topic: &str,
    encoding: &str,
    mark: Option<&str>,
    extra: usize,
) -> Vec<u8> {
    use std::collections::{BTreeMap, HashMap};
    let mut w = mcap::Writer::new(std::io::Cursor::new(Vec::new())).unwrap();
    let mut ids: HashMap<u16, u16> = HashMap::new();
    let mut times = Vec::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let id = *ids.entry(m.channel.id).or_insert_with(|| {
            let s = m.channel.schema.as_ref().unwrap();
            let schema = w.add_schema(&s.name, &s.encoding, &s.data).unwrap();
            w.add_channel(schema, &m.channel.topic, &m.channel.message_encoding, &m.channel.metadata).unwrap()
        });
        if m.channel.topic == "/joint_state" {
            times.push(m.log_time);
        }
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
        };
        w.write_to_known_channel(&header, &m.data).unwrap();
    }
    let schema = match encoding {
        "json" => w.add_schema("other.Thing", "jsonschema", b"{}").unwrap(),
        _ => w.add_schema("other.Thing", "protobuf", b"\x0a\x01x").unwrap(),
    };
    let metadata = match mark {
        Some(key) => BTreeMap::from([(key.to_string(), "true".to_string())]),
        None => BTreeMap::new(),
    };
    let id = w.add_channel(schema, topic, encoding, &metadata).unwrap();
    for (i, t) in times.iter().take(extra).enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: i as u32,
            log_time: *t,
            publish_time: *t,
        };
        let data: &[u8] = if encoding == "json" { b"{\"x\": 1}" } else { b"\x08\x96\x01" };
        w.write_to_known_channel(&header, data).unwrap();
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

/// The reader takes only channels the writer marked as an effect's: another tool's channel
/// (here protobuf, unmarked) is skipped as before, and a marked channel short of messages is
/// an error naming it.
#[test]
fn only_marked_channels_read_back_as_effects() {
    use std::path::Path;
    use vs6d_sim::record::encode_run;
    use vs6d_sim::record::read_run_bytes;
    let run = common::run_spec("6dvs", 0.2);
    let traj = simulate(&run).unwrap();
    let urdf = std::fs::read_to_string("urdf/tx90.urdf").unwrap();
    let bytes = encode_run(&common::record_input(&traj, &run, &urdf, "")).unwrap();
    let n = traj.samples.len();
    let foreign = with_extra_channel(&bytes, "/other", "protobuf", None, n);
    let back = read_run_bytes(&foreign, Path::new("foreign.mcap")).expect("a foreign channel is skipped");
    assert!(back.trajectory.effects.is_empty());
    assert_eq!(back.trajectory.samples.len(), n);
    let full = with_extra_channel(&bytes, "/pushed", "json", Some("vs6d.effect"), n);
    let back = read_run_bytes(&full, Path::new("full.mcap")).unwrap().trajectory;
    assert_eq!((back.effects.len(), back.effects[0].messages.len()), (1, n));
    // A recording written before the rename marks its channel `vs6d.feature`: still read.
    let earlier = with_extra_channel(&bytes, "/pushed", "json", Some("vs6d.feature"), n);
    let back = read_run_bytes(&earlier, Path::new("earlier.mcap")).unwrap().trajectory;
    assert_eq!((back.effects.len(), back.effects[0].messages.len()), (1, n));
    let short = with_extra_channel(&bytes, "/pushed", "json", Some("vs6d.effect"), n - 1);
    let err = read_run_bytes(&short, Path::new("short.mcap")).unwrap_err().to_string();
    assert!(err.contains(&format!("/pushed has {} messages but /joint_state has {n}", n - 1)), "{err}");
}

/// A run that may end once its outcome is decided (a sweep's) is not decided while the
/// force may still act: converged from the start, it would stop after settling, before the
/// push; with the push it runs past the push's end.
#[test]
fn a_run_that_may_stop_early_still_takes_the_push() {
    let c = ConvergenceSpec::default();
    let mut run = common::run_spec("6dvs", 5.0);
    run.q0 = common::q_ref();
    run.early_stop = Some(vs6d_sim::sim::EarlyStop {
        tolerance_px: c.tolerance_px,
        settle_s: 0.2,
        still_rad_s: c.still_rad_s,
        local_minimum_command_ratio: c.local_minimum_command_ratio,
        local_minimum_decay_per_s: c.local_minimum_decay_per_s,
        limit_margin_rad: 0.1,
    });
    let end = |run: &vs6d_sim::sim::RunSetup| simulate(run).unwrap().samples.last().unwrap().t;
    let plain_end = end(&run);
    let spec = DisturbanceSpec { force_n: [20.0, 0.0, 0.0], start_s: 1.0, duration_s: 0.5 };
    run.effects = vec![spec.build(&run.plant_model).unwrap()];
    let pushed_end = end(&run);
    assert!(plain_end < 1.0 && (1.5..5.0).contains(&pushed_end), "{plain_end} s, {pushed_end} s");
}

/// `vs6d-sim run` on the example scenario: the metric is in summary.json for each run and in
/// a third table of the printout.
#[test]
fn the_cli_reports_the_effect_metric() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["scenarios/exp3_disturbance.toml", "--duration", "21", "--no-mcap"];
    let (out, summary) = common::run_summary(&args, dir.path());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("disturbance_peak_error_px"), "{stdout}");
    for r in summary["runs"].as_array().unwrap() {
        let peak = r["disturbance_peak_error_px"].as_f64().expect("a number");
        assert!(peak > 1.0, "the 20 N push shows: {r}");
    }
}
