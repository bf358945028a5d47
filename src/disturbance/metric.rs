//! The disturbance's metric: how far the push drove the image from its goal.

use crate::effect::RunView;

/// The names of its metrics.
pub const METRICS: [&str; 1] = ["disturbance_peak_error_px"];

/// The largest pixel error (against each sample's goal) from the force's onset `start_s`
/// to the run's end (px; ∞ if a corner left an image, NaN if any error is NaN); None when the
/// run ended before the onset.
pub fn peak_error_px(run: &RunView, start_s: f64) -> Option<f64> {
    let onset = run.t.iter().position(|&t| t >= start_s)?;
    let window = &run.pixel_error_px[onset..];
    if window.iter().any(|e| e.is_nan()) {
        return Some(f64::NAN);
    }
    Some(window.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_is_over_the_window_from_the_onset() {
        let t = [0.0, 0.5, 1.0, 1.5];
        let run = |e: &[f64; 4]| peak_error_px(&RunView { t: &t, pixel_error_px: e }, 0.7);
        assert_eq!(run(&[9.0, 8.0, 2.0, 3.0]), Some(3.0));
        assert_eq!(run(&[9.0, 8.0, f64::INFINITY, 3.0]), Some(f64::INFINITY));
        assert!(run(&[9.0, 8.0, f64::NAN, 3.0]).unwrap().is_nan());
        assert_eq!(peak_error_px(&RunView { t: &t, pixel_error_px: &[1.0; 4] }, 2.0), None);
    }
}
