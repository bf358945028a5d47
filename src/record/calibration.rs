//! The online camera estimate's channels (issue 14), recorded only by runs that estimate:
//! `/calibration/estimate`, the estimated left camera in `base_link` as a foxglove.PoseInFrame
//! (so Foxglove's 3D panel shows it beside the true `camera_left` frame), and
//! `/calibration/condition`, what the estimator made of its window.

use nalgebra::Isometry3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::foxglove::{Time, BASE_FRAME};
use super::messages::PoseMsg;
use super::schemas::ChannelDef;
use crate::calibration::{EstimateSample, FitState};

/// `/calibration/estimate`: the estimated left camera pose in the base frame, every sample.
pub const ESTIMATE: ChannelDef =
    ChannelDef { topic: "/calibration/estimate", schema: "foxglove.PoseInFrame" };
/// `/calibration/condition`: the estimator's state, its window and the estimate's true error.
pub const CONDITION: ChannelDef =
    ChannelDef { topic: "/calibration/condition", schema: "vs6d.CalibrationCondition" };
/// The channels of a run with online calibration, after [`super::schemas::CHANNELS`].
pub const CALIBRATION_CHANNELS: [ChannelDef; 2] = [ESTIMATE, CONDITION];

/// A pose in a named frame (foxglove.PoseInFrame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "foxglove.PoseInFrame")]
pub struct PoseInFrame {
    /// Time stamp.
    pub timestamp: Time,
    /// The frame the pose is expressed in.
    pub frame_id: String,
    /// The pose.
    pub pose: PoseMsg,
}

/// `/calibration/condition`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "vs6d.CalibrationCondition")]
pub struct CalibrationConditionMsg {
    /// Simulated time (s).
    pub t: f64,
    /// `guess`, `fitted`, `degenerate` (the window's points on a line: estimate frozen) or
    /// `too_few` (too few pairs: estimate frozen).
    pub state: String,
    /// RMS spread of the window's base points along their principal axes, largest first (m).
    pub spread_m: [f64; 3],
    /// Pairs in the window.
    pub pairs: usize,
    /// Weighted RMS residual of the last fit (m).
    pub rms_residual_m: f64,
    /// Umeyama's scale of the last fit (a stereo-geometry diagnostic).
    pub scale: f64,
    /// Rotation error of the estimate from the true left camera (deg).
    pub error_deg: f64,
    /// Optical-centre error of the estimate (mm).
    pub error_mm: f64,
    /// The estimated T_c^b, `left_from_base` (its inverse is `/calibration/estimate`).
    pub left_from_base: PoseMsg,
}

/// The `/calibration/estimate` message of a sample.
pub fn estimate_msg(stamp: Time, s: &EstimateSample) -> PoseInFrame {
    PoseInFrame {
        timestamp: stamp,
        frame_id: BASE_FRAME.to_string(),
        pose: PoseMsg::from_isometry(&s.left_from_base.inverse()),
    }
}

/// The `/calibration/condition` message of a sample.
pub fn condition_msg(s: &EstimateSample) -> CalibrationConditionMsg {
    CalibrationConditionMsg {
        t: s.t,
        state: s.state.as_str().to_string(),
        spread_m: s.spread_m,
        pairs: s.pairs,
        rms_residual_m: s.rms_residual_m,
        scale: s.scale,
        error_deg: s.error_deg,
        error_mm: s.error_mm,
        left_from_base: PoseMsg::from_isometry(&s.left_from_base),
    }
}

/// The sample a `/calibration/condition` message was written from (`left_from_base` read by
/// `pose`); None for an unknown state name.
pub fn sample_of(m: &CalibrationConditionMsg, left_from_base: Isometry3<f64>) -> Option<EstimateSample> {
    let state = [FitState::Guess, FitState::Fitted, FitState::Degenerate, FitState::TooFew]
        .into_iter()
        .find(|s| s.as_str() == m.state)?;
    Some(EstimateSample {
        t: m.t,
        left_from_base,
        state,
        spread_m: m.spread_m,
        pairs: m.pairs,
        rms_residual_m: m.rms_residual_m,
        scale: m.scale,
        error_deg: m.error_deg,
        error_mm: m.error_mm,
    })
}
