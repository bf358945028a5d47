//! Lens distortion: the Brown–Conrady model with OpenCV's convention and names.
//!
//! On normalised image coordinates (x, y) = (X/Z, Y/Z), with r² = x² + y²,
//!
//! ```text
//! x_d = x·(1 + k1·r² + k2·r⁴ + k3·r⁶) + 2·p1·x·y + p2·(r² + 2x²)
//! y_d = y·(1 + k1·r² + k2·r⁴ + k3·r⁶) + p1·(r² + 2y²) + 2·p2·x·y
//! ```
//!
//! and the pixel is (fx·x_d + cx, fy·y_d + cy), exactly as `cv2.projectPoints` with the
//! coefficient vector (k1, k2, p1, p2, k3). The inverse has no closed form; [`Distortion::undistort`]
//! iterates the fixed point OpenCV's `undistortPoints` uses, to convergence.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::camera::Camera;

/// Most fixed-point iterations [`Distortion::undistort`] takes.
pub const UNDISTORT_MAX_ITERATIONS: usize = 100;

/// Brown–Conrady lens distortion (OpenCV's k1, k2, p1, p2, k3); all zero is a pinhole.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Distortion {
    /// Radial coefficient of r².
    pub k1: f64,
    /// Radial coefficient of r⁴.
    pub k2: f64,
    /// First tangential coefficient.
    pub p1: f64,
    /// Second tangential coefficient.
    pub p2: f64,
    /// Radial coefficient of r⁶.
    pub k3: f64,
}

impl Distortion {
    /// No distortion: a pinhole lens.
    pub const NONE: Distortion = Distortion { k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0 };

    /// Whether every coefficient is zero (the lens is a pinhole).
    pub fn is_none(&self) -> bool {
        *self == Distortion::NONE
    }

    /// The coefficients in OpenCV's order (k1, k2, p1, p2, k3).
    pub fn coefficients(&self) -> [f64; 5] {
        [self.k1, self.k2, self.p1, self.p2, self.k3]
    }

    /// The distorted normalised coordinates of the ideal normalised point `xy`.
    ///
    /// ```
    /// use nalgebra::Vector2;
    /// use vs6d_sim::vision::Distortion;
    /// let barrel = Distortion { k1: -0.2, ..Distortion::NONE };
    /// let d = barrel.distort(&Vector2::new(0.5, 0.0));
    /// assert!((d.x - 0.5 * (1.0 - 0.2 * 0.25)).abs() < 1e-15 && d.y == 0.0);
    /// ```
    pub fn distort(&self, xy: &Vector2<f64>) -> Vector2<f64> {
        let (x, y) = (xy.x, xy.y);
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        let a1 = 2.0 * x * y;
        let a2 = r2 + 2.0 * x * x;
        let a3 = r2 + 2.0 * y * y;
        Vector2::new(x * radial + self.p1 * a1 + self.p2 * a2, y * radial + self.p1 * a3 + self.p2 * a1)
    }

    /// The ideal normalised point whose distorted image is `xy_d`: OpenCV's fixed point
    /// x ← (x_d − δ(x)) / radial(x), from x = x_d, iterated until a step moves it by less
    /// than 1e-16 or [`UNDISTORT_MAX_ITERATIONS`] steps. OpenCV's `undistortPoints` stops after
    /// five; this runs to convergence, as `cv2.undistortPointsIter` with a tight criterion does.
    ///
    /// ```
    /// use nalgebra::Vector2;
    /// use vs6d_sim::vision::Distortion;
    /// let lens = Distortion { k1: -0.25, k2: 0.08, p1: 1e-3, p2: -5e-4, k3: 0.0 };
    /// let ideal = Vector2::new(0.31, -0.22);
    /// assert!((lens.undistort(&lens.distort(&ideal)) - ideal).norm() < 1e-14);
    /// ```
    pub fn undistort(&self, xy_d: &Vector2<f64>) -> Vector2<f64> {
        if self.is_none() {
            return *xy_d;
        }
        let mut xy = *xy_d;
        for _ in 0..UNDISTORT_MAX_ITERATIONS {
            let (x, y) = (xy.x, xy.y);
            let r2 = x * x + y * y;
            let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
            if radial <= 0.0 {
                // Past the lens's fold: OpenCV gives the distorted point back.
                return *xy_d;
            }
            let dx = 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x);
            let dy = self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y;
            let next = Vector2::new((xy_d.x - dx) / radial, (xy_d.y - dy) / radial);
            let step = (next - xy).norm();
            xy = next;
            if step < 1e-16 {
                break;
            }
        }
        xy
    }
}

/// The pixel a camera's lens puts the ideal (pinhole) pixel `pixel` at.
pub fn distort_pixel(camera: &Camera, pixel: &Vector2<f64>) -> Vector2<f64> {
    if camera.distortion.is_none() {
        return *pixel;
    }
    let d = camera.distortion.distort(&camera.normalise(pixel));
    Vector2::new(camera.fx * d.x + camera.cx, camera.fy * d.y + camera.cy)
}

/// The ideal (pinhole) pixel of a pixel seen through a camera's lens: the inverse of
/// [`distort_pixel`] (OpenCV's `undistortPoints` with P = K).
pub fn undistort_pixel(camera: &Camera, pixel: &Vector2<f64>) -> Vector2<f64> {
    if camera.distortion.is_none() {
        return *pixel;
    }
    let u = camera.distortion.undistort(&camera.normalise(pixel));
    Vector2::new(camera.fx * u.x + camera.cx, camera.fy * u.y + camera.cy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Matrix2};
    use proptest::prelude::*;

    fn arb_lens() -> impl Strategy<Value = Distortion> {
        (-0.4f64..0.1, -0.1f64..0.2, -2e-3f64..2e-3, -2e-3f64..2e-3, -0.05f64..0.05)
            .prop_map(|(k1, k2, p1, p2, k3)| Distortion { k1, k2, p1, p2, k3 })
    }

    #[test]
    fn no_distortion_is_the_identity() {
        let cam = Camera::centred(600.0, 640, 480, &Isometry3::identity());
        let p = Vector2::new(12.345, 467.8);
        assert_eq!(distort_pixel(&cam, &p), p);
        assert_eq!(undistort_pixel(&cam, &p), p);
        assert_eq!(Distortion::NONE.distort(&Vector2::new(0.3, -0.7)), Vector2::new(0.3, -0.7));
    }

    #[test]
    fn barrel_distortion_pulls_corners_inward() {
        let cam = Camera {
            distortion: Distortion { k1: -0.3, ..Distortion::NONE },
            ..Camera::centred(600.0, 640, 480, &Isometry3::identity())
        };
        let corner = Vector2::new(630.0, 470.0);
        let d = distort_pixel(&cam, &corner);
        assert!(d.x < corner.x && d.y < corner.y && d.x > 320.0 && d.y > 240.0);
    }

    proptest! {
        #[test]
        fn undistort_inverts_distort(lens in arb_lens(), x in -0.5f64..0.5, y in -0.4f64..0.4) {
            let ideal = Vector2::new(x, y);
            let back = lens.undistort(&lens.distort(&ideal));
            prop_assert!((back - ideal).norm() < 1e-13, "{back:?} vs {ideal:?}");
        }

        #[test]
        fn distortion_jacobian_is_invertible_where_undistort_converges(
            lens in arb_lens(), x in -0.5f64..0.5, y in -0.4f64..0.4,
        ) {
            // The model is a local diffeomorphism over the test's field of view: the central
            // difference Jacobian has a positive determinant, so the inverse is unique there.
            let h = 1e-6;
            let p = Vector2::new(x, y);
            let cx = (lens.distort(&(p + Vector2::x() * h)) - lens.distort(&(p - Vector2::x() * h))) / (2.0 * h);
            let cy = (lens.distort(&(p + Vector2::y() * h)) - lens.distort(&(p - Vector2::y() * h))) / (2.0 * h);
            prop_assert!(Matrix2::from_columns(&[cx, cy]).determinant() > 0.0);
        }
    }
}
