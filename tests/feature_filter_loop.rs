//! The feature filter in the loop, measured against the true (noise-free, current) pixels:
//! on Test 1 with a realistic camera (0.3 px noise, one frame of latency, lost frames) it
//! hands every law a better view than the raw latest frames, and with exact pixels it
//! reproduces the true features through the latency.

use std::path::Path;

use vs6d_sim::batch::{run, Batch, Summary};
use vs6d_sim::control::FilterMode;
use vs6d_sim::scenario::{load, Scenario};

const REALISTIC: &str = "scenarios/test1_realistic_camera.toml";

fn summary(scenario: &Scenario) -> Summary {
    run(&Batch::plan(scenario).expect("the scenario plans"), &()).expect("the batch runs")
}

fn with_mode(mut scenario: Scenario, mode: FilterMode) -> Scenario {
    scenario.spec.filter.mode = mode;
    scenario
}

#[test]
fn the_filter_sees_the_true_features_better_than_the_raw_frames() {
    let scenario = load(Path::new(REALISTIC)).expect("the scenario loads");
    assert_eq!(scenario.spec.filter.mode, FilterMode::RobotMotion, "the default filter");
    let filtered = summary(&scenario);
    let raw = summary(&with_mode(scenario, FilterMode::Off));
    for claim in &filtered.claims {
        assert_eq!(claim.reproduced, Some(true), "{}: {}", claim.text, claim.evidence);
    }
    assert_eq!(filtered.runs.len(), 5);
    for (f, r) in filtered.runs.iter().zip(&raw.runs) {
        let (f_rms, r_rms) = (f.metrics.estimate_rms_error_px, r.metrics.estimate_rms_error_px);
        eprintln!("{}: estimate RMS error {f_rms:.3} px filtered, {r_rms:.3} px raw", f.law);
        assert_eq!(f.metrics.status.as_str(), "converged", "{}: {}", f.law, f.metrics.reason);
        // Below the camera's own 0.3 px noise, and under half the raw frames' error.
        assert!(f_rms < 0.25 && f_rms < 0.5 * r_rms, "{}: {f_rms} px filtered, {r_rms} px raw", f.law);
    }
}

#[test]
fn with_exact_pixels_the_filter_reproduces_the_true_features_through_the_latency() {
    let mut scenario = load(Path::new(REALISTIC)).expect("the scenario loads");
    scenario.spec.noise.sigma_px = 0.0;
    scenario.spec.faults.frame_drop_probability = 0.0;
    scenario.spec.duration_s = 10.0;
    scenario.spec.laws = vec!["6dvs".into(), "ibvs".into()];
    assert_eq!(scenario.spec.timing.latency_s, 0.03);
    let filtered = summary(&scenario);
    let raw = summary(&with_mode(scenario, FilterMode::Off));
    for (f, r) in filtered.runs.iter().zip(&raw.runs) {
        let (f_rms, r_rms) = (f.metrics.estimate_rms_error_px, r.metrics.estimate_rms_error_px);
        eprintln!("{}: estimate RMS error {f_rms:.5} px filtered, {r_rms:.3} px raw", f.law);
        // The raw frames are a latency (and up to a frame period) behind the moving marker.
        assert!(r_rms > 0.3, "{}: raw {r_rms} px", f.law);
        // What is left is J_pix·J(q) held for a law period and the model's linearisation.
        assert!(f_rms < 0.005, "{}: filtered {f_rms} px", f.law);
    }
}
