//! The scenario tables of uncalibrated cameras: `[calibration]` (the online estimator and its
//! initial guess) and `[rig_move]` (the true rig bumped during the run).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which marker points a camera frame contributes to the fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PairPoints {
    /// The four corners (four pairs a frame): the marker's own extent makes the cloud planar
    /// even when the robot is still, so the rotation stays observable at rest (default).
    #[default]
    Corners,
    /// The marker centre only (one pair a frame): the cloud is the path of the marker, and a
    /// motion along one line leaves the rotation about that line undetermined.
    Centre,
}

/// `[calibration]`: estimate the left camera → base transform online, starting from a guess.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationSpec {
    /// Estimate online and give the laws the estimate (default false: the laws keep the
    /// scenario's model rig for the whole run, as before).
    pub online: bool,
    /// The initial guess's rotation error: a rotation vector (deg, base axes) turning the
    /// model's left camera about its optical centre (default 0).
    pub guess_rotation_deg: [f64; 3],
    /// The initial guess's position error: the model's left camera moved by this (m, base
    /// axes), after the turn (default 0). The right camera follows through the stereo
    /// calibration.
    pub guess_offset_m: [f64; 3],
    /// Which marker points make pairs (default `corners`).
    pub points: PairPoints,
    /// Pairs older than this leave the fit (s; default 3).
    pub window_s: f64,
    /// Recency weight exp(−age / forget_s) of a pair in the fit (s; default 1).
    pub forget_s: f64,
    /// The fit is frozen (the last estimate kept) while the second principal spread of the
    /// window's base-frame points is below this (m; default 0.01): the points are then
    /// (nearly) on a line.
    pub min_spread_m: f64,
    /// Fewest pairs in the window before a fit is made (default 12).
    pub min_pairs: usize,
}

impl Default for CalibrationSpec {
    fn default() -> Self {
        Self {
            online: false,
            guess_rotation_deg: [0.0; 3],
            guess_offset_m: [0.0; 3],
            points: PairPoints::Corners,
            window_s: 3.0,
            forget_s: 1.0,
            min_spread_m: 0.01,
            min_pairs: 12,
        }
    }
}

/// `[rig_move]`: at `at_s` the true stereo rig (both cameras, rigidly) is turned about the left
/// camera's optical centre and shifted, as a person bumping the tripod would. The controller is
/// not told.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigMoveSpec {
    /// When the rig moves (s).
    pub at_s: f64,
    /// The turn: a rotation vector (deg, base axes) about the left camera's optical centre.
    pub rotation_deg: [f64; 3],
    /// The shift (m, base axes), after the turn.
    pub offset_m: [f64; 3],
}

/// The first field of `[calibration]` or `[rig_move]` that is out of range, and why (for a run
/// of `duration_s` seconds).
pub fn check(
    calibration: &CalibrationSpec,
    rig_move: Option<&RigMoveSpec>,
    duration_s: f64,
) -> Result<(), (String, String)> {
    let positive = |field: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err((format!("calibration.{field}"), format!("must be a positive number, got {v}")))
        }
    };
    let finite = |field: String, v: &[f64; 3]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err((field, format!("must be finite, got {v:?}")))
        }
    };
    positive("window_s", calibration.window_s)?;
    positive("forget_s", calibration.forget_s)?;
    positive("min_spread_m", calibration.min_spread_m)?;
    if calibration.min_pairs < 3 {
        return Err((
            "calibration.min_pairs".into(),
            format!("a rigid fit needs at least 3 pairs, got {}", calibration.min_pairs),
        ));
    }
    finite("calibration.guess_rotation_deg".into(), &calibration.guess_rotation_deg)?;
    finite("calibration.guess_offset_m".into(), &calibration.guess_offset_m)?;
    if Vector3::from(calibration.guess_rotation_deg).norm() >= 180.0 {
        return Err((
            "calibration.guess_rotation_deg".into(),
            "a turn of 180° or more is not a guess of this camera".into(),
        ));
    }
    if let Some(m) = rig_move {
        if !(m.at_s.is_finite() && m.at_s > 0.0 && m.at_s < duration_s) {
            return Err((
                "rig_move.at_s".into(),
                format!("{} s must lie inside the run (0, duration_s = {duration_s} s)", m.at_s),
            ));
        }
        finite("rig_move.rotation_deg".into(), &m.rotation_deg)?;
        finite("rig_move.offset_m".into(), &m.offset_m)?;
        if Vector3::from(m.rotation_deg).norm() >= 180.0 {
            return Err(("rig_move.rotation_deg".into(), "a turn of 180° or more is not a bump".into()));
        }
    }
    Ok(())
}
