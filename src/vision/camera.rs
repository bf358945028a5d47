//! A pinhole camera fixed in the base frame (OpenCV convention), with an optional lens
//! distortion (`distortion`).
//!
//! Camera z points forward, x right, y down; pixel u grows to the right, v downwards. The
//! extrinsics are the paper's T_c^b (eq. 3): X_cam = rotation·X_base + translation. The
//! controller-side model of Test 2 scales every entry of [R|t] by 1.1, so nothing here
//! assumes `rotation` is orthonormal: inverses are general.

use nalgebra::{Isometry3, Matrix2x3, Matrix3, Matrix3x4, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::distortion::Distortion;

/// Smallest depth (m) in front of the camera at which a point counts as seen.
pub const MIN_DEPTH: f64 = 1e-6;

/// The border margin of a corner that is not in an image (px): just outside the border. The
/// run summaries have always reported this value for a lost corner.
pub const UNSEEN_MARGIN_PX: f64 = -1.0;

/// Smallest distance of the points `px` to the border of a `width` × `height` image (px),
/// [`UNSEEN_MARGIN_PX`] if one is not seen; +∞ for no points.
pub fn border_margin(width: f64, height: f64, px: &[Option<Vector2<f64>>]) -> f64 {
    px.iter()
        .map(|p| match p {
            Some(p) => p.x.min(p.y).min(width - p.x).min(height - p.y),
            None => UNSEEN_MARGIN_PX,
        })
        .fold(f64::INFINITY, f64::min)
}

/// A pinhole camera: intrinsics in pixels and extrinsics X_cam = rotation·X_base + translation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Horizontal focal length (px).
    pub fx: f64,
    /// Vertical focal length (px).
    pub fy: f64,
    /// Principal point, u coordinate (px).
    pub cx: f64,
    /// Principal point, v coordinate (px).
    pub cy: f64,
    /// Image width (px); a pixel is seen when 0 ≤ u < width.
    pub width: u32,
    /// Image height (px); a pixel is seen when 0 ≤ v < height.
    pub height: u32,
    /// R_C^b of eq. (3): base axes expressed in camera axes (need not be orthonormal).
    pub rotation: Matrix3<f64>,
    /// t_C^b of eq. (3): the base origin in camera coordinates (m).
    pub translation: Vector3<f64>,
    /// The lens's distortion (none: a pinhole). The projections below are the pinhole's; a
    /// lens acts on their pixels (`distort_pixel`, `undistort_pixel`).
    #[serde(default, skip_serializing_if = "Distortion::is_none")]
    pub distortion: Distortion,
}

impl Camera {
    /// A camera with the given intrinsics placed at `cam_from_base`.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use vs6d_sim::vision::Camera;
    /// let cam = Camera::from_pose(800.0, 800.0, 320.0, 240.0, 640, 480, &Isometry3::identity());
    /// let px = cam.project(&Vector3::new(0.0, 0.0, 2.0)).unwrap();
    /// assert_eq!((px.x, px.y), (320.0, 240.0));
    /// ```
    pub fn from_pose(
        fx: f64,
        fy: f64,
        cx: f64,
        cy: f64,
        width: u32,
        height: u32,
        cam_from_base: &Isometry3<f64>,
    ) -> Camera {
        Camera {
            fx,
            fy,
            cx,
            cy,
            width,
            height,
            rotation: cam_from_base.rotation.to_rotation_matrix().into_inner(),
            translation: cam_from_base.translation.vector,
            distortion: Distortion::NONE,
        }
    }

    /// A camera with square pixels of focal length `focal_px` and the principal point at the
    /// image centre (width/2, height/2).
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use vs6d_sim::vision::Camera;
    /// let cam = Camera::centred(800.0, 640, 480, &Isometry3::identity());
    /// assert_eq!((cam.cx, cam.cy), (320.0, 240.0));
    /// ```
    pub fn centred(focal_px: f64, width: u32, height: u32, cam_from_base: &Isometry3<f64>) -> Camera {
        let (cx, cy) = (f64::from(width) / 2.0, f64::from(height) / 2.0);
        Camera::from_pose(focal_px, focal_px, cx, cy, width, height, cam_from_base)
    }

    /// The intrinsic matrix K = [fx 0 cx; 0 fy cy; 0 0 1].
    pub fn intrinsic_matrix(&self) -> Matrix3<f64> {
        Matrix3::new(self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0)
    }

    /// The 3×4 projection matrix P = K·[R|t], mapping homogeneous base points to pixels.
    pub fn projection_matrix(&self) -> Matrix3x4<f64> {
        let mut rt = Matrix3x4::zeros();
        rt.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        rt.set_column(3, &self.translation);
        self.intrinsic_matrix() * rt
    }

    /// Eq. (3): a base-frame point in camera coordinates.
    pub fn to_camera(&self, p_base: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_base + self.translation
    }

    /// Eq. (3) inverted: a camera-frame point in base coordinates (None if R is singular).
    pub fn to_base(&self, p_cam: &Vector3<f64>) -> Option<Vector3<f64>> {
        self.rotation.try_inverse().map(|r_inv| r_inv * (p_cam - self.translation))
    }

    /// The optical centre in base coordinates (None if R is singular).
    pub fn centre_in_base(&self) -> Option<Vector3<f64>> {
        self.to_base(&Vector3::zeros())
    }

    /// Normalised image coordinates ((u − cx)/fx, (v − cy)/fy) of a pixel.
    pub fn normalise(&self, pixel: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new((pixel.x - self.cx) / self.fx, (pixel.y - self.cy) / self.fy)
    }

    /// The pinhole image of a camera-frame point, u = fx·x/z + cx, v = fy·y/z + cy, with no
    /// check on depth or image bounds.
    pub fn pixel_of_camera_point(&self, p_cam: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(self.fx * p_cam.x / p_cam.z + self.cx, self.fy * p_cam.y / p_cam.z + self.cy)
    }

    /// The pixel and depth (camera z, m) of a base-frame point in front of the camera,
    /// whether or not the pixel falls inside the image; None if z ≤ `MIN_DEPTH`.
    pub fn project_unchecked(&self, p_base: &Vector3<f64>) -> Option<(Vector2<f64>, f64)> {
        let p_cam = self.to_camera(p_base);
        (p_cam.z > MIN_DEPTH).then(|| (self.pixel_of_camera_point(&p_cam), p_cam.z))
    }

    /// The pixel of a base-frame point, or None if it is behind the camera or outside the image.
    pub fn project(&self, p_base: &Vector3<f64>) -> Option<Vector2<f64>> {
        self.project_unchecked(p_base).map(|(pixel, _)| pixel).filter(|pixel| self.contains(pixel))
    }

    /// Whether a pixel lies in the image, [0, width) × [0, height).
    pub fn contains(&self, pixel: &Vector2<f64>) -> bool {
        (0.0..f64::from(self.width)).contains(&pixel.x) && (0.0..f64::from(self.height)).contains(&pixel.y)
    }

    /// d(u, v)/d(X_cam): the pinhole Jacobian at a camera-frame point (z ≠ 0).
    pub fn point_jacobian_cam(&self, p_cam: &Vector3<f64>) -> Matrix2x3<f64> {
        let (x, y, z) = (p_cam.x, p_cam.y, p_cam.z);
        Matrix2x3::new(self.fx / z, 0.0, -self.fx * x / (z * z), 0.0, self.fy / z, -self.fy * y / (z * z))
    }

    /// d(u, v)/d(X_base): the projection Jacobian at a base-frame point (chain rule through R).
    pub fn projection_jacobian(&self, p_base: &Vector3<f64>) -> Matrix2x3<f64> {
        self.point_jacobian_cam(&self.to_camera(p_base)) * self.rotation
    }
}

/// The rigid `cam_from_base` of a camera at `eye` whose optical axis passes through `target`,
/// with `up` (base frame) pointing up in the image (towards smaller v).
///
/// ```
/// use nalgebra::Vector3;
/// use vs6d_sim::vision::{cam_from_base_looking_at, Camera};
/// let pose = cam_from_base_looking_at(
///     &Vector3::new(2.0, 0.0, 1.0), &Vector3::zeros(), &Vector3::z());
/// let cam = Camera::centred(800.0, 640, 480, &pose);
/// let centre = cam.project(&Vector3::zeros()).unwrap();
/// assert!((centre.x - 320.0).abs() < 1e-9 && (centre.y - 240.0).abs() < 1e-9);
/// ```
pub fn cam_from_base_looking_at(
    eye: &Vector3<f64>,
    target: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Isometry3<f64> {
    // face_towards maps local +z to the viewing direction and local +y to `up`; the image's
    // y axis points down, hence −up.
    Isometry3::face_towards(&Point3::from(*eye), &Point3::from(*target), &(-up)).inverse()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};
    use proptest::prelude::*;

    /// A random rigid pose: rotation vector in a ball of radius π, translation in a 2 m cube.
    pub(crate) fn arb_isometry() -> impl Strategy<Value = Isometry3<f64>> {
        (prop::array::uniform3(-1.8f64..1.8), prop::array::uniform3(-2.0f64..2.0)).prop_map(|(r, t)| {
            Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_scaled_axis(Vector3::from(r)),
            )
        })
    }

    fn test_camera(cam_from_base: &Isometry3<f64>) -> Camera {
        Camera::from_pose(810.0, 790.0, 318.0, 243.0, 640, 480, cam_from_base)
    }

    #[test]
    fn looking_at_keeps_up_up_and_right_right() {
        // Camera on +x looking back at the origin (along −x), base z up: base +y is image right.
        let pose = cam_from_base_looking_at(&Vector3::new(2.0, 0.0, 0.0), &Vector3::zeros(), &Vector3::z());
        let cam = test_camera(&pose);
        let centre = cam.project(&Vector3::zeros()).unwrap();
        let above = cam.project(&Vector3::new(0.0, 0.0, 0.1)).unwrap();
        let right = cam.project(&Vector3::new(0.0, 0.1, 0.0)).unwrap();
        assert!(above.y < centre.y - 30.0 && (above.x - centre.x).abs() < 1e-9);
        assert!(right.x > centre.x + 30.0 && (right.y - centre.y).abs() < 1e-9);
        assert!((cam.project_unchecked(&Vector3::zeros()).unwrap().1 - 2.0).abs() < 1e-12);
        assert!((cam.centre_in_base().unwrap() - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn point_behind_is_not_seen() {
        let cam = test_camera(&Isometry3::identity());
        let behind = Vector3::new(0.0, 0.0, -1.0);
        assert!(cam.project(&behind).is_none());
        assert!(cam.project_unchecked(&behind).is_none());
        // Its mirror image would land on the principal point: only the depth test rejects it.
        assert!(cam.contains(&cam.pixel_of_camera_point(&behind)));
        assert!(cam.project(&Vector3::new(0.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn point_outside_image_is_not_seen() {
        let cam = test_camera(&Isometry3::identity());
        // u = 810·x/1 + 318: x = 0.4 gives u = 642 > 640; x = −0.4 gives u < 0.
        for p in [Vector3::new(0.4, 0.0, 1.0), Vector3::new(-0.4, 0.0, 1.0), Vector3::new(0.0, 0.31, 1.0)] {
            assert!(cam.project(&p).is_none(), "{p:?}");
            assert!(cam.project_unchecked(&p).is_some());
        }
        assert!(cam.project(&Vector3::new(0.39, 0.29, 1.0)).is_some());
        assert!(!cam.contains(&Vector2::new(640.0, 10.0)) && cam.contains(&Vector2::new(0.0, 0.0)));
    }

    #[test]
    fn projection_matrix_agrees_with_project() {
        let pose = cam_from_base_looking_at(&Vector3::new(1.0, 2.0, 0.5), &Vector3::zeros(), &Vector3::z());
        let mut cam = test_camera(&pose);
        cam.rotation *= 1.1;
        cam.translation *= 1.1;
        let p = Vector3::new(0.05, -0.1, 0.2);
        let h = cam.projection_matrix() * p.push(1.0);
        let (px, depth) = cam.project_unchecked(&p).unwrap();
        assert!((h.xy() / h.z - px).norm() < 1e-9);
        assert!((h.z - depth).abs() < 1e-12);
        assert!((cam.to_base(&cam.to_camera(&p)).unwrap() - p).norm() < 1e-12);
    }

    proptest! {
        #[test]
        fn projection_jacobian_matches_central_differences(
            pose in arb_isometry(),
            p_cam in (-1.0f64..1.0, -1.0f64..1.0, 0.3f64..3.0),
            scale in prop_oneof![Just(1.0), Just(1.1)],
        ) {
            let mut cam = test_camera(&pose);
            cam.rotation *= scale;
            cam.translation *= scale;
            let p_cam = Vector3::new(p_cam.0 * p_cam.2, p_cam.1 * p_cam.2, p_cam.2);
            let p = cam.to_base(&p_cam).unwrap();
            let analytic = cam.projection_jacobian(&p);
            let h = 1e-6;
            for k in 0..3 {
                let dp = Vector3::ith(k, h);
                let plus = cam.project_unchecked(&(p + dp)).unwrap().0;
                let minus = cam.project_unchecked(&(p - dp)).unwrap().0;
                let numeric = (plus - minus) / (2.0 * h);
                let err = (numeric - analytic.column(k)).norm();
                prop_assert!(err < 1e-5 * (1.0 + analytic.column(k).norm()), "col {k}: {err}");
            }
        }

        #[test]
        fn point_jacobian_matches_central_differences(
            p in (-1.0f64..1.0, -1.0f64..1.0, 0.3f64..3.0),
        ) {
            let cam = test_camera(&Isometry3::identity());
            let p = Vector3::new(p.0, p.1, p.2);
            let analytic = cam.point_jacobian_cam(&p);
            let h = 1e-6;
            for k in 0..3 {
                let dp = Vector3::ith(k, h);
                let numeric = (cam.pixel_of_camera_point(&(p + dp))
                    - cam.pixel_of_camera_point(&(p - dp))) / (2.0 * h);
                prop_assert!((numeric - analytic.column(k)).norm() < 1e-4);
            }
        }
    }
}
