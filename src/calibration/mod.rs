//! Uncalibrated cameras (issue 14): the controller estimates the left camera's pose in the
//! base frame, T_c^b = `left_from_base`, online from its own data, and the laws see the
//! estimate while the true rig (which may be moved during a run) makes the images.
//!
//! Each delivered camera frame gives point pairs: a marker point in the base frame, from the
//! controller's FK at the frame's exposure, and the same point triangulated in the left camera
//! frame through the model's stereo geometry (intrinsics and the right camera relative to the
//! left). A weighted Kabsch fit over a sliding window of pairs gives R and t once the points
//! span more than a line; otherwise the estimate is frozen.

mod estimate;
mod estimator;
mod online;
mod pose;
mod setup;
mod spec;
mod window;

pub use estimate::{estimate_metrics, EstimateMetrics, EstimateSample};
pub use estimator::{Condition, FitState, OnlineEstimator};
pub use online::OnlineCalibration;
pub use pose::{
    left_camera_error, moved_camera, moved_rig, rig_with_left_extrinsics, stereo_in_left, turn_about,
    BaseMotion,
};
pub use setup::{CalibrationSetup, RigMove};
pub use spec::check;
pub use spec::{CalibrationSpec, PairPoints, RigMoveSpec};
pub use window::{PairWindow, PointPair};
