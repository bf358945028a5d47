//! A solved scenario → the list of runs (law × camera-model variant × law-setting sweep).

use super::setup::{RunSetup, TargetSetup};
use super::trajectory::Goal;
use nalgebra::Vector2;

use crate::calibration::{CalibrationSetup, RigMove};
use crate::error::{Error, Result};
use crate::laws::registry::LawSettings;
use crate::safety::{Safety, SafetySpec};
use crate::scenario::solve::{model_rig, Endpoint, Solved};
use crate::scenario::spec::CameraModelVariant;
use crate::scenario::Scenario;
use crate::target::{TargetPath, TargetSpec};
use crate::vision::{observe, Marker, PixelNoise, StereoRig};

fn goal(from_t: f64, ep: &Endpoint) -> Goal {
    Goal {
        from_t,
        name: ep.name.clone(),
        base_from_marker: ep.base_from_marker,
        left_px: ep.left_px,
        right_px: ep.right_px,
    }
}

/// The goal of a target's runs: where its path ends, as the true rig sees it. An error
/// naming the segment when the path leaves either image (sampled every 50 ms).
fn target_goal(
    scenario: &Scenario,
    target: &TargetSpec,
    desired: &Endpoint,
    rig: &StereoRig,
    marker: &Marker,
) -> Result<Goal> {
    let path = TargetPath::new(target, &desired.base_from_marker);
    let all = |px: [Option<Vector2<f64>>; 4]| -> Option<[Vector2<f64>; 4]> {
        Some([px[0]?, px[1]?, px[2]?, px[3]?])
    };
    let in_view = |t: f64| {
        let seen = observe(rig, marker, &path.held_pose(t), &mut PixelNoise::none());
        all(seen.left).zip(all(seen.right))
    };
    let mut seg_start = target.start_s;
    for (i, seg) in target.segments.iter().enumerate() {
        let steps = (seg.duration_s / TARGET_CHECK_S).ceil() as usize;
        for k in 0..=steps {
            let t = (seg_start + k as f64 * TARGET_CHECK_S).min(seg_start + seg.duration_s);
            if in_view(t).is_none() {
                return Err(scenario.error(
                    &format!("target.segment.{i}"),
                    format!("the target leaves an image at t = {t:.2} s (a corner is out of the left or right image)"),
                ));
            }
        }
        seg_start += seg.duration_s;
    }
    let end = path.end_pose();
    let (left_px, right_px) = in_view(target.end_s())
        .ok_or_else(|| scenario.error("target", "the end of the target's path is not in both images"))?;
    Ok(Goal { from_t: 0.0, name: "target_end".into(), base_from_marker: end, left_px, right_px })
}

/// How often the target's path is checked to stay in view (s).
const TARGET_CHECK_S: f64 = 0.05;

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
    let mut goals = match (&spec.target, &spec.setpoint_change, solved.endpoint("intermediate")) {
        (Some(target), _, _) => vec![target_goal(scenario, target, desired, &solved.rig, &solved.marker)?],
        (None, Some(change), Some(mid)) => vec![goal(0.0, mid), goal(change.at_s, desired)],
        _ => vec![goal(0.0, desired)],
    };
    // A target's runs with and without feed-forward of its features' rate.
    let targets: Vec<(Option<&str>, Option<TargetSpec>)> = match &spec.target {
        None => vec![(None, None)],
        Some(t) if t.compare_without_feed_forward && t.feed_forward => vec![
            (None, Some(t.clone())),
            (Some("no_feed_forward"), Some(TargetSpec { feed_forward: false, ..t.clone() })),
        ],
        Some(t) => vec![(None, Some(t.clone()))],
    };
    // Safety fields, and the same constraints measured with the fields off.
    let safeties: Vec<(Option<&str>, Option<SafetySpec>)> = match &spec.safety {
        None => vec![(None, None)],
        Some(s) => {
            if let Err(Error::Config { field, reason, .. }) = Safety::new(s, &solved.model) {
                return Err(scenario.error(&field, reason));
            }
            let mut v = vec![(None, Some(s.clone()))];
            if s.compare_fields_off {
                v.push((Some("fields_off"), Some(s.fields_off())));
            }
            v
        }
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
            for (((setting, law_settings), (target_name, target)), (safety_name, safety)) in settings
                .iter()
                .flat_map(|s| targets.iter().map(move |t| (s, t)))
                .flat_map(|st| safeties.iter().map(move |f| (st, f)))
            {
                let names: Vec<&str> =
                    [cam.map(variant_name), setting.as_deref(), *target_name, *safety_name]
                        .into_iter()
                        .flatten()
                        .collect();
                let model_rig = model_rig(
                    &solved.rig,
                    spec.camera_error.as_ref(),
                    cam.unwrap_or(CameraModelVariant::Nominal),
                );
                let variant = if names.is_empty() { "nominal".to_string() } else { names.join("-") };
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
                    target: target
                        .clone()
                        .map(|spec| TargetSetup { spec, base_from_start: desired.base_from_marker }),
                    safety: safety.clone(),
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
