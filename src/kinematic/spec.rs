//! A kinematic scenario file: `[plant] kind = "kinematic"`, no arm and no controller. The
//! body that carries the cameras (eye-in-hand) or the marker (eye-to-hand) moves exactly by
//! the law's twist, as ViSP's `vpSimulatorCamera` does.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::field_check::{fail, positive, FieldCheck};
use crate::laws::registry::{self, LawSettings};
use crate::scenario::LawVariantsSpec;
use crate::vision::{observe, Camera, Marker, PixelNoise, StereoRig};

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicScenario {
    /// Scenario name (results/<name>).
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Simulated time (s): iterations = duration_s / period_s, rounded.
    pub duration_s: f64,
    /// Laws to run.
    pub laws: Vec<String>,
    /// `kind = "kinematic"`.
    pub plant: PlantKind,
    /// The task: start, goal, gain and period.
    pub kinematic: KinematicTask,
    /// The marker: a square of side `side_m`, corners (±side/2, ±side/2, 0).
    pub marker: KinematicMarker,
    /// The cameras and where they are carried.
    pub rig: KinematicRig,
    /// Per-law settings (IBVS interaction, PBVS error).
    #[serde(default)]
    pub law_settings: LawSettings,
    /// Other values of a law's setting to run too, as in an arm scenario.
    #[serde(default)]
    pub law_variants: LawVariantsSpec,
    /// When a run counts as converged.
    #[serde(default)]
    pub convergence: KinematicConvergence,
}

/// `[plant]` of a kinematic scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantKind {
    /// "kinematic" (an arm's scenario has no kind, or "arm").
    pub kind: String,
}

/// `[kinematic]`: poses as ViSP's `vpHomogeneousMatrix(t, θu)`, [x, y, z, θu_x, θu_y, θu_z]
/// in m and degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicTask {
    /// cMo at the start (the left camera's frame).
    pub initial_camera_from_marker: [f64; 6],
    /// cMo at the goal.
    pub desired_camera_from_marker: [f64; 6],
    /// The gain λ of v = −λ L⁺ e.
    pub lambda: f64,
    /// The law period T_s (s); the twist is integrated exactly over it.
    pub period_s: f64,
    /// The twist is scaled down as a whole when a linear component exceeds this (m/s), as
    /// `vpRobot::saturateVelocities` does (ViSP's simulated camera: 1 m/s).
    #[serde(default = "default_max_speed")]
    pub max_speed_m_s: f64,
    /// … or an angular one exceeds this (deg/s; ViSP's simulated camera: 90).
    #[serde(default = "default_max_rate")]
    pub max_rate_deg_s: f64,
}

fn default_max_speed() -> f64 {
    1.0
}
fn default_max_rate() -> f64 {
    90.0
}

/// `[marker]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicMarker {
    /// Side of the square (m).
    pub side_m: f64,
}

pub use crate::vision::Mount;

/// `[rig]`: one camera (`left`) or two.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicRig {
    /// Eye-in-hand or eye-to-hand.
    pub mount: Mount,
    /// The left camera: its frame is the task's camera frame c.
    pub left: Intrinsics,
    /// A second camera, placed relative to the left one; absent: a mono rig.
    pub right: Option<RightCamera>,
}

/// A camera's intrinsics (px).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Intrinsics {
    /// Focal length along u (px).
    pub fx_px: f64,
    /// Focal length along v (px).
    pub fy_px: f64,
    /// Principal point u (px).
    pub cx_px: f64,
    /// Principal point v (px).
    pub cy_px: f64,
    /// Image width (px).
    pub width_px: u32,
    /// Image height (px).
    pub height_px: u32,
}

/// `[rig.right]`: intrinsics and the right camera's pose from the left one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RightCamera {
    /// The right camera's intrinsics.
    #[serde(flatten)]
    pub intrinsics: Intrinsics,
    /// X_right = right_from_left · X_left, [x, y, z, θu_x, θu_y, θu_z] in m and degrees.
    pub right_from_left: [f64; 6],
}

/// `[convergence]` of a kinematic scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KinematicConvergence {
    /// A run converged when its largest corner error at the end is below this (px).
    pub tolerance_px: f64,
}

impl Default for KinematicConvergence {
    fn default() -> Self {
        Self { tolerance_px: 1.0 }
    }
}

pub use crate::vision::pose_from_visp;

fn camera(i: &Intrinsics, pose: &Isometry3<f64>) -> Camera {
    Camera::from_pose(i.fx_px, i.fy_px, i.cx_px, i.cy_px, i.width_px, i.height_px, pose)
}

impl KinematicScenario {
    /// The rig in the left camera's frame: the left camera at the origin.
    pub fn rig(&self) -> StereoRig {
        let left = camera(&self.rig.left, &Isometry3::identity());
        match &self.rig.right {
            Some(r) => StereoRig::stereo(left, camera(&r.intrinsics, &pose_from_visp(&r.right_from_left))),
            None => StereoRig::mono(left),
        }
    }

    /// The marker.
    pub fn marker(&self) -> Marker {
        Marker::square(self.marker.side_m)
    }

    /// Iterations of the law: duration over period, rounded.
    pub fn iterations(&self) -> usize {
        (self.duration_s / self.kinematic.period_s).round() as usize
    }

    /// The runs: each law with the scenario's settings (variant "nominal"), then each other value
    /// `[law_variants]` lists for the setting that law varies (variant named by the value).
    pub fn law_runs(&self) -> Vec<(String, String, LawSettings)> {
        let listed = serde_json::to_value(&self.law_variants).expect("law variants serialise");
        let mut runs = Vec::new();
        for law in &self.laws {
            let axis = registry::entry(law).and_then(|e| e.setting);
            let values: Vec<String> = axis
                .and_then(|a| listed.get(a.key))
                .and_then(|v| v.as_array())
                .map(|v| v.iter().filter_map(|x| x.as_str().map(str::to_string)).collect())
                .unwrap_or_default();
            match axis {
                Some(a) => runs.extend(
                    a.variants(&self.law_settings, &values)
                        .into_iter()
                        .map(|(v, s)| (law.clone(), v.unwrap_or_else(|| "nominal".into()), s)),
                ),
                None => runs.push((law.clone(), "nominal".into(), self.law_settings.clone())),
            }
        }
        runs
    }

    /// What `vs6d-sim check --json` prints of it: name, plant, rig, iterations, run names and
    /// the resolved scenario.
    pub fn check_report(&self) -> serde_json::Value {
        let runs: Vec<String> = self.law_runs().iter().map(|(l, v, _)| crate::sim::run_stem(l, v)).collect();
        serde_json::json!({
            "scenario": self.name,
            "plant": "kinematic",
            "rig": self.rig().kind(),
            "iterations": self.iterations(),
            "runs": runs,
            "resolved": self,
        })
    }

    /// What serde's types cannot say: positive numbers, known laws, a stereo rig for a law
    /// that needs one.
    pub fn check(&self) -> FieldCheck {
        if self.plant.kind != "kinematic" {
            return fail(
                "plant.kind",
                format!("{:?}: a kinematic scenario has kind = \"kinematic\"", self.plant.kind),
            );
        }
        positive("duration_s", self.duration_s)?;
        positive("kinematic.lambda", self.kinematic.lambda)?;
        positive("kinematic.period_s", self.kinematic.period_s)?;
        positive("kinematic.max_speed_m_s", self.kinematic.max_speed_m_s)?;
        positive("kinematic.max_rate_deg_s", self.kinematic.max_rate_deg_s)?;
        positive("marker.side_m", self.marker.side_m)?;
        positive("convergence.tolerance_px", self.convergence.tolerance_px)?;
        if self.iterations() == 0 {
            return fail("duration_s", "shorter than one law period");
        }
        for (i, l) in
            [&self.rig.left].into_iter().chain(self.rig.right.as_ref().map(|r| &r.intrinsics)).enumerate()
        {
            let side = ["rig.left", "rig.right"][i];
            positive(&format!("{side}.fx_px"), l.fx_px)?;
            positive(&format!("{side}.fy_px"), l.fy_px)?;
        }
        let all = self
            .kinematic
            .initial_camera_from_marker
            .iter()
            .chain(&self.kinematic.desired_camera_from_marker);
        if all.into_iter().any(|x| !x.is_finite()) {
            return fail("kinematic.initial_camera_from_marker", "poses must be finite");
        }
        if self.laws.is_empty() {
            return fail("laws", "the list is empty");
        }
        let rig = self.rig();
        let marker = self.marker();
        for (field, pose) in [
            ("kinematic.initial_camera_from_marker", &self.kinematic.initial_camera_from_marker),
            ("kinematic.desired_camera_from_marker", &self.kinematic.desired_camera_from_marker),
        ] {
            let obs = observe(&rig, &marker, &pose_from_visp(pose), &mut PixelNoise::none());
            let sides = if rig.mono { 1 } else { 2 };
            for (side, px) in [("left", &obs.left), ("right", &obs.right)].into_iter().take(sides) {
                if let Some(k) = px.iter().position(Option::is_none) {
                    return fail(
                        field,
                        format!(
                            "corner {} of the marker is not in the {side} camera's image at this pose",
                            k + 1
                        ),
                    );
                }
            }
        }
        for (i, name) in self.laws.iter().enumerate() {
            let Some(law) = registry::build(name, &self.law_settings) else {
                return fail(
                    &format!("laws.{i}"),
                    format!("unknown law {name:?}; known: {}", registry::known_list()),
                );
            };
            if rig.mono && law.needs_stereo() {
                return fail(
                    &format!("laws.{i}"),
                    format!("{name} needs a stereo rig (its features are built from both images); this rig is mono (no [rig.right])"),
                );
            }
        }
        Ok(())
    }
}

/// A kinematic scenario from its TOML `text`, standing for the file `path`; errors name the
/// file, the line and the field.
pub fn load_kinematic(path: &Path, text: &str) -> Result<KinematicScenario> {
    let scenario_error = |line: Option<usize>, field: String, reason: String| Error::Scenario {
        file: PathBuf::from(path),
        line,
        field,
        reason,
    };
    let spec: KinematicScenario = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start.min(text.len())].lines().count().max(1));
        scenario_error(line, "(file)".to_string(), e.message().to_string())
    })?;
    spec.check().map_err(|(field, reason)| {
        let key = field.rsplit('.').next().unwrap_or(&field).to_string();
        let line = text.lines().position(|l| l.trim_start().starts_with(&key)).map(|i| i + 1);
        scenario_error(line, field, reason)
    })?;
    Ok(spec)
}
