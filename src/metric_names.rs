//! The names of a run's metrics that other lists are drawn from: the metrics a claim may
//! test, and the unit each §11 run field is in. A leaf module, so that a scenario's claims
//! are checked against the same names at load time that `batch` evaluates them by.

/// Every metric a claim may test, in the order an error lists them: fields of a run's line
/// of `summary.json` (docs/outputs.md), and the few `batch::metric_values` derives from them
/// (`line_deviation_ratio`, `constraint_violations`, `min_constraint_margin`).
pub const CLAIM_METRICS: [&str; 32] = [
    "status",
    "convergence_time_s",
    "final_error_px",
    "final_position_error_mm",
    "final_orientation_error_deg",
    "path_length_m",
    "max_line_deviation_mm",
    "line_deviation_ratio",
    "max_image_line_deviation_px",
    "min_border_margin_px",
    "position_disturbance_mm",
    "error_decay_per_s",
    "final_command_ratio",
    "estimate_rms_error_px",
    "joint_tracking_rms_rad_s",
    "path_shift_mm",
    "image_path_shift_px",
    "tracking_rms_px",
    "tracking_rms_mm",
    "tracking_rms_deg",
    "tracking_max_mm",
    "tracking_chatter_ratio",
    "reacquire_torque_step_ratio",
    "constraint_violations",
    "min_constraint_margin",
    "extrinsic_estimate_error_deg",
    "extrinsic_estimate_error_mm",
    "extrinsic_estimate_settle_s",
    "detector_corner_rms_px",
    "detector_corner_max_px",
    "detector_miss_rate",
    "detector_whole_frame_rate",
];

/// Whether a claim may test metric `name`.
pub fn is_claim_metric(name: &str) -> bool {
    CLAIM_METRICS.contains(&name)
}

/// A field's unit, read from the suffix its name carries (STYLE: non-SI names carry the
/// unit), the longer suffixes first: `peak_torque_nm` → `N·m`, `error_decay_per_s` → `1/s`.
/// None for a count or ratio.
const UNITS: [(&str, &str); 8] = [
    ("_rad_s", "rad/s"),
    ("_per_s", "1/s"),
    ("_nm", "N·m"),
    ("_deg", "deg"),
    ("_px", "px"),
    ("_mm", "mm"),
    ("_m", "m"),
    ("_s", "s"),
];

/// The unit of run field `name` (e.g. `final_error_px` → `px`), or None for a field without
/// one (`limit_hits`, `final_command_ratio`): the one table the CLI's and the report's
/// headers take their units from.
pub fn unit_of(name: &str) -> Option<&'static str> {
    UNITS.iter().find(|(suffix, _)| name.ends_with(suffix)).map(|(_, unit)| *unit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_follow_the_longest_suffix() {
        assert_eq!(unit_of("peak_joint_speed_rad_s"), Some("rad/s"));
        assert_eq!(unit_of("error_decay_per_s"), Some("1/s"));
        assert_eq!(unit_of("convergence_time_s"), Some("s"));
        assert_eq!(unit_of("path_length_m"), Some("m"));
        assert_eq!(unit_of("peak_torque_nm"), Some("N·m"));
        assert_eq!(unit_of("limit_hits"), None);
        assert_eq!(unit_of("final_command_ratio"), None);
    }

    #[test]
    fn claim_metrics_are_listed_once() {
        for (i, name) in CLAIM_METRICS.iter().enumerate() {
            assert!(!CLAIM_METRICS[..i].contains(name), "{name}");
        }
    }
}
