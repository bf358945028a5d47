//! The disturbance's metric: how far the push drove the image from its goal.

use crate::feature::RunView;

/// The names of its metrics.
pub const METRICS: [&str; 1] = ["disturbance_peak_error_px"];

/// The largest pixel error (against each sample's goal) from the force's onset `start_s`
/// to the run's end (px); None when the run ended before the onset.
pub fn peak_error_px(run: &RunView, start_s: f64) -> Option<f64> {
    let onset = run.t.iter().position(|&t| t >= start_s)?;
    Some(run.pixel_error_px[onset..].iter().copied().fold(0.0, f64::max))
}
