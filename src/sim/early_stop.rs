//! Whether a run's outcome is already decided, for a run with an [`EarlyStop`] rule (sweeps):
//! judged at each record tick from the trajectory so far.

use super::metrics::pixel_error;
use super::metrics::{stalled_under, window_stats};
use super::setup::EarlyStop;
use super::trajectory::Trajectory;

/// The streak an early stop watches: since when (the first sample of the current streak) the
/// error has stayed below the tolerance (true) or the joints still with the error above it
/// (false).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Streak {
    since: Option<(f64, bool)>,
}

impl Streak {
    /// Whether the outcome is decided: the streak has lasted `settle_s` after the last goal is
    /// in force; a still arm also needs the window to show a stalled law ([`super::stall`]),
    /// so a slow approach runs on.
    pub fn decided(&mut self, traj: &Trajectory, rule: &EarlyStop) -> bool {
        let (Some(s), Some(last_goal)) = (traj.samples.last(), traj.goals.len().checked_sub(1)) else {
            return false;
        };
        if s.t < traj.goals[last_goal].from_t {
            self.since = None;
            return false;
        }
        let error = pixel_error(traj, traj.samples.len() - 1, last_goal);
        let state = if error < rule.tolerance_px {
            Some(true)
        } else if s.qd.amax() < rule.still_rad_s {
            Some(false)
        } else {
            None
        };
        match (state, self.since) {
            (None, _) => self.since = None,
            (Some(c), Some((_, prev))) if c == prev => {}
            (Some(c), _) => self.since = Some((s.t, c)),
        }
        match self.since {
            Some((t0, converged)) if s.t - t0 >= rule.settle_s => {
                converged
                    || stalled_under(
                        &window_stats(traj, rule.settle_s),
                        rule.local_minimum_command_ratio,
                        rule.local_minimum_decay_per_s,
                    )
            }
            _ => false,
        }
    }
}
