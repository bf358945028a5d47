//! How well a run tracked a moving target, over the window after the initial approach: the
//! robot's marker against the pose the person meant (the scripted path, no tremor).

use serde::Serialize;

use crate::sim::trajectory::Trajectory;

/// Time after the end of a lost stretch over which the torque is watched for a jump (s).
pub const REACQUIRE_WINDOW_S: f64 = 0.5;

/// The tracking figures of one run; all None for a run without a moving target.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TrackingMetrics {
    /// RMS over the window of the 16 corner pixel coordinates (both images) of the robot's
    /// marker against the intended target's (px).
    pub tracking_rms_px: Option<f64>,
    /// RMS of the marker-centre position error (mm).
    pub tracking_rms_mm: Option<f64>,
    /// RMS of the orientation error, the angle of R_targetᵀ R_marker (deg).
    pub tracking_rms_deg: Option<f64>,
    /// Largest marker-centre position error (mm).
    pub tracking_max_mm: Option<f64>,
    /// RMS of the robot marker's acceleration over RMS of the held (trembling) target's, from
    /// second differences of the sampled positions: below 1 the robot is smoother than the
    /// hand.
    pub tracking_chatter_ratio: Option<f64>,
    /// The largest change of commanded torque between two samples (any joint) in the
    /// [`REACQUIRE_WINDOW_S`] after the target is detected again, over the largest change
    /// elsewhere in the window (None without a loss): above 1, re-acquiring jolts the arm.
    pub reacquire_torque_step_ratio: Option<f64>,
}

fn rms(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (n > 0).then(|| (sum / n as f64).sqrt())
}

/// The tracking figures of `traj` (all None unless it tracked a target).
pub fn tracking_metrics(traj: &Trajectory) -> TrackingMetrics {
    if traj.target.len() != traj.samples.len() || traj.target.is_empty() {
        return TrackingMetrics::default();
    }
    let window: Vec<usize> = (0..traj.samples.len()).filter(|&i| traj.target[i].in_window).collect();
    if window.is_empty() {
        return TrackingMetrics::default();
    }
    let pos_err = |i: usize| {
        (traj.samples[i].base_from_marker.translation.vector - traj.target[i].intended.translation.vector)
            .norm()
            * 1e3
    };
    let rot_err = |i: usize| {
        traj.samples[i].base_from_marker.rotation.angle_to(&traj.target[i].intended.rotation).to_degrees()
    };
    let px_err = window.iter().flat_map(|&i| {
        let (s, g) = (&traj.samples[i], &traj.target[i]);
        let pairs =
            s.left_px.iter().zip(&g.intended_left_px).chain(s.right_px.iter().zip(&g.intended_right_px));
        pairs.flat_map(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => vec![a.x - b.x, a.y - b.y],
            _ => vec![],
        })
    });
    let accel = |p: &dyn Fn(usize) -> nalgebra::Vector3<f64>| {
        rms(window
            .windows(3)
            .filter(|w| w[2] == w[0] + 2)
            .map(|w| (p(w[2]) - p(w[1]) * 2.0 + p(w[0])).norm()))
    };
    let robot_accel = accel(&|i| traj.samples[i].base_from_marker.translation.vector);
    let hand_accel = accel(&|i| traj.target[i].held.translation.vector);
    TrackingMetrics {
        tracking_rms_px: rms(px_err),
        tracking_rms_mm: rms(window.iter().map(|&i| pos_err(i))),
        tracking_rms_deg: rms(window.iter().map(|&i| rot_err(i))),
        tracking_max_mm: window.iter().map(|&i| pos_err(i)).reduce(f64::max),
        tracking_chatter_ratio: match (robot_accel, hand_accel) {
            (Some(r), Some(h)) if h > 0.0 => Some(r / h),
            _ => None,
        },
        reacquire_torque_step_ratio: reacquire_ratio(traj, &window),
    }
}

fn reacquire_ratio(traj: &Trajectory, window: &[usize]) -> Option<f64> {
    let reacquired: Vec<f64> = (1..traj.target.len())
        .filter(|&i| traj.target[i].detected && !traj.target[i - 1].detected)
        .map(|i| traj.samples[i].t)
        .collect();
    if reacquired.is_empty() {
        return None;
    }
    let (mut after, mut elsewhere) = (0.0f64, 0.0f64);
    for &i in window.iter().filter(|&&i| i > 0) {
        let step = (traj.samples[i].tau_command - traj.samples[i - 1].tau_command).amax();
        let t = traj.samples[i].t;
        if reacquired.iter().any(|r| t >= *r && t < r + REACQUIRE_WINDOW_S) {
            after = after.max(step);
        } else {
            elsewhere = elsewhere.max(step);
        }
    }
    (elsewhere > 0.0).then(|| after / elsewhere)
}
