//! Every figure draws from short simulated runs: each PNG exists, is a valid PNG of a
//! sensible size and shows coloured data, not just axes.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use vs6d_sim::plot::{draw_all, wants};
use vs6d_sim::record::{Recording, RunMetadata};
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;
use vs6d_sim::sim::plan;
use vs6d_sim::sim::simulate;

/// The runs a figure draws, simulated for `duration_s` (a setpoint change moved to 1 s).
fn short_runs(file: &str, duration_s: f64) -> (String, Vec<Recording>) {
    let mut scenario = load(Path::new(file)).expect("the shipped scenario loads");
    scenario.spec.duration_s = duration_s;
    if let Some(change) = scenario.spec.setpoint_change.as_mut() {
        change.at_s = 1.0;
    }
    let solved = solve(&scenario).expect("the shipped scenario solves");
    let name = scenario.spec.name.clone();
    let specs: Vec<_> = plan(&scenario, &solved)
        .expect("plan")
        .into_iter()
        .filter(|s| wants(&name, &s.law, &s.variant))
        .collect();
    let metadata = RunMetadata::of_run(&scenario, &solved.rig, "test");
    let runs = specs
        .par_iter()
        .map(|s| Recording { trajectory: simulate(s).expect("the run starts"), metadata: metadata.clone() })
        .collect();
    (name, runs)
}

/// Decode a PNG; return (width, height, pixels with a clearly saturated colour).
fn inspect(file: &Path) -> (u32, u32, usize) {
    let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}: not a PNG", file.display());
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{}: expected RGB, got {:?}", file.display(), info.color_type);
    let coloured = buf[..info.buffer_size()]
        .chunks(channels)
        .filter(|p| {
            let (lo, hi) = (p[..3].iter().min().expect("3"), p[..3].iter().max().expect("3"));
            hi - lo > 60
        })
        .count();
    (info.width, info.height, coloured)
}

fn check_figure(file: &str, prefix: &str, expected: &[&str]) {
    check_figure_after(file, 2.0, prefix, expected);
}

/// [`check_figure`] from runs of `duration_s`.
fn check_figure_after(file: &str, duration_s: f64, prefix: &str, expected: &[&str]) {
    let (name, runs) = short_runs(file, duration_s);
    let dir = tempfile::tempdir().expect("temp dir");
    let files: Vec<PathBuf> = draw_all(&name, &runs, dir.path()).expect("the figure draws");
    let names: Vec<String> =
        files.iter().map(|f| f.file_name().expect("a file").to_string_lossy().into_owned()).collect();
    for e in expected {
        assert!(names.iter().any(|n| n == e), "{e} missing from {names:?}");
    }
    for f in &files {
        assert!(f.file_name().expect("a file").to_string_lossy().starts_with(prefix), "{}", f.display());
        let (w, h, coloured) = inspect(f);
        assert!(w >= 600 && h >= 400, "{}: {w} × {h} px", f.display());
        assert!(coloured > 300, "{}: only {coloured} coloured pixels, looks blank", f.display());
    }
}

#[test]
fn fig3_draws_every_panel_of_test1() {
    let mut expected = vec!["fig3_1_cartesian_3d.png".to_string()];
    for law in ["6dvs", "2.5dvs", "ibvs", "pbvs"] {
        for panel in ["2_image", "3_feature_errors", "4_pose_errors"] {
            expected.push(format!("fig3_{panel}_{law}.png"));
        }
    }
    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    check_figure("scenarios/test1_large_motion.toml", "fig3_", &expected);
}

#[test]
fn fig4_draws_image_and_cartesian_panels_of_test2() {
    let expected = [
        "fig4_1_image_6dvs.png",
        "fig4_2_cartesian_3d_6dvs.png",
        "fig4_1_image_ibvs.png",
        "fig4_2_cartesian_3d_ibvs.png",
        "fig4_1_image_pbvs.png",
        "fig4_2_cartesian_3d_pbvs.png",
    ];
    check_figure("scenarios/test2_calibration_error.toml", "fig4_", &expected);
}

#[test]
fn fig5_draws_both_rows_of_test3() {
    let mut expected = Vec::new();
    for law in ["6dvs", "ibvs"] {
        for panel in ["1_image", "2_feature_errors", "3_velocity", "4_cartesian_3d"] {
            expected.push(format!("fig5_{panel}_{law}.png"));
        }
    }
    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    check_figure("scenarios/test3_local_minima.toml", "fig5_", &expected);
}

#[test]
fn fig5_draws_both_rows_of_the_found_minimum_under_its_own_names() {
    let mut expected = Vec::new();
    for law in ["6dvs", "ibvs"] {
        for panel in ["1_image", "2_feature_errors", "3_velocity", "4_cartesian_3d"] {
            expected.push(format!("fig5_found_{panel}_{law}.png"));
        }
    }
    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    // Its motion is nearly all rotation (the marker centre moves 16 mm in the whole run):
    // 2 s draw too short a 3D path to tell from blank, 6 s draw most of it.
    check_figure_after("scenarios/test3_found_local_minimum.toml", 6.0, "fig5_found_", &expected);
}

#[test]
fn fig6_draws_both_rows_of_test4() {
    let mut expected = Vec::new();
    for law in ["6dvs", "2.5dvs"] {
        for panel in ["1_desired_pose", "2_pose_errors", "3_cartesian_3d", "4_image_reference"] {
            expected.push(format!("fig6_{panel}_{law}.png"));
        }
    }
    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
    check_figure("scenarios/test4_decoupling.toml", "fig6_", &expected);
}

#[test]
fn an_unknown_scenario_has_no_figure() {
    let dir = tempfile::tempdir().expect("temp dir");
    let err = draw_all("test9", &[], dir.path()).expect_err("no figure for test9");
    assert!(err.to_string().contains("no paper figure"), "{err}");
}
