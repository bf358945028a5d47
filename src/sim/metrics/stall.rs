//! Whether a run has stalled in a local minimum of its law, judged over a trailing window.
//!
//! A run is a local minimum only when the law itself has stopped commanding motion while its
//! error has not vanished, and the error no longer decreases:
//!
//! - the command ratio ρ = ‖J_s J_s⁺ e‖ / ‖e‖ (unit-scaled e, the loop's own inverse) stays
//!   below `local_minimum_command_ratio` over the window: J_s⁺ e ≈ 0 with e ≠ 0, the
//!   equilibrium of a redundant law (a square law with an exact inverse always has ρ = 1);
//! - the decay rate of the pixel error, −d ln(err)/dt fitted by least squares over the
//!   window, is below `local_minimum_decay_per_s`.
//!
//! A still-decreasing error at the end of a run is `not_converged`, with its decay rate, not a
//! local minimum: a slow approach (joints nearly still, error shrinking) is not a stall.

use super::pixel_error::pixel_error;
use crate::scenario::ConvergenceSpec;
use crate::sim::trajectory::Trajectory;

/// What the trailing window of a run shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowStats {
    /// −d ln(err)/dt over the window (1/s; positive while the error shrinks); None when the
    /// window holds fewer than two samples with a finite, non-zero error.
    pub decay_per_s: Option<f64>,
    /// The largest command ratio ρ in the window.
    pub max_command_ratio: f64,
}

/// The least-squares slope of ln(err) against t, negated; None for fewer than two usable
/// points or no spread in t. One pass over running sums: no allocation (the sweep's early
/// stop asks at every record tick while the arm is still).
pub fn decay_rate(points: impl Iterator<Item = (f64, f64)>) -> Option<f64> {
    let (mut n, mut st, mut sy, mut stt, mut sty) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (t, e) in points.filter(|(_, e)| e.is_finite() && *e > 0.0) {
        let y = e.ln();
        n += 1.0;
        st += t;
        sy += y;
        stt += t * t;
        sty += t * y;
    }
    let spread = n * stt - st * st;
    (n >= 2.0 && spread > 0.0).then(|| -(n * sty - st * sy) / spread)
}

/// The window [t_end − `window_s`, t_end] of `traj` against its last goal (only samples
/// while that goal is in force).
pub fn window_stats(traj: &Trajectory, window_s: f64) -> WindowStats {
    let Some(last) = traj.samples.last() else {
        return WindowStats { decay_per_s: None, max_command_ratio: 0.0 };
    };
    let goal = traj.goals.len() - 1;
    let from = last.t - window_s;
    let first = traj.samples.partition_point(|s| s.t < from);
    let in_window = (first..traj.samples.len()).filter(|&i| traj.samples[i].goal == goal);
    let decay_per_s = decay_rate(in_window.clone().map(|i| (traj.samples[i].t, pixel_error(traj, i, goal))));
    let max_command_ratio = in_window.map(|i| traj.samples[i].command_ratio).fold(0.0, f64::max);
    WindowStats { decay_per_s, max_command_ratio }
}

/// How far below its start (‖e‖ at the last goal's first sample) the law's own error may
/// fall for the law to count as at its own goal ([`at_own_goal`]).
pub const OWN_GOAL_ERROR_RATIO: f64 = 0.01;

/// ‖e‖ at the end over ‖e‖ at the last goal's first sample with an error: how far the law
/// believes it has come (None when the law had no error to reduce, or none was recorded).
pub fn own_error_ratio(traj: &Trajectory) -> Option<f64> {
    let goal = traj.goals.len().checked_sub(1)?;
    let end = traj.samples.last().filter(|s| !s.e.is_empty())?.e.norm();
    let start = traj.samples.iter().find(|s| s.goal == goal && !s.e.is_empty())?.e.norm();
    (start > 0.0 && end.is_finite()).then(|| end / start)
}

/// The law's own error down to [`OWN_GOAL_ERROR_RATIO`] of its start while the pixel error no
/// longer decreases (decay below `spec`'s local-minimum rate): the law is at the goal it sees,
/// a goal the true image does not share (a camera, lens or feature bias). Gives the ratio.
pub fn at_own_goal(traj: &Trajectory, stats: &WindowStats, spec: &ConvergenceSpec) -> Option<f64> {
    let still = stats.decay_per_s.is_some_and(|d| d < spec.local_minimum_decay_per_s);
    own_error_ratio(traj).filter(|r| still && *r <= OWN_GOAL_ERROR_RATIO)
}

/// Whether the window shows a stalled law under `spec`'s thresholds (that the error is above
/// tolerance is the caller's check).
pub fn stalled(stats: &WindowStats, spec: &ConvergenceSpec) -> bool {
    stalled_under(stats, spec.local_minimum_command_ratio, spec.local_minimum_decay_per_s)
}

/// Whether ρ stayed below `max_command_ratio` and the decay rate is below `max_decay_per_s`.
pub fn stalled_under(stats: &WindowStats, max_command_ratio: f64, max_decay_per_s: f64) -> bool {
    stats.max_command_ratio < max_command_ratio && stats.decay_per_s.is_some_and(|d| d < max_decay_per_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exponential_decays_at_its_rate() {
        let d = decay_rate((0..50).map(|i| {
            let t = 0.1 * i as f64;
            (t, 3.0 * (-0.7 * t).exp())
        }))
        .expect("enough points");
        assert!((d - 0.7).abs() < 1e-12, "{d}");
        let flat = decay_rate((0..50).map(|i| (0.1 * i as f64, 2.0))).expect("enough points");
        assert!(flat.abs() < 1e-12, "{flat}");
        let growing = decay_rate((0..50).map(|i| (0.1 * i as f64, (0.2 * i as f64).exp()))).unwrap();
        assert!(growing < 0.0, "a growing error has a negative decay rate: {growing}");
    }

    #[test]
    fn too_few_points_give_no_rate() {
        assert_eq!(decay_rate(std::iter::once((0.0, 1.0))), None);
        assert_eq!(decay_rate([(0.0, 0.0), (1.0, f64::INFINITY)].into_iter()), None);
    }

    #[test]
    fn both_conditions_are_needed() {
        let spec = ConvergenceSpec::default();
        let stall = WindowStats { decay_per_s: Some(0.0), max_command_ratio: 0.01 };
        assert!(stalled(&stall, &spec));
        let commanding = WindowStats { max_command_ratio: 0.9, ..stall };
        assert!(!stalled(&commanding, &spec), "the law still commands motion");
        let decreasing = WindowStats { decay_per_s: Some(0.5), ..stall };
        assert!(!stalled(&decreasing, &spec), "the error still decreases");
        let unknown = WindowStats { decay_per_s: None, ..stall };
        assert!(!stalled(&unknown, &spec));
    }
}
