//! Checks of a merged scenario that serde's types cannot express: a list of each table's own
//! `check()`, in the order a file is read. The first failure names the file, line and field.

use super::field_check::{fail, non_negative, positive, FieldCheck};
use super::source::Scenario;
use super::spec::ScenarioSpec;
use crate::effect::EffectSpec;
use crate::error::Result;
use crate::laws::registry;
use crate::limits::MAX_DURATION_S;
use crate::metric_names::is_claim_metric;

/// Validate every field of a loaded scenario.
pub fn validate(s: &Scenario) -> Result<()> {
    check(&s.spec).map_err(|(field, reason)| s.error(&field, reason))
}

/// Every table of `spec`, the first failure first.
/// World effects' metric names must be new: not a claim metric (every field of the run line
/// a claim may test, and the derived ones) and not another effect's.
fn effect_metric_names(effects: &[&dyn EffectSpec], names: &[&str]) -> FieldCheck {
    for (i, name) in names.iter().enumerate() {
        if is_claim_metric(name) || names[..i].contains(name) {
            let table = effects.iter().find(|f| f.metric_names().contains(name)).map_or("", |f| f.table());
            return fail(table, format!("its metric {name:?} is already a metric of the run"));
        }
    }
    Ok(())
}

fn check(spec: &ScenarioSpec) -> FieldCheck {
    duration(spec.duration_s)?;
    if let Some((entry, why)) = law_list_problem(&spec.laws) {
        return fail(&entry.map_or("laws".to_string(), |i| format!("laws.{i}")), why);
    }
    spec.robot.check(spec.rig.mount)?;
    spec.marker.check(spec.rig.mount)?;
    spec.rig.check()?;
    eye_in_hand(spec)?;
    spec.table_px.check(&spec.rig.left)?;
    spec.timing.check(spec.duration_s)?;
    spec.noise.check(&spec.rig)?;
    spec.faults.check()?;
    spec.sensing.check(spec.marker.side_m)?;
    if !spec.sensing.is_points() && spec.noise.sigma_px > 0.0 {
        return crate::field_check::fail(
            "noise.sigma_px",
            "applies to points mode; in images mode the noise is the image's (sensing.full_well_e, sensing.read_noise_dn)",
        );
    }
    spec.record.check(!spec.sensing.is_points())?;
    spec.camera_error.as_ref().map_or(Ok(()), |e| e.check())?;
    spec.controller.check()?;
    spec.target.as_ref().map_or(Ok(()), |t| t.check())?;
    spec.safety.as_ref().map_or(Ok(()), |t| t.check())?;
    law_settings_and_filter(spec)?;
    spec.convergence.check()?;
    plant(&spec.plant)?;
    spec.model.check()?;
    let effects = spec.effects();
    for f in &effects {
        f.check(spec.duration_s)?;
    }
    let effect_metrics = spec.effect_metric_names();
    effect_metric_names(&effects, &effect_metrics)?;
    for (i, c) in spec.claims.iter().enumerate() {
        c.check(i, &effect_metrics)?;
    }
    crate::calibration::check(&spec.calibration, spec.rig_move.as_ref(), spec.duration_s)?;
    spec.setpoint_change.as_ref().map_or(Ok(()), |c| c.check(spec.duration_s))
}

/// What an eye-in-hand arm does not have yet: the tables that act on or measure the marker
/// on the flange, or the rig fixed in the base frame, are refused by name.
fn eye_in_hand(spec: &ScenarioSpec) -> FieldCheck {
    if spec.rig.mount != crate::vision::Mount::EyeInHand {
        return Ok(());
    }
    let why = |what: &str| {
        format!("{what} is not available with rig.mount = \"eye_in_hand\" (the rig rides on the flange, the marker is fixed)")
    };
    let refused: [(&str, bool, &str); 7] = [
        ("camera_error", spec.camera_error.is_some(), "a camera error in the base frame (eq. 3)"),
        ("target", spec.target.is_some(), "a moving target"),
        ("safety", spec.safety.is_some(), "the safety fields (their capsules include the marker plate)"),
        (
            "calibration.online",
            spec.calibration.online,
            "the online estimate of the left camera in the base frame",
        ),
        ("rig_move", spec.rig_move.is_some(), "a move of the rig in the base frame"),
        ("disturbance", spec.disturbance.is_some(), "a force pushing the marker"),
        ("plant.payload_kg", spec.plant.payload_kg > 0.0, "a payload on the marker frame"),
    ];
    match refused.iter().find(|(_, present, _)| *present) {
        Some((field, _, what)) => fail(field, why(what)),
        None => Ok(()),
    }
}

/// A positive duration no longer than a run may last.
fn duration(duration_s: f64) -> FieldCheck {
    positive("duration_s", duration_s)?;
    if duration_s > MAX_DURATION_S {
        return fail(
            "duration_s",
            format!("{duration_s} s is longer than the {MAX_DURATION_S} s a run may last"),
        );
    }
    Ok(())
}

/// The virtual cameras' scales and the effect filter's noise: positive (tables of `laws`
/// and `control`, checked here for what a scenario sets in them).
fn law_settings_and_filter(spec: &ScenarioSpec) -> FieldCheck {
    let vc = &spec.law_settings.virtual_cameras;
    positive("law_settings.virtual_cameras.f_beta_px", vc.f_beta_px)?;
    positive("law_settings.virtual_cameras.lambda_m", vc.lambda_m)?;
    positive("filter.measurement_sigma_px", spec.filter.measurement_sigma_px)?;
    spec.filter.acceleration_psd.map_or(Ok(()), |psd| positive("filter.acceleration_psd", psd))
}

/// The plant's settings (a table of `physics`, checked here for what a scenario sets in it).
fn plant(plant: &crate::physics::PlantConfig) -> FieldCheck {
    if plant.solver_iterations == 0 || plant.solver_iterations > 64 {
        return fail("plant.solver_iterations", "must be between 1 and 64");
    }
    if !(plant.friction_scale.is_finite() && plant.friction_scale >= 0.0) {
        return fail("plant.friction_scale", "must be zero or positive");
    }
    positive("plant.saturation_limit_s", plant.saturation_limit_s)?;
    if plant.coriolis == crate::physics::Coriolis::Explicit
        && plant.route == crate::physics::PlantRoute::Pipeline
    {
        return fail(
            "plant.coriolis",
            "\"explicit\" (the default) needs route = \"direct\"; the pipeline has only rapier's implicit term, so with route = \"pipeline\" set coriolis = \"implicit\"",
        );
    }
    positive("plant.coulomb_smoothing_rad_s", plant.coulomb_smoothing_rad_s)?;
    non_negative("plant.payload_kg", plant.payload_kg)
}

/// What is wrong with a list of law names, if anything: the entry at fault (0-based; None for
/// the list as a whole) and why, naming the known laws. Shared by the file's `laws` and `--laws`.
pub fn law_list_problem(laws: &[String]) -> Option<(Option<usize>, String)> {
    let known = registry::known_list();
    if laws.is_empty() {
        return Some((None, format!("the list is empty; name at least one of {known}")));
    }
    for (i, law) in laws.iter().enumerate() {
        if registry::entry(law).is_none() {
            return Some((Some(i), format!("unknown law {law:?}; known: {known}")));
        }
        if laws[..i].contains(law) {
            return Some((Some(i), format!("law {law:?} is listed twice; known: {known}")));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// An effect that reports `names`.
    #[derive(Debug)]
    struct Names(&'static [&'static str]);

    impl EffectSpec for Names {
        fn table(&self) -> &'static str {
            "names"
        }
        fn check(&self, _: f64) -> FieldCheck {
            Ok(())
        }
        fn metric_names(&self) -> &'static [&'static str] {
            self.0
        }
        fn build(
            &self,
            _: &crate::robot::RobotModel,
        ) -> std::result::Result<Arc<dyn crate::effect::Effect>, String> {
            Err("not built here".into())
        }
    }

    #[test]
    fn a_feature_metric_name_must_be_new() {
        let check = |names: &'static [&'static str]| {
            let f = Names(names);
            effect_metric_names(&[&f], names)
        };
        assert_eq!(check(&["pushed_px", "pulled_px"]), Ok(()));
        let (field, why) = check(&["final_error_px"]).unwrap_err();
        assert_eq!(field, "names");
        assert!(why.contains("\"final_error_px\" is already a metric"), "{why}");
        assert!(check(&["pushed_px", "pushed_px"]).is_err());
    }
}
