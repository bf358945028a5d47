//! A solved scenario → the list of runs: each law under every combination of the variant
//! axes (camera model × the law's own setting × target feed-forward × safety fields off), with
//! the runtime objects a run needs (its safety fields, its target's path, its online
//! calibration, its world effects) built here once, so nothing is rebuilt later and no error
//! waits for a run.

use std::sync::Arc;

use super::setup::{RunSetup, TargetSetup};
use super::target_goal::target_goal;
use super::trajectory::Goal;

use crate::calibration::{CalibrationSetup, RigMove};
use crate::effect::Effect;
use crate::error::{Error, Result};
use crate::laws::registry::{self, LawSettings};
use crate::moving_target::{TargetPath, TargetSpec};
use crate::robot::{JointVector, RobotModel};
use crate::safety::{Safety, SafetySpec};
use crate::scenario::Scenario;
use crate::scenario::{model_rig, with_controller_lenses, Endpoint, Solved};
use crate::scenario::{CameraModelVariant, LawVariantsSpec};
use crate::vision::StereoRig;

fn goal(from_t: f64, ep: &Endpoint) -> Goal {
    Goal {
        from_t,
        name: ep.name.clone(),
        base_from_marker: ep.base_from_marker,
        left_px: ep.left_px,
        right_px: ep.right_px,
    }
}

/// One axis of variants: its values, each with the name it adds to a run's variant (None: the
/// plain value, which adds no name).
type Axis<T> = Vec<(Option<String>, T)>;

fn variant_name(v: CameraModelVariant) -> &'static str {
    match v {
        CameraModelVariant::Nominal => "nominal",
        CameraModelVariant::Literal => "literal",
        CameraModelVariant::Consistent => "consistent",
    }
}

/// The camera-model axis: the controller's rig under each `[camera_error]` variant.
fn camera_axis(scenario: &Scenario, solved: &Solved) -> Axis<StereoRig> {
    let spec = &scenario.spec;
    let variants: Vec<Option<CameraModelVariant>> = match &spec.camera_error {
        Some(e) => e.variants.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    variants
        .into_iter()
        .map(|v| {
            let rig =
                model_rig(&solved.rig, spec.camera_error.as_ref(), v.unwrap_or(CameraModelVariant::Nominal));
            let rig = with_controller_lenses(&spec.rig, &rig);
            (v.map(|v| variant_name(v).to_string()), rig)
        })
        .collect()
}

/// The values a scenario's `[law_variants]` lists under `key`, as the file spells them.
fn listed(variants: &LawVariantsSpec, key: &str) -> Vec<String> {
    let table = serde_json::to_value(variants).expect("law variants serialise");
    let values = table.get(key).and_then(|v| v.as_array()).cloned().unwrap_or_default();
    values.iter().filter_map(|v| v.as_str().map(str::to_string)).collect()
}

/// The law-setting axis of `law`: the scenario's settings, then each other value the scenario
/// lists for the setting the registry says this law varies.
fn setting_axis(law: &str, base: &LawSettings, variants: &LawVariantsSpec) -> Axis<LawSettings> {
    match registry::entry(law).and_then(|e| e.setting) {
        Some(axis) => axis.variants(base, &listed(variants, axis.key)),
        None => vec![(None, base.clone())],
    }
}

/// The target axis: a target's runs with and without feed-forward of its features' rate
/// (one unnamed `None` without a target). The path is built once and shared.
fn target_axis(spec: Option<&TargetSpec>, path: Option<&TargetPath>) -> Axis<Option<TargetSetup>> {
    let (Some(t), Some(path)) = (spec, path) else { return vec![(None, None)] };
    let setup = |spec: TargetSpec| Some(TargetSetup { spec, path: path.clone() });
    let mut axis = vec![(None, setup(t.clone()))];
    if t.compare_without_feed_forward && t.feed_forward {
        axis.push((Some("no_feed_forward".into()), setup(TargetSpec { feed_forward: false, ..t.clone() })));
    }
    axis
}

/// The safety axis: the scenario's fields, and the same constraints measured with the fields
/// off; each built here, its errors pointing into the scenario file.
fn safety_axis(scenario: &Scenario, model: &RobotModel) -> Result<Axis<Option<Safety>>> {
    let Some(s) = &scenario.spec.safety else { return Ok(vec![(None, None)]) };
    // Safety reads only the model's kinematics (its capsules' frames), which the controller's
    // model shares with the plant's.
    let build = |spec: &SafetySpec| match Safety::new(spec, model) {
        Err(Error::Config { field, reason, .. }) => Err(scenario.error(&field, reason)),
        other => other,
    };
    let mut axis = vec![(None, Some(build(s)?))];
    if s.compare_fields_off {
        axis.push((Some("fields_off".into()), Some(build(&s.fields_off())?)));
    }
    Ok(axis)
}

/// A run's name within its scenario: its law and variant.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RunId {
    /// Law.
    pub law: String,
    /// Variant (`nominal`, a camera-model variant, a law setting, or both joined by `-`).
    pub variant: String,
}

impl RunId {
    /// The name of a planned run.
    pub fn of(run: &RunSetup) -> RunId {
        RunId { law: run.law.clone(), variant: run.variant.clone() }
    }
}

impl std::fmt::Display for RunId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.law, self.variant)
    }
}

/// Every run of a scenario, in a fixed order: laws as listed, then variants.
pub fn plan(scenario: &Scenario, solved: &Solved) -> Result<Vec<RunSetup>> {
    plan_laws(scenario, solved, &scenario.spec.laws)
}

/// What every run of a scenario shares, built once.
struct Shared {
    /// The goals (carried with the rig when it moves).
    goals: Vec<Goal>,
    rig_move: Option<RigMove>,
    controller_model: RobotModel,
    q0: JointVector,
    effects: Vec<Arc<dyn Effect>>,
}

impl Shared {
    /// `path` is the target's, when the scenario has one.
    fn new(scenario: &Scenario, solved: &Solved, path: Option<&TargetPath>) -> Result<Shared> {
        let spec = &scenario.spec;
        let initial = solved.endpoint("initial").expect("solve gives an initial endpoint");
        let desired = solved.endpoint("desired").expect("solve gives a desired endpoint");
        let mut goals = match (&spec.target, path, &spec.setpoint_change, solved.endpoint("intermediate")) {
            (Some(target), Some(path), _, _) => {
                vec![target_goal(scenario, target, path, &solved.rig, &solved.marker)?]
            }
            (None, _, Some(change), Some(mid)) => vec![goal(0.0, mid), goal(change.at_s, desired)],
            _ => vec![goal(0.0, desired)],
        };
        let rig_move = spec.rig_move.as_ref().map(|m| RigMove::plan(m, &solved.rig));
        if let Some(m) = &rig_move {
            // The goal is its pixels: after the move they are seen with the marker where the
            // moved cameras see it there, so the metrics measure against that pose.
            move_goals(&mut goals, &solved.rig, &m.rig);
        }
        let m = &spec.model;
        let controller_model =
            solved.model.with_scaled_dynamics(m.mass_scale, m.inertia_scale, m.armature_scale);
        let effects = spec
            .effects()
            .iter()
            .map(|f| f.build(&solved.model).map_err(|reason| scenario.error(f.table(), reason)))
            .collect::<Result<_>>()?;
        Ok(Shared { goals, rig_move, controller_model, q0: initial.q, effects })
    }
}

/// One run's place on every axis.
struct Choice<'c> {
    law: &'c str,
    variant: String,
    law_settings: &'c LawSettings,
    model_rig: StereoRig,
    target: &'c Option<TargetSetup>,
    safety: &'c Option<Safety>,
}

/// The variant name of a run from its axes' names: `nominal` when none adds one.
fn variant_of(names: [&Option<String>; 4]) -> String {
    let names: Vec<&str> = names.into_iter().flatten().map(String::as_str).collect();
    if names.is_empty() {
        "nominal".to_string()
    } else {
        names.join("-")
    }
}

/// The runs of `laws` (in that order, then variants) as the scenario would plan them, whether
/// or not its own law list names them (`run --laws`). The order of the axes, outermost first:
/// law, camera model, law setting, target feed-forward, safety fields.
pub fn plan_laws(scenario: &Scenario, solved: &Solved, laws: &[String]) -> Result<Vec<RunSetup>> {
    let spec = &scenario.spec;
    let desired = solved.endpoint("desired").expect("solve gives a desired endpoint");
    let path = spec.target.as_ref().map(|t| TargetPath::new(t, &desired.base_from_marker));
    let shared = Shared::new(scenario, solved, path.as_ref())?;
    let cameras = camera_axis(scenario, solved);
    let targets = target_axis(spec.target.as_ref(), path.as_ref());
    let safeties = safety_axis(scenario, &solved.model)?;
    let mut runs = Vec::new();
    for law in laws {
        let settings = setting_axis(law, &spec.law_settings, &spec.law_variants);
        for (cam, model_rig) in &cameras {
            for (setting, law_settings) in &settings {
                for (target_name, target) in &targets {
                    for (safety_name, safety) in &safeties {
                        let variant = variant_of([cam, setting, target_name, safety_name]);
                        let choice =
                            Choice { law, variant, law_settings, model_rig: *model_rig, target, safety };
                        runs.push(run_setup(scenario, solved, &shared, choice));
                    }
                }
            }
        }
    }
    Ok(runs)
}

/// The run of one choice on every axis.
fn run_setup(scenario: &Scenario, solved: &Solved, shared: &Shared, c: Choice) -> RunSetup {
    let spec = &scenario.spec;
    RunSetup {
        law: c.law.to_string(),
        variant: c.variant,
        law_settings: c.law_settings.clone(),
        plant_model: solved.model.clone(),
        controller_model: shared.controller_model.clone(),
        plant: spec.plant,
        mount: solved.mount,
        true_rig: solved.rig,
        model_rig: c.model_rig,
        marker: solved.marker,
        q0: shared.q0,
        goals: shared.goals.clone(),
        timing: spec.timing.clone(),
        noise: spec.noise.clone(),
        sensing: spec.sensing.clone(),
        image_every: spec.record.image_stride(!spec.sensing.is_points()),
        faults: spec.faults.clone(),
        filter: spec.filter,
        controller: spec.controller.clone(),
        duration_s: spec.duration_s,
        stale_frames: 3,
        early_stop: None,
        target: c.target.clone(),
        safety: c.safety.clone(),
        calibration: CalibrationSetup::plan(&spec.calibration, &c.model_rig),
        rig_move: shared.rig_move,
        effects: shared.effects.clone(),
    }
}

/// Each goal's marker pose carried with the rig from `before` to `after` (the pose at which the
/// moved rig sees the goal's pixels): base_from_marker' = G·base_from_marker, G the rig's
/// motion in the base frame (base_from_left' · left_from_base).
fn move_goals(goals: &mut [Goal], before: &StereoRig, after: &StereoRig) {
    let pose = |c: &crate::vision::Camera| {
        let r = nalgebra::Rotation3::from_matrix_unchecked(c.rotation);
        nalgebra::Isometry3::from_parts(
            c.translation.into(),
            nalgebra::UnitQuaternion::from_rotation_matrix(&r),
        )
    };
    let g = pose(&after.left).inverse() * pose(&before.left);
    for goal in goals {
        goal.base_from_marker = g * goal.base_from_marker;
    }
}

/// For each run, the run it differs from only by the controller's camera error: the run of
/// the same law and law settings whose camera model is the true rig. None for a run whose
/// model is the truth itself (Test 2's `nominal`, every run of a scenario without camera
/// errors), or when no such run is among `runs`.
pub fn camera_error_references(runs: &[RunSetup]) -> Vec<Option<usize>> {
    runs.iter()
        .map(|run| {
            if run.model_rig == run.true_rig {
                return None;
            }
            runs.iter().position(|r| {
                r.law == run.law && r.law_settings == run.law_settings && r.model_rig == r.true_rig
            })
        })
        .collect()
}

/// The file stem of a run: `<law>` for the plain run, `<law>-<variant>` otherwise.
pub fn run_stem(law: &str, variant: &str) -> String {
    if variant == "nominal" {
        law.to_string()
    } else {
        format!("{law}-{variant}")
    }
}
