//! Marker pose from its triangulated corners: Kabsch rotation, centre as position (docs/laws.md, PBVS).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use super::camera::Camera;
use super::pnp::solve_pnp;
use super::rig::{Marker, StereoObservation, StereoRig};
use super::triangulate::{triangulate, triangulate_corners};
use crate::error::{Error, Result};

/// Smallest ratio of the second to the first singular value of the cross-covariance for which
/// the points span a plane; below it they are (nearly) collinear and the rotation about their
/// line is undetermined.
const MIN_SPREAD_RATIO: f64 = 1e-6;

/// The rotation R minimising Σ |R·(model_i − model̄) − (measured_i − measured̄)|² (Kabsch, with
/// the determinant fix so R is proper even when the best orthogonal map is a reflection).
///
/// Fails on fewer than three point pairs, mismatched lengths, or (nearly) collinear points.
pub fn kabsch_rotation(model: &[Vector3<f64>], measured: &[Vector3<f64>]) -> Result<Rotation3<f64>> {
    let fail = |reason: String| Error::Estimation { what: "rigid fit (Kabsch)".to_string(), reason };
    if model.len() != measured.len() {
        return Err(Error::SizeMismatch {
            what: "rigid fit (Kabsch): measured points".to_string(),
            input: measured.len(),
            required: model.len(),
        });
    }
    if model.len() < 3 {
        return Err(fail(format!("{} point pairs, at least 3 are needed", model.len())));
    }
    let model_mean = centroid(model);
    let measured_mean = centroid(measured);
    let cross_covariance: Matrix3<f64> =
        model.iter().zip(measured).map(|(m, p)| (p - measured_mean) * (m - model_mean).transpose()).sum();
    proper_rotation(&cross_covariance)
}

/// The proper rotation R maximising tr(Rᵀ·H) for a cross-covariance H = Σ wᵢ·pᵢ·mᵢᵀ of
/// centred point pairs (measured p ≈ R·m): R = U·diag(1, 1, d)·Vᵀ from H = U S Vᵀ.
///
/// Fails when H is not finite or has rank below two (the points are collinear or coincident,
/// so the rotation about their line is undetermined).
fn proper_rotation(cross_covariance: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    let fail = |reason: String| Error::Estimation { what: "rigid fit (Kabsch)".to_string(), reason };
    if !cross_covariance.iter().all(|x| x.is_finite()) {
        return Err(fail("the points are not finite".to_string()));
    }
    let svd = cross_covariance.svd(true, true);
    let (u, v_t) = (svd.u.expect("SVD was asked for U"), svd.v_t.expect("SVD was asked for V"));
    let mut s = svd.singular_values;
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    if s[order[1]] <= MIN_SPREAD_RATIO * s[order[0]] {
        return Err(fail("the points are collinear (or coincident)".to_string()));
    }
    // measured ≈ R·model gives H = Σ p·mᵀ = U S Vᵀ and R = U·diag(1, 1, d)·Vᵀ, where the
    // sign d flips the least significant axis if U·Vᵀ would be a reflection.
    let d = (u * v_t).determinant().signum();
    s.fill(1.0);
    s[order[2]] = d;
    let r = u * Matrix3::from_diagonal(&s) * v_t;
    Ok(Rotation3::from_matrix_unchecked(r))
}

/// A weighted rigid fit `to ≈ R·from + t` (weighted Kabsch) with what says how well the data
/// determine it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidFit {
    /// The fitted transform: `to_from_from * from_i ≈ to_i`.
    pub to_from_from: Isometry3<f64>,
    /// √ of the eigenvalues of the weighted covariance of the `from` points, largest first
    /// (m): the RMS spread of the cloud along its principal axes. The second one near zero
    /// means the points lie on a line, and the rotation about it is not determined.
    pub spread_m: [f64; 3],
    /// Weighted RMS of |R·from_i + t − to_i| (m).
    pub rms_residual_m: f64,
    /// Umeyama's similarity scale s of `to ≈ s·R·from + t` (a diagnostic: 1 when the `to`
    /// points have the metric of the `from` points; it is not applied to the fit).
    pub scale: f64,
}

/// The rigid transform minimising Σ wᵢ·|R·fromᵢ + t − toᵢ|² (Kabsch with weights; Umeyama
/// without scale): with centroids f̄ = Σ wᵢ fromᵢ / Σ wᵢ, t̄ likewise, R is the proper
/// rotation of H = Σ wᵢ (toᵢ − t̄)(fromᵢ − f̄)ᵀ and t = t̄ − R·f̄.
///
/// Fails on mismatched lengths, fewer than three pairs, weights that are negative, not
/// finite or sum to zero, or (nearly) collinear points.
pub fn weighted_rigid_fit(from: &[Vector3<f64>], to: &[Vector3<f64>], weights: &[f64]) -> Result<RigidFit> {
    let fail = |reason: String| Error::Estimation { what: "weighted rigid fit".to_string(), reason };
    for (what, n) in [("target points", to.len()), ("weights", weights.len())] {
        if n != from.len() {
            return Err(Error::SizeMismatch {
                what: format!("weighted rigid fit: {what}"),
                input: n,
                required: from.len(),
            });
        }
    }
    if from.len() < 3 {
        return Err(fail(format!("{} point pairs, at least 3 are needed", from.len())));
    }
    if weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
        return Err(fail("a weight is negative or not finite".to_string()));
    }
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return Err(fail("the weights sum to zero".to_string()));
    }
    let mean = |points: &[Vector3<f64>]| {
        points.iter().zip(weights).map(|(p, w)| p * *w).sum::<Vector3<f64>>() / total
    };
    let (from_mean, to_mean) = (mean(from), mean(to));
    let mut h = Matrix3::zeros();
    let mut covariance = Matrix3::zeros();
    for ((f, t), w) in from.iter().zip(to).zip(weights) {
        let (df, dt) = (f - from_mean, t - to_mean);
        h += dt * df.transpose() * *w;
        covariance += df * df.transpose() * *w;
    }
    covariance /= total;
    let spread_m = principal_spread(&covariance);
    let rotation = proper_rotation(&h)?;
    let translation = to_mean - rotation * from_mean;
    let residual: f64 = from
        .iter()
        .zip(to)
        .zip(weights)
        .map(|((f, t), w)| (rotation * f + translation - t).norm_squared() * w)
        .sum();
    let from_variance = covariance.trace() * total;
    // Umeyama: s = tr(Rᵀ H) / Σ w |from − f̄|².
    let scale = (rotation.matrix().transpose() * h).trace() / from_variance;
    Ok(RigidFit {
        to_from_from: Isometry3::from_parts(
            Translation3::from(translation),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ),
        spread_m,
        rms_residual_m: (residual / total).sqrt(),
        scale,
    })
}

/// The RMS spread (m) of points along the principal axes of their weighted covariance,
/// largest first: √ of its eigenvalues. [0, 0, 0] for no weight.
pub fn weighted_spread(points: &[Vector3<f64>], weights: &[f64]) -> [f64; 3] {
    let total: f64 = weights.iter().sum();
    if total.is_nan() || total <= 0.0 || points.len() != weights.len() {
        return [0.0; 3];
    }
    let mean = points.iter().zip(weights).map(|(p, w)| p * *w).sum::<Vector3<f64>>() / total;
    let covariance: Matrix3<f64> = points
        .iter()
        .zip(weights)
        .map(|(p, w)| (p - mean) * (p - mean).transpose() * *w)
        .sum::<Matrix3<f64>>()
        / total;
    principal_spread(&covariance)
}

fn principal_spread(covariance: &Matrix3<f64>) -> [f64; 3] {
    let mut eigen: Vec<f64> = covariance.symmetric_eigenvalues().iter().map(|e| e.max(0.0).sqrt()).collect();
    eigen.sort_by(|a, b| b.total_cmp(a));
    [eigen[0], eigen[1], eigen[2]]
}

/// The marker pose `base_from_marker` fitted to its four corners measured in the base frame:
/// position = centre (mean) of the four points, rotation = Kabsch rotation of the model
/// corners onto them.
///
/// The marker's corners are centred on its frame origin (as `Marker::square` builds them), so
/// the centre of the measured points is the least-squares position of that origin.
pub fn marker_pose_from_points(marker: &Marker, points_base: &[Vector3<f64>; 4]) -> Result<Isometry3<f64>> {
    let rotation = kabsch_rotation(&marker.corners, points_base)?;
    let centre = centroid(points_base);
    Ok(Isometry3::from_parts(Translation3::from(centre), UnitQuaternion::from_rotation_matrix(&rotation)))
}

/// The marker pose in the base frame from a stereo observation: triangulate each corner, then
/// fit (the PBVS and 6DVS measurement).
pub fn marker_pose_from_stereo(
    rig: &StereoRig,
    marker: &Marker,
    observation: &StereoObservation,
) -> Result<Isometry3<f64>> {
    if rig.mono {
        return marker_pose_from_points(marker, &corners_from_mono(&rig.left, marker, &observation.left)?);
    }
    marker_pose_from_points(marker, &triangulate_corners(rig, observation)?)
}

/// The four marker corners in the base frame from one camera's image: the marker pose in
/// the camera by PnP (the best of its minima), then each corner carried to the base frame.
/// All four corners must be seen.
pub fn corners_from_mono(
    camera: &Camera,
    marker: &Marker,
    pixels: &[Option<nalgebra::Vector2<f64>>; 4],
) -> Result<[Vector3<f64>; 4]> {
    let cam_from_marker = solve_pnp(camera, marker, pixels)?.cam_from_marker;
    let mut out = [Vector3::zeros(); 4];
    for (slot, corner) in out.iter_mut().zip(&marker.corners) {
        let p_cam = cam_from_marker * nalgebra::Point3::from(*corner);
        *slot = camera.to_base(&p_cam.coords).ok_or_else(|| Error::Estimation {
            what: "marker corners from one camera".to_string(),
            reason: "the camera model's rotation is singular".to_string(),
        })?;
    }
    Ok(out)
}

/// The four marker corners in the base frame, also when some are not seen by both cameras:
/// triangulated where both see them, and the others placed by the rigid fit of the marker
/// onto those (at least three). A corner seen by one camera only thus still has a position,
/// and the marker centre (the mean of the four) stays where it is.
///
/// Fails when fewer than three corners are seen by both cameras, or as triangulation and
/// the fit fail.
pub fn corners_from_stereo(
    rig: &StereoRig,
    marker: &Marker,
    observation: &StereoObservation,
) -> Result<[Vector3<f64>; 4]> {
    if rig.mono {
        return corners_from_mono(&rig.left, marker, &observation.left);
    }
    let mut found: [Option<Vector3<f64>>; 4] = [None; 4];
    for (i, point) in found.iter_mut().enumerate() {
        if let (Some(l), Some(r)) = (observation.left[i], observation.right[i]) {
            *point = Some(triangulate(&rig.left, &rig.right, &l, &r)?);
        }
    }
    if let [Some(a), Some(b), Some(c), Some(d)] = found {
        return Ok([a, b, c, d]);
    }
    let both: Vec<usize> = (0..4).filter(|&i| found[i].is_some()).collect();
    if both.len() < 3 {
        return Err(Error::Estimation {
            what: "marker corners from stereo".to_string(),
            reason: format!(
                "{} of 4 corners are seen by both cameras; placing the others needs 3",
                both.len()
            ),
        });
    }
    let model: Vec<Vector3<f64>> = both.iter().map(|&i| marker.corners[i]).collect();
    let measured: Vec<Vector3<f64>> = both.iter().filter_map(|&i| found[i]).collect();
    let rotation = kabsch_rotation(&model, &measured)?;
    let offset = centroid(&measured) - rotation * centroid(&model);
    Ok(std::array::from_fn(|i| found[i].unwrap_or_else(|| rotation * marker.corners[i] + offset)))
}

fn centroid(points: &[Vector3<f64>]) -> Vector3<f64> {
    points.iter().sum::<Vector3<f64>>() / points.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::camera::tests::arb_isometry;
    use crate::vision::noise::PixelNoise;
    use crate::vision::rig::observe;
    use crate::vision::rig::tests::{facing_rig, test_rig};
    use nalgebra::Point3;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn recovers_a_random_pose_from_exact_corners(pose in arb_isometry(), side in 0.05f64..0.3) {
            let marker = Marker::square(side);
            let found = marker_pose_from_points(&marker, &marker.corners_in_base(&pose)).unwrap();
            prop_assert!((found.translation.vector - pose.translation.vector).norm() < 1e-12);
            prop_assert!(found.rotation.angle_to(&pose.rotation) < 1e-12);
        }

        #[test]
        fn rotation_is_proper_for_scrambled_points(
            pts in prop::array::uniform4(prop::array::uniform3(-1.0f64..1.0)),
            pose in arb_isometry(),
        ) {
            // A mirrored copy: the best orthogonal map is a reflection; the fit must stay proper.
            let model: Vec<Vector3<f64>> = pts.iter().map(|p| Vector3::from(*p)).collect();
            let measured: Vec<Vector3<f64>> = model
                .iter()
                .map(|m| (pose * Point3::new(-m.x, m.y, m.z)).coords)
                .collect();
            if let Ok(r) = kabsch_rotation(&model, &measured) {
                let m = r.matrix();
                prop_assert!((m.determinant() - 1.0).abs() < 1e-9);
                prop_assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-9);
            }
        }
    }

    #[test]
    fn marker_seen_by_the_rig_is_recovered() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        let pose = facing_rig(Vector3::new(0.05, 0.1, -0.05), 0.7);
        let exact = observe(&rig, &marker, &pose, &mut PixelNoise::none());
        let found = marker_pose_from_stereo(&rig, &marker, &exact).unwrap();
        assert!((found.translation.vector - pose.translation.vector).norm() < 1e-9);
        assert!(found.rotation.angle_to(&pose.rotation) < 1e-9);

        let noisy = observe(&rig, &marker, &pose, &mut PixelNoise::new(0.5, false, 3));
        let found = marker_pose_from_stereo(&rig, &marker, &noisy).unwrap();
        assert!((found.translation.vector - pose.translation.vector).norm() < 0.01);
        assert!(found.rotation.angle_to(&pose.rotation) < 0.15);
    }

    #[test]
    fn corners_not_seen_by_both_cameras_are_placed_by_the_others() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        let pose = facing_rig(Vector3::new(0.05, 0.1, -0.05), 0.7);
        let truth = marker.corners_in_base(&pose);
        let full = observe(&rig, &marker, &pose, &mut PixelNoise::none());
        assert_eq!(
            corners_from_stereo(&rig, &marker, &full).unwrap(),
            triangulate_corners(&rig, &full).unwrap()
        );
        for lost in 0..4 {
            let mut obs = full;
            obs.right[lost] = None;
            if lost == 1 {
                obs.left[lost] = None;
            }
            let found = corners_from_stereo(&rig, &marker, &obs).unwrap();
            for (f, t) in found.iter().zip(&truth) {
                assert!((f - t).norm() < 1e-9, "corner {lost} lost: {f} vs {t}");
            }
        }
        let mut obs = full;
        obs.left[0] = None;
        obs.right[2] = None;
        let err = corners_from_stereo(&rig, &marker, &obs).unwrap_err().to_string();
        assert!(err.contains("2 of 4 corners are seen by both cameras"), "{err}");
    }

    #[test]
    fn the_weighted_fit_recovers_a_pose_ignores_unweighted_pairs_and_reports_the_scale() {
        let pose = Isometry3::from_parts(
            Translation3::new(0.3, -1.2, 0.8),
            UnitQuaternion::from_euler_angles(0.4, -0.9, 2.1),
        );
        let from: Vec<Vector3<f64>> = (0..10)
            .map(|i| {
                let s = i as f64;
                Vector3::new((0.7 * s).sin(), 0.3 * s - 1.0, (1.3 * s).cos() * 0.5)
            })
            .collect();
        let mut to: Vec<Vector3<f64>> = from.iter().map(|p| (pose * Point3::from(*p)).coords).collect();
        let mut weights = vec![1.0; 10];
        // A wild pair with no weight changes nothing.
        to[3] += Vector3::new(5.0, -3.0, 2.0);
        weights[3] = 0.0;
        let fit = weighted_rigid_fit(&from, &to, &weights).unwrap();
        assert!(fit.to_from_from.rotation.angle_to(&pose.rotation) < 1e-12);
        assert!((fit.to_from_from.translation.vector - pose.translation.vector).norm() < 1e-12);
        assert!(fit.rms_residual_m < 1e-12 && (fit.scale - 1.0).abs() < 1e-12);
        assert!(
            fit.spread_m[0] >= fit.spread_m[1] && fit.spread_m[1] >= fit.spread_m[2] && fit.spread_m[2] > 0.1
        );
        // Umeyama's scale sees a uniformly stretched target; the rotation stays.
        let stretched: Vec<Vector3<f64>> =
            from.iter().map(|p| (pose * Point3::from(*p * 1.1)).coords).collect();
        let fit = weighted_rigid_fit(&from, &stretched, &[1.0; 10]).unwrap();
        assert!((fit.scale - 1.1).abs() < 1e-12, "{}", fit.scale);
        assert!(fit.to_from_from.rotation.angle_to(&pose.rotation) < 1e-12);
        assert!(weighted_rigid_fit(&from, &to, &[0.0; 10]).is_err());
        assert!(matches!(weighted_rigid_fit(&from, &to[..9], &weights), Err(Error::SizeMismatch { .. })));
        let line: Vec<Vector3<f64>> = (0..5).map(|i| Vector3::x() * i as f64).collect();
        assert!(weighted_rigid_fit(&line, &line, &[1.0; 5]).is_err());
        assert!(weighted_spread(&line, &[1.0; 5])[1] < 1e-12);
    }

    #[test]
    fn collinear_points_are_rejected() {
        let line = [0.0, 1.0, 2.0, 3.0].map(|s| Vector3::new(s, 2.0 * s, -s));
        let marker = Marker::square(0.1);
        let err = marker_pose_from_points(&marker, &line).unwrap_err();
        assert!(err.to_string().contains("collinear"), "{err}");
        let same = [Vector3::new(1.0, 1.0, 1.0); 4];
        assert!(marker_pose_from_points(&marker, &same).is_err());
        assert!(kabsch_rotation(&marker.corners[..2], &line[..2]).is_err());
        assert!(matches!(kabsch_rotation(&marker.corners, &line[..3]), Err(Error::SizeMismatch { .. })));
    }
}
