//! A results directory written by hand for the report's tests: three scenarios (one with a
//! paper figure, one of a figure mapped by prefix, one with none), run fields old and new,
//! every verdict, real PNG panels with one left out, and a merged sweep.
#![allow(dead_code)]

use std::path::Path;

use serde_json::{json, Value};

/// The colour of the block every fixture panel has, found nowhere in the page's styles: a
/// screenshot with it shows the browser decoded and drew the images.
pub const MARK_RGB: [u8; 3] = [201, 17, 219];

/// The figure panels the fixture draws: all of Fig. 3 but [`LEFT_OUT`], one of Fig. 8 and
/// one of the sweep.
pub const DRAWN: usize = 12 + 1 + 1;

/// The panel of Fig. 3 the fixture leaves out.
pub const LEFT_OUT: &str = "fig3_2_image_pbvs.png";

/// A PNG of `w` × `h`: a grey gradient with a [`MARK_RGB`] block in its middle.
pub fn png(w: u32, h: u32) -> Vec<u8> {
    let mut data = Vec::with_capacity((w * h * 3) as usize);
    for y in 0..h {
        for x in 0..w {
            let inside = x > w / 4 && x < 3 * w / 4 && y > h / 4 && y < 3 * h / 4;
            if inside {
                data.extend_from_slice(&MARK_RGB);
            } else {
                let g = (255 * x / w) as u8;
                data.extend_from_slice(&[g, g, 255 - g]);
            }
        }
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header().unwrap().write_image_data(&data).unwrap();
    }
    out
}

/// One run's object with every §11 field, plus `extra` fields.
pub fn run(law: &str, variant: &str, status: &str, extra: Value) -> Value {
    let mut r = json!({
        "law": law, "variant": variant, "status": status, "reason": format!("{law} {status}"),
        "convergence_time_s": if status == "converged" { json!(14.25) } else { Value::Null },
        "final_error_px": 0.125, "final_position_error_mm": 0.375, "final_orientation_error_deg": 0.03,
        "path_length_m": 0.75, "straight_line_m": 0.74, "max_line_deviation_mm": 16.25,
        "min_border_margin_px": 100.5, "peak_joint_speed_rad_s": [0.1, 0.37, 0.2, 0.1, 0.1, 0.1],
        "peak_torque_nm": [10.0, -153.0, 40.0, 1.0, 1.0, 1.0], "limit_hits": 0,
        "position_disturbance_mm": null, "path_shift_mm": null, "image_path_shift_px": null,
        "max_image_line_deviation_px": 5.25, "estimate_rms_error_px": 0.0, "joint_tracking_rms_rad_s": 0.002
    });
    for (k, v) in extra.as_object().unwrap() {
        r[k] = v.clone();
    }
    r
}

/// A claim's object.
pub fn claim(text: &str, law: &str, reproduced: Option<bool>, evidence: &str) -> Value {
    json!({"text": text, "law": law, "variant": null, "criterion": "status = converged",
           "reproduced": reproduced, "evidence": evidence})
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

/// Write a summary for the scenario in `dir/stem`.
pub fn write_summary(dir: &Path, stem: &str, runs: Vec<Value>, claims: Vec<Value>) {
    let v = json!({"scenario": stem, "runs": runs, "claims": claims});
    write(&dir.join(stem).join("summary.json"), &serde_json::to_string_pretty(&v).unwrap());
}

/// The fixture, written into `dir`.
pub fn write_results(dir: &Path) {
    write_summary(
        dir,
        "test1_large_motion",
        vec![
            run("6dvs", "nominal", "converged", json!({})),
            run("ibvs", "nominal", "converged", json!({})),
            run("pbvs", "nominal", "local_minimum", json!({})),
            run("2.5dvs", "nominal", "converged", json!({})),
        ],
        vec![
            claim(
                "All four laws converge on Test 1",
                "all",
                Some(false),
                "pbvs/nominal: status = local_minimum",
            ),
            claim("6DVS converges", "6dvs", Some(true), "6dvs/nominal: status = converged"),
            claim("IBVS converges", "ibvs", None, "no run of ibvs/literal was made"),
        ],
    );
    write_summary(
        dir,
        "exp1_teach_execute",
        vec![
            run(
                "6dvs",
                "nominal",
                "converged",
                json!({"tracking_rms_px": 1.5, "tracking_rms_mm": 2.25, "tracking_rms_deg": null,
                       "tracking_max_mm": 7.75,
                       "constraints": {"table": {"min_distance_m": 0.05, "violations": 0, "active_s": 1.5}}}),
            ),
            run("ibvs", "nominal", "not_converged", json!({"tracking_rms_mm": null})),
        ],
        vec![claim("6DVS tracks the taught path within 5 mm", "6dvs", Some(true), "tracking_rms_mm = 2.250")],
    );
    write_summary(
        dir,
        "uncalibrated_rig",
        vec![run(
            "6dvs",
            "nominal",
            "converged",
            json!({"extrinsic_estimate_error_deg": 0.5, "extrinsic_estimate_error_mm": 3.0,
                   "extrinsic_estimate_settle_s": null, "brand_new_metric_m": 42.5}),
        )],
        vec![claim("6DVS converges without calibration", "6dvs", Some(true), "6dvs/nominal: converged")],
    );
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).unwrap();
    let mut names = vec!["fig3_1_cartesian_3d.png".to_string(), "fig8_1_visual_position.png".to_string()];
    for panel in ["fig3_2_image", "fig3_3_feature_errors", "fig3_4_pose_errors"] {
        names.extend(["2.5dvs", "6dvs", "ibvs", "pbvs"].map(|law| format!("{panel}_{law}.png")));
    }
    for name in names.iter().filter(|n| *n != LEFT_OUT) {
        std::fs::write(figures.join(name), png(160, 120)).unwrap();
    }
    let sweep = dir.join("sweeps").join("smoke");
    write(
        &sweep.join("sweep_summary.json"),
        r#"{"sweep": "smoke", "samples": 8, "shards": 2, "laws": {
            "6dvs": {"runs": 8, "converged": 7, "local_minimum": 1, "not_converged": 0, "diverged": 0,
                     "success_rate": 0.875, "success_ci95": [0.53, 0.98],
                     "convergence_time_s": {"p50": 14.5, "p90": 16.0},
                     "max_line_deviation_mm": {"p50": 12.0, "p90": null}}},
            "coverage": {"bin_deg": 10.0, "undrawn": 0, "empty_requested": [], "pairs": {
                "marker_normal": [3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 5],
                "optical_axis": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
                "other": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}}"#,
    );
    write(
        &sweep.join("shard-0-of-2.json"),
        r#"{"sweep": "smoke", "sweep_hash": "0123456789abcdef", "crate_version": "0.1.0",
            "git_revision": "feedc0de", "shard": 0, "shards": 2, "samples_total": 8,
            "samples": [0, 1, 2, 3], "runs": 4}"#,
    );
    std::fs::create_dir_all(sweep.join("figures")).unwrap();
    std::fs::write(sweep.join("figures").join("success_by_scale.png"), png(120, 90)).unwrap();
}

/// Every claim of every summary under `dir`, as (scenario, text, reproduced).
pub fn claims_in(dir: &Path) -> Vec<(String, String, Value)> {
    let mut out = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
    dirs.sort();
    for d in dirs {
        let Ok(text) = std::fs::read_to_string(d.join("summary.json")) else { continue };
        let v: Value = serde_json::from_str(&text).unwrap();
        for c in v["claims"].as_array().unwrap() {
            let stem = d.file_name().unwrap().to_string_lossy().into_owned();
            out.push((stem, c["text"].as_str().unwrap().to_string(), c["reproduced"].clone()));
        }
    }
    out
}
