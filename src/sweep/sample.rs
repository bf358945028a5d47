//! Drawing sample i's start and goal poses: a pure function of (sweep seed, i). Draws that
//! are not seen by both cameras with margin, or not reachable with margin to the joint
//! limits, are redrawn from sample i's own generator, so they never shift later samples.

use nalgebra::{Isometry3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use super::axes::{bins_of_range, classify, twist_about_deg, AxisClass, BIN_DEG};
use super::spec::PoseSampler;
use crate::rng::Rng;
use crate::robot::{solve_all, IkBranch, IkSolution};
use crate::robot::{JointVector, RobotModel};
use crate::vision::{border_margin, observe, Marker, PixelNoise, StereoRig};

/// Draws a sample tries before it is reported as impossible.
pub const MAX_TRIES: usize = 10_000;

/// One drawn start/goal pair.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplePoses {
    /// Sample index.
    pub index: usize,
    /// The seed of its generator (recorded in the CSV).
    pub seed: u64,
    /// Start marker pose and configuration.
    pub start: (Isometry3<f64>, JointVector),
    /// Goal marker pose and configuration.
    pub goal: (Isometry3<f64>, JointVector),
    /// Distance between the marker centres (m).
    pub translation_m: f64,
    /// Angle of the relative rotation (deg).
    pub rotation_deg: f64,
    /// The relative rotation's turn about the left camera's optical axis (deg; drawn in the
    /// optical-axis mode, its swing–twist part in the rotation-group mode).
    pub optical_axis_rotation_deg: f64,
    /// The class of the relative rotation's axis.
    pub axis_class: AxisClass,
    /// The IK branch of the start configuration.
    pub start_branch: IkBranch,
    /// The IK branch of the goal configuration: the start's whenever the goal has a
    /// configuration there inside the joint limits.
    pub goal_branch: IkBranch,
}

impl SamplePoses {
    /// Whether reaching the goal needs a change of IK branch: the goal has no configuration in
    /// the start's branch inside the joint limits (a wrist flip, an elbow or shoulder change:
    /// a continuous motion has to cross a singularity or a joint limit to make it).
    pub fn branch_change(&self) -> bool {
        self.start_branch != self.goal_branch
    }
}

/// A sample that no draw could make: its index and what it asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct Undrawn {
    /// Sample index.
    pub index: usize,
    /// The axis class it asked for (rotation-group mode).
    pub axis_class: Option<AxisClass>,
    /// The range of the relative rotation it asked for (deg).
    pub rotation_deg: [f64; 2],
    /// Whether it asked for the goal in the start's IK branch.
    pub same_branch_only: bool,
}

impl std::fmt::Display for Undrawn {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let class = self.axis_class.map_or(String::new(), |c| format!(" about the {} class", c.as_str()));
        let branch = if self.same_branch_only { " (the goal in the start's IK branch)" } else { "" };
        write!(
            f,
            "sample {}: no start/goal pair turned {}–{}°{class} is seen by both cameras and reachable{branch} in {MAX_TRIES} draws",
            self.index, self.rotation_deg[0], self.rotation_deg[1]
        )
    }
}

/// What drawing needs of the base scenario.
pub struct PoseWorld<'a> {
    /// The robot (true kinematics).
    pub model: &'a RobotModel,
    /// The true rig.
    pub rig: &'a StereoRig,
    /// The marker.
    pub marker: &'a Marker,
    /// The preferred IK branch (another is taken when it has no solution inside the limits).
    pub branch: IkBranch,
    /// Reference configuration for IK (the base's initial one).
    pub reference: JointVector,
    /// Reference orientation of the start (the base's initial marker orientation).
    pub orientation: UnitQuaternion<f64>,
}

/// The seed of sample i's generator.
pub fn sample_seed(sweep_seed: u64, index: usize) -> u64 {
    // splitmix64 of the pair, so neighbouring indices give unrelated streams.
    let mut z = sweep_seed ^ (index as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn in_range(rng: &mut Rng, r: [f64; 2]) -> f64 {
    r[0] + (r[1] - r[0]) * rng.uniform()
}

fn optical_axis(rig: &StereoRig) -> Unit<Vector3<f64>> {
    Unit::new_normalize(rig.left.rotation.row(2).transpose())
}

/// Whether a pose is seen by both cameras with `margin` px and faces each within `angle`.
fn seen(w: &PoseWorld, pose: &Isometry3<f64>, margin: f64, max_angle_deg: f64) -> bool {
    let obs = observe(w.rig, w.marker, pose, &mut PixelNoise::none());
    let normal = pose.rotation * Vector3::z();
    for (cam, px) in [(&w.rig.left, &obs.left), (&w.rig.right, &obs.right)] {
        if px.iter().any(Option::is_none) || border_margin(cam.width as f64, cam.height as f64, px) < margin {
            return false;
        }
        let centre = -(cam.rotation.transpose() * cam.translation);
        let to_camera = (centre - pose.translation.vector).normalize();
        if normal.dot(&to_camera) < max_angle_deg.to_radians().cos() {
            return false;
        }
    }
    true
}

/// Every configuration placing the marker at `pose` inside the joint limits.
fn solutions(w: &PoseWorld, pose: &Isometry3<f64>) -> Vec<IkSolution> {
    let Some(frame) = w.model.frame("marker") else { return Vec::new() };
    solve_all(w.model, frame, pose).unwrap_or_default()
}

/// Of `all`, the configurations `margin` inside every joint limit.
fn inside(w: &PoseWorld, all: &[IkSolution], margin: f64) -> Vec<IkSolution> {
    let within = |q: &JointVector| {
        w.model.joints.iter().enumerate().all(|(k, j)| q[k] > j.lower + margin && q[k] < j.upper - margin)
    };
    all.iter().filter(|s| within(&s.q)).cloned().collect()
}

/// Of `all`, the solution nearest `reference` in the first of `branches` that has one, else
/// any branch's nearest it.
fn nearest(all: &[IkSolution], branches: &[IkBranch], reference: &JointVector) -> Option<IkSolution> {
    let closest = |of: &dyn Fn(&IkSolution) -> bool| {
        all.iter()
            .filter(|s| of(s))
            .min_by(|a, b| (a.q - reference).norm().total_cmp(&(b.q - reference).norm()))
            .cloned()
    };
    branches.iter().find_map(|b| closest(&|s| s.branch == *b)).or_else(|| closest(&|_| true))
}

/// A start configuration: the preferred branch's nearest the reference if it has one inside
/// the margin, else any branch's nearest it. Reachability is the sampler's question; the path
/// to the goal is the law's business.
fn reachable(w: &PoseWorld, pose: &Isometry3<f64>, margin: f64) -> Option<IkSolution> {
    nearest(&inside(w, &solutions(w, pose), margin), &[w.branch], &w.reference)
}

/// A goal configuration, when the goal is reachable `margin` inside the limits in some branch:
/// in the start's branch if the goal has one there inside the limits (nearest the start; it
/// may be nearer a limit than the margin, the run is judged on the pose), else as
/// [`reachable`] picks. So the goal's branch differs from the start's exactly when reaching
/// it needs a branch change.
fn reachable_from(
    w: &PoseWorld,
    pose: &Isometry3<f64>,
    margin: f64,
    start: &IkSolution,
) -> Option<IkSolution> {
    let all = solutions(w, pose);
    let with_margin = inside(w, &all, margin);
    if with_margin.is_empty() {
        return None;
    }
    let own: Vec<IkSolution> =
        inside(w, &all, 0.0).into_iter().filter(|s| s.branch == start.branch).collect();
    nearest(&own, &[start.branch], &start.q).or_else(|| nearest(&with_margin, &[w.branch], &start.q))
}

fn position(rng: &mut Rng, s: &PoseSampler) -> Vector3<f64> {
    Vector3::from_fn(|k, _| s.box_min_m[k] + (s.box_max_m[k] - s.box_min_m[k]) * rng.uniform())
}

/// A unit vector across `axis`, at a uniform angle about it.
fn across(rng: &mut Rng, axis: &Unit<Vector3<f64>>) -> Unit<Vector3<f64>> {
    let base = axis
        .cross(&Vector3::x())
        .try_normalize(1e-9)
        .unwrap_or_else(|| axis.cross(&Vector3::y()).normalize());
    let phi = 2.0 * std::f64::consts::PI * rng.uniform();
    Unit::new_normalize(Rotation3::from_axis_angle(axis, phi) * base)
}

/// `axis` tilted by an angle uniform over the spherical cap of half-angle `cone_deg`.
fn in_cone(rng: &mut Rng, axis: &Unit<Vector3<f64>>, cone_deg: f64) -> Unit<Vector3<f64>> {
    let cos_max = cone_deg.to_radians().cos();
    let tilt = (1.0 - rng.uniform() * (1.0 - cos_max)).clamp(-1.0, 1.0).acos();
    let side = across(rng, axis);
    Unit::new_normalize(UnitQuaternion::from_axis_angle(&side, tilt) * axis.into_inner())
}

/// A uniform direction on the sphere.
fn uniform_axis(rng: &mut Rng) -> Unit<Vector3<f64>> {
    let z = 2.0 * rng.uniform() - 1.0;
    let phi = 2.0 * std::f64::consts::PI * rng.uniform();
    let r = (1.0 - z * z).max(0.0).sqrt();
    Unit::new_normalize(Vector3::new(r * phi.cos(), r * phi.sin(), z))
}

/// The start orientation: the base's, tilted across the optical axis and spun about it.
fn start_orientation(
    rng: &mut Rng,
    w: &PoseWorld,
    s: &PoseSampler,
    axis: &Unit<Vector3<f64>>,
) -> UnitQuaternion<f64> {
    let spin = s.start_spin_deg * (2.0 * rng.uniform() - 1.0);
    let tilt = if s.start_tilt_deg > 0.0 {
        let side = across(rng, axis);
        UnitQuaternion::from_axis_angle(&side, (s.start_tilt_deg * rng.uniform()).to_radians())
    } else {
        UnitQuaternion::identity()
    };
    UnitQuaternion::from_axis_angle(axis, spin.to_radians()) * tilt * w.orientation
}

/// What sample `index` asks for in the rotation-group mode: its class and angle range.
pub fn stratum(s: &PoseSampler, index: usize) -> Option<(AxisClass, [f64; 2])> {
    let range = s.rotation_deg?;
    let class = s.axes[index % s.axes.len()];
    let bins = bins_of_range(range);
    let b = bins[(index / s.axes.len()) % bins.len()];
    let lo = (b as f64 * BIN_DEG).max(range[0]);
    let hi = ((b + 1) as f64 * BIN_DEG).min(range[1]);
    Some((class, [lo, hi]))
}

/// One try of the relative rotation: (rotation, its axis) in the sampler's mode, or None when
/// the drawn axis fell outside the class asked for.
fn relative_rotation(
    rng: &mut Rng,
    s: &PoseSampler,
    index: usize,
    start_rot: &UnitQuaternion<f64>,
    optical: &Unit<Vector3<f64>>,
) -> Option<(UnitQuaternion<f64>, f64)> {
    let normal = Unit::new_normalize(start_rot * Vector3::z());
    if let Some((class, range)) = stratum(s, index) {
        let angle = in_range(rng, range);
        let axis = match class {
            AxisClass::MarkerNormal => in_cone(rng, &normal, s.axis_jitter_deg),
            AxisClass::OpticalAxis => in_cone(rng, optical, s.axis_jitter_deg),
            AxisClass::Other => uniform_axis(rng),
        };
        // A random direction of turn: −θ about a is θ about −a.
        let axis = if rng.uniform() < 0.5 { -axis } else { axis };
        let drawn = classify(&axis, &normal, optical);
        return (drawn == class)
            .then(|| (UnitQuaternion::from_axis_angle(&axis, angle.to_radians()), f64::NAN));
    }
    let range = s.optical_axis_rotation_deg.expect("the spec has one rotation mode");
    let oa = in_range(rng, range);
    let tilt = in_range(rng, s.tilt_deg);
    let tilt_axis = across(rng, optical);
    let relative = UnitQuaternion::from_axis_angle(optical, oa.to_radians())
        * UnitQuaternion::from_axis_angle(&tilt_axis, tilt.to_radians());
    Some((relative, oa))
}

/// Draw sample `index`; [`Undrawn`] if no acceptable pair is found in [`MAX_TRIES`] draws.
pub fn draw(
    w: &PoseWorld,
    s: &PoseSampler,
    sweep_seed: u64,
    index: usize,
) -> std::result::Result<SamplePoses, Undrawn> {
    let seed = sample_seed(sweep_seed, index);
    let mut rng = Rng::seeded(seed);
    let axis = optical_axis(w.rig);
    for _ in 0..MAX_TRIES {
        let start_rot = start_orientation(&mut rng, w, s, &axis);
        let start = Isometry3::from_parts(Translation3::from(position(&mut rng, s)), start_rot);
        let Some((relative, oa)) = relative_rotation(&mut rng, s, index, &start_rot, &axis) else {
            continue;
        };
        let goal = Isometry3::from_parts(Translation3::from(position(&mut rng, s)), relative * start_rot);
        if !(seen(w, &start, s.border_margin_px, s.max_view_angle_deg)
            && seen(w, &goal, s.border_margin_px, s.max_view_angle_deg))
        {
            continue;
        }
        let Some(q_start) = reachable(w, &start, s.joint_margin_rad) else { continue };
        let Some(q_goal) = reachable_from(w, &goal, s.joint_margin_rad, &q_start) else { continue };
        if s.same_branch_only && q_goal.branch != q_start.branch {
            continue;
        }
        let normal = start_rot * Vector3::z();
        let axis_class = relative.axis().map_or(AxisClass::Other, |a| classify(&a, &normal, &axis));
        return Ok(SamplePoses {
            index,
            seed,
            translation_m: (goal.translation.vector - start.translation.vector).norm(),
            rotation_deg: relative.angle().to_degrees(),
            optical_axis_rotation_deg: if oa.is_nan() { twist_about_deg(&relative, &axis) } else { oa },
            axis_class,
            start_branch: q_start.branch,
            goal_branch: q_goal.branch,
            start: (start, q_start.q),
            goal: (goal, q_goal.q),
        });
    }
    let (axis_class, rotation_deg) = match stratum(s, index) {
        Some((c, r)) => (Some(c), r),
        None => (None, [0.0, 180.0]),
    };
    Err(Undrawn { index, axis_class, rotation_deg, same_branch_only: s.same_branch_only })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_sample_has_its_own_stream() {
        let seeds: Vec<u64> = (0..1000).map(|i| sample_seed(7, i)).collect();
        let mut unique = seeds.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), seeds.len());
        assert_eq!(sample_seed(7, 3), seeds[3], "a pure function of (seed, i)");
        assert_ne!(sample_seed(8, 3), seeds[3]);
    }
}
