//! What a run's trajectory says: status, convergence time, final errors, path shape.

use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use std::collections::BTreeMap;

use super::constraints::{constraint_metrics, ConstraintMetrics};
use super::mechanism::{failure, Failure};
use super::pixel_error::pixel_error;
use super::stall::{at_own_goal, stalled, window_stats, WindowStats};
use super::tracking::{tracking_metrics, TrackingMetrics};
use crate::calibration::{estimate_metrics, EstimateMetrics};
use crate::scenario::ConvergenceSpec;
use crate::sim::trajectory::{Status, Trajectory};
use crate::vision::border_margin;

/// The §11 metrics of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Status.
    pub status: Status,
    /// Why, in words.
    pub reason: String,
    /// The mechanism of a run that did not converge (null when it did).
    pub failure: Option<Failure>,
    /// First time after which the pixel error stays below tolerance (s).
    pub convergence_time_s: Option<f64>,
    /// Max |e| over both images at the end (px).
    pub final_error_px: f64,
    /// Marker position error at the end (mm).
    pub final_position_error_mm: f64,
    /// Marker orientation error at the end (deg).
    pub final_orientation_error_deg: f64,
    /// Length of the marker centre's path (m).
    pub path_length_m: f64,
    /// Distance from start to the final goal (m).
    pub straight_line_m: f64,
    /// Largest distance of the path from the start–goal segment (mm).
    pub max_line_deviation_mm: f64,
    /// Smallest distance of any corner to any image border over the run (px;
    /// [`UNSEEN_MARGIN_PX`](crate::vision::UNSEEN_MARGIN_PX) once a corner has left an image).
    pub min_border_margin_px: f64,
    /// Peak |q̇| per joint (rad/s).
    pub peak_joint_speed_rad_s: [f64; 6],
    /// Peak |τ| per joint (N·m).
    pub peak_torque_nm: [f64; 6],
    /// Peak linear speed of the arm's moving frame: the marker centre, or eye-in-hand the
    /// left camera's optical centre (m/s; the free-flying runs' field of the same name).
    pub peak_speed_m_s: f64,
    /// Peak angular rate of the arm's moving frame (deg/s).
    pub peak_rate_deg_s: f64,
    /// Events at which a saturated stretch of torque began or a joint reached a position limit
    /// (a stretch counts once however long it lasts).
    pub limit_hits: usize,
    /// With a setpoint change: largest displacement of the marker centre after the change
    /// from where it was at the change (mm).
    pub position_disturbance_mm: Option<f64>,
    /// −d ln(err)/dt of the pixel error over the last `settle_s` (1/s, least squares;
    /// positive while it shrinks): how fast a run that ran out of time was still converging.
    pub error_decay_per_s: Option<f64>,
    /// The largest command ratio ρ = ‖J_s J_s⁺ e‖ / ‖e‖ over the last `settle_s`: near 0 when
    /// the law has stopped commanding motion with error left (1 for square laws).
    pub final_command_ratio: f64,
    /// Largest deviation of each corner's left-image path from its straight start–goal
    /// segment (px), the IBVS "straight image lines" measure.
    pub max_image_line_deviation_px: f64,
    /// RMS over the samples of the law input's pixel error against the true, noise-free
    /// pixels at the same instant (px): what noise, latency, lost frames and the filter
    /// leave of the camera's view.
    pub estimate_rms_error_px: f64,
    /// RMS over the samples of ‖q̇ − q̇_r‖ (rad/s): how closely the joints track the law's
    /// reference.
    pub joint_tracking_rms_rad_s: f64,
    /// With a moving target: how well it was tracked (every field None otherwise).
    #[serde(flatten)]
    pub tracking: TrackingMetrics,
    /// With safety fields: each constraint by name (empty otherwise).
    pub constraints: BTreeMap<String, ConstraintMetrics>,
    /// The online camera estimate's final errors and settling time (null when it is off).
    #[serde(flatten)]
    pub estimate: EstimateMetrics,
    /// Images mode's detector against the true projection (null in points mode).
    #[serde(flatten)]
    pub detector: crate::sim::DetectorMetrics,
    /// Each world effect's metrics by name (null: the run has no value; no key without the
    /// effect). Computed by the run (`Trajectory::effects`), so a trajectory read back from
    /// a recording gives none.
    #[serde(flatten)]
    pub effects: BTreeMap<String, Option<f64>>,
}

fn segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t =
        if ab.norm_squared() > 0.0 { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * t)).norm()
}

fn segment_distance2(p: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    let (p3, a3, b3) =
        (Vector3::new(p.x, p.y, 0.0), Vector3::new(a.x, a.y, 0.0), Vector3::new(b.x, b.y, 0.0));
    segment_distance(&p3, &a3, &b3)
}

impl Metrics {
    /// The metrics of a run that could not be simulated at all (set-up failed).
    pub fn failed(reason: String) -> Self {
        Self {
            status: Status::Diverged,
            reason,
            failure: Some(Failure::Numerical),
            convergence_time_s: None,
            final_error_px: f64::NAN,
            final_position_error_mm: f64::NAN,
            final_orientation_error_deg: f64::NAN,
            path_length_m: f64::NAN,
            straight_line_m: f64::NAN,
            max_line_deviation_mm: f64::NAN,
            min_border_margin_px: f64::NAN,
            peak_joint_speed_rad_s: [f64::NAN; 6],
            peak_torque_nm: [f64::NAN; 6],
            peak_speed_m_s: f64::NAN,
            peak_rate_deg_s: f64::NAN,
            limit_hits: 0,
            position_disturbance_mm: None,
            error_decay_per_s: None,
            final_command_ratio: f64::NAN,
            max_image_line_deviation_px: f64::NAN,
            estimate_rms_error_px: f64::NAN,
            joint_tracking_rms_rad_s: f64::NAN,
            tracking: TrackingMetrics::default(),
            constraints: BTreeMap::new(),
            estimate: EstimateMetrics::default(),
            detector: Default::default(),
            effects: BTreeMap::new(),
        }
    }
}

/// The root mean square of `values` (0 for none).
fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(sum, n), x| (sum + x * x, n + 1));
    if n == 0 {
        0.0
    } else {
        (sum / n as f64).sqrt()
    }
}

fn last_t(traj: &Trajectory) -> f64 {
    traj.samples.last().map_or(0.0, |s| s.t)
}

/// What the recorded path shows: its length, how far it strays from the straight line (and
/// the image paths from theirs), how near the image border it comes, and peak speeds and
/// torques. The line and image paths count while the first goal is in force.
struct PathFigures {
    path_length_m: f64,
    max_dev: f64,
    margin: f64,
    peak_qd: [f64; 6],
    peak_tau: [f64; 6],
    img_dev: f64,
}

fn path_figures(traj: &Trajectory, width: f64, height: f64) -> PathFigures {
    let start = traj.samples[0].base_from_marker.translation.vector;
    let mut path_length_m = 0.0;
    let mut max_dev: f64 = 0.0;
    let mut margin = f64::INFINITY;
    let mut peak_qd = [0.0f64; 6];
    let mut peak_tau = [0.0f64; 6];
    let mut img_dev: f64 = 0.0;
    let first_goal_targets = &traj.goals[0].left_px;
    for (i, s) in traj.samples.iter().enumerate() {
        let p = s.base_from_marker.translation.vector;
        if i > 0 {
            path_length_m += (p - traj.samples[i - 1].base_from_marker.translation.vector).norm();
        }
        if s.goal == 0 {
            let seg_end = traj.goals[0].base_from_marker.translation.vector;
            max_dev = max_dev.max(segment_distance(&p, &start, &seg_end));
            for (k, c) in s.left_px.iter().enumerate() {
                if let (Some(c), Some(a)) = (c, traj.samples[0].left_px[k]) {
                    img_dev = img_dev.max(segment_distance2(c, &a, &first_goal_targets[k]));
                }
            }
        }
        margin = margin.min(border_margin(width, height, &s.left_px)).min(border_margin(
            width,
            height,
            &s.right_px,
        ));
        for j in 0..6 {
            peak_qd[j] = peak_qd[j].max(s.qd[j].abs());
            peak_tau[j] = peak_tau[j].max(s.tau[j].abs());
        }
    }
    PathFigures { path_length_m, max_dev, margin, peak_qd, peak_tau, img_dev }
}

/// The status of a run and the words for it: diverged (it stopped early), converged,
/// a local minimum (the law stopped commanding motion with error left, and the error no
/// longer decreases: [`super::stall`]), or not converged: time ran out, or the law is at
/// the goal it sees with true error left (a biased equilibrium, [`super::stall::at_own_goal`]).
fn outcome(
    traj: &Trajectory,
    spec: &ConvergenceSpec,
    convergence_time_s: Option<f64>,
    final_error_px: f64,
    window: &WindowStats,
) -> (Status, String) {
    if let Some(stop) = &traj.stop {
        (Status::Diverged, stop.to_string())
    } else if convergence_time_s.is_some() {
        (
            Status::Converged,
            format!(
                "pixel error below {} px from t = {:.2} s",
                spec.tolerance_px,
                convergence_time_s.unwrap_or(0.0)
            ),
        )
    } else if stalled(window, spec) && final_error_px.is_finite() && final_error_px >= spec.tolerance_px {
        (
            Status::LocalMinimum,
            format!(
                "the law stopped commanding motion (‖J_s J_s⁺ e‖/‖e‖ ≤ {:.3} < {} over the last {} s) \
                 with {:.2} px error left, decaying at {:.4}/s",
                window.max_command_ratio,
                spec.local_minimum_command_ratio,
                spec.settle_s,
                final_error_px,
                window.decay_per_s.unwrap_or(f64::NAN)
            ),
        )
    } else if let Some(ratio) =
        at_own_goal(traj, window, spec).filter(|_| final_error_px >= spec.tolerance_px)
    {
        (
            Status::NotConverged,
            format!(
                "the law reached the goal it sees (its own error down to {:.2} % of its start) with \
                 {final_error_px:.2} px of true error left, decaying at {:.1e}/s: a biased equilibrium \
                 (the camera, lens or feature model is wrong), which more time would not remove",
                100.0 * ratio,
                window.decay_per_s.unwrap_or(f64::NAN)
            ),
        )
    } else {
        let settling = if final_error_px < spec.tolerance_px {
            " (below tolerance, but for less than settle_s)".to_string()
        } else {
            match window.decay_per_s {
                Some(d) if d > 0.0 => format!(", still decreasing at {d:.3}/s"),
                _ => String::new(),
            }
        };
        (Status::NotConverged, format!("time ran out with {final_error_px:.2} px error{settling}"))
    }
}

/// The largest norm over the samples of the moving frame's twist rows `from..from + 3`
/// (0: its linear velocity, 3: its angular velocity).
fn peak_norm(traj: &Trajectory, from: usize) -> f64 {
    traj.samples.iter().map(|s| s.twist.fixed_rows::<3>(from).norm()).fold(0.0, f64::max)
}

/// Compute the metrics of a trajectory. The world effects' metrics are the ones the run
/// computed (`Trajectory::effects`); a trajectory read back from a recording has none.
pub fn evaluate(traj: &Trajectory, spec: &ConvergenceSpec, width: f64, height: f64) -> Metrics {
    let n = traj.samples.len();
    let last_goal = traj.goals.len() - 1;
    let goal = &traj.goals[last_goal];
    let last = traj.samples.last().expect("a run records at least one sample");
    let err: Vec<f64> = (0..n).map(|i| pixel_error(traj, i, traj.samples[i].goal)).collect();
    let final_error_px = pixel_error(traj, n - 1, last_goal);
    let settled_from =
        (0..n).rev().take_while(|&i| err[i] < spec.tolerance_px && traj.samples[i].goal == last_goal).last();
    // "Staying there": the error must stay below tolerance for settle_s at the end.
    let convergence_time_s = settled_from
        .map(|i| traj.samples[i].t)
        .filter(|t0| last_t(traj) - t0 >= spec.settle_s || traj.samples[0].t == *t0);
    let p_end = last.base_from_marker.translation.vector;
    let final_position_error_mm = (p_end - goal.base_from_marker.translation.vector).norm() * 1e3;
    let final_orientation_error_deg =
        last.base_from_marker.rotation.angle_to(&goal.base_from_marker.rotation).to_degrees();
    let start = traj.samples[0].base_from_marker.translation.vector;
    let target = goal.base_from_marker.translation.vector;
    let PathFigures { path_length_m, max_dev, margin, peak_qd, peak_tau, img_dev } =
        path_figures(traj, width, height);
    let limit_hits = traj
        .events
        .iter()
        .filter(|e| matches!(e.kind, crate::sim::EventKind::Saturation | crate::sim::EventKind::LimitHit))
        .count();
    let position_disturbance_mm = (traj.goals.len() > 1).then(|| {
        let change = traj.samples.iter().position(|s| s.goal == last_goal).unwrap_or(n - 1);
        let at = traj.samples[change].base_from_marker.translation.vector;
        traj.samples[change..]
            .iter()
            .map(|s| (s.base_from_marker.translation.vector - at).norm())
            .fold(0.0, f64::max)
            * 1e3
    });
    let window = window_stats(traj, spec.settle_s);
    let (status, reason) = outcome(traj, spec, convergence_time_s, final_error_px, &window);
    Metrics {
        failure: failure(traj, status),
        status,
        reason,
        convergence_time_s,
        final_error_px,
        final_position_error_mm,
        final_orientation_error_deg,
        path_length_m,
        straight_line_m: (target - start).norm(),
        max_line_deviation_mm: max_dev * 1e3,
        min_border_margin_px: margin,
        peak_joint_speed_rad_s: peak_qd,
        peak_torque_nm: peak_tau,
        peak_speed_m_s: peak_norm(traj, 0),
        peak_rate_deg_s: peak_norm(traj, 3).to_degrees(),
        limit_hits,
        position_disturbance_mm,
        error_decay_per_s: window.decay_per_s,
        final_command_ratio: window.max_command_ratio,
        max_image_line_deviation_px: img_dev,
        estimate_rms_error_px: rms(traj.samples.iter().map(|s| s.estimate_error_px)),
        joint_tracking_rms_rad_s: rms(traj.samples.iter().map(|s| s.s_q_norm)),
        tracking: tracking_metrics(traj),
        constraints: constraint_metrics(traj),
        estimate: estimate_metrics(
            &traj.calibration,
            spec.estimate_tolerance_deg,
            spec.estimate_tolerance_mm,
        ),
        detector: traj.detector.map(|d| d.metrics()).unwrap_or_default(),
        effects: traj.effects.iter().flat_map(|f| f.metrics.clone()).collect(),
    }
}
