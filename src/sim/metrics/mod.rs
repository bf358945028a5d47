//! What a finished run says, computed from its [`Trajectory`](super::Trajectory): status,
//! convergence time, final errors and path shape ([`evaluate`] into [`Metrics`]), the safety
//! constraints' margins, a moving target's tracking, a stall in a local minimum, why a run
//! failed, and how far paths moved from a reference run's.

mod constraints;
mod mechanism;
mod path_shift;
mod pixel_error;
mod run_metrics;
mod stall;
mod tracking;

pub use constraints::{constraint_metrics, ConstraintMetrics};
pub use mechanism::{failure, min_cos_pitch, Failure, EULER_SINGULAR_COS};
pub use path_shift::{
    frechet_distance, path_shift, resampled, thinned, PathShift, RunPaths, IMAGE_STEP_PX, PATH_STEP_M,
};
pub use pixel_error::pixel_error;
pub use run_metrics::{evaluate, Metrics};
pub use stall::{
    at_own_goal, decay_rate, own_error_ratio, stalled, stalled_under, window_stats, WindowStats,
    OWN_GOAL_ERROR_RATIO,
};
pub use tracking::{tracking_metrics, TrackingMetrics, REACQUIRE_WINDOW_S};
