//! Numbers at the edges — zero and negative periods, periods the loop would round, zero and
//! absurd durations, zero gains, empty and repeated law lists, huge noise, an unreachable
//! setpoint change: each is a one-line error naming the file, line and field (or the CLI
//! flag), or a run that ends with a truthful recorded outcome. A rejected run writes nothing.

mod common;

use std::path::PathBuf;

use serde_json::Value;
use vs6d_sim::scenario::load;
use vs6d_sim::scenario::solve;

use common::{standalone, vs6d};

fn test1() -> String {
    standalone("scenarios/test1_large_motion.toml")
}

fn test4() -> String {
    standalone("scenarios/test4_decoupling.toml")
}

struct Case {
    dir: tempfile::TempDir,
    path: PathBuf,
}

fn write(text: &str) -> Case {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, text).unwrap();
    Case { dir, path }
}

/// 1-based line of the first line containing `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("{needle:?} not in the text")) + 1
}

/// The load (or solve) error of `text`, asserted to be one line.
fn error_of(text: &str) -> String {
    let case = write(text);
    let msg = match load(&case.path) {
        Err(e) => e.to_string(),
        Ok(s) => solve(&s).expect_err("the scenario must be rejected").to_string(),
    };
    assert!(!msg.contains('\n'), "one line: {msg}");
    msg
}

/// The error of `text` names the file at `line`, the field and `why`.
fn assert_error(text: &str, line: usize, field: &str, why: &str) {
    let msg = error_of(text);
    assert!(msg.contains(&format!("case.toml:{line}: {field}: ")), "{field} at line {line} in: {msg}");
    assert!(msg.to_lowercase().contains(&why.to_lowercase()), "{field}: {why:?} in: {msg}");
}

/// `base` with `key = value` in a `[table]` of its own is rejected at that line.
fn assert_rejected(base: &str, table: &str, key: &str, value: &str, why: &str) {
    let text = format!("{base}\n[{table}]\n{key} = {value}\n");
    assert_error(&text, text.lines().count(), &format!("{table}.{key}"), why);
}

fn assert_loads(text: &str) {
    let case = write(text);
    let s = load(&case.path).unwrap_or_else(|e| panic!("must load: {e}"));
    solve(&s).unwrap_or_else(|e| panic!("must solve: {e}"));
}

/// `vs6d-sim run` on `case` with `extra` flags must fail, name `flag` and `why` on one line,
/// and leave no output directory behind.
fn assert_run_rejected(case: &Case, extra: &[&str], flag: &str, why: &str) {
    let out = case.dir.path().join("out");
    let mut args = vec!["run", case.path.to_str().unwrap(), "--no-mcap", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = vs6d(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{extra:?} must be rejected: {err}");
    let err = err.trim();
    assert!(!err.contains('\n'), "{extra:?}: one line: {err}");
    assert!(err.contains(flag) && err.contains(why), "{extra:?}: {flag:?} and {why:?} in: {err}");
    assert!(!out.exists(), "{extra:?}: a rejected run must not create {}", out.display());
}

/// Run `case` briefly and return the runs of its summary.json.
fn short_run(case: &Case, laws: &str, duration: &str) -> Vec<Value> {
    let out = case.dir.path().join("out");
    let args = [case.path.to_str().unwrap(), "--no-mcap", "--laws", laws, "--duration", duration, "-j", "2"];
    let (_, v) = common::run_summary(&args, &out);
    v["runs"].as_array().unwrap().clone()
}

/// The summary's numbers a run that never started cannot have (Option fields excluded).
const MEASURED: [&str; 13] = [
    "final_error_px",
    "final_position_error_mm",
    "final_orientation_error_deg",
    "path_length_m",
    "straight_line_m",
    "max_line_deviation_mm",
    "min_border_margin_px",
    "max_image_line_deviation_px",
    "peak_joint_speed_rad_s",
    "peak_torque_nm",
    "limit_hits",
    "estimate_rms_error_px",
    "joint_tracking_rms_rad_s",
];

fn numbers(v: &Value) -> Vec<Option<f64>> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        other => vec![other.as_f64()],
    }
}

/// Not converged, a status the failure modes allow, a reason; and either every measured
/// number finite, or — for a run that could not start — none at all (null, never a number
/// that looks measured).
fn assert_truthful_failure(run: &Value) {
    let status = run["status"].as_str().unwrap();
    assert!(["not_converged", "diverged"].contains(&status), "status {status}: {run}");
    let reason = run["reason"].as_str().unwrap();
    assert!(!reason.trim().is_empty(), "a reason: {run}");
    let never_started = reason.starts_with("could not start");
    for key in MEASURED {
        for x in numbers(&run[key]) {
            if never_started && key != "limit_hits" {
                assert!(x.is_none(), "{key} of a run that never started must be null: {run}");
            } else {
                assert!(x.is_some_and(f64::is_finite), "{key} must be finite: {run}");
            }
        }
    }
}

// 1. Periods.

const PERIODS: [&str; 5] = ["physics_dt_s", "control_dt_s", "estimate_dt_s", "camera_dt_s", "record_dt_s"];

#[test]
fn every_period_zero_or_negative_names_the_field() {
    let base = test1();
    for key in PERIODS {
        for value in ["0.0", "-0.004", "nan", "-inf"] {
            assert_rejected(&base, "timing", key, value, "must be a positive number");
        }
    }
    for value in ["-0.004", "nan", "inf"] {
        assert_rejected(&base, "timing", "latency_s", value, "must be zero or positive");
    }
}

#[test]
fn periods_the_loop_would_round_are_errors_not_silent_changes() {
    let base = test1();
    for (key, value) in [
        ("control_dt_s", "0.0015"),
        ("estimate_dt_s", "0.0045"),
        ("camera_dt_s", "0.0333"),
        ("record_dt_s", "0.0105"),
        ("latency_s", "0.0005"),
    ] {
        assert_rejected(&base, "timing", key, value, "whole multiple of timing.physics_dt_s = 0.001 s");
    }
    for key in ["control_dt_s", "estimate_dt_s", "camera_dt_s", "record_dt_s"] {
        assert_rejected(&base, "timing", key, "0.0004", "shorter than the physics step");
    }
    // A coarser physics step makes the default 1 ms control period a fraction of a step.
    let text = format!("{base}\n[timing]\nphysics_dt_s = 0.002\n");
    assert_error(&text, line_of(&text, "[timing]"), "timing.control_dt_s", "shorter than the physics step");
    // A physics step the default periods are not multiples of names the first of them.
    let text = format!("{base}\n[timing]\nphysics_dt_s = 0.0007\n");
    assert_error(&text, line_of(&text, "[timing]"), "timing.control_dt_s", "would round it to 0.0007 s");
    // Whole multiples within floating-point noise are accepted (0.03 / 0.001 is not exactly 30).
    assert_loads(&format!(
        "{base}\n[timing]\nphysics_dt_s = 0.0005\ncontrol_dt_s = 0.001\nestimate_dt_s = 0.003\n\
         camera_dt_s = 0.03\nlatency_s = 0.0035\nrecord_dt_s = 0.02\n"
    ));
}

#[test]
fn the_shipped_scenarios_still_check() {
    for path in vs6d_sim::scenario::PAPER_SCENARIOS {
        let o = vs6d(&["check", path]);
        assert!(o.status.success(), "{path}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn periods_longer_than_the_run_or_a_latency_no_frame_outlives_are_errors() {
    let base = test1().replace("duration_s = 40.0", "duration_s = 0.05");
    assert_rejected(&base, "timing", "camera_dt_s", "0.06", "longer than duration_s = 0.05 s");
    assert_rejected(&base, "timing", "latency_s", "0.05", "no frame would arrive");
}

// 2. Durations.

#[test]
fn a_zero_negative_or_absurd_duration_in_the_file_is_an_error() {
    let base = test1();
    let line = line_of(&base, "duration_s = 40.0");
    for (value, why) in [
        ("0.0", "must be a positive number"),
        ("-1.0", "must be a positive number"),
        ("nan", "must be a positive number"),
        ("inf", "must be a positive number"),
        ("1e12", "longer than the 100000 s a run may last"),
        ("12.3456", "would round it to 12.346 s"),
    ] {
        assert_error(
            &base.replace("duration_s = 40.0", &format!("duration_s = {value}")),
            line,
            "duration_s",
            why,
        );
    }
}

#[test]
fn step_and_sample_counts_are_bounded_before_anything_is_allocated() {
    let base = test1();
    // 40 s in nanosecond steps: 4e10 steps.
    let text = format!(
        "{base}\n[timing]\nphysics_dt_s = 1e-9\ncontrol_dt_s = 1e-9\nestimate_dt_s = 1e-9\n\
         camera_dt_s = 1e-9\nrecord_dt_s = 1e-9\n"
    );
    let line = line_of(&text, "physics_dt_s = 1e-9");
    assert_error(&text, line, "timing.physics_dt_s", "4.000e10 physics steps, more than the 1e8");
    // 2000 s sampled every millisecond: 2e6 samples.
    let long = base.replace("duration_s = 40.0", "duration_s = 2000.0");
    assert_rejected(&long, "timing", "record_dt_s", "0.001", "samples, more than the 1e6");
}

#[test]
fn bad_cli_durations_name_the_flag_and_write_nothing() {
    let case = write(&test1());
    for d in ["0", "-1", "nan", "inf", "-inf"] {
        assert_run_rejected(&case, &["--duration", d], "--duration", "must be a positive number");
    }
    assert_run_rejected(&case, &["--duration", "1e12"], "--duration", "longer than the 100000 s");
    // Shorter than the camera period: the file's periods are re-checked against the flag.
    assert_run_rejected(&case, &["--duration", "0.02"], "--duration 0.02", "timing.camera_dt_s");
    // A run that stops before the setpoint change.
    let case = write(&test4());
    assert_run_rejected(&case, &["--duration", "30"], "--duration", "before the setpoint change at 30 s");
}

// 3. Gains.

#[test]
fn gains_that_must_be_positive_name_the_field() {
    let base = test1();
    for key in ["alpha_per_s", "kappa_per_s", "beta_s", "bandwidth_per_s"] {
        assert_rejected(&base, "controller", key, "0.0", "must be a positive number");
    }
    let text = format!("{base}\n[controller]\nkd = [300.0, 300.0, 0.0, 30.0, 30.0, 30.0]\n");
    assert_error(&text, text.lines().count(), "controller.kd[2]", "must be a positive number, got 0");
    assert_rejected(&base, "controller", "max_speed_fraction", "0.0", "(0, 1]");
    assert_rejected(&base, "controller", "gamma_per_s2", "-0.02", "zero or positive");
    assert_rejected(&base, "controller", "adaptation_gain", "nan", "zero or positive");
    for key in ["measurement_sigma_px", "acceleration_psd"] {
        assert_rejected(&base, "filter", key, "0.0", "must be a positive number");
    }
}

#[test]
fn zero_integral_and_adaptation_gains_run_to_a_truthful_outcome() {
    let text = format!("{}\n[controller]\ngamma_per_s2 = 0.0\nadaptation_gain = 0.0\n", test1());
    let case = write(&text);
    let runs = short_run(&case, "6dvs,ibvs", "0.3");
    assert_eq!(runs.len(), 2);
    for r in &runs {
        // 0.3 s is far too short to converge from Table I's start, whatever the gains.
        assert_truthful_failure(r);
        assert!(!r["reason"].as_str().unwrap().starts_with("could not start"), "{r}");
        assert!(r["path_length_m"].as_f64().unwrap() > 0.0, "the marker moved: {r}");
    }
}

// 4. Law lists.

#[test]
fn law_lists_in_the_file_are_checked() {
    let base = test1();
    let line = line_of(&base, "laws = ");
    let laws = |l: &str| {
        base.replace("laws = [\"6dvs\", \"ibvs\", \"pbvs\", \"2.5dvs\", \"g6dvs\"]", &format!("laws = {l}"))
    };
    for (list, field, why) in [
        ("[]", "laws", "the list is empty"),
        ("[\"6dvs\", \"6dvs\"]", "laws[1]", "listed twice"),
        ("[\"\"]", "laws[0]", "unknown law"),
        ("[\"6DVS\"]", "laws[0]", "known: 6dvs, ibvs, pbvs, 2.5dvs, g6dvs"),
        ("[\"6dvs\", \"ibvs2\"]", "laws[1]", "unknown law"),
    ] {
        assert_error(&laws(list), line, field, why);
    }
}

#[test]
fn law_lists_on_the_cli_name_the_flag_and_the_valid_names() {
    let case = write(&test1());
    let known = "6dvs, ibvs, pbvs, 2.5dvs, g6dvs";
    for (laws, why) in [
        ("", "the list is empty"),
        (",", "the list is empty"),
        ("6dvs,", "entry 2 is empty"),
        ("6dvs,6dvs", "law \"6dvs\" is listed twice"),
        ("foo", "unknown law \"foo\""),
    ] {
        assert_run_rejected(&case, &["--laws", laws], "--laws", why);
        assert_run_rejected(&case, &["--laws", laws], "--laws", known);
    }
}

// 5. Noise.

#[test]
fn noise_beyond_the_image_or_not_a_number_is_an_error() {
    let base = test1();
    assert_rejected(&base, "noise", "sigma_px", "1e6", "not below the smaller image side (480 px)");
    assert_rejected(&base, "noise", "sigma_px", "480.0", "not below the smaller image side");
    for value in ["nan", "inf", "-1.0"] {
        assert_rejected(&base, "noise", "sigma_px", value, "must be zero or positive");
    }
}

#[test]
fn heavy_noise_ends_in_a_recorded_failure_with_finite_numbers() {
    let case = write(&format!("{}\n[noise]\nsigma_px = 30.0\n", test1()));
    let runs = short_run(&case, "6dvs,ibvs,pbvs,2.5dvs", "0.3");
    assert_eq!(runs.len(), 4);
    for r in &runs {
        assert_truthful_failure(r);
        assert!(!r["reason"].as_str().unwrap().starts_with("could not start"), "{r}");
    }
}

#[test]
fn noise_near_the_image_size_fails_to_start_without_faking_numbers() {
    // 400 px of noise throws the first frame's corners off the image: the run cannot
    // start, and says so, with no measured numbers.
    let case = write(&format!("{}\n[noise]\nsigma_px = 400.0\n", test1()));
    let runs = short_run(&case, "6dvs", "0.3");
    assert_eq!(runs.len(), 1);
    assert_truthful_failure(&runs[0]);
    assert_eq!(runs[0]["status"], "diverged", "{}", runs[0]);
    assert!(runs[0]["reason"].as_str().unwrap().contains("not visible at the start"), "{}", runs[0]);
    // A world effect's metric is in its line too, as null.
    let pushed = "[disturbance]\nforce_n = [5.0, 0.0, 0.0]\nstart_s = 0.1\nduration_s = 0.1\n";
    let case = write(&format!("{}\n[noise]\nsigma_px = 400.0\n{pushed}", test1()));
    let runs = short_run(&case, "6dvs", "0.3");
    assert_truthful_failure(&runs[0]);
    assert!(runs[0].get("disturbance_peak_error_px").is_some_and(Value::is_null), "{}", runs[0]);
}

// 6. Setpoint change.

/// Test 4 with its desired pixels 20 px lower: the desired pose is still seen, but the goal
/// before the change (desired position, initial orientation) puts corner 1 below the image.
fn unseen_intermediate() -> String {
    test4().replace(
        "desired = [[291, 444], [304, 382], [367, 376], [354, 434]]",
        "desired = [[291, 464], [304, 402], [367, 396], [354, 454]]",
    )
}

#[test]
fn a_setpoint_change_through_an_unseen_pose_is_an_error_at_check() {
    let text = unseen_intermediate();
    let line = line_of(&text, "[setpoint_change]");
    let msg = error_of(&text);
    assert!(msg.contains(&format!("case.toml:{line}: setpoint_change: ")), "{msg}");
    assert!(msg.contains("intermediate endpoint") && msg.contains("not visible"), "{msg}");
    assert!(msg.contains("desired position with the initial orientation"), "{msg}");
    // The same pixels without the change are a valid scenario: it is the change that fails.
    let without = text.replace("[setpoint_change]\nat_s = 30.0\nkind = \"orientation_only\"\n", "");
    assert_ne!(without, text);
    assert_loads(&without);
    let case = write(&text);
    let o = vs6d(&["check", case.path.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("setpoint_change"));
}

#[test]
fn a_run_with_an_unseen_setpoint_change_writes_nothing() {
    let case = write(&unseen_intermediate());
    assert_run_rejected(&case, &["--laws", "6dvs"], "setpoint_change", "not visible in the left camera");
}

#[test]
fn a_setpoint_change_at_the_start_or_past_the_end_is_an_error() {
    let base = test4();
    for at in ["0.0", "-5.0", "60.0", "nan"] {
        let text = base.replace("at_s = 30.0", &format!("at_s = {at}"));
        assert_error(&text, line_of(&text, "at_s = "), "setpoint_change.at_s", "inside the run");
    }
}

// 7. Other edges.

#[test]
fn a_zero_marker_or_focal_length_is_an_error() {
    let base = test1();
    for (from, to, field) in [
        ("side_m = 0.1", "side_m = 0.0", "marker.side_m"),
        ("fx_px = 600.0", "fx_px = 0.0", "rig.left.fx_px"),
        ("fy_px = 600.0", "fy_px = -600.0", "rig.left.fy_px"),
    ] {
        let text = base.replacen(from, to, 1);
        assert_error(&text, line_of(&text, to), field, "must be a positive number");
    }
    let text = base.replacen("fx_px = 600.0", "fx_px = 600.0\nwidth_px = 0", 1);
    assert_error(&text, line_of(&text, "width_px = 0"), "rig.left.width_px", "image size must be positive");
}

#[test]
fn seeds_take_the_whole_toml_integer_range_and_nothing_else() {
    let base = test1();
    assert_loads(&format!("{base}\n[noise]\nseed = 0\n[faults]\nseed = 9223372036854775807\n"));
    assert_rejected(&base, "noise", "seed", "-1", "invalid value");
    assert_rejected(&base, "faults", "seed", "1.5", "invalid type");
}
