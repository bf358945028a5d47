//! What is reported of one equilibrium: its type, how far it is from the goal in pixels and
//! in space, whether both cameras see it, and whether the robot can hold the marker there.

use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

use super::classify::{classify, real_parts, Kind};
use super::flow::{stacked, unbounded_pixels, Flow};
use super::seeds::in_view;
use crate::robot::{solve_all, IkBranch};
use crate::robot::{FixedFrame, RobotModel};
use crate::vision::{border_margin, Camera};

/// Two equilibria closer than this in position (mm) and rotation (deg) are one.
pub const SAME_MM: f64 = 1.0;
/// See [`SAME_MM`].
pub const SAME_DEG: f64 = 1.0;
/// An equilibrium this close to the goal in position (mm) and rotation ([`GOAL_DEG`]) is the
/// goal.
pub const GOAL_MM: f64 = 0.01;
/// See [`GOAL_MM`] (deg).
pub const GOAL_DEG: f64 = 0.01;

/// One equilibrium of a law's flow, described.
#[derive(Debug, Clone, Serialize)]
pub struct Equilibrium {
    /// `attractive`, `saddle` or `repelling`.
    pub kind: Kind,
    /// Whether it is the goal itself.
    pub is_goal: bool,
    /// The marker pose (4×4 rows, base frame).
    pub base_from_marker: [[f64; 4]; 4],
    /// Real parts of the flow Jacobian's eigenvalues, ascending (1/s at unit gain).
    pub eigenvalue_real_parts: [f64; 6],
    /// ‖V‖ left after polishing (m/s and rad/s at unit gain).
    pub flow_norm: f64,
    /// Max |s − s*| over the 16 pixel coordinates (px).
    pub residual_max_px: f64,
    /// RMS of s − s* over the 16 pixel coordinates (px).
    pub residual_rms_px: f64,
    /// Distance of the marker centre from the goal's (mm).
    pub offset_mm: f64,
    /// Rotation angle from the goal (deg).
    pub offset_deg: f64,
    /// Every corner inside both images, and the front shown to both cameras.
    pub visible: bool,
    /// Smallest distance of a corner to an image border, both cameras (px; negative outside).
    pub margin_px: f64,
    /// Angle between the marker's front normal and the line to each camera [left, right]
    /// (deg; 0 faces the camera, above 90 shows its back).
    pub facing_deg: [f64; 2],
    /// An IK solution inside the joint limits exists (any branch).
    pub reachable: bool,
    /// The branches that reach it.
    pub ik_branches: Vec<IkBranch>,
    /// The names of the seeds that led here.
    pub seeds: Vec<String>,
    /// The pose itself.
    #[serde(skip)]
    pub pose: Isometry3<f64>,
}

/// Where one robot holds the marker, for reachability.
#[derive(Clone, Copy)]
pub struct Reach<'a> {
    /// The robot model.
    pub model: &'a RobotModel,
    /// Its marker frame.
    pub frame: &'a FixedFrame,
}

/// The smallest distance of `px` to the border of `cam`'s image (negative outside).
fn margin(cam: &Camera, px: &[Option<nalgebra::Vector2<f64>>; 4]) -> f64 {
    border_margin(f64::from(cam.width), f64::from(cam.height), px)
}

/// The angle between the marker normal at `x` and the line from its centre to `cam` (deg).
fn facing_deg(cam: &Camera, x: &Isometry3<f64>) -> f64 {
    let to_cam = cam.centre_in_base().expect("a true camera's rotation is invertible") - x.translation.vector;
    (x.rotation * Vector3::z()).angle(&to_cam).to_degrees()
}

/// Describe the equilibrium at `x` (found from `seed`) of `flow` toward `goal`; None if the
/// flow's Jacobian cannot be taken there.
pub fn describe(
    flow: &Flow,
    reach: Reach,
    goal: &Isometry3<f64>,
    x: &Isometry3<f64>,
    seed: &str,
) -> Option<Equilibrium> {
    let re = real_parts(&flow.jacobian(x)?);
    let obs = unbounded_pixels(flow.rig(), flow.marker(), x)?;
    let r = stacked(&obs) - flow.goal_pixels();
    let offset_mm = (x.translation.vector - goal.translation.vector).norm() * 1e3;
    let offset_deg = x.rotation.angle_to(&goal.rotation).to_degrees();
    let branches: Vec<IkBranch> = solve_all(reach.model, reach.frame, x)
        .map(|s| {
            s.into_iter().map(|s| s.branch).collect::<std::collections::BTreeSet<_>>().into_iter().collect()
        })
        .unwrap_or_default();
    let rig = flow.rig();
    let m = x.to_homogeneous();
    Some(Equilibrium {
        kind: classify(&re),
        is_goal: offset_mm < GOAL_MM && offset_deg < GOAL_DEG,
        base_from_marker: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        eigenvalue_real_parts: re,
        flow_norm: flow.velocity(x).map_or(f64::NAN, |v| v.norm()),
        residual_max_px: r.amax(),
        residual_rms_px: (r.norm_squared() / r.len() as f64).sqrt(),
        offset_mm,
        offset_deg,
        visible: in_view(rig, flow.marker(), x),
        margin_px: margin(&rig.left, &obs.left).min(margin(&rig.right, &obs.right)),
        facing_deg: [facing_deg(&rig.left, x), facing_deg(&rig.right, x)],
        reachable: !branches.is_empty(),
        ik_branches: branches,
        seeds: vec![seed.to_string()],
        pose: *x,
    })
}

/// Whether two poses are one equilibrium ([`SAME_MM`], [`SAME_DEG`]).
pub fn same(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.translation.vector - b.translation.vector).norm() * 1e3 < SAME_MM
        && a.rotation.angle_to(&b.rotation).to_degrees() < SAME_DEG
}
