//! A solved scenario → the list of runs (law × camera-model variant × law-setting sweep).

use super::setup::RunSetup;
use super::trajectory::Goal;
use crate::calibration::{CalibrationSetup, RigMove};
use crate::error::Result;
use crate::laws::registry::LawSettings;
use crate::scenario::solve::{model_rig, Endpoint, Solved};
use crate::scenario::spec::CameraModelVariant;
use crate::scenario::Scenario;

fn goal(from_t: f64, ep: &Endpoint) -> Goal {
    Goal {
        from_t,
        name: ep.name.clone(),
        base_from_marker: ep.base_from_marker,
        left_px: ep.left_px,
        right_px: ep.right_px,
    }
}

fn variant_name(v: CameraModelVariant) -> &'static str {
    match v {
        CameraModelVariant::Nominal => "nominal",
        CameraModelVariant::Literal => "literal",
        CameraModelVariant::Consistent => "consistent",
    }
}

fn setting_name<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v).ok().and_then(|j| j.as_str().map(str::to_string)).unwrap_or_default()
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

/// The runs of `laws` (in that order, then variants) as the scenario would plan them, whether
/// or not its own law list names them (`run --laws`).
pub fn plan_laws(scenario: &Scenario, solved: &Solved, laws: &[String]) -> Result<Vec<RunSetup>> {
    let spec = &scenario.spec;
    let initial = solved.endpoint("initial").expect("solve gives an initial endpoint");
    let desired = solved.endpoint("desired").expect("solve gives a desired endpoint");
    let mut goals = match (&spec.setpoint_change, solved.endpoint("intermediate")) {
        (Some(change), Some(mid)) => vec![goal(0.0, mid), goal(change.at_s, desired)],
        _ => vec![goal(0.0, desired)],
    };
    let rig_move = spec.rig_move.as_ref().map(|m| RigMove::plan(m, &solved.rig));
    if let Some(m) = &rig_move {
        // The goal is its pixels: after the move they are seen with the marker where the
        // moved cameras see it there, so the metrics measure against that pose.
        move_goals(&mut goals, &solved.rig, &m.rig);
    }
    let camera_variants: Vec<Option<CameraModelVariant>> = match &spec.camera_error {
        Some(e) => e.variants.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    let mut runs = Vec::new();
    for law in laws {
        let mut settings: Vec<(Option<String>, LawSettings)> = vec![(None, spec.law_settings.clone())];
        if law == "ibvs" {
            for i in &spec.law_variants.ibvs_interaction {
                if *i != spec.law_settings.ibvs_interaction {
                    settings.push((
                        Some(setting_name(i)),
                        LawSettings { ibvs_interaction: *i, ..spec.law_settings.clone() },
                    ));
                }
            }
        }
        if law == "2.5dvs" {
            for r in &spec.law_variants.dvs25_reference {
                if *r != spec.law_settings.dvs25_reference {
                    settings.push((
                        Some(setting_name(r)),
                        LawSettings { dvs25_reference: *r, ..spec.law_settings.clone() },
                    ));
                }
            }
        }
        for cam in &camera_variants {
            for (setting, law_settings) in &settings {
                let model_rig = model_rig(
                    &solved.rig,
                    spec.camera_error.as_ref(),
                    cam.unwrap_or(CameraModelVariant::Nominal),
                );
                let variant = match (cam, setting) {
                    (Some(c), Some(s)) => format!("{}-{s}", variant_name(*c)),
                    (Some(c), None) => variant_name(*c).to_string(),
                    (None, Some(s)) => s.clone(),
                    (None, None) => "nominal".to_string(),
                };
                runs.push(RunSetup {
                    law: law.clone(),
                    variant,
                    law_settings: law_settings.clone(),
                    plant_model: solved.model.clone(),
                    controller_model: solved.model.with_scaled_dynamics(
                        spec.model.mass_scale,
                        spec.model.inertia_scale,
                        spec.model.armature_scale,
                    ),
                    plant: spec.plant,
                    true_rig: solved.rig,
                    model_rig,
                    marker: solved.marker,
                    q0: initial.q,
                    goals: goals.clone(),
                    timing: spec.timing.clone(),
                    noise: spec.noise.clone(),
                    faults: spec.faults.clone(),
                    filter: spec.filter,
                    controller: spec.controller.clone(),
                    duration_s: spec.duration_s,
                    stale_frames: 3,
                    early_stop: None,
                    calibration: CalibrationSetup::plan(&spec.calibration, &model_rig),
                    rig_move,
                });
            }
        }
    }
    Ok(runs)
}

/// Each goal's marker pose carried with the rig from `before` to `after` (the pose at which the
/// moved rig sees the goal's pixels): base_from_marker' = G·base_from_marker, G the rig's
/// motion in the base frame (base_from_left' · left_from_base).
fn move_goals(goals: &mut [Goal], before: &crate::vision::StereoRig, after: &crate::vision::StereoRig) {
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
