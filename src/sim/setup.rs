//! Everything one run needs, as runtime values: what `plan` builds from a solved scenario and
//! what `simulate` consumes. The objects runs share are built by `plan` once (the safety
//! fields, a target's path, the online estimator's initial guess, the world effects); a
//! run's start builds only its own state from them (filters, the target's stream, the
//! estimator).

use std::sync::Arc;

use super::trajectory::Goal;

use crate::calibration::{CalibrationSetup, RigMove};
use crate::control::ControllerSpec;
use crate::control::FeatureFilterSpec;
use crate::effect::Effect;
use crate::imaging::SensingSpec;
use crate::laws::registry::LawSettings;
use crate::moving_target::{TargetPath, TargetSpec};
use crate::physics::PlantConfig;
use crate::robot::{JointVector, RobotModel};
use crate::safety::Safety;
use crate::scenario::{FaultSpec, NoiseSpec, TimingSpec};
use crate::vision::{Marker, RigMount, StereoRig};

/// One run, owned, so runs can go to threads independently.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// Law name.
    pub law: String,
    /// Variant name.
    pub variant: String,
    /// Per-law settings.
    pub law_settings: LawSettings,
    /// The robot the plant simulates (the plant adds `plant.payload_kg`).
    pub plant_model: RobotModel,
    /// The controller's model of the robot (may differ, e.g. in masses).
    pub controller_model: RobotModel,
    /// Plant settings (effects, payload, drive trip time).
    pub plant: PlantConfig,
    /// Where the rig is carried: fixed (eye-to-hand, the rig in the base frame) or on the
    /// flange (eye-in-hand, the rig in the left camera's frame, the marker fixed).
    pub mount: RigMount,
    /// The true rig that makes the images, in the rig's frame.
    pub true_rig: StereoRig,
    /// The controller's model of the rig.
    pub model_rig: StereoRig,
    /// The marker.
    pub marker: Marker,
    /// Start configuration (at rest).
    pub q0: JointVector,
    /// Goals in time order; the first from t = 0.
    pub goals: Vec<Goal>,
    /// Loop periods, the physics step and the recording period among them.
    pub timing: TimingSpec,
    /// Camera noise.
    pub noise: NoiseSpec,
    /// What a camera frame is: points (default) or rendered images.
    pub sensing: SensingSpec,
    /// In images mode, every how many camera frames one is kept for the recording (0: none;
    /// always 0 in points mode).
    pub image_every: usize,
    /// Camera faults.
    pub faults: FaultSpec,
    /// Feature filter.
    pub filter: FeatureFilterSpec,
    /// Controller gains.
    pub controller: ControllerSpec,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Frames a corner may go uncorrected before the law stops using it.
    pub stale_frames: usize,
    /// End the run early once its outcome is decided (sweeps); None runs the full duration.
    pub early_stop: Option<EarlyStop>,
    /// Online estimation of the left camera's pose: the laws then see the estimate instead of
    /// `model_rig` (whose intrinsics and stereo calibration it keeps). None: off.
    pub calibration: Option<CalibrationSetup>,
    /// A move of the true rig during the run; None: it stays put.
    pub rig_move: Option<RigMove>,
    /// A moving target whose features are the law's goal (Sec. V); None: the fixed goals.
    pub target: Option<TargetSetup>,
    /// Safety fields after the law, and the constraints they measure (built from the
    /// scenario's `[safety]`, checked); None: none.
    pub safety: Option<Safety>,
    /// The scenario's optional world effects (`ScenarioSpec::effects`), built once;
    /// empty: none.
    pub effects: Vec<Arc<dyn Effect>>,
}

/// A run's moving target: the scenario's `[target]` and its path.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSetup {
    /// The target as the scenario gives it (its `feed_forward` as this run uses it).
    pub spec: TargetSpec,
    /// Its path, from the desired endpoint's marker pose.
    pub path: TargetPath,
}

/// When a run may end before its duration: its outcome is then already decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarlyStop {
    /// The pixel error (both images, against the last goal) below which the run counts as
    /// converged (px).
    pub tolerance_px: f64,
    /// It ends once the error has stayed below the tolerance — or the joints have stayed
    /// still above it (a local minimum) — for this long (s).
    pub settle_s: f64,
    /// Joint speed below which the arm counts as still (rad/s).
    pub still_rad_s: f64,
    /// A still arm ends the run only if the law's command ratio stayed below this over the
    /// window ([`super::stall`])…
    pub local_minimum_command_ratio: f64,
    /// …and the pixel error's decay rate is below this (1/s).
    pub local_minimum_decay_per_s: f64,
    /// A converged run is not decided while a joint moving towards one of its limits is
    /// nearer it than this (rad): an arm creeping at rest speed onto a goal at or past a limit
    /// would reach the limit later.
    pub limit_margin_rad: f64,
}
