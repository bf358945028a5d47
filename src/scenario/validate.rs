//! Checks of a merged scenario that serde's types cannot express. Each failure names the
//! file, line and field.

use super::source::Scenario;
use super::spec::{CameraSpec, Quad};
use crate::error::Result;
use crate::laws::registry;
use crate::limits::{MAX_DURATION_S, MAX_PHYSICS_STEPS, MAX_RECORDED_SAMPLES, MULTIPLE_TOLERANCE};
use crate::metric_names::{is_claim_metric, CLAIM_METRICS};

/// Validate every field of a loaded scenario.
pub fn validate(s: &Scenario) -> Result<()> {
    let spec = &s.spec;
    positive(s, "duration_s", spec.duration_s)?;
    if spec.duration_s > MAX_DURATION_S {
        return Err(s.error(
            "duration_s",
            format!("{} s is longer than the {MAX_DURATION_S} s a run may last", spec.duration_s),
        ));
    }
    if let Some((entry, why)) = law_list_problem(&spec.laws) {
        return Err(s.error(&entry.map_or("laws".to_string(), |i| format!("laws.{i}")), why));
    }
    positive(s, "marker.side_m", spec.marker.side_m)?;
    camera(s, "rig.left", &spec.rig.left)?;
    camera(s, "rig.right", &spec.rig.right)?;
    quad(s, "table_px.initial", &spec.table_px.initial, &spec.rig.left)?;
    quad(s, "table_px.desired", &spec.table_px.desired, &spec.rig.left)?;
    timing(s)?;
    if !(spec.noise.sigma_px.is_finite() && spec.noise.sigma_px >= 0.0) {
        return Err(
            s.error("noise.sigma_px", format!("must be zero or positive, got {}", spec.noise.sigma_px))
        );
    }
    let (left, right) = (&spec.rig.left, &spec.rig.right);
    let image_side = left.width_px.min(left.height_px).min(right.width_px).min(right.height_px) as f64;
    if spec.noise.sigma_px >= image_side {
        return Err(s.error(
            "noise.sigma_px",
            format!(
                "{} px is not below the smaller image side ({image_side} px): every corner would \
                 land anywhere, leaving nothing to servo on",
                spec.noise.sigma_px
            ),
        ));
    }
    let f = &spec.faults;
    if !(f.frame_drop_probability.is_finite() && (0.0..=1.0).contains(&f.frame_drop_probability)) {
        return Err(s.error(
            "faults.frame_drop_probability",
            format!("must lie in [0, 1], got {}", f.frame_drop_probability),
        ));
    }
    if f.frame_drop_probability > 0.0 && f.drop_burst_frames == 0 {
        return Err(s.error("faults.drop_burst_frames", "must be at least 1 when frames are dropped"));
    }
    for (i, [a, b]) in f.occlusions_s.iter().enumerate() {
        if !(a.is_finite() && b.is_finite() && *a >= 0.0 && a < b) {
            return Err(s.error(
                &format!("faults.occlusions_s.{i}"),
                format!("[{a}, {b}] must be an interval with 0 ≤ from < to"),
            ));
        }
    }
    positive(s, "faults.max_hold_s", f.max_hold_s)?;
    if let Some(e) = &spec.camera_error {
        positive(s, "camera_error.focal_scale", e.focal_scale)?;
        positive(s, "camera_error.extrinsic_scale", e.extrinsic_scale)?;
        if e.variants.is_empty() {
            return Err(
                s.error("camera_error.variants", "the list is empty; use nominal, literal, consistent")
            );
        }
        for (i, v) in e.variants.iter().enumerate() {
            if e.variants[..i].contains(v) {
                return Err(s.error(&format!("camera_error.variants.{i}"), format!("{v:?} is listed twice")));
            }
        }
    }
    if let Err((field, reason)) = spec.controller.check() {
        return Err(s.error(&field, reason));
    }
    if let Some(Err((field, reason))) = spec.target.as_ref().map(|t| t.check()) {
        return Err(s.error(&field, reason));
    }
    if let Some(Err((field, reason))) = spec.safety.as_ref().map(|t| t.check()) {
        return Err(s.error(&field, reason));
    }
    let vc = &spec.law_settings.virtual_cameras;
    positive(s, "law_settings.virtual_cameras.f_beta_px", vc.f_beta_px)?;
    positive(s, "law_settings.virtual_cameras.lambda_m", vc.lambda_m)?;
    positive(s, "filter.measurement_sigma_px", spec.filter.measurement_sigma_px)?;
    if let Some(psd) = spec.filter.acceleration_psd {
        positive(s, "filter.acceleration_psd", psd)?;
    }
    positive(s, "convergence.tolerance_px", spec.convergence.tolerance_px)?;
    positive(s, "convergence.still_rad_s", spec.convergence.still_rad_s)?;
    positive(s, "convergence.settle_s", spec.convergence.settle_s)?;
    positive(s, "convergence.local_minimum_command_ratio", spec.convergence.local_minimum_command_ratio)?;
    positive(s, "convergence.local_minimum_decay_per_s", spec.convergence.local_minimum_decay_per_s)?;
    positive(s, "convergence.estimate_tolerance_deg", spec.convergence.estimate_tolerance_deg)?;
    positive(s, "convergence.estimate_tolerance_mm", spec.convergence.estimate_tolerance_mm)?;
    if spec.plant.solver_iterations == 0 || spec.plant.solver_iterations > 64 {
        return Err(s.error("plant.solver_iterations", "must be between 1 and 64"));
    }
    if !(spec.plant.friction_scale.is_finite() && spec.plant.friction_scale >= 0.0) {
        return Err(s.error("plant.friction_scale", "must be zero or positive"));
    }
    positive(s, "plant.saturation_limit_s", spec.plant.saturation_limit_s)?;
    if spec.plant.coriolis == crate::physics::Coriolis::Explicit
        && spec.plant.route == crate::physics::PlantRoute::Pipeline
    {
        return Err(s.error(
            "plant.coriolis",
            "\"explicit\" (the default) needs route = \"direct\"; the pipeline has only rapier's implicit term, so with route = \"pipeline\" set coriolis = \"implicit\"",
        ));
    }
    positive(s, "plant.coulomb_smoothing_rad_s", spec.plant.coulomb_smoothing_rad_s)?;
    if !(spec.plant.payload_kg.is_finite() && spec.plant.payload_kg >= 0.0) {
        return Err(
            s.error("plant.payload_kg", format!("must be zero or positive, got {}", spec.plant.payload_kg))
        );
    }
    positive(s, "model.mass_scale", spec.model.mass_scale)?;
    positive(s, "model.inertia_scale", spec.model.inertia_scale)?;
    positive(s, "model.armature_scale", spec.model.armature_scale)?;
    for (i, c) in spec.claims.iter().enumerate() {
        let field = format!("claims.{i}");
        if c.law != "all" && registry::entry(&c.law).is_none() {
            return Err(
                s.error(&format!("{field}.law"), format!("claim {:?}: unknown law {:?}", c.text, c.law))
            );
        }
        if !is_claim_metric(&c.metric) {
            return Err(s.error(
                &format!("{field}.metric"),
                format!(
                    "claim {:?}: unknown metric {:?}; known: {}",
                    c.text,
                    c.metric,
                    CLAIM_METRICS.join(", ")
                ),
            ));
        }
        let criteria = [
            c.equals.is_some(),
            c.not_equals.is_some(),
            c.below.is_some(),
            c.above.is_some(),
            c.above_factor_of.is_some(),
            c.below_factor_of.is_some(),
        ];
        if criteria.iter().filter(|x| **x).count() != 1 {
            return Err(s.error(
                &field,
                format!(
                    "claim {:?}: give exactly one of equals, not_equals, below, above, above_factor_of, \
                     below_factor_of",
                    c.text
                ),
            ));
        }
        for (name, rel) in [("above_factor_of", &c.above_factor_of), ("below_factor_of", &c.below_factor_of)]
        {
            let Some(rel) = rel else { continue };
            if registry::entry(&rel.law).is_none() {
                return Err(s.error(
                    &format!("{field}.{name}.law"),
                    format!("claim {:?}: unknown law {:?}", c.text, rel.law),
                ));
            }
            if !(rel.factor.is_finite() && rel.factor > 0.0) {
                return Err(s.error(
                    &format!("{field}.{name}.factor"),
                    format!("claim {:?}: the factor must be a positive number, got {}", c.text, rel.factor),
                ));
            }
        }
    }
    if let Err((field, reason)) =
        crate::calibration::spec::check(&spec.calibration, spec.rig_move.as_ref(), spec.duration_s)
    {
        return Err(s.error(&field, reason));
    }
    if let Some(c) = &spec.setpoint_change {
        if !(c.at_s.is_finite() && c.at_s > 0.0 && c.at_s < spec.duration_s) {
            return Err(s.error(
                "setpoint_change.at_s",
                format!("{} s must lie inside the run (0, duration_s = {} s)", c.at_s, spec.duration_s),
            ));
        }
    }
    Ok(())
}

/// The loop periods: each positive, no longer than the run, and a whole number of physics
/// steps, because the loop counts steps and would otherwise silently round the period.
fn timing(s: &Scenario) -> Result<()> {
    let (t, duration) = (&s.spec.timing, s.spec.duration_s);
    let dt = t.physics_dt_s;
    for (name, v) in [
        ("timing.physics_dt_s", dt),
        ("timing.control_dt_s", t.control_dt_s),
        ("timing.estimate_dt_s", t.estimate_dt_s),
        ("timing.camera_dt_s", t.camera_dt_s),
        ("timing.record_dt_s", t.record_dt_s),
    ] {
        positive(s, name, v)?;
        if v > duration {
            return Err(s.error(name, format!("period {v} s is longer than duration_s = {duration} s")));
        }
        if v < dt {
            return Err(s.error(
                name,
                format!("period {v} s is shorter than the physics step timing.physics_dt_s = {dt} s"),
            ));
        }
        whole_steps(s, name, v)?;
    }
    if !(t.latency_s.is_finite() && t.latency_s >= 0.0) {
        return Err(s.error("timing.latency_s", format!("must be zero or positive, got {}", t.latency_s)));
    }
    if t.latency_s >= duration {
        return Err(s.error(
            "timing.latency_s",
            format!("{} s is not shorter than duration_s = {duration} s: no frame would arrive", t.latency_s),
        ));
    }
    whole_steps(s, "timing.latency_s", t.latency_s)?;
    let steps = duration / dt;
    if steps > MAX_PHYSICS_STEPS {
        return Err(s.error(
            "timing.physics_dt_s",
            format!(
                "duration_s = {duration} s in steps of {dt} s is {steps:.3e} physics steps, more than \
                 the {MAX_PHYSICS_STEPS:.0e} a run may take"
            ),
        ));
    }
    whole_steps(s, "duration_s", duration)?;
    let samples = duration / t.record_dt_s;
    if samples > MAX_RECORDED_SAMPLES {
        return Err(s.error(
            "timing.record_dt_s",
            format!(
                "duration_s = {duration} s sampled every {} s is {samples:.3e} samples, more than the \
                 {MAX_RECORDED_SAMPLES:.0e} a run may record",
                t.record_dt_s
            ),
        ));
    }
    Ok(())
}

fn whole_steps(s: &Scenario, field: &str, v: f64) -> Result<()> {
    let dt = s.spec.timing.physics_dt_s;
    let ratio = v / dt;
    if (ratio - ratio.round()).abs() > MULTIPLE_TOLERANCE * ratio.max(1.0) {
        return Err(s.error(
            field,
            format!(
                "{v} s is {ratio} physics steps; it must be a whole multiple of timing.physics_dt_s = {dt} s \
                 (the loop would round it to {} s)",
                ratio.round() * dt
            ),
        ));
    }
    Ok(())
}

/// What is wrong with a list of law names, if anything: the entry at fault (0-based; None for
/// the list as a whole) and why, naming the known laws. Shared by the file's `laws` and `--laws`.
pub fn law_list_problem(laws: &[String]) -> Option<(Option<usize>, String)> {
    let known = registry::names().join(", ");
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

fn positive(s: &Scenario, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(s.error(field, format!("must be a positive number, got {v}")))
    }
}

fn camera(s: &Scenario, field: &str, c: &CameraSpec) -> Result<()> {
    positive(s, &format!("{field}.fx_px"), c.fx_px)?;
    positive(s, &format!("{field}.fy_px"), c.fy_px)?;
    if c.width_px == 0 || c.height_px == 0 {
        return Err(s.error(&format!("{field}.width_px"), "image size must be positive"));
    }
    if !(c.cx_px > 0.0 && c.cx_px < c.width_px as f64 && c.cy_px > 0.0 && c.cy_px < c.height_px as f64) {
        return Err(s.error(
            &format!("{field}.cx_px"),
            format!(
                "principal point ({}, {}) must lie inside the {}×{} image",
                c.cx_px, c.cy_px, c.width_px, c.height_px
            ),
        ));
    }
    let all = c.position_m.iter().chain(&c.look_at_m).chain(&c.up);
    if all.clone().any(|x| !x.is_finite()) {
        return Err(s.error(&format!("{field}.position_m"), "position_m, look_at_m and up must be finite"));
    }
    let p = nalgebra::Vector3::from(c.position_m);
    let view = nalgebra::Vector3::from(c.look_at_m) - p;
    if view.norm() < 1e-6 {
        return Err(s.error(&format!("{field}.look_at_m"), "look_at_m must differ from position_m"));
    }
    let up = nalgebra::Vector3::from(c.up);
    if up.norm() < 1e-9 || view.normalize().cross(&up.normalize()).norm() < 1e-3 {
        return Err(
            s.error(&format!("{field}.up"), "up must not be zero or parallel to the viewing direction")
        );
    }
    Ok(())
}

/// Twice the signed area (shoelace, v axis down: positive = clockwise on screen).
pub fn signed_area2(q: &Quad) -> f64 {
    (0..4).map(|i| q[i][0] * q[(i + 1) % 4][1] - q[(i + 1) % 4][0] * q[i][1]).sum()
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let orient =
        |p: [f64; 2], q: [f64; 2], r: [f64; 2]| (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
    let (o1, o2, o3, o4) = (orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

fn quad(s: &Scenario, field: &str, q: &Quad, cam: &CameraSpec) -> Result<()> {
    for (i, p) in q.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite())
            || p[0] < 0.0
            || p[1] < 0.0
            || p[0] >= cam.width_px as f64
            || p[1] >= cam.height_px as f64
        {
            return Err(s.error(
                field,
                format!(
                    "point {} ({}, {}) lies outside the {}×{} left image",
                    i + 1,
                    p[0],
                    p[1],
                    cam.width_px,
                    cam.height_px
                ),
            ));
        }
    }
    if segments_cross(q[0], q[1], q[2], q[3]) || segments_cross(q[1], q[2], q[3], q[0]) {
        return Err(s.error(
            field,
            "the quadrilateral 1-2-3-4 intersects itself; list the corners in order around it",
        ));
    }
    let area = signed_area2(q) / 2.0;
    if area.abs() < 4.0 {
        return Err(s.error(field, format!("the quadrilateral is degenerate (area {area:.2} px²)")));
    }
    if area < 0.0 {
        return Err(s.error(
            field,
            "corners 1→4 run counter-clockwise in the image, which shows the marker's back; \
             the marker's corners run clockwise seen from its front",
        ));
    }
    Ok(())
}
