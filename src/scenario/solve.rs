//! From Table I pixels to the simulated world: the cameras of the rig, the marker pose of
//! each endpoint (planar PnP in the true left camera), its joint configuration (IK in the
//! scenario's branch), and its reprojection in both cameras.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector2};

use super::drives::DriveRow;
use super::source::Scenario;
use super::spec::{
    CameraErrorSpec, CameraModelVariant, CameraSpec, DesiredPoseChoice, Quad, RigSpec, SetpointChangeKind,
};
use crate::error::{Error, Result};
use crate::robot::{has_closed_form, solve_branch, solve_near, NumericIkOptions};
use crate::robot::{FixedFrame, JointVector, RobotModel, DOF};
use crate::vision::{
    border_margin, cam_from_base_looking_at, observe, pose_from_visp, solve_pnp_all, Camera, Marker, Mount,
    PixelNoise, RigMount, StereoObservation, StereoRig, LEFT_CAMERA_FRAME,
};

/// Two PnP solutions whose worst residuals differ by less than this fit "as well".
pub const PNP_AMBIGUITY_PX: f64 = 0.5;

/// The true camera described by a spec.
pub fn camera_from_spec(spec: &CameraSpec) -> Camera {
    let pose = cam_from_base_looking_at(&spec.position_m.into(), &spec.look_at_m.into(), &spec.up.into());
    let camera = Camera::from_pose(
        spec.fx_px,
        spec.fy_px,
        spec.cx_px,
        spec.cy_px,
        spec.width_px,
        spec.height_px,
        &pose,
    );
    Camera { distortion: spec.lens(), ..camera }
}

/// The controller's model rig `model` with the lenses the scenario gives the controller
/// (`controller_lens`); a camera without one keeps the lens it has (the true one).
pub fn with_controller_lenses(spec: &RigSpec, model: &StereoRig) -> StereoRig {
    let mut rig = *model;
    for (camera, spec) in [(&mut rig.left, &spec.left), (&mut rig.right, &spec.right)] {
        if let Some(lens) = spec.controller_lens {
            camera.distortion = lens;
        }
    }
    rig
}

/// The marker described by a spec: a square whose corner pattern is turned about the normal.
pub fn marker_from_spec(spec: &super::spec::MarkerSpec) -> Marker {
    let mut m = Marker::square(spec.side_m);
    let turn = Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), spec.corner_layout_deg.to_radians());
    m.corners = m.corners.map(|c| turn * c);
    m
}

/// The true stereo rig.
pub fn rig_from_spec(spec: &RigSpec) -> StereoRig {
    StereoRig::stereo(camera_from_spec(&spec.left), camera_from_spec(&spec.right))
}

/// The controller's model of one camera under a variant of the calibration error.
pub fn model_camera(truth: &Camera, error: &CameraErrorSpec, variant: CameraModelVariant) -> Camera {
    let mut c = *truth;
    if variant == CameraModelVariant::Nominal {
        return c;
    }
    c.fx *= error.focal_scale;
    c.fy *= error.focal_scale;
    match variant {
        CameraModelVariant::Nominal => {}
        CameraModelVariant::Literal => {
            c.rotation *= error.extrinsic_scale;
            c.translation *= error.extrinsic_scale;
        }
        CameraModelVariant::Consistent => {
            let r = Rotation3::from_matrix(&truth.rotation);
            let scaled = Rotation3::from_scaled_axis(r.scaled_axis() * error.extrinsic_scale);
            c.rotation = scaled.into_inner();
            c.translation *= error.extrinsic_scale;
        }
    }
    c
}

/// The controller's model of the rig under the paper's eq. 3: the error is in the *left
/// camera to base* transform, T̂_c^b = s_T·T_c^b (and f̂ = s_f·f in both cameras); the stereo
/// pair's own calibration, the right camera relative to the left, is untouched, so the right
/// model camera moves rigidly with the left one (same baseline, same relative rotation).
pub fn model_rig(
    truth: &StereoRig,
    error: Option<&CameraErrorSpec>,
    variant: CameraModelVariant,
) -> StereoRig {
    let Some(e) = error.filter(|_| variant != CameraModelVariant::Nominal) else {
        return *truth;
    };
    let left = model_camera(&truth.left, e, variant);
    // x_r = R_rl x_l + t_rl with R_rl = R_r R_lᵀ, t_rl = t_r − R_rl t_l (true rig), applied
    // to the model's x_l = R̂_l x_b + t̂_l (R̂_l need not be a rotation: the literal variant).
    let r_rl = truth.right.rotation * truth.left.rotation.transpose();
    let t_rl = truth.right.translation - r_rl * truth.left.translation;
    let mut right = truth.right;
    right.fx *= e.focal_scale;
    right.fy *= e.focal_scale;
    right.rotation = r_rl * left.rotation;
    right.translation = r_rl * left.translation + t_rl;
    StereoRig::stereo(left, right)
}

/// One solved endpoint of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Endpoint {
    /// `initial`, `desired`, or `intermediate` (Test 4: desired position, initial orientation).
    pub name: String,
    /// Joint configuration (rad).
    pub q: JointVector,
    /// The pose of the arm's moving frame in the base frame: the marker's (eye-to-hand) or
    /// the left camera's (eye-in-hand).
    pub base_from_marker: Isometry3<f64>,
    /// The pose's corners in the true left camera (px).
    pub left_px: [Vector2<f64>; 4],
    /// The pose's corners in the true right camera (px).
    pub right_px: [Vector2<f64>; 4],
    /// The file's pixels (None for a derived endpoint).
    pub table_px: Option<Quad>,
    /// Max over the 8 coordinates of |left_px − table_px| (px).
    pub max_reprojection_error_px: f64,
    /// Smallest distance of any corner to any image border, both cameras (px).
    pub min_border_margin_px: f64,
    /// How the PnP ambiguity was resolved, in words.
    pub pnp_choice: String,
}

impl Endpoint {
    /// The noise-free stereo observation of this endpoint.
    pub fn observation(&self) -> StereoObservation {
        StereoObservation { left: self.left_px.map(Some), right: self.right_px.map(Some) }
    }
}

/// A scenario with every endpoint solved.
#[derive(Debug, Clone)]
pub struct Solved {
    /// The true rig, in the rig's frame: the base (eye-to-hand) or the left camera
    /// (eye-in-hand, the left camera at the origin).
    pub rig: StereoRig,
    /// Where the rig is carried, and the fixed marker's pose when it is the rig that moves.
    pub mount: RigMount,
    /// The marker.
    pub marker: Marker,
    /// The robot model (from the scenario's URDF); eye-in-hand, its fixed frames are the
    /// URDF's less `marker`, plus the left camera ([`LEFT_CAMERA_FRAME`]).
    pub model: RobotModel,
    /// Endpoints: initial, desired, then any derived ones.
    pub endpoints: Vec<Endpoint>,
    /// Every joint's drive data as the run uses it, and where each value came from (the URDF,
    /// `[robot.drives]`, or a default).
    pub drives: Vec<DriveRow>,
}

impl Solved {
    /// The endpoint called `name`.
    pub fn endpoint(&self, name: &str) -> Option<&Endpoint> {
        self.endpoints.iter().find(|e| e.name == name)
    }
}

/// What solving an endpoint needs.
struct World<'a> {
    scenario: &'a Scenario,
    rig: &'a StereoRig,
    mount: &'a RigMount,
    marker: &'a Marker,
    model: &'a RobotModel,
    /// IK picks the 2π copies of joints 4 and 6 nearest this configuration.
    reference: JointVector,
}

fn endpoint_from_pose(
    w: &World,
    name: &str,
    field: &str,
    base_from_marker: Isometry3<f64>,
) -> Result<Endpoint> {
    let (scenario, solved_rig, marker, model) = (w.scenario, w.rig, w.marker, w.model);
    let body = w.mount.body_frame();
    let frame = model.chain_frame(body).ok_or_else(|| Error::Urdf {
        path: scenario.urdf_path.clone(),
        element: format!("link {body}"),
        reason: format!("missing: the {body} frame is required"),
    })?;
    let robot = &scenario.spec.robot;
    let q = match robot.reference_posture_deg {
        Some(_) => solve_near(model, &frame, &base_from_marker, &w.reference, &NumericIkOptions::default()),
        None => solve_branch(model, &frame, &base_from_marker, robot.ik_branch, &w.reference),
    }
    .map_err(|e| scenario.error(field, format!("{name} endpoint: {e}")))?;
    let seen = w.mount.rig_from_marker(&base_from_marker);
    let obs = observe(solved_rig, marker, &seen, &mut PixelNoise::none());
    for (side, cam, px) in [("left", &solved_rig.left, &obs.left), ("right", &solved_rig.right, &obs.right)] {
        if let Some(i) = px.iter().position(Option::is_none) {
            return Err(scenario.error(
                field,
                format!("{name} endpoint: corner {} is not visible in the {side} camera", i + 1),
            ));
        }
        let _ = cam;
    }
    // Every corner is seen here (checked above), so the unseen-corner value never shows.
    let (l, r) = (&solved_rig.left, &solved_rig.right);
    let margin = border_margin(l.width as f64, l.height as f64, &obs.left).min(border_margin(
        r.width as f64,
        r.height as f64,
        &obs.right,
    ));
    Ok(Endpoint {
        name: name.to_string(),
        q,
        base_from_marker,
        left_px: obs.left.map(|p| p.expect("checked visible")),
        right_px: obs.right.map(|p| p.expect("checked visible")),
        table_px: None,
        max_reprojection_error_px: 0.0,
        min_border_margin_px: margin,
        pnp_choice: String::new(),
    })
}

/// The camera's pose in the frame its extrinsics are given in (the base, the rig's or the
/// flange's): the inverse of its `[R | t]`, with R taken as a rotation.
fn frame_from_camera(camera: &Camera) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(-(camera.rotation.transpose() * camera.translation)),
        UnitQuaternion::from_matrix(&camera.rotation.transpose()),
    )
}

/// Solve one Table I quadrilateral: every PnP pose that fits as well as the best, the first
/// (by residual, then by nearness in rotation to `prefer_near`) that is reachable and seen
/// by both cameras.
fn endpoint_from_pixels(
    w: &World,
    name: &str,
    field: &str,
    table: &Quad,
    prefer_near: Option<&UnitQuaternion<f64>>,
) -> Result<Endpoint> {
    let (scenario, rig, marker) = (w.scenario, w.rig, w.marker);
    let pixels = table.map(|p| Some(Vector2::new(p[0], p[1])));
    let solutions = solve_pnp_all(&rig.left, marker, &pixels)
        .map_err(|e| scenario.error(field, format!("{name}: {e}")))?;
    let best = solutions.first().map(|s| s.max_px).unwrap_or(f64::INFINITY);
    let rig_from_left = frame_from_camera(&rig.left);
    let mut candidates: Vec<_> = solutions
        .iter()
        .filter(|s| s.max_px <= best + PNP_AMBIGUITY_PX)
        .map(|s| (s, w.mount.base_from_body(&(rig_from_left * s.cam_from_marker))))
        .collect();
    if let Some(near) = prefer_near {
        candidates.sort_by(|a, b| a.1.rotation.angle_to(near).total_cmp(&b.1.rotation.angle_to(near)));
        if scenario.spec.table_px.desired_pose == DesiredPoseChoice::Alternative {
            candidates.reverse();
        }
    }
    let mut last_err = None;
    for (k, (sol, pose)) in candidates.iter().enumerate() {
        match endpoint_from_pose(w, name, field, *pose) {
            Ok(mut ep) => {
                ep.table_px = Some(*table);
                ep.max_reprojection_error_px = ep
                    .left_px
                    .iter()
                    .zip(table)
                    .map(|(p, t)| (p.x - t[0]).abs().max((p.y - t[1]).abs()))
                    .fold(0.0, f64::max);
                ep.pnp_choice = format!(
                    "{} PnP pose(s) fit within {PNP_AMBIGUITY_PX} px of the best; took #{} (max residual {:.3} px{})",
                    candidates.len(),
                    k + 1,
                    sol.max_px,
                    match (prefer_near.is_some(), scenario.spec.table_px.desired_pose) {
                        (false, _) => ", ordered by residual",
                        (true, DesiredPoseChoice::NearestToInitial) => ", ordered by rotation nearest the initial pose",
                        (true, DesiredPoseChoice::Alternative) => ", ordered by rotation farthest from the initial pose",
                    }
                );
                return Ok(ep);
            }
            Err(e) => last_err = Some(e),
        }
    }
    Err(last_err.unwrap_or_else(|| scenario.error(field, format!("{name}: PnP found no pose"))))
}

/// Solve every endpoint of a scenario.
pub fn solve(scenario: &Scenario) -> Result<Solved> {
    let mut model = RobotModel::from_urdf_file(&scenario.urdf_path).map_err(|e| {
        let cached = scenario.urdf_path.components().any(|c| c.as_os_str() == "robots");
        let hint = if cached && !scenario.urdf_path.exists() {
            " (the arms beyond the TX90 are copied there by scripts/robots.sh VENV: docs/robots.md)"
        } else {
            ""
        };
        scenario.error("robot.urdf", format!("{e}{hint}"))
    })?;
    if model.dof() != DOF {
        return Err(scenario.error(
            "robot.urdf",
            format!(
                "{}: the chain has {} joints; a run's controller and laws are six-joint yet, so only \
                 `vs6d-sim robot --urdf` reads this arm (docs/robots.md)",
                scenario.urdf_path.display(),
                model.dof()
            ),
        ));
    }
    let drives = super::drives::apply(scenario, &mut model)?;
    let (rig, mount) = mounted_rig(scenario, &mut model)?;
    attach_marker_frame(scenario, &mut model)?;
    if scenario.spec.safety.is_some() && !has_closed_form(&model) {
        return Err(scenario.error(
            "safety",
            "the safety capsules are the TX90's (src/safety/capsules.rs); an arm that is not TX90-shaped has none yet",
        ));
    }
    let marker = marker_from_spec(&scenario.spec.marker);
    let t = &scenario.spec.table_px;
    let w = World {
        scenario,
        rig: &rig,
        mount: &mount,
        marker: &marker,
        model: &model,
        reference: ik_reference(scenario, &model)?,
    };
    let initial = endpoint_from_pixels(&w, "initial", "table_px.initial", &t.initial, None)?;
    // Later endpoints stay near the start in joints 4 and 6.
    let w = World { reference: initial.q, ..w };
    let desired = endpoint_from_pixels(
        &w,
        "desired",
        "table_px.desired",
        &t.desired,
        Some(&initial.base_from_marker.rotation),
    )?;
    let mut endpoints = vec![initial, desired];
    if let Some(change) = &scenario.spec.setpoint_change {
        match change.kind {
            SetpointChangeKind::OrientationOnly => {
                let pose = Isometry3::from_parts(
                    endpoints[1].base_from_marker.translation,
                    endpoints[0].base_from_marker.rotation,
                );
                let ep =
                    endpoint_from_pose(&w, "intermediate", "setpoint_change", pose).map_err(|e| match e {
                        Error::Scenario { file, line, field, reason } => Error::Scenario {
                            file,
                            line,
                            field,
                            reason: format!(
                            "{reason} (the goal before the change: the desired position with the initial \
                             orientation)"
                        ),
                        },
                        other => other,
                    })?;
                endpoints.push(ep);
            }
        }
    }
    Ok(Solved { rig, mount, marker, model, endpoints, drives })
}

/// `[robot] marker_frame`: the marker becomes a fixed frame of `model` on the named link,
/// replacing the URDF's `marker` link if it has one.
fn attach_marker_frame(scenario: &Scenario, model: &mut RobotModel) -> Result<()> {
    let Some(spec) = &scenario.spec.robot.marker_frame else {
        return Ok(());
    };
    let parent = model.chain_frame(&spec.parent).ok_or_else(|| {
        scenario.error(
            "robot.marker_frame.parent",
            format!("no link {:?} on the chain; its links: {}", spec.parent, model.chain_links().join(", ")),
        )
    })?;
    model.frames.retain(|f| f.name != "marker");
    model.frames.push(FixedFrame {
        name: "marker".to_string(),
        link: parent.link,
        link_from_frame: parent.link_from_frame * pose_from_visp(&spec.parent_from_marker),
    });
    Ok(())
}

/// The joints the first endpoint's IK solution is chosen nearest: `[robot]
/// reference_posture_deg`, or zeros for the TX90's named branches. An arm without the closed
/// form needs the posture.
fn ik_reference(scenario: &Scenario, model: &RobotModel) -> Result<JointVector> {
    match scenario.spec.robot.reference_posture_deg {
        Some(deg) => Ok(JointVector::from_iterator(deg.iter().map(|d| d.to_radians()))),
        None if has_closed_form(model) => Ok(JointVector::zeros()),
        None => Err(scenario.error(
            "robot.reference_posture_deg",
            "required: this arm has no closed-form IK (it is not TX90-shaped), so every endpoint is \
             solved numerically, nearest a reference posture (6 joint angles, deg)",
        )),
    }
}

/// The true rig in its own frame and the resolved mount. Eye-to-hand: the rig as the file
/// poses it, in the base frame. Eye-in-hand: the file poses the cameras in the flange frame;
/// the left camera becomes a fixed frame of `model` ([`LEFT_CAMERA_FRAME`], on the flange's
/// link), the URDF's `marker` frame leaves it (the marker is on the table), and the rig is
/// returned in the left camera's frame.
fn mounted_rig(scenario: &Scenario, model: &mut RobotModel) -> Result<(StereoRig, RigMount)> {
    let spec = &scenario.spec;
    let rig = rig_from_spec(&spec.rig);
    let (Mount::EyeInHand, Some(marker_pose)) = (spec.rig.mount, spec.marker.base_from_marker) else {
        return Ok((rig, RigMount::EyeToHand));
    };
    let flange = model.chain_frame("flange").ok_or_else(|| Error::Urdf {
        path: scenario.urdf_path.clone(),
        element: "link flange".into(),
        reason: "missing: an eye-in-hand rig is posed in the flange frame".into(),
    })?;
    let flange_from_left = frame_from_camera(&rig.left);
    model.frames.retain(|f| f.name != "marker" && f.name != LEFT_CAMERA_FRAME);
    model.frames.push(FixedFrame {
        name: LEFT_CAMERA_FRAME.to_string(),
        link: flange.link,
        link_from_frame: flange.link_from_frame * flange_from_left,
    });
    let mount = RigMount::EyeInHand { base_from_marker: pose_from_visp(&marker_pose) };
    Ok((crate::calibration::stereo_in_left(&rig), mount))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    fn rig() -> StereoRig {
        let cam = |x: f64| {
            let pose = cam_from_base_looking_at(
                &Vector3::new(x, -1.2, 0.6),
                &Vector3::new(0.5, 0.0, 0.7),
                &Vector3::z(),
            );
            Camera::from_pose(600.0, 600.0, 320.0, 240.0, 640, 480, &pose)
        };
        StereoRig::stereo(cam(0.3), cam(0.6))
    }

    /// The right camera relative to the left: (R_r R̂_lᵀ… as matrices) x_r = A x_l + b.
    fn relative(rig: &StereoRig) -> (Matrix3<f64>, Vector3<f64>) {
        let inv = rig.left.rotation.try_inverse().unwrap();
        let a = rig.right.rotation * inv;
        (a, rig.right.translation - a * rig.left.translation)
    }

    #[test]
    fn the_error_moves_the_left_camera_and_the_right_rigidly_with_it() {
        let truth = rig();
        let error = CameraErrorSpec {
            focal_scale: 1.1,
            extrinsic_scale: 1.1,
            variants: vec![CameraModelVariant::Literal, CameraModelVariant::Consistent],
        };
        assert_eq!(model_rig(&truth, Some(&error), CameraModelVariant::Nominal), truth);
        let (a0, b0) = relative(&truth);
        for variant in [CameraModelVariant::Literal, CameraModelVariant::Consistent] {
            let model = model_rig(&truth, Some(&error), variant);
            assert_eq!(model.left, model_camera(&truth.left, &error, variant));
            assert!((model.right.fx - 1.1 * truth.right.fx).abs() < 1e-12);
            let (a, b) = relative(&model);
            assert!((a - a0).norm() < 1e-12 && (b - b0).norm() < 1e-12, "{variant:?}: the stereo pair moved");
            assert!((model.right.translation - truth.right.translation).norm() > 1e-3, "{variant:?}");
        }
    }

    #[test]
    fn the_literal_model_keeps_the_left_centre_and_the_stereo_geometry() {
        // Test 2's literal model (every entry of [R|t] × 1.1, the stereo calibration kept):
        // unrotated, the same optical centre, and the same stereo geometry.
        use crate::calibration::{left_camera_error, stereo_in_left};
        use crate::scenario::spec::{CameraErrorSpec, CameraModelVariant};
        let rig = crate::vision::tests::test_rig();
        let error = CameraErrorSpec { focal_scale: 1.0, extrinsic_scale: 1.1, variants: Vec::new() };
        let literal = model_rig(&rig, Some(&error), CameraModelVariant::Literal);
        assert!((literal.left.rotation - rig.left.rotation * 1.1).amax() < 1e-15);
        let (deg, mm) = left_camera_error(&literal, &rig);
        assert!(deg < 1e-6 && mm < 1e-9, "{deg}° {mm} mm");
        let local = stereo_in_left(&literal);
        let p = Vector3::new(0.1, -0.05, 0.2);
        let in_left = rig.left.to_camera(&p);
        assert!((local.right.rotation - rig.right.rotation * rig.left.rotation.transpose()).amax() < 1e-12);
        assert!((local.right.to_camera(&in_left) - rig.right.to_camera(&p)).norm() < 1e-12);
    }
}
