//! The online camera estimate's channels (issue 14), recorded only by runs that estimate:
//! `/calibration/estimate`, the estimated left camera in `base_link` as a foxglove.PoseInFrame
//! (so Foxglove's 3D panel shows it beside the true `camera_left` frame), and
//! `/calibration/condition`, what the estimator made of its window: the trajectory's
//! [`EstimateSample`] itself.

use super::channel::{ChannelDef, Frame};
use super::foxglove::PoseInFrame;
use super::recorder::Out;
use crate::calibration::EstimateSample;
use crate::error::Result;

/// `/calibration/estimate`: the estimated left camera pose in the base frame, every sample.
pub const ESTIMATE: ChannelDef =
    ChannelDef { topic: "/calibration/estimate", schema: "foxglove.PoseInFrame" };
/// `/calibration/condition`: the estimator's state, its window and the estimate's true error.
pub const CONDITION: ChannelDef =
    ChannelDef { topic: "/calibration/condition", schema: "vs6d.CalibrationCondition" };

/// The `/calibration/estimate` message of a sample at `ns` nanoseconds.
pub fn estimate_msg(ns: u64, s: &EstimateSample) -> PoseInFrame {
    PoseInFrame::in_base(ns, &s.left_from_base.inverse())
}

/// `/calibration/estimate` at a sample.
pub fn write_estimate(out: &mut Out, f: &Frame) -> Result<()> {
    match f.input.trajectory.calibration.get(f.i) {
        Some(c) => out.put(f.ns, &estimate_msg(f.ns, c)),
        None => Ok(()),
    }
}

/// `/calibration/condition` at a sample.
pub fn write_condition(out: &mut Out, f: &Frame) -> Result<()> {
    match f.input.trajectory.calibration.get(f.i) {
        Some(c) => out.put(f.ns, c),
        None => Ok(()),
    }
}
