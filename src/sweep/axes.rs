//! Rotation-axis classes of a start/goal pair, and the 10° bins of the relative rotation that
//! `sweep_summary.json`'s `coverage` counts.
//!
//! The relative rotation R_goal·R_startᵀ (base frame) turns about an axis line. It is
//! `marker_normal` when that line is within [`CLASS_CONE_DEG`] of the start's marker normal,
//! `optical_axis` when within it of the left camera's optical axis, and `other` otherwise; a
//! line within the cone of both belongs to the nearer. Lines, not directions: a turn of −θ
//! about a is a turn of θ about −a.

use nalgebra::{Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::robot::wrap_angle;

/// How near (deg) an axis line must be to the normal or the optical axis to be in its class.
pub const CLASS_CONE_DEG: f64 = 30.0;

/// Width of a coverage bin of the relative rotation angle (deg).
pub const BIN_DEG: f64 = 10.0;

/// Number of coverage bins over 0–180°.
pub const BINS: usize = 18;

/// The class of a rotation axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisClass {
    /// About the marker's normal (within 30°).
    MarkerNormal,
    /// About the left camera's optical axis (within 30°).
    OpticalAxis,
    /// Any other axis.
    Other,
}

impl AxisClass {
    /// Every class, in the order the summary lists them.
    pub const ALL: [AxisClass; 3] = [AxisClass::MarkerNormal, AxisClass::OpticalAxis, AxisClass::Other];

    /// The snake-case name (CSV cells, JSON keys).
    pub fn as_str(self) -> &'static str {
        match self {
            AxisClass::MarkerNormal => "marker_normal",
            AxisClass::OpticalAxis => "optical_axis",
            AxisClass::Other => "other",
        }
    }

    /// The class called `name`.
    pub fn from_name(name: &str) -> Option<AxisClass> {
        AxisClass::ALL.into_iter().find(|c| c.as_str() == name)
    }
}

/// The angle (deg, 0–90) between two lines.
pub fn line_angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let c = (a.dot(b) / (a.norm() * b.norm())).abs().min(1.0);
    c.acos().to_degrees()
}

/// The class of an axis given the start's marker normal and the optical axis.
pub fn classify(axis: &Vector3<f64>, normal: &Vector3<f64>, optical: &Vector3<f64>) -> AxisClass {
    let (to_normal, to_optical) = (line_angle_deg(axis, normal), line_angle_deg(axis, optical));
    if to_normal <= CLASS_CONE_DEG && to_normal <= to_optical {
        AxisClass::MarkerNormal
    } else if to_optical <= CLASS_CONE_DEG {
        AxisClass::OpticalAxis
    } else {
        AxisClass::Other
    }
}

/// The signed angle (deg, −180…180] of the twist of `r` about `axis` (swing–twist split):
/// the turn about the axis that remains when the rest of `r` tilts the axis.
pub fn twist_about_deg(r: &UnitQuaternion<f64>, axis: &Unit<Vector3<f64>>) -> f64 {
    let q = r.quaternion();
    let along = axis.dot(&q.imag());
    wrap_angle(2.0 * along.atan2(q.w)).to_degrees()
}

/// The coverage bin of a rotation angle (deg): 10° bins, 180° in the last.
pub fn bin_of(angle_deg: f64) -> Option<usize> {
    (angle_deg.is_finite() && (0.0..=180.0).contains(&angle_deg))
        .then(|| ((angle_deg / BIN_DEG) as usize).min(BINS - 1))
}

/// The coverage bins a range [lo, hi] (deg) asks for: those it overlaps by more than a point.
pub fn bins_of_range(range: [f64; 2]) -> Vec<usize> {
    (0..BINS)
        .filter(|&b| {
            let (lo, hi) = (b as f64 * BIN_DEG, (b + 1) as f64 * BIN_DEG);
            range[1] > lo && range[0] < hi || (range[0] == range[1] && bin_of(range[0]) == Some(b))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_take_the_nearer_cone() {
        let n = Vector3::z();
        let o = Vector3::new(0.0, 0.5f64.sin(), 0.5f64.cos()); // 28.6° from the normal
        assert_eq!(classify(&n, &n, &o), AxisClass::MarkerNormal);
        assert_eq!(classify(&-o, &n, &o), AxisClass::OpticalAxis, "a line, not a direction");
        assert_eq!(classify(&Vector3::x(), &n, &o), AxisClass::Other);
        let near_both = Vector3::new(0.0, 0.2f64.sin(), 0.2f64.cos());
        assert_eq!(classify(&near_both, &n, &o), AxisClass::MarkerNormal);
    }

    #[test]
    fn the_twist_about_an_axis_is_the_turn_about_it() {
        let axis = Unit::new_normalize(Vector3::new(0.3, -0.2, 0.9));
        for deg in [-170.0, -45.0, 0.0, 30.0, 179.0] {
            let r = UnitQuaternion::from_axis_angle(&axis, f64::to_radians(deg));
            assert!((twist_about_deg(&r, &axis) - deg).abs() < 1e-9, "{deg}");
        }
        let across = Unit::new_normalize(axis.cross(&Vector3::x()));
        let tilt = UnitQuaternion::from_axis_angle(&across, 0.7);
        assert!(twist_about_deg(&tilt, &axis).abs() < 1e-9, "a pure tilt has no twist");
    }

    #[test]
    fn bins_cover_zero_to_one_eighty() {
        assert_eq!(bin_of(0.0), Some(0));
        assert_eq!(bin_of(9.99), Some(0));
        assert_eq!(bin_of(10.0), Some(1));
        assert_eq!(bin_of(180.0), Some(17));
        assert_eq!(bin_of(-1.0), None);
        assert_eq!(bins_of_range([150.0, 180.0]), vec![15, 16, 17]);
        assert_eq!(bins_of_range([0.0, 180.0]).len(), BINS);
        assert_eq!(bins_of_range([125.0, 125.0]), vec![12]);
    }
}
