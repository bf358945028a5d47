//! `vs6d-sim run` at the process boundary: the summary's fields, claims, and bad output paths.

mod common;

use serde_json::Value;

use common::{run_summary, vs6d};

#[test]
fn a_short_run_writes_every_summary_field_and_every_claim() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t1");
    let args = ["scenarios/test1_large_motion.toml", "--duration", "1.5", "--laws", "6dvs,ibvs", "-j", "2"];
    let (o, v) = run_summary(&args, &out);
    assert_eq!(v["scenario"], "test1_large_motion");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.iter().map(|r| r["law"].as_str().unwrap()).collect::<Vec<_>>(), ["6dvs", "ibvs"]);
    for r in runs {
        for key in [
            "law",
            "variant",
            "status",
            "reason",
            "convergence_time_s",
            "final_error_px",
            "final_position_error_mm",
            "final_orientation_error_deg",
            "path_length_m",
            "straight_line_m",
            "max_line_deviation_mm",
            "min_border_margin_px",
            "peak_joint_speed_rad_s",
            "peak_torque_nm",
            "limit_hits",
            "path_shift_mm",
            "image_path_shift_px",
        ] {
            assert!(r.get(key).is_some(), "missing {key} in {r}");
        }
        // 1.5 s is far too short to converge from Table I's start.
        assert_eq!(r["status"], "not_converged", "{r}");
    }
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 6, "four paper claims and two of G6DVS");
    for c in claims {
        assert!(c["text"].is_string() && c["evidence"].is_string(), "{c}");
        assert_eq!(c["beyond_paper"], c["law"] == "g6dvs", "{c}");
        // The claims on 6DVS and IBVS alone are judged; those that need PBVS or G6DVS are not.
        let judged = c["law"] == "6dvs" || c["law"] == "ibvs";
        assert_eq!(c["reproduced"].is_boolean(), judged, "{c}");
        assert_eq!(c["reproduced"].is_null(), !judged, "{c}");
    }
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("6dvs") && table.contains("not_converged") && table.contains("[not evaluated]"),
        "{table}"
    );
    assert!(!out.join("summary.json.partial").exists());
}

#[test]
fn claims_on_laws_that_did_not_run_are_not_evaluated() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t1");
    let (o, v) = run_summary(&["scenarios/test1_large_motion.toml", "--laws", "pbvs", "--no-mcap"], &out);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["status"], "converged", "the claim on all laws would hold for PBVS alone");
    let claims = v["claims"].as_array().unwrap();
    let of = |law: &'static str| claims.iter().filter(move |c| c["law"] == law);
    assert_eq!(claims.iter().filter(|c| c["law"] == "all").count(), 1);
    for c in of("all").chain(of("6dvs")).chain(of("ibvs")).chain(of("g6dvs")) {
        assert!(c["reproduced"].is_null(), "{c}");
        let evidence = c["evidence"].as_str().unwrap();
        assert!(evidence.contains("was made") && !evidence.contains("pbvs"), "{c}");
    }
    let all = of("all").next().unwrap()["evidence"].as_str().unwrap();
    for missing in ["6dvs/nominal", "ibvs/nominal", "2.5dvs/nominal"] {
        assert!(all.contains(missing), "{all}");
    }
    for c in of("pbvs") {
        assert_eq!(c["reproduced"], true, "{c}");
    }
    let table = String::from_utf8_lossy(&o.stdout);
    let marks: Vec<&str> =
        table.lines().filter_map(|l| l.split(']').next().filter(|_| l.starts_with('['))).collect();
    assert_eq!(
        marks,
        [
            "[not evaluated",
            "[reproduced",
            "[not evaluated",
            "[not evaluated",
            "[not evaluated",
            "[not evaluated"
        ],
        "{table}"
    );
}

#[test]
fn an_output_path_that_is_a_file_fails_before_simulating() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("occupied");
    std::fs::write(&file, "x").unwrap();
    let o = vs6d(&["run", "scenarios/test1_large_motion.toml", "--out", file.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("not a directory"), "{err}");
    assert!(!err.contains("runs of"), "no simulation started: {err}");
}

#[test]
fn unknown_laws_and_bad_durations_name_the_flag() {
    let o = vs6d(&["run", "scenarios/test1_large_motion.toml", "--laws", "6dvs,foo"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--laws: unknown law \"foo\""));
    let o = vs6d(&["run", "scenarios/test4_decoupling.toml", "--duration", "10"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--duration"));
}

#[test]
fn plot_draws_from_the_recordings_and_names_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t3");
    let o = vs6d(&[
        "run",
        "scenarios/test3_local_minima.toml",
        "--duration",
        "1",
        "--laws",
        "6dvs,ibvs",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("6dvs.mcap").exists() && out.join("ibvs.mcap").exists());
    let figs = dir.path().join("figs");
    let o = vs6d(&["plot", out.to_str().unwrap(), "--out", figs.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for panel in [
        "fig5_1_image_6dvs.png",
        "fig5_2_feature_errors_ibvs.png",
        "fig5_3_velocity_6dvs.png",
        "fig5_4_cartesian_3d_ibvs.png",
    ] {
        let bytes = std::fs::read(figs.join(panel)).unwrap_or_else(|_| panic!("{panel} missing"));
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    }
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let o = vs6d(&["plot", empty.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no .mcap recordings"));
}

#[test]
fn bench_quick_prints_the_cost_keys() {
    let o = vs6d(&["bench", "--quick", "--json", "--repeats", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["physics_step_us", "control_step_us", "camera_frame_us", "rnea_us", "mass_matrix_us", "cores"]
    {
        assert!(v[key].as_f64().is_some_and(|x| x > 0.0), "{key} in {v}");
    }
    // Images mode's render and detect per frame (issue 34); --quick skips its timed run.
    for key in ["render_us", "detect_us"] {
        assert!(v["images"][key].as_f64().is_some_and(|x| x > 0.0), "images.{key} in {v}");
    }
    assert!(v["images"]["realtime_factor"].is_null(), "--quick times no images run");
    // bench times the law update of every run of Test 1.
    let test1 =
        vs6d_sim::scenario::load(std::path::Path::new(vs6d_sim::scenario::PAPER_SCENARIOS[0])).unwrap();
    for law in &test1.spec.laws {
        assert!(v["law_update_us"][law].as_f64().is_some(), "law_update_us.{law}");
    }
}
