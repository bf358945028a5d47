//! Stereo triangulation of one point: linear DLT, then Gauss–Newton on the reprojection error.
//!
//! This is the "standard stereo vision model" the paper uses before eq. (3). It works on the
//! general 3×4 matrices [R|t] and never assumes R orthonormal, so the controller-side
//! camera models of Test 2 triangulate as the paper's controller would.

use nalgebra::{Matrix3, RowVector4, Vector2, Vector3};

use super::camera::{Camera, MIN_DEPTH};
use super::rig::{StereoObservation, StereoRig};
use crate::error::{Error, Result};

/// Smallest angle (rad) between the two viewing rays of a point that can be triangulated:
/// 1e-4 rad is a 0.5 m baseline seen from 5 km, far beyond any working distance.
pub const MIN_PARALLAX_RAD: f64 = 1e-4;

/// Gauss–Newton iterations allowed after the DLT (it converges in two or three).
const MAX_REFINE_STEPS: usize = 20;

/// The base-frame point whose images are `left_px` in `left` and `right_px` in `right`,
/// minimising the reprojection error in both images.
///
/// Fails if a camera's R is singular, if the viewing rays are within `MIN_PARALLAX_RAD` of
/// parallel, or if the point is behind either camera or not finite.
pub fn triangulate(
    left: &Camera,
    right: &Camera,
    left_px: &Vector2<f64>,
    right_px: &Vector2<f64>,
) -> Result<Vector3<f64>> {
    triangulate_named(|| "triangulation".to_string(), left, right, left_px, right_px)
}

/// The triangulated point in left-camera coordinates, the paper's X_Cl (input of eq. 3).
pub fn triangulate_in_left(
    left: &Camera,
    right: &Camera,
    left_px: &Vector2<f64>,
    right_px: &Vector2<f64>,
) -> Result<Vector3<f64>> {
    triangulate(left, right, left_px, right_px).map(|p| left.to_camera(&p))
}

/// The four marker corners triangulated in the base frame; every corner must be seen by both
/// cameras.
pub fn triangulate_corners(rig: &StereoRig, observation: &StereoObservation) -> Result<[Vector3<f64>; 4]> {
    let mut points = [Vector3::zeros(); 4];
    for (i, point) in points.iter_mut().enumerate() {
        let seen = |side: &[Option<Vector2<f64>>; 4], camera: &str| {
            side[i].ok_or_else(|| Error::NotVisible {
                what: format!("triangulation ({camera} camera)"),
                corner: i + 1,
            })
        };
        let (l, r) = (seen(&observation.left, "left")?, seen(&observation.right, "right")?);
        let what = || format!("triangulation of corner {}", i + 1);
        *point = triangulate_named(what, &rig.left, &rig.right, &l, &r)?;
    }
    Ok(points)
}

/// [`triangulate`], its errors named by `what` (built only on an error: this runs at the
/// law's rate and must not allocate).
fn triangulate_named(
    what: impl Fn() -> String,
    left: &Camera,
    right: &Camera,
    left_px: &Vector2<f64>,
    right_px: &Vector2<f64>,
) -> Result<Vector3<f64>> {
    let fail = |reason: String| Error::Estimation { what: what(), reason };
    let ray_left = viewing_ray(left, left_px).ok_or_else(|| singular(&what(), "left"))?;
    let ray_right = viewing_ray(right, right_px).ok_or_else(|| singular(&what(), "right"))?;
    let parallax = ray_left.angle(&ray_right);
    if parallax.is_nan() || parallax < MIN_PARALLAX_RAD {
        return Err(fail(format!(
            "viewing rays are {parallax:.3e} rad from parallel (< {MIN_PARALLAX_RAD:e})"
        )));
    }

    let mut point = linear_triangulation(left, right, left_px, right_px)
        .ok_or_else(|| fail("the linear solution is at infinity".to_string()))?;
    refine(left, right, left_px, right_px, &mut point);

    if !point.iter().all(|x| x.is_finite()) {
        return Err(fail(format!("the point is not finite: {point:?}")));
    }
    for (camera, name) in [(left, "left"), (right, "right")] {
        let depth = camera.to_camera(&point).z;
        if depth <= MIN_DEPTH {
            return Err(fail(format!("the point is behind the {name} camera (depth {depth:.3e} m)")));
        }
    }
    Ok(point)
}

fn singular(what: &str, camera: &str) -> Error {
    Error::Singular { what: format!("{what}: {camera} camera rotation"), detail: String::new() }
}

/// Direction, in base axes, of the ray through `pixel` (None if R is singular).
fn viewing_ray(camera: &Camera, pixel: &Vector2<f64>) -> Option<Vector3<f64>> {
    let r_inv = camera.rotation.try_inverse()?;
    Some(r_inv * camera.normalise(pixel).push(1.0))
}

/// DLT on the two normalised projection matrices [R|t], solved for the point with w = 1:
/// the least-squares solution of the four unit-weighted algebraic rows (None if they do not
/// fix a finite point). Gauss–Newton ([`refine`]) then takes it to the reprojection optimum,
/// so this only has to be close; a 3×3 solve costs a fraction of the 4×4 SVD.
fn linear_triangulation(
    left: &Camera,
    right: &Camera,
    left_px: &Vector2<f64>,
    right_px: &Vector2<f64>,
) -> Option<Vector3<f64>> {
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for (camera, pixel) in [(left, left_px), (right, right_px)] {
        let x = camera.normalise(pixel);
        let rt = extrinsic_rows(camera);
        for (j, coord) in [x.x, x.y].into_iter().enumerate() {
            let row = coord * rt[2] - rt[j];
            // Unit rows keep the two cameras equally weighted whatever their scale.
            let row = row / row.norm();
            let b = Vector3::new(row[0], row[1], row[2]);
            normal += b * b.transpose();
            rhs -= b * row[3];
        }
    }
    let point = normal.cholesky()?.solve(&rhs);
    point.iter().all(|x| x.is_finite()).then_some(point)
}

/// The three rows of [R|t].
fn extrinsic_rows(camera: &Camera) -> [RowVector4<f64>; 3] {
    let r = &camera.rotation;
    let t = &camera.translation;
    [0, 1, 2].map(|i| RowVector4::new(r[(i, 0)], r[(i, 1)], r[(i, 2)], t[i]))
}

/// Gauss–Newton on the 4 reprojection residuals, keeping only steps that lower the cost.
fn refine(
    left: &Camera,
    right: &Camera,
    left_px: &Vector2<f64>,
    right_px: &Vector2<f64>,
    point: &mut Vector3<f64>,
) {
    let views = [(left, left_px), (right, right_px)];
    let cost = |p: &Vector3<f64>| -> f64 {
        views
            .iter()
            .map(|(cam, px)| (cam.pixel_of_camera_point(&cam.to_camera(p)) - *px).norm_squared())
            .sum()
    };
    let mut current = cost(point);
    for _ in 0..MAX_REFINE_STEPS {
        let mut normal = Matrix3::zeros();
        let mut gradient = Vector3::zeros();
        for (cam, px) in views {
            let jac = cam.projection_jacobian(point);
            let residual = cam.pixel_of_camera_point(&cam.to_camera(point)) - px;
            normal += jac.transpose() * jac;
            gradient += jac.transpose() * residual;
        }
        let Some(step) = normal.try_inverse().map(|inv| -(inv * gradient)) else {
            return;
        };
        let candidate = *point + step;
        let next = cost(&candidate);
        if next.is_nan() || next > current {
            return;
        }
        *point = candidate;
        current = next;
        if step.norm() < 1e-13 * (1.0 + point.norm()) {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::camera::tests::arb_isometry;
    use crate::vision::noise::PixelNoise;
    use crate::vision::rig::tests::test_rig;
    use nalgebra::Isometry3;
    use proptest::prelude::*;

    fn exact_pixels(rig: &StereoRig, p: &Vector3<f64>) -> (Vector2<f64>, Vector2<f64>) {
        (rig.left.project_unchecked(p).unwrap().0, rig.right.project_unchecked(p).unwrap().0)
    }

    /// A rig moved rigidly by `base_from_rig` (the cameras keep their relative pose).
    fn moved_rig(base_from_rig: &Isometry3<f64>) -> StereoRig {
        let mut rig = test_rig();
        let rig_from_base = base_from_rig.inverse();
        for cam in [&mut rig.left, &mut rig.right] {
            let r = rig_from_base.rotation.to_rotation_matrix().into_inner();
            cam.translation += cam.rotation * rig_from_base.translation.vector;
            cam.rotation *= r;
        }
        rig
    }

    proptest! {
        #[test]
        fn noise_free_triangulation_is_exact(
            base_from_rig in arb_isometry(),
            p in prop::array::uniform3(-0.3f64..0.3),
            literal_scale in prop_oneof![Just(1.0), Just(1.1)],
        ) {
            let rig = moved_rig(&base_from_rig);
            let p_rig = Vector3::from(p);
            let p = base_from_rig * nalgebra::Point3::from(p_rig);
            let (l, r) = exact_pixels(&rig, &p.coords);
            // Test 2's literal model: both [R|t] scaled by 1.1 project identically.
            let mut model = rig;
            for cam in [&mut model.left, &mut model.right] {
                cam.rotation *= literal_scale;
                cam.translation *= literal_scale;
            }
            let found = triangulate(&model.left, &model.right, &l, &r).unwrap();
            prop_assert!((found - p.coords).norm() < 1e-9, "error {}", (found - p.coords).norm());
            let in_left = triangulate_in_left(&model.left, &model.right, &l, &r).unwrap();
            prop_assert!((in_left - model.left.to_camera(&p.coords)).norm() < 1e-9);
        }
    }

    #[test]
    fn noisy_triangulation_is_within_a_few_millimetres() {
        let rig = test_rig();
        let mut noise = PixelNoise::new(0.5, false, 7);
        let mut sampler = crate::rng::Rng::seeded(8);
        let n = 500;
        let mut sum_sq = 0.0;
        for _ in 0..n {
            let p =
                Vector3::new(sampler.uniform() - 0.5, sampler.uniform() - 0.5, sampler.uniform() - 0.5) * 0.4;
            let (l, r) = exact_pixels(&rig, &p);
            let found = triangulate(&rig.left, &rig.right, &noise.perturb(&l), &noise.perturb(&r)).unwrap();
            sum_sq += (found - p).norm_squared();
        }
        // First order: σ_z ≈ z²·σ_disparity/(f·b) = 1.5²·0.71/(800·0.5) ≈ 4 mm at this range.
        let rms = (sum_sq / n as f64).sqrt();
        assert!(rms < 0.005, "rms error {rms} m");
        assert!(rms > 0.0005, "noise had no effect: rms {rms} m");
    }

    #[test]
    fn refinement_reduces_reprojection_error() {
        let rig = test_rig();
        let p = Vector3::new(0.1, -0.1, 0.05);
        let (l, r) = exact_pixels(&rig, &p);
        let (l, r) = (l + Vector2::new(2.0, -1.0), r + Vector2::new(-1.5, 0.5));
        let reprojection = |q: &Vector3<f64>| {
            let (ql, qr) = exact_pixels(&rig, q);
            (ql - l).norm_squared() + (qr - r).norm_squared()
        };
        let linear = linear_triangulation(&rig.left, &rig.right, &l, &r).unwrap();
        let refined = triangulate(&rig.left, &rig.right, &l, &r).unwrap();
        assert!(reprojection(&refined) <= reprojection(&linear));
        // At the optimum the gradient of the reprojection cost vanishes.
        let h = 1e-7;
        for k in 0..3 {
            let d = Vector3::ith(k, h);
            let g = (reprojection(&(refined + d)) - reprojection(&(refined - d))) / (2.0 * h);
            assert!(g.abs() < 1e-2, "gradient {g}");
        }
    }

    #[test]
    fn parallel_rays_are_rejected() {
        let rig = test_rig();
        // The same camera twice: every pair of rays through the same pixel is parallel.
        let px = Vector2::new(300.0, 200.0);
        let err = triangulate(&rig.left, &rig.left, &px, &px).unwrap_err();
        assert!(matches!(err, Error::Estimation { .. }), "{err}");
        // Rays to a point 100 km away are parallel to within 1e-4 rad too.
        let far = Vector3::new(-1e5, 0.0, 0.0);
        let (l, r) = exact_pixels(&rig, &far);
        assert!(triangulate(&rig.left, &rig.right, &l, &r).is_err());
    }

    #[test]
    fn point_behind_the_cameras_is_rejected() {
        let rig = test_rig();
        // Behind both cameras (they look along −x from x = 1.5): the pinhole formula still
        // gives pixels, and the rays meet there, but no camera can see it.
        let behind = Vector3::new(3.0, 0.05, 0.3);
        let pix = |cam: &Camera| cam.pixel_of_camera_point(&cam.to_camera(&behind));
        assert!(rig.left.to_camera(&behind).z < 0.0 && rig.right.to_camera(&behind).z < 0.0);
        let err = triangulate(&rig.left, &rig.right, &pix(&rig.left), &pix(&rig.right)).unwrap_err();
        assert!(err.to_string().contains("behind"), "{err}");
    }

    #[test]
    fn corners_need_both_views() {
        let rig = test_rig();
        let mut obs = crate::vision::rig::observe(
            &rig,
            &crate::vision::rig::Marker::square(0.1),
            &crate::vision::rig::tests::facing_rig(Vector3::zeros(), 0.2),
            &mut PixelNoise::none(),
        );
        assert!(triangulate_corners(&rig, &obs).is_ok());
        obs.right[2] = None;
        match triangulate_corners(&rig, &obs) {
            Err(Error::NotVisible { corner: 3, what }) => assert!(what.contains("right")),
            other => panic!("expected corner 3 not visible, got {other:?}"),
        }
    }
}
