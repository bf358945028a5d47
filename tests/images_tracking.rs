//! Images mode's tracked search (`[sensing] detector_search = "tracked"`, the default): the
//! detector searches a window around its last detection and renders only that window. The
//! window holds the very pixels of the whole frame there and the detector finds the corners
//! it finds in the whole frame, to its own arithmetic's rounding (its quad fit is in f32 at
//! the window's coordinates) carried through the sub-pixel refinement: a few thousandths of
//! a pixel. A run with either search is then the same run to within that.

use std::path::Path;

use vs6d_sim::imaging::{
    frame_key, render, render_window, DetectorSearch, GrayImage, Scene, TagDetector, TagPattern,
};
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::{plan, simulate, RunSetup, Trajectory};

const SCENARIO: &str = "scenarios/test1_images.toml";

fn run(law: &str, search: DetectorSearch, duration_s: f64) -> (RunSetup, Trajectory) {
    let mut scenario = load(Path::new(SCENARIO)).expect("the images scenario loads");
    scenario.spec.duration_s = duration_s;
    scenario.spec.sensing.detector_search = search;
    let solved = solve(&scenario).expect("it solves");
    let mut run = plan(&scenario, &solved).unwrap().into_iter().find(|r| r.law == law).unwrap();
    run.image_every = 7;
    let traj = simulate(&run).expect("the run starts");
    (run, traj)
}

/// The largest distance (px) between the true corners of two runs' samples, both images.
fn largest_gap(a: &Trajectory, b: &Trajectory) -> f64 {
    let mut gap = 0.0f64;
    for (x, y) in a.samples.iter().zip(&b.samples) {
        for (p, q) in x.left_px.iter().chain(&x.right_px).zip(y.left_px.iter().chain(&y.right_px)) {
            if let (Some(p), Some(q)) = (p, q) {
                gap = gap.max((p - q).norm());
            }
        }
    }
    gap
}

#[test]
fn a_tracked_search_runs_as_the_whole_frame_search_does() {
    for law in ["6dvs", "ibvs"] {
        let (_, tracked) = run(law, DetectorSearch::Tracked, 6.0);
        let (_, whole) = run(law, DetectorSearch::Whole, 6.0);
        assert_eq!(tracked.samples.len(), whole.samples.len());
        assert_eq!(tracked.frames.len(), whole.frames.len());
        for (t, w) in tracked.frames.iter().zip(&whole.frames) {
            // After the first frame the tracked search found the tag in its window.
            if t.t > 0.0 {
                assert_eq!(t.frame.searched_whole, [false, false], "{law} at {}", t.t);
                assert!(t.frame.windows.iter().all(|w| w.width < 640 && w.height < 480));
            }
            assert_eq!(w.frame.searched_whole, [true, true]);
            // The kept frames are whole either way.
            assert_eq!((t.frame.left.width, t.frame.left.height), (640, 480));
        }
        let (a, b) = (tracked.detector.unwrap().metrics(), whole.detector.unwrap().metrics());
        let (ra, rb) = (a.detector_corner_rms_px.unwrap(), b.detector_corner_rms_px.unwrap());
        let gap = largest_gap(&tracked, &whole);
        println!("{law}: corner RMS {ra:.4} px tracked, {rb:.4} px whole; the runs' corners at most {gap:.4} px apart");
        assert_eq!((a.detector_miss_rate, b.detector_miss_rate), (Some(0.0), Some(0.0)));
        assert!((ra - rb).abs() < 0.1 * rb, "{law}: {ra} vs {rb}");
        // A quarter of the detector's own corner error (RMS 0.04 px).
        assert!(gap < 0.01, "{law}: {gap} px");
    }
}

#[test]
fn a_window_is_searched_with_the_whole_frames_pixels_and_finds_the_same_corners() {
    let scenario = load(Path::new(SCENARIO)).unwrap();
    let solved = solve(&scenario).unwrap();
    let spec = &scenario.spec.sensing;
    let scene = Scene::new(TagPattern::tag36h11(spec.tag_id).unwrap(), &solved.marker, spec);
    for name in ["initial", "desired"] {
        let pose = solved.endpoint(name).unwrap().base_from_marker;
        for camera in [&solved.rig.left, &solved.rig.right] {
            let key = frame_key(scenario.spec.noise.seed, 3, 0);
            let mut whole = GrayImage::default();
            render(camera, &scene, &[pose], spec, key, &mut whole);
            let mut detector = TagDetector::new(spec.detector_decimate);
            let found = detector.detect(&whole, spec.tag_id).expect("the tag is found in the whole frame");
            let window =
                vs6d_sim::imaging::search_window(camera, &found).expect("a window smaller than the frame");
            let mut part = GrayImage::default();
            render_window(camera, &scene, &[pose], spec, key, &window, &mut part);
            assert_eq!(part, whole.crop(&window), "{name}: the window's pixels");
            let offset = nalgebra::Vector2::new(f64::from(window.u0), f64::from(window.v0));
            let again = detector.detect(&part, spec.tag_id).expect("the tag is found in the window");
            for (a, b) in again.iter().zip(&found) {
                let d = (a + offset - b).norm();
                println!("{name}: {d:.2e} px");
                // Half the detector's own corner error on Test 1 (RMS 0.04 px).
                assert!(d < 0.02, "{name}: {a:?} + {offset:?} vs {b:?}");
            }
        }
    }
}
