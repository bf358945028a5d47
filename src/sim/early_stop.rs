//! Whether a run's outcome is already decided, for a run with an [`EarlyStop`] rule (sweeps):
//! judged at each record tick from the trajectory so far.

use super::metrics::pixel_error;
use super::metrics::{stalled_under, window_stats};
use super::setup::EarlyStop;
use super::trajectory::{Sample, Trajectory};
use crate::robot::RobotModel;

/// Whether a joint of `s` moves towards one of `model`'s limits from nearer it than `margin`.
fn creeping_to_limit(model: &RobotModel, s: &Sample, margin: f64) -> bool {
    model.joints.iter().enumerate().any(|(i, j)| {
        (s.qd[i] > 0.0 && j.upper - s.q[i] < margin) || (s.qd[i] < 0.0 && s.q[i] - j.lower < margin)
    })
}

/// The streak an early stop watches: since when (the first sample of the current streak) the
/// error has stayed below the tolerance (true) or the joints still with the error above it
/// (false).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Streak {
    since: Option<(f64, bool)>,
}

impl Streak {
    /// Whether the outcome is decided: the streak has lasted `settle_s` after the last goal is
    /// in force; a converged streak also needs the arm still now (every joint below
    /// `still_rad_s`) and no joint creeping onto a limit of `model` (within
    /// `limit_margin_rad`), so that a run whose error dipped below the tolerance while the arm
    /// still moves (into a joint limit, or back out of the tolerance) runs on to its own
    /// verdict; a still arm above the tolerance also needs the window to show a stalled law
    /// ([`super::stall`]), so a slow approach runs on.
    pub fn decided(&mut self, traj: &Trajectory, rule: &EarlyStop, model: &RobotModel) -> bool {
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
                if converged {
                    s.qd.amax() < rule.still_rad_s && !creeping_to_limit(model, s, rule.limit_margin_rad)
                } else {
                    stalled_under(
                        &window_stats(traj, rule.settle_s),
                        rule.local_minimum_command_ratio,
                        rule.local_minimum_decay_per_s,
                    )
                }
            }
            _ => false,
        }
    }
}
