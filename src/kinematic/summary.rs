//! What a kinematic run gives: its status and the figures of its path, in the names the arm
//! runs' summary uses where they mean the same; the fields only an arm has are null.

use serde::{Deserialize, Serialize};

use super::sim::KinematicRun;
use super::spec::KinematicScenario;

/// Why the arm's fields are null.
pub const NO_ARM: &str =
    "a kinematic plant has no arm and no controller: joint speeds, torques and limit hits do not exist (null)";

/// One run of a kinematic scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KinematicRunSummary {
    /// Law.
    pub law: String,
    /// Variant ("" for the scenario's own settings).
    pub variant: String,
    /// converged, not_converged or diverged.
    pub status: String,
    /// Why the run stopped early, if it did.
    pub reason: Option<String>,
    /// Law iterations run.
    pub iterations: usize,
    /// The first iteration's time after which the pixel error stays below tolerance (s).
    pub convergence_time_s: Option<f64>,
    /// Largest corner error over the images at the last iteration (px).
    pub final_error_px: f64,
    /// ‖c*t_c‖ at the last iteration: the camera's distance from its goal pose (mm).
    pub final_position_error_mm: f64,
    /// The angle of c*R_c at the last iteration (deg).
    pub final_orientation_error_deg: f64,
    /// Length of the moving body's path: the camera (eye-in-hand) or the marker (m).
    pub path_length_m: f64,
    /// Distance from its start to its end (m).
    pub straight_line_m: f64,
    /// The moving body's largest distance from where it started (m): a camera that backs
    /// away on the way shows it here.
    pub max_excursion_m: f64,
    /// Largest linear speed commanded, after saturation (m/s).
    pub peak_speed_m_s: f64,
    /// Largest angular rate commanded, after saturation (deg/s).
    pub peak_rate_deg_s: f64,
    /// Iterations whose twist the speed limits scaled down.
    pub saturated_iterations: usize,
    /// Null: no arm.
    pub peak_joint_speed_rad_s: Option<[f64; 6]>,
    /// Null: no arm.
    pub peak_torque_nm: Option<[f64; 6]>,
    /// Null: no arm.
    pub limit_hits: Option<usize>,
}

/// `summary.json` of a kinematic scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KinematicSummary {
    /// Scenario name.
    pub scenario: String,
    /// "kinematic".
    pub plant: String,
    /// eye_in_hand or eye_to_hand.
    pub mount: String,
    /// mono or stereo.
    pub rig: String,
    /// Why the arm's fields are null.
    pub arm_fields: String,
    /// One entry per run, in plan order.
    pub runs: Vec<KinematicRunSummary>,
    /// The claims' verdicts: none yet (a kinematic scenario has no `[[claims]]`); present so
    /// that the report reads this summary as any other.
    pub claims: Vec<serde_json::Value>,
}

/// The summary of one run.
pub fn summarize(spec: &KinematicScenario, run: &KinematicRun) -> KinematicRunSummary {
    let tol = spec.convergence.tolerance_px;
    let samples = &run.samples;
    let goal = super::spec::pose_from_visp(&spec.kinematic.desired_camera_from_marker);
    let (pos_mm, angle_deg) = samples.last().map_or((f64::NAN, f64::NAN), |last| {
        let cd_m_c = goal * last.camera_from_marker.inverse();
        (cd_m_c.translation.vector.norm() * 1000.0, cd_m_c.rotation.angle().to_degrees())
    });
    let settled = samples.iter().rposition(|s| s.pixel_error_px >= tol).map_or(0, |i| i + 1);
    let convergence_time_s =
        (run.status(tol) == "converged").then(|| samples[settled.min(samples.len() - 1)].t);
    let path: Vec<_> = samples.iter().map(|s| s.world_from_body.translation.vector).collect();
    let path_length_m = path.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let straight_line_m = match (path.first(), path.last()) {
        (Some(a), Some(b)) => (b - a).norm(),
        _ => 0.0,
    };
    let max_excursion_m =
        path.first().map_or(0.0, |p0| path.iter().map(|p| (p - p0).norm()).fold(0.0, f64::max));
    let peak = |range: std::ops::Range<usize>| {
        samples
            .iter()
            .map(|s| s.camera_twist.rows(range.start, range.len()).norm() * s.saturation)
            .fold(0.0, f64::max)
    };
    KinematicRunSummary {
        law: run.law.clone(),
        variant: run.variant.clone(),
        status: run.status(tol).to_string(),
        reason: run.stop.clone(),
        iterations: samples.len(),
        convergence_time_s,
        final_error_px: samples.last().map_or(f64::INFINITY, |s| s.pixel_error_px),
        final_position_error_mm: pos_mm,
        final_orientation_error_deg: angle_deg,
        path_length_m,
        straight_line_m,
        max_excursion_m,
        peak_speed_m_s: peak(0..3),
        peak_rate_deg_s: peak(3..6).to_degrees(),
        saturated_iterations: samples.iter().filter(|s| s.saturation < 1.0).count(),
        peak_joint_speed_rad_s: None,
        peak_torque_nm: None,
        limit_hits: None,
    }
}

impl KinematicSummary {
    /// The summary of a scenario's runs.
    pub fn of(spec: &KinematicScenario, runs: &[KinematicRun]) -> KinematicSummary {
        let mount = serde_json::to_value(spec.rig.mount).ok().and_then(|v| v.as_str().map(String::from));
        KinematicSummary {
            scenario: spec.name.clone(),
            plant: "kinematic".into(),
            mount: mount.unwrap_or_default(),
            rig: spec.rig().kind().to_string(),
            arm_fields: NO_ARM.to_string(),
            runs: runs.iter().map(|r| summarize(spec, r)).collect(),
            claims: Vec::new(),
        }
    }

    /// Pretty JSON with every object's keys sorted, as the arm scenarios' summary.json.
    pub fn to_json(&self) -> serde_json::Result<String> {
        serde_json::to_string_pretty(&serde_json::to_value(self)?)
    }
}
