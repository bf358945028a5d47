//! Images mode's recording: every `[record] image_every`th camera frame as a PNG on
//! `/camera/{left,right}/image` (foxglove.CompressedImage) with the detector's corners on
//! `/camera/{left,right}/detections` (foxglove.ImageAnnotations). Every message validates
//! against its channel's schema, the schemas have the official Foxglove fields, and each
//! PNG decodes to the very frame the detector was given.

mod common;

use std::path::Path;

use serde_json::Value;
use vs6d_sim::imaging::GrayImage;
use vs6d_sim::record::{base64_decode, encode_run, schema_document};
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::{plan, simulate, RunSetup, Trajectory};

const SCENARIO: &str = "scenarios/test1_images.toml";

/// Test 1 in images mode for `duration_s`, the 6DVS run with every `every`th frame kept.
fn images_run(duration_s: f64, every: usize) -> (RunSetup, Trajectory) {
    let mut scenario = load(Path::new(SCENARIO)).expect("the images scenario loads");
    scenario.spec.duration_s = duration_s;
    let solved = solve(&scenario).expect("it solves");
    let mut run = plan(&scenario, &solved).unwrap().into_iter().find(|r| r.law == "6dvs").unwrap();
    run.image_every = every;
    let traj = simulate(&run).expect("the run starts");
    (run, traj)
}

fn recording(run: &RunSetup, traj: &Trajectory) -> Vec<u8> {
    encode_run(&common::record_input(traj, run, "<robot/>", "")).expect("the recording encodes")
}

fn png_image(value: &Value) -> GrayImage {
    assert_eq!(value["format"], "png");
    let bytes = base64_decode(value["data"].as_str().unwrap()).expect("data is base64");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut pixels = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut pixels).expect("a PNG frame");
    assert_eq!((info.color_type, info.bit_depth), (png::ColorType::Grayscale, png::BitDepth::Eight));
    pixels.truncate(info.buffer_size());
    GrayImage { width: info.width, height: info.height, pixels }
}

fn ns(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

#[test]
fn kept_frames_are_every_nth_exposure_from_the_first() {
    let (run, traj) = images_run(1.0, 5);
    let camera_dt = run.timing.camera_dt_s;
    let times: Vec<f64> = traj.frames.iter().map(|f| f.t).collect();
    let expected: Vec<f64> =
        (0..).map(|n| (5 * n) as f64 * camera_dt).take_while(|t| *t <= 1.0 + 1e-9).collect();
    assert_eq!(times.len(), expected.len(), "{times:?}");
    for (t, e) in times.iter().zip(&expected) {
        assert!((t - e).abs() < 1e-9, "{times:?} vs {expected:?}");
    }
    for f in &traj.frames {
        assert!(
            f.frame.left_corners.is_some() && f.frame.right_corners.is_some(),
            "the tag is seen at {}",
            f.t
        );
        assert_eq!(
            (f.frame.left.width, f.frame.left.height),
            (run.true_rig.left.width, run.true_rig.left.height)
        );
    }
    // None kept, and the same run otherwise, bit for bit.
    let (_, none) = images_run(1.0, 0);
    assert!(none.frames.is_empty());
    assert_eq!(none.samples, traj.samples);
}

#[test]
fn image_channels_validate_and_decode_to_the_detected_frames() {
    let (run, traj) = images_run(0.7, 4);
    let bytes = recording(&run, &traj);
    let messages = common::recording::validated_messages(&bytes);
    for (camera, frame_id) in [("left", "camera_left"), ("right", "camera_right")] {
        let images: Vec<_> =
            messages.iter().filter(|m| m.topic == format!("/camera/{camera}/image")).collect();
        let found: Vec<_> =
            messages.iter().filter(|m| m.topic == format!("/camera/{camera}/detections")).collect();
        assert_eq!(images.len(), traj.frames.len(), "{camera}: one image per kept frame");
        assert_eq!(found.len(), traj.frames.len(), "{camera}: one detection per kept frame");
        for ((image, det), kept) in images.iter().zip(&found).zip(&traj.frames) {
            assert_eq!(image.schema, "foxglove.CompressedImage");
            assert_eq!(det.schema, "foxglove.ImageAnnotations");
            assert_eq!((image.log_time, det.log_time), (ns(kept.t), ns(kept.t)));
            assert_eq!(image.value["frame_id"], frame_id);
            let stamp = &image.value["timestamp"];
            assert_eq!(
                stamp["sec"].as_u64().unwrap() * 1_000_000_000 + stamp["nsec"].as_u64().unwrap(),
                ns(kept.t)
            );
            let (rendered, corners) = match camera {
                "left" => (&kept.frame.left, kept.frame.left_corners.unwrap()),
                _ => (&kept.frame.right, kept.frame.right_corners.unwrap()),
            };
            assert!(
                png_image(&image.value) == *rendered,
                "{camera} at {}: the PNG is the rendered frame",
                kept.t
            );
            let points = det.value["points"][1]["points"].as_array().unwrap();
            assert_eq!(det.value["points"][1]["type"], 2, "a closed outline");
            assert_eq!(points.len(), 4);
            for (p, c) in points.iter().zip(&corners) {
                assert!(
                    (p["x"].as_f64().unwrap() - c.x).abs() <= 5e-4
                        && (p["y"].as_f64().unwrap() - c.y).abs() <= 5e-4
                );
            }
        }
    }
}

#[test]
fn compressed_image_schema_has_the_official_foxglove_fields() {
    // foxglove.CompressedImage as Foxglove publishes it: timestamp (time), frame_id (string),
    // data (bytes, base64 in JSON), format (string).
    let doc = schema_document("foxglove.CompressedImage").expect("the table has the schema");
    let props = doc["properties"].as_object().unwrap();
    let mut keys: Vec<&str> = props.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["data", "format", "frame_id", "timestamp"]);
    assert_eq!(props["frame_id"]["type"], "string");
    assert_eq!(props["format"]["type"], "string");
    assert_eq!(props["data"]["type"], "string");
    assert_eq!(props["data"]["contentEncoding"], "base64");
    let time = &props["timestamp"]["properties"];
    assert_eq!(time["sec"]["type"], "integer");
    assert_eq!(time["nsec"]["type"], "integer");
    assert_eq!(time["nsec"]["maximum"], 999_999_999);
}

#[test]
fn a_lens_goes_into_the_recorded_calibration() {
    let mut scenario = load(Path::new("scenarios/test1_lens_unmodelled.toml")).unwrap();
    scenario.spec.duration_s = 0.05;
    let solved = solve(&scenario).unwrap();
    let run = plan(&scenario, &solved).unwrap().remove(0);
    let traj = simulate(&run).unwrap();
    let bytes = recording(&run, &traj);
    let calibration = common::recording::validated_messages(&bytes)
        .into_iter()
        .find(|m| m.topic == "/camera/left/calibration")
        .expect("a calibration message");
    let lens = &run.true_rig.left.distortion;
    let d: Vec<f64> =
        calibration.value["D"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(d, [lens.k1, lens.k2, lens.p1, lens.p2, lens.k3]);
    assert_eq!(calibration.value["distortion_model"], "plumb_bob");
    assert!(lens.k1 != 0.0, "the scenario's lens is not a pinhole");
}
