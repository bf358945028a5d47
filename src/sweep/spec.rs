//! The TOML sweep file: a base scenario and what varies.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::axes::AxisClass;
use crate::error::{Error, Result};
use crate::scenario::field_at;
use crate::scenario::{load, Scenario};

/// How start and goal marker poses are drawn (`[poses]`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseSampler {
    /// Lower corner of the box the marker centre is drawn in, base frame (m).
    pub box_min_m: [f64; 3],
    /// Upper corner of that box (m).
    pub box_max_m: [f64; 3],
    /// Optical-axis mode: range of the goal's rotation about the left camera's optical axis
    /// relative to the start, [lo, hi] (deg): the classic case where IBVS retreats or stalls.
    /// Give this or `rotation_deg`, not both.
    #[serde(default)]
    pub optical_axis_rotation_deg: Option<[f64; 2]>,
    /// Optical-axis mode: range of the goal's tilt relative to the start, about a random axis
    /// across the optical axis, [lo, hi] (deg). The total relative rotation is reported per
    /// sample.
    #[serde(default = "no_range")]
    pub tilt_deg: [f64; 2],
    /// Rotation-group mode: range of the relative rotation angle, [lo, hi] within [0, 180]
    /// (deg). Sample i takes axis class `axes[i mod len]` and a 10° bin of this range in turn,
    /// so every (class, bin) gets the same share of the samples.
    #[serde(default)]
    pub rotation_deg: Option<[f64; 2]>,
    /// Rotation-group mode: the axis classes drawn (default all three): `marker_normal` (the
    /// start's normal), `optical_axis` (the left camera's), `other` (a uniform axis outside
    /// both 30° cones).
    #[serde(default = "all_axes")]
    pub axes: Vec<AxisClass>,
    /// Rotation-group mode: a class axis is tilted by up to this (deg, uniform in the cone).
    #[serde(default = "default_jitter")]
    pub axis_jitter_deg: f64,
    /// The start's own turn about the optical axis from the base scenario's initial
    /// orientation is drawn in ±this (deg).
    #[serde(default)]
    pub start_spin_deg: f64,
    /// The start is also tilted from the base's initial orientation by up to this (deg),
    /// about a random axis across the optical axis, so its normal is not always near it.
    #[serde(default)]
    pub start_tilt_deg: f64,
    /// Every corner of both poses at least this far inside both images (px).
    #[serde(default = "default_margin")]
    pub border_margin_px: f64,
    /// The marker faces each camera within this angle (deg).
    #[serde(default = "default_view_angle")]
    pub max_view_angle_deg: f64,
    /// Both configurations at least this far inside every joint's limits (rad).
    #[serde(default = "default_joint_margin")]
    pub joint_margin_rad: f64,
    /// Draw only pairs whose goal has a configuration in the start's IK branch (inside the
    /// joint margin), so that no run needs a branch change (the CSV's `branch_change` is then
    /// false throughout). Default false: every pair, labelled.
    #[serde(default)]
    pub same_branch_only: bool,
}

fn no_range() -> [f64; 2] {
    [0.0, 0.0]
}
fn all_axes() -> Vec<AxisClass> {
    AxisClass::ALL.to_vec()
}
fn default_jitter() -> f64 {
    10.0
}
fn default_margin() -> f64 {
    20.0
}
fn default_view_angle() -> f64 {
    70.0
}
fn default_joint_margin() -> f64 {
    0.1
}
fn one() -> Vec<f64> {
    vec![1.0]
}
fn zero() -> Vec<f64> {
    vec![0.0]
}

/// What else varies (`[vary]`): every combination is one variant of each sample.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VarySpec {
    /// Camera model error scales s: f̂ = s·f and T̂ = s·T (the consistent form of Test 2).
    #[serde(default = "one")]
    pub camera_error_scale: Vec<f64>,
    /// Pixel noise σ (px).
    #[serde(default = "zero")]
    pub noise_px: Vec<f64>,
    /// 6DVS's virtual-camera λ (m); empty keeps the base scenario's.
    #[serde(default)]
    pub lambda_m: Vec<f64>,
    /// Camera latency (s, whole physics steps); empty keeps the base scenario's.
    #[serde(default)]
    pub latency_s: Vec<f64>,
}

impl Default for VarySpec {
    fn default() -> Self {
        Self { camera_error_scale: one(), noise_px: zero(), lambda_m: Vec::new(), latency_s: Vec::new() }
    }
}

/// A sweep file as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The sweep's name (default: the file stem).
    pub name: Option<String>,
    /// The base scenario (rig, robot, controller, timing), relative to this file.
    pub base: PathBuf,
    /// Seed of the pose sampler.
    pub seed: u64,
    /// Number of start/goal pairs.
    pub samples: usize,
    /// Laws to run (default: the base scenario's).
    pub laws: Option<Vec<String>>,
    /// Simulated time per run at most (default: the base scenario's).
    pub duration_s: Option<f64>,
    /// How poses are drawn.
    pub poses: PoseSampler,
    /// What else varies.
    #[serde(default)]
    pub vary: VarySpec,
}

/// A loaded sweep: its spec, base scenario, and the file's hash.
#[derive(Debug, Clone)]
pub struct SweepFile {
    /// The file.
    pub path: PathBuf,
    /// Its name.
    pub name: String,
    /// FNV-1a 64 of its bytes, hex: shards of different files do not merge.
    pub hash: String,
    /// The spec.
    pub spec: SweepSpec,
    /// The base scenario.
    pub base: Scenario,
}

pub use crate::provenance::fnv1a_hex;

fn invalid(path: &Path, field: &str, reason: String) -> Error {
    Error::Scenario { file: path.to_path_buf(), line: None, field: field.to_string(), reason }
}

/// The `[poses]` rotation fields: one mode, each range ordered and within its bounds.
fn check_rotations(path: &Path, p: &PoseSampler) -> Result<()> {
    let ranges = match (p.optical_axis_rotation_deg, p.rotation_deg) {
        (Some(oa), None) => {
            vec![("poses.optical_axis_rotation_deg", oa, -180.0), ("poses.tilt_deg", p.tilt_deg, -180.0)]
        }
        (None, Some(r)) => vec![("poses.rotation_deg", r, 0.0)],
        (Some(_), Some(_)) => {
            return Err(invalid(
                path,
                "poses.rotation_deg",
                "give optical_axis_rotation_deg or rotation_deg, not both".into(),
            ))
        }
        (None, None) => {
            return Err(invalid(
                path,
                "poses",
                "needs optical_axis_rotation_deg (with tilt_deg) or rotation_deg".into(),
            ))
        }
    };
    for (field, r, lowest) in ranges {
        if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1] && r[0] >= lowest && r[1] <= 180.0) {
            return Err(invalid(path, field, format!("{r:?}: needs lo ≤ hi within [{lowest}, 180]")));
        }
    }
    if p.rotation_deg.is_some() && p.axes.is_empty() {
        return Err(invalid(path, "poses.axes", "needs at least one axis class".into()));
    }
    for (field, v, max) in [
        ("poses.axis_jitter_deg", p.axis_jitter_deg, 30.0),
        ("poses.start_spin_deg", p.start_spin_deg, 180.0),
        ("poses.start_tilt_deg", p.start_tilt_deg, 90.0),
    ] {
        if !(v.is_finite() && (0.0..=max).contains(&v)) {
            return Err(invalid(path, field, format!("{v}: needs 0 ≤ value ≤ {max}")));
        }
    }
    Ok(())
}

/// The camera errors, noise levels and latencies a sweep varies: positive, non-negative and
/// whole plant steps below a second.
fn check_vary(path: &Path, vary: &VarySpec) -> Result<()> {
    for (field, values) in
        [("vary.camera_error_scale", &vary.camera_error_scale), ("vary.lambda_m", &vary.lambda_m)]
    {
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(invalid(path, field, format!("{v} must be a positive number")));
        }
    }
    if vary.camera_error_scale.is_empty() || vary.noise_px.is_empty() {
        return Err(invalid(path, "vary", "camera_error_scale and noise_px need at least one value".into()));
    }
    if let Some(v) = vary.noise_px.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
        return Err(invalid(path, "vary.noise_px", format!("{v} must be zero or positive")));
    }
    let dt = crate::physics::DEFAULT_DT_S;
    for v in &vary.latency_s {
        let steps = v / dt;
        if !(v.is_finite() && *v >= 0.0 && (steps - steps.round()).abs() < 1e-6 && *v < 1.0) {
            return Err(invalid(
                path,
                "vary.latency_s",
                format!("{v}: needs whole {dt} s steps in [0, 1) s"),
            ));
        }
    }
    Ok(())
}

/// The sweep's base scenario, loaded; refused (by name) when the sampler cannot draw its
/// pairs: an eye-in-hand rig (the sampler draws marker poses before a fixed rig) or an arm
/// without the TX90's closed-form IK (the sampler's branches are the closed form's).
fn load_base(path: &Path, base: &Path) -> Result<Scenario> {
    let base_path = path.parent().unwrap_or(Path::new(".")).join(base);
    let scenario =
        load(&base_path).map_err(|e| invalid(path, "base", format!("{}: {e}", base_path.display())))?;
    if scenario.spec.rig.mount != crate::vision::Mount::EyeToHand {
        return Err(invalid(
            path,
            "base",
            format!(
                "{}: an eye-in-hand scenario; the sampler draws marker poses before a fixed rig (eye-to-hand only)",
                base_path.display()
            ),
        ));
    }
    let model = crate::robot::RobotModel::from_urdf_file(&scenario.urdf_path)
        .map_err(|e| invalid(path, "base", format!("{}: {e}", base_path.display())))?;
    if !crate::robot::has_closed_form(&model) {
        return Err(invalid(
            path,
            "base",
            format!(
                "{}: {} has no closed-form IK (not TX90-shaped); the sampler labels each pair by the closed form's branches, so only the TX90 is swept yet",
                base_path.display(),
                scenario.urdf_path.display()
            ),
        ));
    }
    Ok(scenario)
}

/// Read, parse and check a sweep file; errors name the file, the field and why.
pub fn load_sweep(path: &Path) -> Result<SweepFile> {
    let text =
        std::fs::read_to_string(path).map_err(|cause| Error::Io { path: path.to_path_buf(), cause })?;
    let spec: SweepSpec = toml::from_str(&text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start].matches('\n').count() + 1);
        Error::Scenario {
            file: path.to_path_buf(),
            line,
            field: e.span().and_then(|s| field_at(&text, s.start)).unwrap_or_else(|| "sweep".into()),
            // toml's messages can span lines; errors here are one line.
            reason: e
                .message()
                .split('\n')
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join("; "),
        }
    })?;
    let p = &spec.poses;
    for k in 0..3 {
        if !(p.box_min_m[k].is_finite() && p.box_max_m[k].is_finite() && p.box_min_m[k] <= p.box_max_m[k]) {
            return Err(invalid(path, "poses.box_min_m", format!("must not exceed box_max_m (axis {k})")));
        }
    }
    check_rotations(path, p)?;
    if spec.samples == 0 {
        return Err(invalid(path, "samples", "must be at least 1".into()));
    }
    check_vary(path, &spec.vary)?;
    let mut base = load_base(path, &spec.base)?;
    if let Some(laws) = &spec.laws {
        for law in laws {
            if crate::laws::registry::entry(law).is_none() {
                return Err(invalid(path, "laws", format!("unknown law {law:?}")));
            }
        }
        base.spec.laws = laws.clone();
    }
    if let Some(d) = spec.duration_s {
        if !(d.is_finite() && d > 0.0) {
            return Err(invalid(path, "duration_s", format!("{d} must be a positive number")));
        }
        base.spec.duration_s = d;
    }
    // The sweep's own variants replace the base scenario's.
    base.spec.camera_error = None;
    base.spec.law_variants = Default::default();
    base.spec.setpoint_change = None;
    let name = spec
        .name
        .clone()
        .unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default());
    Ok(SweepFile { path: path.to_path_buf(), name, hash: fnv1a_hex(text.as_bytes()), spec, base })
}
