//! The TOML-facing structs of a scenario file, each table with the `check()` of what serde's
//! types cannot express. Every table rejects unknown fields. The larger tables have files of
//! their own (`camera_spec`, `table_px`, `timing`, `faults`, `claim_spec`), named here too.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::calibration::{CalibrationSpec, RigMoveSpec};
use crate::control::ControllerSpec;
use crate::control::FeatureFilterSpec;
use crate::effect::EffectSpec;
use crate::laws::registry::LawSettings;
use crate::laws::Interaction;
use crate::laws::ReferencePoint;
use crate::physics::PlantConfig;
use crate::robot::IkBranch;
use crate::vision::Mount;

pub use super::camera_spec::{CameraSpec, RigSpec};
pub use super::claim_spec::{ClaimSpec, RelativeSpec};
pub use super::faults::{FaultSpec, NoiseSpec};
use super::field_check::{fail, positive, FieldCheck};
pub use super::table_px::{DesiredPoseChoice, Quad, TablePxSpec};
pub use super::timing::TimingSpec;

/// Every law, for a scenario that names none.
fn all_laws() -> Vec<String> {
    crate::laws::registry::names().into_iter().map(String::from).collect()
}

/// A scenario: every table's fields, declared once.
///
/// Each file is read into it alone first (`load`'s check of types and unknown fields, which
/// lets a file leave required top-level entries to the other), then the merged top-level
/// tables of the scenario and its include once; the `serde(default)`s are the defaults of
/// the fields neither file gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// A file (relative to this one) supplying the tables this file leaves out; `None` once
    /// merged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub include: Option<PathBuf>,
    /// Scenario name.
    pub name: String,
    /// What the scenario is for.
    #[serde(default)]
    pub description: String,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Laws to run.
    #[serde(default = "all_laws")]
    pub laws: Vec<String>,
    /// The robot.
    pub robot: RobotSpec,
    /// The marker.
    pub marker: MarkerSpec,
    /// The stereo rig.
    pub rig: RigSpec,
    /// Table I pixels.
    pub table_px: TablePxSpec,
    /// Loop periods.
    #[serde(default)]
    pub timing: TimingSpec,
    /// Pixel noise.
    #[serde(default)]
    pub noise: NoiseSpec,
    /// Camera faults.
    #[serde(default)]
    pub faults: FaultSpec,
    /// What a camera frame is: points (default) or rendered images.
    #[serde(default, skip_serializing_if = "crate::imaging::SensingSpec::is_points")]
    pub sensing: crate::imaging::SensingSpec,
    /// What the recording keeps besides the samples (images mode's frames).
    #[serde(default, skip_serializing_if = "super::RecordSpec::is_default")]
    pub record: super::RecordSpec,
    /// Controller-side camera error, if any.
    pub camera_error: Option<CameraErrorSpec>,
    /// Setpoint change, if any.
    pub setpoint_change: Option<SetpointChangeSpec>,
    /// Controller gains.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// Per-law settings.
    #[serde(default)]
    pub law_settings: LawSettings,
    /// Law-setting sweeps.
    #[serde(default)]
    pub law_variants: LawVariantsSpec,
    /// Feature filter.
    #[serde(default)]
    pub filter: FeatureFilterSpec,
    /// Convergence thresholds.
    #[serde(default)]
    pub convergence: ConvergenceSpec,
    /// Plant settings.
    #[serde(default)]
    pub plant: PlantConfig,
    /// The controller's nominal dynamic model.
    #[serde(default)]
    pub model: NominalModelSpec,
    /// Claims to evaluate.
    #[serde(default)]
    pub claims: Vec<ClaimSpec>,
    /// A moving target, if any.
    pub target: Option<crate::moving_target::TargetSpec>,
    /// Safety fields, if any.
    pub safety: Option<crate::safety::SafetySpec>,
    /// Online camera calibration (off by default).
    #[serde(default)]
    pub calibration: CalibrationSpec,
    /// A move of the true rig, if any.
    pub rig_move: Option<RigMoveSpec>,
    /// A force pushing the marker, if any (a world effect).
    pub disturbance: Option<crate::disturbance::DisturbanceSpec>,
    /// A kinematic scenario (a file, relative to this one) of the same task on a free-flying
    /// camera: `run` runs it too, into its own results directory beside this one, and the
    /// report sets the two side by side.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kinematic_twin: Option<PathBuf>,
}

impl ScenarioSpec {
    /// The scenario's world effects ([`crate::effect`]), in the order their channels are
    /// recorded: a new one is its field above and one entry here.
    pub fn effects(&self) -> Vec<&dyn EffectSpec> {
        let mut effects: Vec<&dyn EffectSpec> = Vec::new();
        effects.extend(self.disturbance.as_ref().map(|d| d as &dyn EffectSpec));
        effects
    }

    /// The names of the metrics the world effects report, in their order.
    pub fn effect_metric_names(&self) -> Vec<&'static str> {
        self.effects().iter().flat_map(|f| f.metric_names().iter().copied()).collect()
    }
}

/// The controller's nominal dynamic model (scenario `[model]` table): the plant's URDF with
/// every link's inertials and every drive's armature off by a stated factor, as a CAD model
/// is (cables, motors and covers missing from the masses; hollow parts modelled solid in the
/// inertias; rotor data from a catalogue). Its parameters are the adaptive controller's
/// starting θ̂; the kinematics stay exact. A payload the plant carries is unknown to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NominalModelSpec {
    /// Every link's mass (and so its first moments; the centre of mass is kept) × this.
    pub mass_scale: f64,
    /// Every link's inertia tensor about its centre of mass × this.
    pub inertia_scale: f64,
    /// Every drive's armature × this.
    pub armature_scale: f64,
}

impl Default for NominalModelSpec {
    /// 15 % light, inertias 25 % high, armature 25 % low: errors of the size a CAD model
    /// without identification has (the TX90's own CAD inertials were 52 % light).
    fn default() -> Self {
        Self { mass_scale: 0.85, inertia_scale: 1.25, armature_scale: 0.75 }
    }
}

impl NominalModelSpec {
    /// Every scale positive.
    pub fn check(&self) -> FieldCheck {
        positive("model.mass_scale", self.mass_scale)?;
        positive("model.inertia_scale", self.inertia_scale)?;
        positive("model.armature_scale", self.armature_scale)
    }

    /// The model whose parameters are exactly the plant's.
    pub const EXACT: NominalModelSpec =
        NominalModelSpec { mass_scale: 1.0, inertia_scale: 1.0, armature_scale: 1.0 };
}

/// Extra runs of one law with another setting (each becomes its own run and file).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LawVariantsSpec {
    /// IBVS interaction matrices to run besides `law_settings.ibvs_interaction`.
    pub ibvs_interaction: Vec<Interaction>,
    /// 2.5DVS reference points to run besides `law_settings.dvs25_reference`.
    pub dvs25_reference: Vec<ReferencePoint>,
}

/// The robot description and the IK branch every endpoint is solved in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// URDF path, relative to the file that names it.
    pub urdf: PathBuf,
    /// Which IK branch to use for the endpoints (the TX90's closed form; ignored when
    /// `reference_posture_deg` is given).
    #[serde(default)]
    pub ik_branch: IkBranch,
    /// Joint angles (deg): the initial endpoint is the IK solution nearest this posture, each
    /// later one the solution nearest the initial endpoint's joints. Required for an arm
    /// without the TX90's closed form (solved numerically, within the joint limits); on the
    /// TX90 it picks among the closed-form solutions instead of `ik_branch`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_posture_deg: Option<[f64; 6]>,
    /// The marker's frame when the URDF has no `marker` link (or to replace it): the link it
    /// is fixed to and its pose there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub marker_frame: Option<MarkerFrameSpec>,
    /// What the URDF does not say about the drives, per joint ([`super::drives::DrivesSpec`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drives: Option<super::drives::DrivesSpec>,
}

/// Where the marker is fixed on the arm, for a URDF without a `marker` link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerFrameSpec {
    /// A link of the chain (a moving link or a fixed one such as a UR's `tool0`).
    pub parent: String,
    /// The marker's pose in that link's frame, [x, y, z, θu_x, θu_y, θu_z] in m and degrees
    /// (as ViSP's `vpHomogeneousMatrix(t, θu)`).
    pub parent_from_marker: [f64; 6],
}

impl RobotSpec {
    /// Finite postures and poses; a fixed marker frame only for an arm that carries the marker.
    pub fn check(&self, mount: Mount) -> FieldCheck {
        if let Some(p) = &self.reference_posture_deg {
            if p.iter().any(|x| !x.is_finite()) {
                return fail("robot.reference_posture_deg", "every entry must be finite");
            }
        }
        if let Some(m) = &self.marker_frame {
            if m.parent_from_marker.iter().any(|x| !x.is_finite()) {
                return fail("robot.marker_frame.parent_from_marker", "every entry must be finite");
            }
            if mount == Mount::EyeInHand {
                return fail(
                    "robot.marker_frame",
                    "an eye-in-hand rig has the marker fixed in the base frame (marker.base_from_marker), not on the arm",
                );
            }
        }
        Ok(())
    }
}

/// The square marker plate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerSpec {
    /// Side length (m).
    pub side_m: f64,
    /// Rotation of the printed corner pattern about the plate normal, relative to the marker
    /// frame (which is parallel to the flange), in degrees. Corner k sits at
    /// Rz(corner_layout_deg)·c_k with c = (−a,+a), (+a,+a), (+a,−a), (−a,−a).
    #[serde(default)]
    pub corner_layout_deg: f64,
    /// Eye-in-hand only: the marker's fixed pose in the base frame, [x, y, z, θu_x, θu_y,
    /// θu_z] in m and degrees (as ViSP's `vpHomogeneousMatrix(t, θu)`). Eye-to-hand, the
    /// marker is the URDF's `marker` frame on the flange and this is absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_from_marker: Option<[f64; 6]>,
}

impl MarkerSpec {
    /// A positive side, and a fixed pose exactly when the rig is carried (`mount`).
    pub fn check(&self, mount: Mount) -> FieldCheck {
        positive("marker.side_m", self.side_m)?;
        match (mount, &self.base_from_marker) {
            (Mount::EyeInHand, None) => fail(
                "marker.base_from_marker",
                "an eye-in-hand rig needs the marker's fixed pose in the base frame, [x, y, z, θu_x, θu_y, θu_z] (m, deg)",
            ),
            (Mount::EyeToHand, Some(_)) => fail(
                "marker.base_from_marker",
                "only an eye-in-hand rig (rig.mount = \"eye_in_hand\") has a fixed marker; eye-to-hand, the marker is the URDF's marker frame",
            ),
            (_, Some(p)) if p.iter().any(|x| !x.is_finite()) => {
                fail("marker.base_from_marker", "every entry must be finite")
            }
            _ => Ok(()),
        }
    }
}

/// How the controller's camera model departs from the true one (paper Test 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraErrorSpec {
    /// f̂ = focal_scale · f.
    pub focal_scale: f64,
    /// T̂ = extrinsic_scale · T (read per variant).
    pub extrinsic_scale: f64,
    /// Variants to run: `nominal` (no error), `literal` (every entry of [R|t] scaled, used
    /// as is), `consistent` (rotation angle and translation scaled, R̂ stays a rotation).
    pub variants: Vec<CameraModelVariant>,
}

impl CameraErrorSpec {
    /// Positive scales, and a list of variants, none twice.
    pub fn check(&self) -> FieldCheck {
        positive("camera_error.focal_scale", self.focal_scale)?;
        positive("camera_error.extrinsic_scale", self.extrinsic_scale)?;
        if self.variants.is_empty() {
            return fail("camera_error.variants", "the list is empty; use nominal, literal, consistent");
        }
        for (i, v) in self.variants.iter().enumerate() {
            if self.variants[..i].contains(v) {
                return fail(&format!("camera_error.variants.{i}"), format!("{v:?} is listed twice"));
            }
        }
        Ok(())
    }
}

/// One reading of the controller-side camera model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CameraModelVariant {
    /// The true camera model.
    Nominal,
    /// f̂ = s_f·f and every entry of [R|t] times s_T.
    Literal,
    /// f̂ = s_f·f, rotation angle and translation times s_T.
    Consistent,
}

/// A setpoint change during the run (paper Test 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetpointChangeSpec {
    /// When the change happens (s).
    pub at_s: f64,
    /// What changes.
    pub kind: SetpointChangeKind,
}

impl SetpointChangeSpec {
    /// The change inside a run of `duration_s` (s).
    pub fn check(&self, duration_s: f64) -> FieldCheck {
        if !(self.at_s.is_finite() && self.at_s > 0.0 && self.at_s < duration_s) {
            return fail(
                "setpoint_change.at_s",
                format!("{} s must lie inside the run (0, duration_s = {duration_s} s)", self.at_s),
            );
        }
        Ok(())
    }
}

/// Kinds of setpoint change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SetpointChangeKind {
    /// Before `at_s` the goal is the desired position with the initial orientation; from
    /// `at_s` on it is the full desired pose, so only the orientation changes.
    OrientationOnly,
}

/// Thresholds that decide a run's status.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConvergenceSpec {
    /// Converged when the max pixel error over both images stays below this (px).
    pub tolerance_px: f64,
    /// Joints slower than this (max |q̇|, rad/s) count as still: a sweep's run may end early
    /// once its error has stayed below the tolerance for `settle_s` and the joints are still,
    /// or once they have been still for `settle_s` and the window shows a local minimum.
    pub still_rad_s: f64,
    /// Window over which convergence, stillness and a local minimum are judged (s).
    pub settle_s: f64,
    /// A local minimum needs the command ratio ρ = ‖J_s J_s⁺ e‖ / ‖e‖ (the share of its error
    /// the law still commands away) below this over the last `settle_s`.
    pub local_minimum_command_ratio: f64,
    /// …and the pixel error's decay rate −d ln(err)/dt over that window below this (1/s).
    pub local_minimum_decay_per_s: f64,
    /// The online camera estimate counts as settled while its rotation error stays below this
    /// (deg; with `estimate_tolerance_mm`).
    pub estimate_tolerance_deg: f64,
    /// …and its optical-centre error below this (mm).
    pub estimate_tolerance_mm: f64,
}

impl Default for ConvergenceSpec {
    fn default() -> Self {
        Self {
            tolerance_px: 1.0,
            still_rad_s: 2e-3,
            settle_s: 2.0,
            local_minimum_command_ratio: 0.1,
            local_minimum_decay_per_s: 0.01,
            estimate_tolerance_deg: 1.0,
            estimate_tolerance_mm: 10.0,
        }
    }
}

impl ConvergenceSpec {
    /// Every threshold positive.
    pub fn check(&self) -> FieldCheck {
        positive("convergence.tolerance_px", self.tolerance_px)?;
        positive("convergence.still_rad_s", self.still_rad_s)?;
        positive("convergence.settle_s", self.settle_s)?;
        positive("convergence.local_minimum_command_ratio", self.local_minimum_command_ratio)?;
        positive("convergence.local_minimum_decay_per_s", self.local_minimum_decay_per_s)?;
        positive("convergence.estimate_tolerance_deg", self.estimate_tolerance_deg)?;
        positive("convergence.estimate_tolerance_mm", self.estimate_tolerance_mm)
    }
}
