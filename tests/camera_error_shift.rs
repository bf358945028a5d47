//! Test 2's path shift: each run under a camera error is compared with its law's run without
//! one, and the shift the batch reports is the one its two trajectories give.

use std::path::Path;

use vs6d_sim::batch::{self, Batch};
use vs6d_sim::scenario::{load, solve};
use vs6d_sim::sim::metrics::{path_shift, RunPaths};
use vs6d_sim::sim::simulate;
use vs6d_sim::sim::{camera_error_references, plan};

#[test]
fn each_error_variant_is_compared_with_its_laws_nominal_run() {
    let scenario = load(Path::new("scenarios/test2_calibration_error.toml")).unwrap();
    let runs = plan(&scenario, &solve(&scenario).unwrap()).unwrap();
    let references = camera_error_references(&runs);
    assert_eq!(references.len(), runs.len());
    for (run, reference) in runs.iter().zip(&references) {
        match run.variant.as_str() {
            "nominal" => assert_eq!(*reference, None, "{}", run.law),
            _ => {
                let r = &runs[reference.unwrap_or_else(|| panic!("{}/{} has none", run.law, run.variant))];
                assert_eq!((r.law.as_str(), r.variant.as_str()), (run.law.as_str(), "nominal"));
            }
        }
    }
    // Law-setting variants without a camera error (Test 3's IBVS interaction matrices) have
    // no reference: they are other runs, not the same run with an error.
    let test3 = load(Path::new("scenarios/test3_local_minima.toml")).unwrap();
    let runs = plan(&test3, &solve(&test3).unwrap()).unwrap();
    assert!(runs.iter().any(|r| r.law == "ibvs" && r.variant != "nominal"));
    assert!(camera_error_references(&runs).iter().all(Option::is_none));
}

#[test]
fn the_batch_reports_the_shift_of_the_two_trajectories() {
    let mut scenario = load(Path::new("scenarios/test2_calibration_error.toml")).unwrap();
    scenario.spec.duration_s = 4.0;
    let laws = ["6dvs".to_string()];
    let planned = Batch::plan_selected(&scenario, Some(&laws)).unwrap();
    assert_eq!(planned.runs.len(), 3);
    assert_eq!(planned.scenario_runs.len(), 15, "the file's five laws × three variants");
    let summary = batch::run(&planned, &()).unwrap();
    let nominal = RunPaths::of(&simulate(&planned.runs[0]).unwrap());
    assert_eq!(summary.runs[0].variant, "nominal");
    assert_eq!(summary.runs[0].shift.path_shift_mm, None);
    assert_eq!(summary.runs[0].shift.image_path_shift_px, None);
    for (setup, run) in planned.runs.iter().zip(&summary.runs).skip(1) {
        let direct = path_shift(&RunPaths::of(&simulate(setup).unwrap()), &nominal);
        assert_eq!(run.shift, direct, "{}", run.variant);
        let mm = direct.path_shift_mm.unwrap();
        let px = direct.image_path_shift_px.unwrap();
        assert!(mm.is_finite() && mm > 0.0 && px.is_finite() && px > 0.0, "{}: {direct:?}", run.variant);
    }
    // The robustness claims compare 6DVS with IBVS, which did not run: not evaluated.
    let robust: Vec<_> =
        summary.claims.iter().filter(|c| c.law == "6dvs" && c.text.contains("no more than IBVS's")).collect();
    assert_eq!(robust.len(), 4);
    for c in robust {
        assert_eq!(c.reproduced, None, "{c:?}");
        assert!(c.evidence.starts_with("no run of ibvs/"), "{c:?}");
    }
}
