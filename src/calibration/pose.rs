//! Camera poses moved about in the base frame, and the stereo rig rebuilt around an estimate of
//! its left camera.
//!
//! A camera's extrinsics are eq. (3)'s X_cam = R·X_b + t (`Camera::rotation`,
//! `Camera::translation`); R need not be orthonormal (Test 2's literal model), so nothing here
//! inverts it as a rotation.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::vision::{Camera, StereoRig};

/// A rigid motion G of things in the base frame: a point x goes to G·x.
pub type BaseMotion = Isometry3<f64>;

/// The motion turning by the rotation vector `rotation_deg` (base axes) about `centre`, then
/// shifting by `offset_m`: G·x = R_g·(x − c) + c + d.
///
/// ```
/// use nalgebra::Vector3;
/// use vs6d_sim::calibration::turn_about;
/// let g = turn_about(&Vector3::new(1.0, 0.0, 0.0), [0.0, 0.0, 90.0], [0.0, 0.0, 0.5]);
/// let p = g * nalgebra::Point3::new(2.0, 0.0, 0.0);
/// assert!((p.coords - Vector3::new(1.0, 1.0, 0.5)).norm() < 1e-12);
/// ```
pub fn turn_about(centre: &Vector3<f64>, rotation_deg: [f64; 3], offset_m: [f64; 3]) -> BaseMotion {
    let r = UnitQuaternion::from_scaled_axis(Vector3::from(rotation_deg).map(f64::to_radians));
    let t = centre - r * centre + Vector3::from(offset_m);
    Isometry3::from_parts(Translation3::from(t), r)
}

/// The camera carried by the base-frame motion `g`: a point at G·x is seen where x was, so
/// X_cam = R·G⁻¹·X_b + t, i.e. R' = R·R_gᵀ and t' = t − R·R_gᵀ·t_g.
pub fn moved_camera(camera: &Camera, g: &BaseMotion) -> Camera {
    let r_g = g.rotation.to_rotation_matrix().into_inner();
    let rotation = camera.rotation * r_g.transpose();
    Camera { rotation, translation: camera.translation - rotation * g.translation.vector, ..*camera }
}

/// Both cameras carried rigidly by `g` (the stereo calibration is kept).
pub fn moved_rig(rig: &StereoRig, g: &BaseMotion) -> StereoRig {
    StereoRig { left: moved_camera(&rig.left, g), right: moved_camera(&rig.right, g), mono: rig.mono }
}

/// `model`'s intrinsics and stereo calibration with its left camera at X_cam = R·X_b + t: the
/// right camera follows through the model's right-from-left transform x_r = R_rl·x_l + t_rl
/// (R_rl = R_r·R_l⁻¹, t_rl = t_r − R_rl·t_l, as `scenario::solve::model_rig` builds
/// it; R_l⁻¹ and not R_lᵀ, since Test 2's literal model R̂_l = 1.1·R_l is not a rotation).
///
/// Panics if the model's left R is singular (a camera model always has an invertible R).
pub fn rig_with_left_extrinsics(
    model: &StereoRig,
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
) -> StereoRig {
    let r_l_inv = model.left.rotation.try_inverse().expect("a model camera with an invertible R");
    let r_rl = model.right.rotation * r_l_inv;
    let t_rl = model.right.translation - r_rl * model.left.translation;
    let left = Camera { rotation: *rotation, translation: *translation, ..model.left };
    let right = Camera { rotation: r_rl * rotation, translation: r_rl * translation + t_rl, ..model.right };
    StereoRig::stereo(left, right)
}

/// The model's stereo geometry alone: the rig with its left camera at the origin, so
/// triangulating through it gives points in the left camera frame, whatever the extrinsics.
pub fn stereo_in_left(model: &StereoRig) -> StereoRig {
    rig_with_left_extrinsics(model, &Matrix3::identity(), &Vector3::zeros())
}

/// The left camera's optical centre in the base frame, −R⁻¹·t (None if R is singular).
pub fn left_centre(rig: &StereoRig) -> Option<Vector3<f64>> {
    rig.left.centre_in_base()
}

/// The rotation error (deg) and optical-centre distance (mm) of `estimate`'s left camera from
/// `truth`'s: the angle of the rotation nearest to R̂·Rᵀ (its polar factor, so a scaled R̂ such
/// as Test 2's literal 1.1·R counts as unrotated), and |ĉ − c|.
pub fn left_camera_error(estimate: &StereoRig, truth: &StereoRig) -> (f64, f64) {
    let relative = estimate.left.rotation * truth.left.rotation.transpose();
    let svd = relative.svd(true, true);
    let (u, v_t) = (svd.u.expect("SVD was asked for U"), svd.v_t.expect("SVD was asked for V"));
    let polar = nalgebra::Rotation3::from_matrix_unchecked(u * v_t);
    let angle_deg = UnitQuaternion::from_rotation_matrix(&polar).angle().to_degrees();
    let distance_mm = match (left_centre(estimate), left_centre(truth)) {
        (Some(a), Some(b)) => (a - b).norm() * 1e3,
        _ => f64::NAN,
    };
    (angle_deg, distance_mm)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::tests::test_rig;

    #[test]
    fn a_moved_camera_sees_a_moved_point_where_it_saw_the_point() {
        let rig = test_rig();
        let g = turn_about(&Vector3::new(1.5, 0.25, 0.2), [3.0, -5.0, 8.0], [0.05, -0.02, 0.03]);
        let moved = moved_rig(&rig, &g);
        let p = Vector3::new(0.1, -0.05, 0.2);
        let gp = (g * nalgebra::Point3::from(p)).coords;
        assert!((moved.left.to_camera(&gp) - rig.left.to_camera(&p)).norm() < 1e-12);
        assert!((moved.right.to_camera(&gp) - rig.right.to_camera(&p)).norm() < 1e-12);
        let (deg, mm) = left_camera_error(&moved, &rig);
        assert!((deg - (3.0f64.powi(2) + 25.0 + 64.0).sqrt()).abs() < 1e-9, "{deg}");
        // The left centre was the turn's centre: it moves by the shift alone.
        assert!(
            (mm - (0.05f64.powi(2) + 0.02f64.powi(2) + 0.03f64.powi(2)).sqrt() * 1e3).abs() < 1e-6,
            "{mm}"
        );
    }

    #[test]
    fn the_rig_rebuilt_at_its_own_left_pose_is_itself() {
        let rig = test_rig();
        let same = rig_with_left_extrinsics(&rig, &rig.left.rotation, &rig.left.translation);
        assert!((same.right.rotation - rig.right.rotation).norm() < 1e-12);
        assert!((same.right.translation - rig.right.translation).norm() < 1e-12);
        let local = stereo_in_left(&rig);
        let p = Vector3::new(0.1, -0.05, 0.2);
        let in_left = rig.left.to_camera(&p);
        assert!((local.right.to_camera(&in_left) - rig.right.to_camera(&p)).norm() < 1e-12);
    }
}
