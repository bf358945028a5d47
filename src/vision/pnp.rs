//! Planar PnP: the marker pose in one camera from its four corner pixels.
//!
//! Normalised DLT homography → pose by decomposition (orthonormalised) → Levenberg–Marquardt
//! on the 8 reprojection residuals over the 6 pose parameters. A plane seen obliquely has two
//! poses that fit nearly equally well (the marker normal mirrored about the viewing ray, as
//! IPPE describes); `solve_pnp_all` refines from both and returns every distinct minimum.

use nalgebra::{
    Isometry3, Matrix3, Matrix6, Rotation3, SMatrix, Translation3, UnitQuaternion, Vector2, Vector3, Vector6,
};

use super::camera::{Camera, MIN_DEPTH};
use super::rig::Marker;
use crate::error::{Error, Result};

/// Smallest height of a triangle of corner pixels, as a fraction of its longest side, for
/// which the three corners are not collinear.
const MIN_TRIANGLE_ASPECT: f64 = 1e-6;

/// Levenberg–Marquardt iterations allowed per starting pose.
const MAX_LM_STEPS: usize = 200;

/// Two refined poses closer than this (rotation angle, rad; translation relative to its
/// norm) are the same minimum.
const SAME_MINIMUM: f64 = 1e-4;

/// One pose that fits the corner pixels, with its reprojection residuals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PnpSolution {
    /// The marker pose in the camera frame.
    pub cam_from_marker: Isometry3<f64>,
    /// Root mean square, over the four corners, of the reprojection error (px).
    pub rms_px: f64,
    /// Largest reprojection error of a corner (px).
    pub max_px: f64,
}

impl PnpSolution {
    /// Whether the camera sees the marker's front (+z) face.
    pub fn faces_camera(&self) -> bool {
        let normal = self.cam_from_marker.rotation * Vector3::z();
        normal.dot(&self.cam_from_marker.translation.vector) < 0.0
    }
}

/// The pose of `marker` that best reprojects onto `pixels` (corners 1–4) in `camera`.
///
/// Only the camera's intrinsics are used. See `solve_pnp_all` for the ambiguity.
pub fn solve_pnp(
    camera: &Camera,
    marker: &Marker,
    pixels: &[Option<Vector2<f64>>; 4],
) -> Result<PnpSolution> {
    let all = solve_pnp_all(camera, marker, pixels)?;
    Ok(all[0])
}

/// Every distinct local minimum of the reprojection error found, best first.
///
/// Refinement starts from the homography pose, from its mirror (normal reflected about the
/// viewing ray to the marker centre) and from the mirror of the first refined pose; poses
/// with a corner behind the camera are dropped. Near-frontal views give one solution; oblique
/// views usually two, and with noise the true pose need not be the best one, so callers that
/// must pick should say how (e.g. continuity with the previous pose).
///
/// Fails if a corner is missing, three corners are (nearly) collinear in the image, or no
/// starting pose refines to a pose in front of the camera.
pub fn solve_pnp_all(
    camera: &Camera,
    marker: &Marker,
    pixels: &[Option<Vector2<f64>>; 4],
) -> Result<Vec<PnpSolution>> {
    let mut observed = [Vector2::zeros(); 4];
    for (i, (slot, pixel)) in observed.iter_mut().zip(pixels).enumerate() {
        *slot = pixel.ok_or_else(|| Error::NotVisible { what: "PnP".to_string(), corner: i + 1 })?;
    }
    check_not_collinear(&observed)?;

    let problem = Problem { camera, model: &marker.corners, observed: &observed };
    let initial = homography_pose(camera, marker, &observed)?;
    let first = problem.refine(&initial);
    let starts: Vec<Isometry3<f64>> = mirrored(&initial).into_iter().chain(mirrored(&first)).collect();
    let mut solutions: Vec<PnpSolution> = Vec::new();
    push_distinct(&mut solutions, &problem, first);
    for start in &starts {
        push_distinct(&mut solutions, &problem, problem.refine(start));
    }
    solutions.sort_by(|a, b| a.rms_px.total_cmp(&b.rms_px));
    if solutions.is_empty() {
        return Err(Error::Estimation {
            what: "PnP".to_string(),
            reason: "no pose with every corner in front of the camera fits the pixels".to_string(),
        });
    }
    Ok(solutions)
}

/// Adds the pose unless it is behind the camera, not finite, or already in the list.
fn push_distinct(solutions: &mut Vec<PnpSolution>, problem: &Problem, pose: Isometry3<f64>) {
    let Some(solution) = problem.evaluate(&pose) else {
        return;
    };
    let same = |s: &PnpSolution| {
        let (a, b) = (&s.cam_from_marker, &solution.cam_from_marker);
        a.rotation.angle_to(&b.rotation) < SAME_MINIMUM
            && (a.translation.vector - b.translation.vector).norm()
                < SAME_MINIMUM * b.translation.vector.norm()
    };
    match solutions.iter_mut().find(|s| same(s)) {
        Some(existing) if solution.rms_px < existing.rms_px => *existing = solution,
        Some(_) => {}
        None => solutions.push(solution),
    }
}

fn check_not_collinear(pixels: &[Vector2<f64>; 4]) -> Result<()> {
    if !pixels.iter().all(|p| p.iter().all(|x| x.is_finite())) {
        return Err(Error::Estimation {
            what: "PnP".to_string(),
            reason: format!("corner pixels are not finite: {pixels:?}"),
        });
    }
    for skip in 0..4 {
        let [a, b, c] = [1, 2, 3].map(|k| pixels[(skip + k) % 4]);
        let (ab, ac, bc) = (b - a, c - a, c - b);
        let twice_area = (ab.x * ac.y - ab.y * ac.x).abs();
        let longest = ab.norm().max(ac.norm()).max(bc.norm());
        if twice_area <= MIN_TRIANGLE_ASPECT * longest * longest {
            return Err(Error::Estimation {
                what: "PnP".to_string(),
                reason: format!("three corner pixels (all but corner {}) are collinear", skip + 1),
            });
        }
    }
    Ok(())
}

/// Hartley's similarity taking the points' centroid to 0 and their mean distance to √2.
fn normalising_transform(points: &[Vector2<f64>; 4]) -> Matrix3<f64> {
    let mean = points.iter().sum::<Vector2<f64>>() / 4.0;
    let spread = points.iter().map(|p| (p - mean).norm()).sum::<f64>() / 4.0;
    let s = std::f64::consts::SQRT_2 / spread;
    Matrix3::new(s, 0.0, -s * mean.x, 0.0, s, -s * mean.y, 0.0, 0.0, 1.0)
}

/// The homography H with [x, y, 1] ∝ H·[X, Y, 1] from marker-plane points to normalised image
/// points (normalised DLT, Hartley & Zisserman alg. 4.2).
fn homography(plane: &[Vector2<f64>; 4], image: &[Vector2<f64>; 4]) -> Option<Matrix3<f64>> {
    let t_plane = normalising_transform(plane);
    let t_image = normalising_transform(image);
    // Eight equations in nine unknowns; a zero row makes the SVD return the null vector.
    let mut a = SMatrix::<f64, 9, 9>::zeros();
    for i in 0..4 {
        let p = (t_plane * plane[i].push(1.0)).xy();
        let q = (t_image * image[i].push(1.0)).xy();
        let rows = [
            [p.x, p.y, 1.0, 0.0, 0.0, 0.0, -q.x * p.x, -q.x * p.y, -q.x],
            [0.0, 0.0, 0.0, p.x, p.y, 1.0, -q.y * p.x, -q.y * p.y, -q.y],
        ];
        for (j, row) in rows.iter().enumerate() {
            for (k, value) in row.iter().enumerate() {
                a[(2 * i + j, k)] = *value;
            }
        }
    }
    let svd = a.svd(false, true);
    let v_t = svd.v_t?;
    let h = v_t.row(svd.singular_values.imin());
    let h_normalised = Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
    Some(t_image.try_inverse()? * h_normalised * t_plane)
}

/// The pose from the homography: H ∝ [r1 r2 t], with the marker in front of the camera and the
/// rotation projected onto SO(3).
fn homography_pose(camera: &Camera, marker: &Marker, observed: &[Vector2<f64>; 4]) -> Result<Isometry3<f64>> {
    let fail =
        |reason: &str| Error::Estimation { what: "PnP homography".to_string(), reason: reason.to_string() };
    let plane = marker.corners.map(|c| c.xy());
    let image = observed.map(|p| camera.normalise(&p));
    let h = homography(&plane, &image).ok_or_else(|| fail("the DLT system is degenerate"))?;
    let (h1, h2, h3) = (h.column(0), h.column(1), h.column(2));
    let mut scale = 2.0 / (h1.norm() + h2.norm());
    if !scale.is_finite() {
        return Err(fail("the homography is zero"));
    }
    if h3.z * scale < 0.0 {
        scale = -scale;
    }
    let (r1, r2) = (h1 * scale, h2 * scale);
    let approx = Matrix3::from_columns(&[r1, r2, r1.cross(&r2)]);
    let rotation = nearest_rotation(&approx).ok_or_else(|| fail("the rotation is degenerate"))?;
    Ok(Isometry3::from_parts(Translation3::from(h3 * scale), UnitQuaternion::from_rotation_matrix(&rotation)))
}

/// The rotation closest to `m` in the Frobenius norm (U·diag(1, 1, det)·Vᵀ).
fn nearest_rotation(m: &Matrix3<f64>) -> Option<Rotation3<f64>> {
    let svd = m.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = (u * v_t).determinant().signum();
    let mut s = svd.singular_values;
    let smallest = s.imin();
    s.fill(1.0);
    s[smallest] = d;
    let r = u * Matrix3::from_diagonal(&s) * v_t;
    r.iter().all(|x| x.is_finite()).then(|| Rotation3::from_matrix_unchecked(r))
}

/// The other pose of the planar ambiguity: the marker normal reflected about the viewing ray
/// through its centre, same centre (None when the marker is seen edge-on).
fn mirrored(cam_from_marker: &Isometry3<f64>) -> Option<Isometry3<f64>> {
    let ray = cam_from_marker.translation.vector.try_normalize(1e-12)?;
    let normal = cam_from_marker.rotation * Vector3::z();
    let reflected = 2.0 * normal.dot(&ray) * ray - normal;
    let turn = UnitQuaternion::rotation_between(&normal, &reflected)?;
    Some(Isometry3::from_parts(cam_from_marker.translation, turn * cam_from_marker.rotation))
}

/// The reprojection problem of one camera and four correspondences.
struct Problem<'a> {
    camera: &'a Camera,
    model: &'a [Vector3<f64>; 4],
    observed: &'a [Vector2<f64>; 4],
}

impl Problem<'_> {
    /// Pixel residuals (projection − observation) and their 8×6 Jacobian with respect to
    /// [δt; δω], the pose perturbed as t + δt, exp(δω)·R.
    fn linearise(&self, pose: &Isometry3<f64>) -> (SMatrix<f64, 8, 1>, SMatrix<f64, 8, 6>) {
        let mut residual = SMatrix::<f64, 8, 1>::zeros();
        let mut jacobian = SMatrix::<f64, 8, 6>::zeros();
        for i in 0..4 {
            let rotated = pose.rotation * self.model[i];
            let p_cam = rotated + pose.translation.vector;
            let r = self.camera.pixel_of_camera_point(&p_cam) - self.observed[i];
            residual.fixed_rows_mut::<2>(2 * i).copy_from(&r);
            let d_pixel = self.camera.point_jacobian_cam(&p_cam);
            jacobian.fixed_view_mut::<2, 3>(2 * i, 0).copy_from(&d_pixel);
            jacobian.fixed_view_mut::<2, 3>(2 * i, 3).copy_from(&(-d_pixel * rotated.cross_matrix()));
        }
        (residual, jacobian)
    }

    fn cost(&self, pose: &Isometry3<f64>) -> f64 {
        (0..4)
            .map(|i| {
                let p_cam = pose * nalgebra::Point3::from(self.model[i]);
                (self.camera.pixel_of_camera_point(&p_cam.coords) - self.observed[i]).norm_squared()
            })
            .sum()
    }

    /// Levenberg–Marquardt (Marquardt's diagonal scaling) from `start`.
    fn refine(&self, start: &Isometry3<f64>) -> Isometry3<f64> {
        let mut pose = *start;
        let mut cost = self.cost(&pose);
        let mut damping = 1e-3;
        for _ in 0..MAX_LM_STEPS {
            let (residual, jacobian) = self.linearise(&pose);
            let normal: Matrix6<f64> = jacobian.transpose() * jacobian;
            let gradient: Vector6<f64> = jacobian.transpose() * residual;
            if gradient.amax() < 1e-14 {
                break;
            }
            let damped = normal + damping * Matrix6::from_diagonal(&normal.diagonal());
            let Some(step) = damped.cholesky().map(|c| -c.solve(&gradient)) else {
                damping *= 10.0;
                continue;
            };
            let candidate = apply_step(&pose, &step);
            let candidate_cost = self.cost(&candidate);
            if candidate_cost < cost {
                pose = candidate;
                let converged = cost - candidate_cost <= 1e-15 * cost || step.amax() < 1e-13;
                cost = candidate_cost;
                damping = (damping / 3.0).max(1e-12);
                if converged {
                    break;
                }
            } else {
                damping *= 4.0;
                if damping > 1e12 {
                    break;
                }
            }
        }
        pose
    }

    /// The solution record of a pose, or None if a corner is behind the camera or the pose
    /// is not finite.
    fn evaluate(&self, pose: &Isometry3<f64>) -> Option<PnpSolution> {
        let mut sum_sq = 0.0;
        let mut max_px: f64 = 0.0;
        for i in 0..4 {
            let p_cam = (pose * nalgebra::Point3::from(self.model[i])).coords;
            if !p_cam.z.is_finite() || p_cam.z <= MIN_DEPTH {
                return None;
            }
            let err = (self.camera.pixel_of_camera_point(&p_cam) - self.observed[i]).norm();
            sum_sq += err * err;
            max_px = max_px.max(err);
        }
        let rms_px = (sum_sq / 4.0).sqrt();
        rms_px.is_finite().then_some(PnpSolution { cam_from_marker: *pose, rms_px, max_px })
    }
}

/// The pose after the step [δt; δω]: t + δt and exp(δω)·R.
fn apply_step(pose: &Isometry3<f64>, step: &Vector6<f64>) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_scaled_axis(step.fixed_rows::<3>(3).into_owned());
    let mut rotation = turn * pose.rotation;
    rotation.renormalize();
    Isometry3::from_parts(Translation3::from(pose.translation.vector + step.fixed_rows::<3>(0)), rotation)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::noise::PixelNoise;
    use crate::vision::rig::observe_points;
    use proptest::prelude::*;

    fn test_camera() -> Camera {
        Camera::from_pose(800.0, 805.0, 322.0, 238.0, 640, 480, &Isometry3::identity())
    }

    /// The marker at `distance` on the ray through normalised (x, y), facing the camera,
    /// then tilted by `tilt` about the axis at angle `azimuth` in its own plane and rolled.
    fn marker_pose(x: f64, y: f64, distance: f64, tilt: f64, azimuth: f64, roll: f64) -> Isometry3<f64> {
        let centre = Vector3::new(x, y, 1.0).normalize() * distance;
        // Facing: marker z towards the camera, marker y up in the image (camera −y).
        let facing = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::new(
            1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0,
        )));
        let axis = nalgebra::Unit::new_normalize(Vector3::new(azimuth.cos(), azimuth.sin(), 0.0));
        let rotation = facing
            * UnitQuaternion::from_axis_angle(&axis, tilt)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll);
        Isometry3::from_parts(Translation3::from(centre), rotation)
    }

    fn pixels_of(
        camera: &Camera,
        marker: &Marker,
        pose: &Isometry3<f64>,
        noise: &mut PixelNoise,
    ) -> [Option<Vector2<f64>>; 4] {
        // The camera sits at the base origin, so cam_from_marker is also base_from_marker.
        observe_points(camera, &marker.corners_in_base(pose), noise)
    }

    fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
        ((a.translation.vector - b.translation.vector).norm(), a.rotation.angle_to(&b.rotation))
    }

    proptest! {
        #[test]
        fn noise_free_round_trip(
            x in -0.2f64..0.2, y in -0.15f64..0.15, distance in 0.6f64..2.5,
            tilt in 0.0f64..1.2, azimuth in 0.0f64..6.3, roll in -3.1f64..3.1,
        ) {
            let camera = test_camera();
            let marker = Marker::square(0.1);
            let truth = marker_pose(x, y, distance, tilt, azimuth, roll);
            let pixels = pixels_of(&camera, &marker, &truth, &mut PixelNoise::none());
            prop_assume!(pixels.iter().all(Option::is_some));
            let best = solve_pnp(&camera, &marker, &pixels).unwrap();
            prop_assert!(best.max_px < 1e-6, "max residual {} px", best.max_px);
            let (dt, dr) = pose_error(&best.cam_from_marker, &truth);
            prop_assert!(dt < 1e-6 && dr < 1e-6, "pose error {dt} m, {dr} rad");
            prop_assert!(best.faces_camera());
        }

        #[test]
        fn noisy_data_converge_near_the_truth(
            x in -0.15f64..0.15, y in -0.1f64..0.1, distance in 0.6f64..1.2,
            tilt in 0.0f64..1.1, azimuth in 0.0f64..6.3, seed in 0u64..1000,
        ) {
            let truth = marker_pose(x, y, distance, tilt, azimuth, 0.4);
            let pixels = pixels_of(&test_camera(), &Marker::square(0.1), &truth, &mut PixelNoise::new(0.5, false, seed));
            prop_assume!(pixels.iter().all(Option::is_some));
            check_noisy_fit(&truth, &pixels.map(|p| p.unwrap()))?;
        }
    }

    /// What a fit to pixels with 0.5 px noise must satisfy, whatever the noise did.
    fn check_noisy_fit(
        truth: &Isometry3<f64>,
        observed: &[Vector2<f64>; 4],
    ) -> std::result::Result<(), TestCaseError> {
        let camera = test_camera();
        let marker = Marker::square(0.1);
        let all = solve_pnp_all(&camera, &marker, &observed.map(Some)).unwrap();
        let problem = Problem { camera: &camera, model: &marker.corners, observed };
        // The best fit is at most as far from the pixels as the truth is.
        prop_assert!(all[0].rms_px <= problem.evaluate(truth).unwrap().rms_px + 1e-9);
        prop_assert!(all[0].rms_px < 1.5);
        // The solver misses no minimum the truth could belong to: refining from the truth
        // itself lands on one of the returned poses. How far that minimum is from the truth
        // is the noise's business, not the solver's: the tilt of a near-frontal 70 px marker
        // has almost no first-order effect on the image, so 0.5 px noise can move it by 20°
        // or more (see `near_frontal_tilt_is_poorly_determined`).
        let from_truth = problem.refine(truth);
        let (dt, dr) = all
            .iter()
            .map(|s| pose_error(&s.cam_from_marker, &from_truth))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let distance = truth.translation.vector.norm();
        prop_assert!(
            dt < SAME_MINIMUM * distance && dr < SAME_MINIMUM,
            "the minimum below the truth, {from_truth:?}, is not among {all:?} ({dt} m, {dr} rad)"
        );
        // Depth is better determined, σ_z ≈ z·σ/(marker size in px) ≈ 1 cm here.
        prop_assert!(pose_error(&from_truth, truth).0 < 0.05 * distance);
        Ok(())
    }

    /// A case proptest once drew: a 15° tilt, 0.5 px noise, and the only minimum is 23° from
    /// the truth while fitting the pixels better than the truth does.
    #[test]
    fn near_frontal_tilt_is_poorly_determined() {
        let truth = marker_pose(-0.0215066, 0.0999366, 1.0827712, 0.2673487, 3.9113375, 0.4);
        let pixels =
            pixels_of(&test_camera(), &Marker::square(0.1), &truth, &mut PixelNoise::new(0.5, false, 569));
        let observed = pixels.map(|p| p.unwrap());
        check_noisy_fit(&truth, &observed).unwrap();
        let all = solve_pnp_all(&test_camera(), &Marker::square(0.1), &pixels).unwrap();
        let off = all.iter().map(|s| pose_error(&s.cam_from_marker, &truth).1).fold(f64::INFINITY, f64::min);
        assert!(off > 0.3, "nearest minimum only {off} rad from the truth");
    }

    #[test]
    fn oblique_view_finds_both_poses_of_the_ambiguity() {
        let camera = test_camera();
        let marker = Marker::square(0.1);
        for tilt_deg in [60.0f64, 65.0, 70.0] {
            for azimuth in [0.0, 1.0, 2.5] {
                let truth = marker_pose(0.05, -0.03, 1.2, tilt_deg.to_radians(), azimuth, 0.3);
                let pixels = pixels_of(&camera, &marker, &truth, &mut PixelNoise::none());
                let all = solve_pnp_all(&camera, &marker, &pixels).unwrap();
                let found = all.iter().any(|s| {
                    let (dt, dr) = pose_error(&s.cam_from_marker, &truth);
                    dt < 1e-6 && dr < 1e-6
                });
                assert!(found, "tilt {tilt_deg}°, azimuth {azimuth}: {all:?}");
                // The mirror pose (normal reflected about the viewing ray) is a minimum too.
                assert_eq!(all.len(), 2, "tilt {tilt_deg}°, azimuth {azimuth}: {all:?}");
                let off = all[1].cam_from_marker.rotation.angle_to(&truth.rotation).to_degrees();
                assert!(off > 100.0, "second pose only {off}° away");
                assert!(all[0].rms_px < 1e-6);
                for pair in all.windows(2) {
                    assert!(pair[0].rms_px <= pair[1].rms_px);
                }
            }
        }
    }

    #[test]
    fn mirrored_start_finds_the_second_minimum_of_a_frontal_ish_view() {
        // Moderately tilted, small in the image: the classic two-minimum case.
        let camera = test_camera();
        let marker = Marker::square(0.1);
        let truth = marker_pose(0.1, 0.05, 2.0, 0.4, 0.7, 0.0);
        let pixels = pixels_of(&camera, &marker, &truth, &mut PixelNoise::none());
        let all = solve_pnp_all(&camera, &marker, &pixels).unwrap();
        assert_eq!(all.len(), 2, "{all:?}");
        let (dt, dr) = pose_error(&all[0].cam_from_marker, &truth);
        assert!(dt < 1e-6 && dr < 1e-6);
        // The other one is tilted the other way about the viewing ray and fits worse.
        let other = &all[1];
        assert!(other.rms_px > 1e-6 && other.rms_px < 2.0, "{other:?}");
        assert!(other.cam_from_marker.rotation.angle_to(&truth.rotation) > 0.3);
        assert!(other.faces_camera());
        // And it is a genuine minimum: the gradient Jᵀr of the cost vanishes there.
        let observed = pixels.map(|p| p.unwrap());
        let problem = Problem { camera: &camera, model: &marker.corners, observed: &observed };
        let (r, j) = problem.linearise(&other.cam_from_marker);
        let gradient = j.transpose() * r;
        assert!(gradient.amax() < 1e-8 * j.amax() * r.amax(), "gradient {gradient:?}");
    }

    #[test]
    fn missing_or_collinear_corners_are_rejected() {
        let camera = test_camera();
        let marker = Marker::square(0.1);
        let mut pixels = [
            Some(Vector2::new(100.0, 100.0)),
            Some(Vector2::new(200.0, 110.0)),
            Some(Vector2::new(210.0, 200.0)),
            Some(Vector2::new(90.0, 190.0)),
        ];
        assert!(solve_pnp(&camera, &marker, &pixels).is_ok());
        pixels[1] = None;
        assert!(matches!(solve_pnp(&camera, &marker, &pixels), Err(Error::NotVisible { corner: 2, .. })));
        // Corners 1, 2, 3 on a line.
        pixels[1] = Some(Vector2::new(150.0, 150.0));
        pixels[2] = Some(Vector2::new(200.0, 200.0));
        let err = solve_pnp_all(&camera, &marker, &pixels).unwrap_err();
        assert!(err.to_string().contains("collinear"), "{err}");
        // All four on a line (an edge-on marker).
        let line = [0.0, 1.0, 2.0, 3.0].map(|s| Some(Vector2::new(100.0 + 20.0 * s, 200.0 + 5.0 * s)));
        assert!(solve_pnp(&camera, &marker, &line).is_err());
    }

    #[test]
    fn residual_jacobian_matches_central_differences() {
        let camera = test_camera();
        let marker = Marker::square(0.1);
        let pose = marker_pose(0.1, -0.05, 1.0, 0.8, 0.3, 0.5);
        let observed = [Vector2::new(300.0, 200.0); 4];
        let problem = Problem { camera: &camera, model: &marker.corners, observed: &observed };
        let (_, jacobian) = problem.linearise(&pose);
        let h = 1e-6;
        for k in 0..6 {
            let step = Vector6::ith(k, h);
            let (plus, _) = problem.linearise(&apply_step(&pose, &step));
            let (minus, _) = problem.linearise(&apply_step(&pose, &(-step)));
            let numeric = (plus - minus) / (2.0 * h);
            let err = (numeric - jacobian.column(k)).norm();
            assert!(err < 1e-4 * (1.0 + numeric.norm()), "column {k}: {err}");
        }
    }
}
