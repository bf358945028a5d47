//! The columns of a scenario's runs table: the §11 fields in a reading order with their
//! units (from `metric_names::unit_of`, the table the CLI's headers use too), the optional ones shown only when some run has a value, then any field this list
//! does not know (added since), so nothing a summary holds is left out.

use serde_json::{Map, Value};

use super::values::{cell, peak, NONE};
use crate::metric_names::unit_of;

/// How a column shows its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Show {
    /// A value with this many decimals.
    Decimals(usize),
    /// The largest entry of a per-joint list, with its joint.
    Peak(usize),
}

/// One known column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// The run field.
    pub key: &'static str,
    /// Its header without the unit, which [`unit_of`] adds from the field's name.
    pub label: &'static str,
    /// How to show it.
    pub show: Show,
    /// Shown even when no run has a value.
    pub always: bool,
}

const fn col(key: &'static str, label: &'static str, show: Show, always: bool) -> Column {
    Column { key, label, show, always }
}

impl Column {
    /// Its header: the label, and the field's unit in parentheses if it has one.
    pub fn header(&self) -> String {
        match unit_of(self.key) {
            Some(unit) => format!("{} ({unit})", self.label),
            None => self.label.to_string(),
        }
    }
}

use Show::{Decimals as D, Peak as P};

/// The run fields the report knows, in the order the table shows them. `law`, `variant`
/// and `reason` are shown apart (the run's name, and a last column).
pub const COLUMNS: &[Column] = &[
    col("status", "status", D(0), true),
    col("convergence_time_s", "t_conv", D(1), true),
    col("final_error_px", "final error", D(2), true),
    col("final_position_error_mm", "final pos.", D(2), true),
    col("final_orientation_error_deg", "final rot.", D(2), true),
    col("path_length_m", "path", D(3), true),
    col("straight_line_m", "line", D(3), true),
    col("max_line_deviation_mm", "line deviation", D(1), true),
    col("max_image_line_deviation_px", "image line dev.", D(1), false),
    col("min_border_margin_px", "border margin", D(1), true),
    col("peak_joint_speed_rad_s", "peak q̇", P(2), true),
    col("peak_torque_nm", "peak τ", P(0), true),
    col("limit_hits", "limit hits", D(0), true),
    col("position_disturbance_mm", "disturbance", D(1), false),
    col("error_decay_per_s", "error decay", D(3), false),
    col("final_command_ratio", "command ratio", D(3), false),
    col("path_shift_mm", "path shift", D(1), false),
    col("image_path_shift_px", "image path shift", D(1), false),
    col("estimate_rms_error_px", "estimate RMS", D(2), false),
    col("joint_tracking_rms_rad_s", "joint tracking RMS", D(3), false),
    col("tracking_rms_px", "tracking RMS", D(2), false),
    col("tracking_rms_mm", "tracking RMS", D(2), false),
    col("tracking_rms_deg", "tracking RMS", D(2), false),
    col("tracking_max_mm", "tracking max", D(2), false),
    col("constraints", "constraints", D(3), false),
    col("extrinsic_estimate_error_deg", "extrinsic error", D(2), false),
    col("extrinsic_estimate_error_mm", "extrinsic error", D(1), false),
    col("extrinsic_estimate_settle_s", "extrinsic settle", D(1), false),
    col("detector_corner_rms_px", "detector RMS", D(3), false),
    col("detector_corner_max_px", "detector max", D(2), false),
    col("detector_miss_rate", "detector misses", D(3), false),
    col("detector_whole_frame_rate", "whole-frame searches", D(3), false),
];

/// The fields shown apart from the columns.
const APART: [&str; 3] = ["law", "variant", "reason"];

/// A column of a particular table: a known one, or a field the list does not know.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TableColumn {
    /// One of [`COLUMNS`].
    Known(Column),
    /// An unknown field, by name.
    Other(String),
}

impl TableColumn {
    /// The header.
    pub fn header(&self) -> String {
        match self {
            Self::Known(c) => c.header(),
            Self::Other(k) => k.clone(),
        }
    }

    /// The cell of a run (its object of fields).
    pub fn cell(&self, run: &Map<String, Value>) -> String {
        let (key, show) = match self {
            Self::Known(c) => (c.key, c.show),
            Self::Other(k) => (k.as_str(), D(3)),
        };
        match (run.get(key), show) {
            (None, _) => NONE.to_string(),
            (Some(v), D(d)) => cell(v, d),
            (Some(v), P(d)) => peak(v, d),
        }
    }
}

fn has_value(runs: &[&Map<String, Value>], key: &str) -> bool {
    runs.iter().any(|r| r.get(key).is_some_and(|v| !v.is_null()))
}

/// The columns of a table of `runs`: every always-shown known column, each optional one
/// some run has a value for, then the unknown fields (sorted), then `reason`.
pub fn columns_for(runs: &[&Map<String, Value>]) -> Vec<TableColumn> {
    let mut out: Vec<TableColumn> = COLUMNS
        .iter()
        .filter(|c| c.always || has_value(runs, c.key))
        .map(|c| TableColumn::Known(*c))
        .collect();
    let mut unknown: Vec<&String> = runs
        .iter()
        .flat_map(|r| r.keys())
        .filter(|k| !APART.contains(&k.as_str()) && !COLUMNS.iter().any(|c| c.key == k.as_str()))
        .collect();
    unknown.sort();
    unknown.dedup();
    out.extend(unknown.into_iter().filter(|k| has_value(runs, k)).map(|k| TableColumn::Other(k.clone())));
    out.push(TableColumn::Other("reason".into()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn obj(v: Value) -> Map<String, Value> {
        v.as_object().unwrap().clone()
    }

    #[test]
    fn optional_and_unknown_fields_show_when_any_run_has_them() {
        let a = obj(json!({"law": "6dvs", "status": "converged", "tracking_rms_mm": null,
                           "path_shift_mm": null, "new_metric_x": null, "reason": "r"}));
        let b = obj(json!({"law": "ibvs", "status": "converged", "tracking_rms_mm": 1.234,
                           "path_shift_mm": null, "new_metric_x": 2.0, "reason": "r"}));
        let headers: Vec<String> = columns_for(&[&a, &b]).iter().map(TableColumn::header).collect();
        assert!(headers.contains(&"tracking RMS (mm)".to_string()), "{headers:?}");
        assert!(headers.contains(&"new_metric_x".to_string()), "{headers:?}");
        assert!(!headers.contains(&"path shift (mm)".to_string()), "{headers:?}");
        assert_eq!(headers.last().unwrap(), "reason");
        let tracking =
            columns_for(&[&a, &b]).into_iter().find(|c| c.header() == "tracking RMS (mm)").unwrap();
        assert_eq!(tracking.cell(&a), "—");
        assert_eq!(tracking.cell(&b), "1.23");
    }

    #[test]
    fn headers_take_their_units_from_the_field_names() {
        let header = |key: &str| COLUMNS.iter().find(|c| c.key == key).unwrap().header();
        assert_eq!(header("convergence_time_s"), "t_conv (s)");
        assert_eq!(header("peak_joint_speed_rad_s"), "peak q̇ (rad/s)");
        assert_eq!(header("peak_torque_nm"), "peak τ (N·m)");
        assert_eq!(header("error_decay_per_s"), "error decay (1/s)");
        assert_eq!(header("limit_hits"), "limit hits");
        assert_eq!(header("constraints"), "constraints");
    }

    #[test]
    fn known_keys_are_unique() {
        for (i, c) in COLUMNS.iter().enumerate() {
            assert!(!COLUMNS[..i].iter().any(|d| d.key == c.key), "{}", c.key);
        }
    }
}
