//! `summary.json` (DESIGN §11) as typed values.
//!
//! Fields are declared in alphabetical order: the file was first written through
//! `serde_json::Value`, whose maps sort their keys, and scripts diff it byte for byte.

use serde::Serialize;

use crate::sim::claims::{ClaimResult, RunResult};
use crate::sim::Status;

/// The summary of one batch: the scenario, each run's metrics, and the paper's claims.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The claims' verdicts, in the scenario file's order.
    pub claims: Vec<ClaimVerdict>,
    /// One entry per run, in plan order.
    pub runs: Vec<RunSummary>,
    /// Scenario name.
    pub scenario: String,
}

/// One run's line of the summary (the §11 run fields).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// First time after which the pixel error stays below tolerance (s); null if none.
    pub convergence_time_s: Option<f64>,
    /// Max |e| over both images at the end (px).
    pub final_error_px: f64,
    /// Marker orientation error at the end (deg).
    pub final_orientation_error_deg: f64,
    /// Marker position error at the end (mm).
    pub final_position_error_mm: f64,
    /// Law name.
    pub law: String,
    /// Events at which a saturated stretch of torque began or a joint reached a position
    /// limit (a stretch counts once however long it lasts).
    pub limit_hits: usize,
    /// Largest deviation of a corner's left-image path from its straight line (px).
    pub max_image_line_deviation_px: f64,
    /// Largest distance of the marker path from the start–goal segment (mm).
    pub max_line_deviation_mm: f64,
    /// Smallest distance of any corner to any image border (px; −1 while a corner is unseen).
    pub min_border_margin_px: f64,
    /// Length of the marker centre's path (m).
    pub path_length_m: f64,
    /// Peak |q̇| per joint (rad/s).
    pub peak_joint_speed_rad_s: [f64; 6],
    /// Peak |τ| per joint (N·m).
    pub peak_torque_nm: [f64; 6],
    /// With a setpoint change: largest displacement after it (mm); null otherwise.
    pub position_disturbance_mm: Option<f64>,
    /// Why the run has its status, in words.
    pub reason: String,
    /// How the run ended.
    pub status: Status,
    /// Distance from start to the final goal (m).
    pub straight_line_m: f64,
    /// Variant name (`nominal`, `literal`, `consistent`, or a law setting).
    pub variant: String,
}

/// One claim's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimVerdict {
    /// The numbers behind the verdict.
    pub evidence: String,
    /// The law it concerns (`all` for every law).
    pub law: String,
    /// Whether every matching run satisfies it.
    pub reproduced: bool,
    /// The finding, in the paper's words.
    pub text: String,
}

impl From<&RunResult> for RunSummary {
    fn from(r: &RunResult) -> Self {
        let m = &r.metrics;
        Self {
            convergence_time_s: m.convergence_time_s,
            final_error_px: m.final_error_px,
            final_orientation_error_deg: m.final_orientation_error_deg,
            final_position_error_mm: m.final_position_error_mm,
            law: r.law.clone(),
            limit_hits: m.limit_hits,
            max_image_line_deviation_px: m.max_image_line_deviation_px,
            max_line_deviation_mm: m.max_line_deviation_mm,
            min_border_margin_px: m.min_border_margin_px,
            path_length_m: m.path_length_m,
            peak_joint_speed_rad_s: m.peak_joint_speed_rad_s,
            peak_torque_nm: m.peak_torque_nm,
            position_disturbance_mm: m.position_disturbance_mm,
            reason: m.reason.clone(),
            status: m.status,
            straight_line_m: m.straight_line_m,
            variant: r.variant.clone(),
        }
    }
}

impl From<ClaimResult> for ClaimVerdict {
    fn from(c: ClaimResult) -> Self {
        Self { evidence: c.evidence, law: c.law, reproduced: c.reproduced, text: c.text }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::metrics::Metrics;

    fn value<T: Serialize>(v: &T) -> serde_json::Value {
        serde_json::to_value(v).expect("serializes")
    }

    fn summary() -> Summary {
        let mut metrics = Metrics::failed("could not start: x".into());
        metrics.position_disturbance_mm = Some(1.5);
        metrics.convergence_time_s = Some(2.0);
        let run = RunResult { law: "6dvs".into(), variant: "nominal".into(), metrics };
        let claim =
            ClaimResult { text: "t".into(), law: "all".into(), reproduced: false, evidence: "e".into() };
        Summary { claims: vec![claim.into()], runs: vec![(&run).into()], scenario: "s".into() }
    }

    #[test]
    fn keys_come_out_in_the_order_of_the_json_value_the_summary_was_first_written_through() {
        let s = summary();
        let direct = serde_json::to_string_pretty(&s).expect("serializes");
        let through_value =
            serde_json::to_string_pretty(&serde_json::to_value(&s).expect("a value")).expect("serializes");
        assert_eq!(direct, through_value);
    }

    #[test]
    fn a_run_line_is_the_run_result_it_replaces_and_a_verdict_the_claim_result() {
        let mut metrics = Metrics::failed("x".into());
        metrics.final_error_px = 0.25;
        let run = RunResult { law: "ibvs".into(), variant: "mean".into(), metrics };
        assert_eq!(value(&RunSummary::from(&run)), value(&run));
        let claim =
            ClaimResult { text: "t".into(), law: "pbvs".into(), reproduced: true, evidence: "e".into() };
        assert_eq!(value(&ClaimVerdict::from(claim.clone())), value(&claim));
    }
}
