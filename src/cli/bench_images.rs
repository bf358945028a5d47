//! `vs6d-sim bench`'s images-mode figures (issue 34): one camera frame rendered, the tag
//! detected in it, and the real-time factor of the start of Test 1 in images mode.

use std::hint::black_box;

use serde::Serialize;
use vs6d_sim::imaging::{
    frame_key, render, render_window, search_window, GrayImage, Scene, TagDetector, TagPattern,
};

use super::bench_measure::{median_us, realtime};

/// The scenario the figures are measured on.
const SCENARIO: &str = "scenarios/test1_images.toml";
/// The law of the timed run.
const LAW: &str = "6dvs";
/// Simulated seconds of the timed run (the approach, where the tag is largest on the way).
const RUN_S: f64 = 10.0;

/// What images mode costs.
#[derive(Debug, Clone, Serialize)]
pub struct ImagesFigures {
    /// The scenario measured.
    pub scenario: &'static str,
    /// One camera's whole frame rendered at the scenario's start: supersampling and sensor
    /// noise as the scenario sets them (µs, median).
    pub render_us: f64,
    /// The tag found in that frame and its corners refined (µs, median).
    pub detect_us: f64,
    /// The side of the square window the tracked search looks in at the scenario's start,
    /// around the tag found in the whole frame (px).
    pub window_px: u32,
    /// That window of the frame rendered alone (µs, median): what a tracked frame costs.
    pub render_window_us: f64,
    /// The tag found in that window and its corners refined (µs, median).
    pub detect_window_us: f64,
    /// The law of the timed run.
    pub law: &'static str,
    /// Its simulated seconds.
    pub run_s: f64,
    /// Simulated seconds per wall second of that run on one thread (None with `--quick`).
    pub realtime_factor: Option<f64>,
    /// The recording of the whole scenario's run of the law, at the scenario's
    /// `[record] image_every` (None with `--quick`).
    pub recording: Option<RecordingSize>,
}

/// How big an images-mode recording is, and how much of it is images.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingSize {
    /// Simulated seconds recorded.
    pub run_s: f64,
    /// Camera frames kept for the recording (each one image per camera).
    pub kept_frames: usize,
    /// The whole MCAP file (bytes).
    pub bytes: u64,
    /// The same run's recording without its images (bytes).
    pub bytes_without_images: u64,
}

/// The recording of `run` (the whole scenario) and of the same trajectory without its frames.
fn recording_size(
    scenario: &vs6d_sim::scenario::Scenario,
    run: &vs6d_sim::sim::RunSetup,
) -> anyhow::Result<RecordingSize> {
    let mut traj = vs6d_sim::sim::simulate(run)?;
    let urdf = std::fs::read_to_string(&scenario.spec.robot.urdf).unwrap_or_default();
    let size = |traj: &vs6d_sim::sim::Trajectory| -> anyhow::Result<u64> {
        let input = vs6d_sim::record::RunRecordInput::for_run(traj, run, scenario, &urdf, "bench");
        Ok(vs6d_sim::record::encode_run(&input)?.len() as u64)
    };
    let bytes = size(&traj)?;
    let kept_frames = std::mem::take(&mut traj.frames).len();
    Ok(RecordingSize {
        run_s: traj.samples.last().map_or(0.0, |s| s.t),
        kept_frames,
        bytes,
        bytes_without_images: size(&traj)?,
    })
}

/// Measure the images-mode figures; `batch_repeats` of the timed run unless `quick`. Per core:
/// on a thread of a one-thread pool, so that the detector's own parallel loops (kornia-apriltag
/// splits its passes with rayon) run on that core too, as they do in a batch whose workers are
/// all busy.
pub fn measure(repeats: usize, batch_repeats: usize, quick: bool) -> anyhow::Result<ImagesFigures> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()?
        .install(|| measure_here(repeats, batch_repeats, quick))
}

fn measure_here(repeats: usize, batch_repeats: usize, quick: bool) -> anyhow::Result<ImagesFigures> {
    let scenario = vs6d_sim::scenario::load(std::path::Path::new(SCENARIO))?;
    let solved = vs6d_sim::scenario::solve(&scenario)?;
    let spec = &scenario.spec.sensing;
    let pose = solved.endpoint("initial").expect("initial").base_from_marker;
    let scene = Scene::new(TagPattern::tag36h11(spec.tag_id)?, &solved.marker, spec);
    let mut image = GrayImage::default();
    let render_us = median_us(repeats, 20, |_| {
        render(&solved.rig.left, &scene, black_box(&[pose]), spec, frame_key(7, 0, 0), &mut image);
    });
    let mut detector = TagDetector::new(spec.detector_decimate);
    let found = detector.detect(&image, spec.tag_id).ok_or_else(|| {
        anyhow::anyhow!("{SCENARIO}: the tag is not found in the left camera's frame at the start")
    })?;
    let detect_us = median_us(repeats, 20, |_| {
        black_box(detector.detect(black_box(&image), spec.tag_id));
    });
    let window = search_window(&solved.rig.left, &found)
        .ok_or_else(|| anyhow::anyhow!("{SCENARIO}: the tag's search window is the whole frame"))?;
    let key = frame_key(7, 0, 0);
    let mut part = GrayImage::default();
    let render_window_us = median_us(repeats, 20, |_| {
        render_window(&solved.rig.left, &scene, black_box(&[pose]), spec, key, &window, &mut part);
    });
    let detect_window_us = median_us(repeats, 20, |_| {
        black_box(detector.detect(black_box(&part), spec.tag_id));
    });
    let (realtime_factor, recording) = if quick {
        (None, None)
    } else {
        let whole = vs6d_sim::sim::plan(&scenario, &solved)?
            .into_iter()
            .find(|r| r.law == LAW)
            .ok_or_else(|| anyhow::anyhow!("{SCENARIO} has no {LAW} run"))?;
        let run = vs6d_sim::sim::RunSetup { duration_s: RUN_S, ..whole.clone() };
        (Some(realtime(&run, batch_repeats)?), Some(recording_size(&scenario, &whole)?))
    };
    Ok(ImagesFigures {
        scenario: SCENARIO,
        render_us,
        detect_us,
        window_px: window.width,
        render_window_us,
        detect_window_us,
        law: LAW,
        run_s: RUN_S,
        realtime_factor,
        recording,
    })
}
