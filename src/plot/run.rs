//! [`PlotRun`]: the series a figure draws of one run, derived once from its [`Recording`]
//! (the trajectory and its metadata) whether it was read from a file or just simulated.

use nalgebra::{Isometry3, Vector2, Vector3, Vector6};

use super::style::recorded_law_settings;
use crate::laws::registry::LawSettings;
use crate::laws::{wrap_angle, zyx_angles};
use crate::record::Recording;

/// One goal of a run as the figures show it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotGoal {
    /// The goal is in force from this time on (s).
    pub from_t: f64,
    /// Name of the endpoint (`desired`, `intermediate`, …).
    pub name: String,
    /// Desired marker-centre position, base frame (m).
    pub position_m: Vector3<f64>,
    /// Desired ZYX Euler angles [α, β, γ] of the marker, base frame (rad), each goal's
    /// within π of the previous goal's.
    pub euler_rad: Vector3<f64>,
    /// Desired pixels of corners 1–4, left camera.
    pub left_px: [Vector2<f64>; 4],
}

/// What the figures draw from one run, sample by sample (all vectors have the length of
/// `t`, except `goals`): the trajectory's values in the figures' terms, with the angles
/// unwrapped, computed once per figure rather than per panel.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotRun {
    /// Law name: `6dvs`, `ibvs`, `pbvs`, `2.5dvs`, `g6dvs`.
    pub law: String,
    /// Variant name (`nominal`, `literal`, `consistent`, or a law setting).
    pub variant: String,
    /// The law's settings in this run (its error's layout depends on them).
    pub law_settings: LawSettings,
    /// Left image size [width, height] (px); the paper's cameras are 640 × 480.
    pub image_size_px: [f64; 2],
    /// Sample times (s).
    pub t: Vec<f64>,
    /// True marker-centre position, base frame (m).
    pub position_m: Vec<Vector3<f64>>,
    /// True ZYX Euler angles [α, β, γ] of the marker, base frame (rad), unwrapped in time
    /// so that a curve does not jump by 2π.
    pub euler_rad: Vec<Vector3<f64>>,
    /// True pixels of corners 1–4 in the left image; `None` when a corner is not seen.
    pub left_px: Vec<[Option<Vector2<f64>>; 4]>,
    /// The law's error e at each sample (layout per law, see [`feature_layout`](super::style::feature_layout)).
    pub feature_error: Vec<Vec<f64>>,
    /// True twist [v (m/s); ω (rad/s)] of the marker centre, base frame.
    pub twist: Vec<Vector6<f64>>,
    /// The goals in time order; the first from t = 0.
    pub goals: Vec<PlotGoal>,
    /// The law's features s at each sample (s − e is the goal's, for a law whose error is
    /// a difference).
    pub features: Vec<Vec<f64>>,
    /// A moving target, when the run tracked one.
    pub target: Option<PlotTarget>,
    /// Each safety constraint's name and margin at every sample (m; rad for the
    /// singularity); empty without safety fields.
    pub constraints: Vec<(String, Vec<f64>)>,
}

/// A moving target as the figures draw it, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotTarget {
    /// Marker-centre position the hand holds (with tremor), base frame (m).
    pub held_position_m: Vec<Vector3<f64>>,
    /// ZYX Euler angles the hand holds (rad), unwrapped like the robot's and within π of them.
    pub held_euler_rad: Vec<Vector3<f64>>,
    /// The intended (scripted) marker-centre position (m).
    pub intended_position_m: Vec<Vector3<f64>>,
    /// Whether the target was detected (false: the last detection held).
    pub detected: Vec<bool>,
}

fn euler_of(pose: &Isometry3<f64>) -> Vector3<f64> {
    zyx_angles(&pose.rotation.to_rotation_matrix())
}

/// Keep each angle within π of the previous sample's, so angle curves stay continuous.
fn unwrap_angles(angles: &mut [Vector3<f64>]) {
    for i in 1..angles.len() {
        let prev = angles[i - 1];
        let cur = &mut angles[i];
        for k in 0..3 {
            cur[k] = prev[k] + wrap_angle(cur[k] - prev[k]);
        }
    }
}

/// A setpoint change shows as the rotation it asks for, not a 2π jump.
fn unwrap_goal_angles(goals: &mut [PlotGoal]) {
    let mut angles: Vec<Vector3<f64>> = goals.iter().map(|g| g.euler_rad).collect();
    unwrap_angles(&mut angles);
    for (g, a) in goals.iter_mut().zip(angles) {
        g.euler_rad = a;
    }
}

/// The image size assumed for a recording that carries no camera calibration (the paper's).
pub const DEFAULT_IMAGE_SIZE_PX: [f64; 2] = [640.0, 480.0];

impl PlotRun {
    /// The figure data of a run; the image size is the recording's left calibration, or the
    /// paper's 640 × 480 when it has none.
    pub fn new(run: &Recording) -> Self {
        let (traj, image_size_px) =
            (&run.trajectory, run.metadata.image_size_px.unwrap_or(DEFAULT_IMAGE_SIZE_PX));
        let mut goals: Vec<PlotGoal> = traj
            .goals
            .iter()
            .map(|g| PlotGoal {
                from_t: g.from_t,
                name: g.name.clone(),
                position_m: g.base_from_marker.translation.vector,
                euler_rad: euler_of(&g.base_from_marker),
                left_px: g.left_px,
            })
            .collect();
        unwrap_goal_angles(&mut goals);
        let s = &traj.samples;
        let mut euler_rad: Vec<Vector3<f64>> = s.iter().map(|x| euler_of(&x.base_from_marker)).collect();
        unwrap_angles(&mut euler_rad);
        let target = (traj.target.len() == s.len() && !s.is_empty()).then(|| {
            let mut held_euler_rad: Vec<Vector3<f64>> =
                traj.target.iter().map(|x| euler_of(&x.held)).collect();
            if let (Some(h), Some(r)) = (held_euler_rad.first_mut(), euler_rad.first()) {
                *h = r + (*h - r).map(wrap_angle);
            }
            unwrap_angles(&mut held_euler_rad);
            PlotTarget {
                held_position_m: traj.target.iter().map(|x| x.held.translation.vector).collect(),
                held_euler_rad,
                intended_position_m: traj.target.iter().map(|x| x.intended.translation.vector).collect(),
                detected: traj.target.iter().map(|x| x.detected).collect(),
            }
        });
        PlotRun {
            law: traj.law.clone(),
            variant: traj.variant.clone(),
            law_settings: recorded_law_settings(run),
            image_size_px,
            t: s.iter().map(|x| x.t).collect(),
            position_m: s.iter().map(|x| x.base_from_marker.translation.vector).collect(),
            euler_rad,
            left_px: s.iter().map(|x| x.left_px).collect(),
            feature_error: s.iter().map(|x| x.e.iter().copied().collect()).collect(),
            twist: s.iter().map(|x| x.twist).collect(),
            features: s.iter().map(|x| x.s.iter().copied().collect()).collect(),
            target,
            constraints: if traj.constraints.len() == s.len() {
                traj.constraint_names
                    .iter()
                    .enumerate()
                    .map(|(k, n)| (n.clone(), traj.constraints.iter().map(|c| c.margins[k]).collect()))
                    .collect()
            } else {
                Vec::new()
            },
            goals,
        }
    }

    /// `<law>` for the nominal run, `<law>-<variant>` otherwise (as the run files are named).
    pub fn stem(&self) -> String {
        crate::sim::run_stem(&self.law, &self.variant)
    }

    /// Index of the goal in force at time `t`.
    pub fn goal_index_at(&self, t: f64) -> usize {
        self.goals.iter().rposition(|g| g.from_t <= t).unwrap_or(0)
    }

    /// The goal in force at time `t`.
    ///
    /// Panics when the run has no goal (every run has at least one).
    pub fn goal_at(&self, t: f64) -> &PlotGoal {
        &self.goals[self.goal_index_at(t)]
    }

    /// Left-image pixel error s − s_d of corner `corner` (0-based) at sample `i` against the
    /// goal in force, or `None` when the corner is not seen.
    pub fn pixel_error(&self, i: usize, corner: usize) -> Option<Vector2<f64>> {
        let goal = self.goal_at(self.t[i]);
        self.left_px[i][corner].map(|p| p - goal.left_px[corner])
    }

    /// Position error X − X_d (m) and ZYX Euler-angle error θ − θ_d (rad, wrapped) at
    /// sample `i` against the goal in force.
    pub fn pose_error(&self, i: usize) -> (Vector3<f64>, Vector3<f64>) {
        let goal = self.goal_at(self.t[i]);
        let dp = self.position_m[i] - goal.position_m;
        let d = self.euler_rad[i] - goal.euler_rad;
        (dp, d.map(wrap_angle))
    }

    /// The marker centre in the left image at sample `i` as the intersection of the
    /// image diagonals (corners 1–3 and 2–4), or `None` when a corner is not seen or the
    /// diagonals are parallel.
    pub fn centre_px(&self, i: usize) -> Option<Vector2<f64>> {
        let c = &self.left_px[i];
        diagonal_intersection(&[c[0]?, c[1]?, c[2]?, c[3]?])
    }
}

/// The intersection of the diagonals 1–3 and 2–4 of an image quadrilateral — the image of
/// the marker centre under perspective projection — or `None` when they are parallel.
pub fn diagonal_intersection(q: &[Vector2<f64>; 4]) -> Option<Vector2<f64>> {
    let (a, b) = (q[0], q[2] - q[0]);
    let (c, d) = (q[1], q[3] - q[1]);
    let cross = b.x * d.y - b.y * d.x;
    if cross.abs() < 1e-12 {
        return None;
    }
    let ac = c - a;
    let t = (ac.x * d.y - ac.y * d.x) / cross;
    Some(a + b * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonals_of_a_square_meet_at_its_centre() {
        let q =
            [Vector2::new(0.0, 0.0), Vector2::new(2.0, 0.0), Vector2::new(2.0, 2.0), Vector2::new(0.0, 2.0)];
        let c = diagonal_intersection(&q).expect("a square's diagonals cross");
        assert!((c - Vector2::new(1.0, 1.0)).norm() < 1e-12);
    }

    #[test]
    fn unwrapped_angles_do_not_jump() {
        let mut a = vec![Vector3::new(3.1, 0.0, 0.0), Vector3::new(-3.1, 0.0, 0.0)];
        unwrap_angles(&mut a);
        assert!((a[1].x - (2.0 * std::f64::consts::PI - 3.1)).abs() < 1e-12);
    }
}
