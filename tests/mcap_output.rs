//! A run's MCAP recording: complete (summary, indexes, metadata, attachment), every message
//! valid against its channel's JSON Schema, per-channel times monotonic, readable back, and
//! the same bytes of payload whatever the run or the thread count.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use vs6d_sim::record::{encode_run, read_run, write_run, RunRecordInput, CHANNELS, METADATA_NAME};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::{simulate, RunSetup, Trajectory};

const SCENARIO: &str = "scenarios/test1_large_motion.toml";
const URDF: &str = "urdf/tx90.urdf";

struct Fixture {
    runs: Vec<RunSetup>,
    scenario_text: String,
    include_text: String,
    urdf_text: String,
}

fn fixture(duration_s: f64) -> Fixture {
    let mut scenario = load(Path::new(SCENARIO)).expect("Test 1 loads");
    scenario.spec.duration_s = duration_s;
    let solved = solve(&scenario).expect("Test 1 solves");
    Fixture {
        runs: plan(&scenario, &solved).expect("Test 1 plans"),
        scenario_text: scenario.source.text.clone(),
        include_text: scenario.include.as_ref().expect("Test 1 includes common.toml").text.clone(),
        urdf_text: std::fs::read_to_string(URDF).expect("the URDF reads"),
    }
}

fn input<'a>(f: &'a Fixture, run: &'a RunSetup, traj: &'a Trajectory) -> RunRecordInput<'a> {
    RunRecordInput {
        trajectory: traj,
        robot: &run.plant_model,
        rig: &run.true_rig,
        marker: &run.marker,
        scenario_name: "test1_large_motion",
        scenario_toml: &f.scenario_text,
        include_toml: Some(&f.include_text),
        urdf_text: &f.urdf_text,
        git_revision: "test",
        safety: None,
    }
}

/// (topic, log time, payload) of every message, in file order.
fn messages(bytes: &[u8]) -> Vec<(String, u64, Vec<u8>)> {
    mcap::MessageStream::new(bytes)
        .expect("the file starts as MCAP")
        .map(|m| {
            let m = m.expect("every message reads");
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect()
}

fn metadata(bytes: &[u8]) -> BTreeMap<String, String> {
    let summary = mcap::Summary::read(bytes).unwrap().unwrap();
    let index = summary.metadata_indexes.iter().find(|m| m.name == METADATA_NAME).expect("vs6d-sim metadata");
    mcap::read::metadata(bytes, index).unwrap().metadata
}

#[test]
fn recording_is_complete_valid_and_reads_back() {
    let f = fixture(2.0);
    let run = &f.runs[0];
    let traj = simulate(run).expect("the run starts");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("6dvs.mcap");
    let size = write_run(&path, &input(&f, run, &traj)).expect("the recording writes");
    let leftovers: Vec<PathBuf> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(leftovers, vec![path.clone()], "only the final file is left");
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(bytes.len() as u64, size);

    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert!(!summary.chunk_indexes.is_empty(), "chunk indexes");
    assert_eq!(summary.channels.len(), CHANNELS.len());
    assert_eq!(stats.channel_count as usize, CHANNELS.len());
    for ch in summary.channels.values() {
        assert_eq!(ch.message_encoding, "json", "{}", ch.topic);
        let schema = ch.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema", "{}", ch.topic);
        assert!(
            stats.channel_message_counts.get(&ch.id).copied().unwrap_or(0) > 0,
            "{} has messages",
            ch.topic
        );
    }
    let attachment =
        summary.attachment_indexes.iter().find(|a| a.name == "robot.urdf").expect("URDF attachment");
    let urdf = mcap::read::attachment(&bytes, attachment).unwrap();
    assert_eq!(urdf.data.as_ref(), f.urdf_text.as_bytes());
    let meta = metadata(&bytes);
    for (k, v) in [
        ("law", "6dvs"),
        ("variant", "nominal"),
        ("scenario", "test1_large_motion"),
        ("git_revision", "test"),
    ] {
        assert_eq!(meta.get(k).map(String::as_str), Some(v), "metadata {k}");
    }
    assert_eq!(meta["scenario_toml"], f.scenario_text);
    assert_eq!(meta["crate_version"], env!("CARGO_PKG_VERSION"));

    // Every message against its schema; times monotonic and log = publish per channel.
    let mut validators: HashMap<u16, jsonschema::Validator> = HashMap::new();
    let mut last: HashMap<String, (u64, u32)> = HashMap::new();
    let mut count = 0;
    let mut sizes: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m.channel.schema.as_ref().unwrap();
        let validator = validators.entry(schema.id).or_insert_with(|| {
            let doc: Value = serde_json::from_slice(&schema.data).expect("the schema is JSON");
            if let Err(e) = jsonschema::meta::validate(&doc) {
                panic!("{}: schema {} is not a valid JSON Schema: {e}", m.channel.topic, schema.name);
            }
            jsonschema::validator_for(&doc).expect("the schema compiles")
        });
        let value: Value = serde_json::from_slice(&m.data).unwrap();
        if let Err(e) = validator.validate(&value) {
            panic!(
                "{} message {} at {} ns: {e} (at {})",
                m.channel.topic,
                m.sequence,
                m.log_time,
                e.instance_path()
            );
        }
        assert_eq!(m.log_time, m.publish_time);
        if let Some((t, seq)) = last.get(&m.channel.topic) {
            assert!(m.log_time >= *t, "{}: time goes back at {} ns", m.channel.topic, m.log_time);
            assert_eq!(m.sequence, seq + 1, "{}: sequence", m.channel.topic);
        }
        last.insert(m.channel.topic.clone(), (m.log_time, m.sequence));
        *sizes.entry(m.channel.topic.clone()).or_default() += m.data.len();
        count += 1;
    }
    assert_eq!(count as u64, stats.message_count);
    eprintln!("{} bytes, {count} messages; uncompressed payload bytes per topic: {sizes:?}", bytes.len());

    let read = read_run(&path).expect("the recording reads back");
    let rec = &read.trajectory;
    assert_eq!(read.metadata.image_size_px, Some([640.0, 480.0]), "the left image size from the calibration");
    assert_eq!((rec.law.as_str(), rec.variant.as_str()), ("6dvs", "nominal"));
    assert_eq!(rec.samples.len(), traj.samples.len());
    let (s0, r0) = (&traj.samples[10], 10);
    assert_eq!(rec.samples[r0].t, s0.t);
    assert_eq!(rec.samples[r0].q, s0.q);
    assert_eq!(rec.samples[r0].base_from_marker.translation.x, s0.base_from_marker.translation.x);
    assert_eq!(rec.samples[r0].left_px[2], s0.left_px[2]);
    assert_eq!(rec.samples[r0].e, s0.e);
    assert_eq!(rec.samples[r0].twist[5], s0.twist[5]);
    assert_eq!(rec.goals.len(), traj.goals.len());
    assert_eq!(rec.goals[rec.goal_index_at(1.0)].left_px[0], traj.goals[0].left_px[0]);
    // One shape of a finished run: what was simulated is what reads back, bit for bit.
    assert_eq!(rec.samples, traj.samples);
    assert_eq!(rec.goals, traj.goals);
    assert_eq!(rec.stop, traj.stop);
    assert_eq!(&rec.events[..traj.events.len()], &traj.events[..], "then the closing status event");
    assert_eq!(rec.events.last().map(|e| e.kind), Some(vs6d_sim::sim::EventKind::Status));
    assert_eq!(read.metadata.scenario, "test1_large_motion");
    assert_eq!(read.metadata.scenario_toml, f.scenario_text);
}

#[test]
fn unwritable_destination_leaves_no_partial_file() {
    let f = fixture(0.1);
    let traj = simulate(&f.runs[0]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // The final name is a non-empty directory, so the rename fails after the partial is written.
    let path = dir.path().join("taken.mcap");
    std::fs::create_dir(&path).unwrap();
    std::fs::write(path.join("keep"), b"").unwrap();
    let err = write_run(&path, &input(&f, &f.runs[0], &traj)).unwrap_err();
    assert!(err.to_string().contains("taken.mcap"), "{err}");
    assert!(!dir.path().join("taken.mcap.partial").exists());
}

#[test]
fn same_run_gives_the_same_payloads() {
    let f = fixture(1.0);
    let run = &f.runs[1];
    let a = encode_run(&input(&f, run, &simulate(run).unwrap())).unwrap();
    let b = encode_run(&input(&f, run, &simulate(run).unwrap())).unwrap();
    assert_eq!(messages(&a), messages(&b));
    assert_eq!(metadata(&a), metadata(&b));
}

#[test]
fn thread_count_does_not_change_the_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let common = std::fs::canonicalize("scenarios/common.toml").unwrap();
    let text = std::fs::read_to_string(SCENARIO)
        .unwrap()
        .replace("duration_s = 40.0", "duration_s = 1.5")
        .replace("include = \"common.toml\"", &format!("include = {:?}", common.to_string_lossy()));
    let scenario = dir.path().join("short.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = |jobs: &str| {
        let d = dir.path().join(format!("j{jobs}"));
        let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
            .args(["run", scenario.to_str().unwrap(), "--out", d.to_str().unwrap(), "-j", jobs])
            .output()
            .expect("the binary runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        d
    };
    let (d1, d2) = (out("1"), out("2"));
    for law in &vs6d_sim::scenario::load(Path::new(SCENARIO)).expect("loads").spec.laws {
        let read = |d: &Path| std::fs::read(d.join(format!("{law}.mcap"))).expect("a recording per law");
        let (a, b) = (read(&d1), read(&d2));
        assert!(!messages(&a).is_empty());
        assert_eq!(messages(&a), messages(&b), "{law}");
        assert_eq!(metadata(&a), metadata(&b), "{law}");
    }
}

#[test]
fn no_mcap_flag_writes_only_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let common = std::fs::canonicalize("scenarios/common.toml").unwrap();
    let text = std::fs::read_to_string(SCENARIO)
        .unwrap()
        .replace("duration_s = 40.0", "duration_s = 0.2")
        .replace("include = \"common.toml\"", &format!("include = {:?}", common.to_string_lossy()));
    let scenario = dir.path().join("short.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim"))
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--laws",
            "pbvs",
            "--no-mcap",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["summary.json".to_string()]);
    // A summary-only rerun over a batch with recordings keeps them.
    let run = |extra: &[&str]| {
        let mut args =
            vec!["run", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), "--laws", "pbvs"];
        args.extend_from_slice(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_vs6d-sim")).args(&args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run(&[]);
    let recorded = std::fs::read(out.join("pbvs.mcap")).expect("a recording");
    run(&["--no-mcap"]);
    assert_eq!(std::fs::read(out.join("pbvs.mcap")).expect("kept"), recorded);
    assert!(out.join("summary.json").exists());
}
