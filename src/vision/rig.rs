//! The stereo rig, the square marker, and what the rig sees of the marker.

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use super::camera::Camera;
use super::noise::PixelNoise;

/// Two cameras (or one: `mono`) in the law's frame; `left` is the paper's C_l.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StereoRig {
    /// The left camera, C_l, the reference of the stereo model.
    pub left: Camera,
    /// The right camera (a copy of the left one in a mono rig, never seen through).
    pub right: Camera,
    /// A rig of one camera, `left`: the right image is never made, 3-D points come from the
    /// left image by PnP on the known marker.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub mono: bool,
}

impl StereoRig {
    /// A rig of two cameras.
    pub fn stereo(left: Camera, right: Camera) -> StereoRig {
        StereoRig { left, right, mono: false }
    }

    /// A rig of one camera.
    pub fn mono(camera: Camera) -> StereoRig {
        StereoRig { left: camera, right: camera, mono: true }
    }

    /// "mono" or "stereo", for messages.
    pub fn kind(&self) -> &'static str {
        if self.mono {
            "mono"
        } else {
            "stereo"
        }
    }

    /// The image size [width, height] (px) both cameras share: the smaller of each, which
    /// metrics judge borders against.
    pub fn common_image_size_px(&self) -> [f64; 2] {
        let (l, r) = (&self.left, &self.right);
        [l.width.min(r.width) as f64, l.height.min(r.height) as f64]
    }
}

/// A planar square marker; its frame's origin is the centre and +z its front normal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// Side length (m).
    pub side: f64,
    /// Corners 1–4 in the marker frame, clockwise seen from the front (+z side).
    pub corners: [Vector3<f64>; 4],
}

impl Marker {
    /// A square of side `side` centred on its frame origin in the z = 0 plane, corners
    /// (−a, +a), (+a, +a), (+a, −a), (−a, −a) with a = side/2.
    ///
    /// Seen from the front (looking along −z) x is to the right and y up, so the order is
    /// top-left, top-right, bottom-right, bottom-left: clockwise.
    ///
    /// ```
    /// use vs6d_sim::vision::Marker;
    /// let m = Marker::square(0.1);
    /// assert_eq!(m.corners[0].x, -0.05);
    /// assert_eq!(m.corners.iter().sum::<nalgebra::Vector3<f64>>().norm(), 0.0);
    /// ```
    pub fn square(side: f64) -> Marker {
        let a = side / 2.0;
        Marker {
            side,
            corners: [
                Vector3::new(-a, a, 0.0),
                Vector3::new(a, a, 0.0),
                Vector3::new(a, -a, 0.0),
                Vector3::new(-a, -a, 0.0),
            ],
        }
    }

    /// The four corners in the base frame when the marker is at `base_from_marker`.
    pub fn corners_in_base(&self, base_from_marker: &Isometry3<f64>) -> [Vector3<f64>; 4] {
        self.corners.map(|c| (base_from_marker * Point3::from(c)).coords)
    }
}

/// The four marker corners as each camera reports them; None where a corner is not seen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StereoObservation {
    /// Corners 1–4 in the left image (px).
    pub left: [Option<Vector2<f64>>; 4],
    /// Corners 1–4 in the right image (px).
    pub right: [Option<Vector2<f64>>; 4],
}

impl StereoObservation {
    /// Whether all eight corner images are present.
    pub fn is_complete(&self) -> bool {
        self.left.iter().chain(&self.right).all(Option::is_some)
    }
}

/// The detector's view of base-frame points in one camera: projected, perturbed by `noise`,
/// then kept only if in front of the camera and inside the image.
///
/// Noise is drawn for every point, seen or not, so the random sequence does not depend on
/// visibility: the noise on the right image is the same whether or not a left corner is lost.
pub fn observe_points(
    camera: &Camera,
    points_base: &[Vector3<f64>; 4],
    noise: &mut PixelNoise,
) -> [Option<Vector2<f64>>; 4] {
    observe_points_through(camera, points_base, noise, |pixel| *pixel)
}

/// [`observe_points`] with `lens` applied to each ideal projection before the noise (the
/// identity gives `observe_points`'s pixels, bit for bit).
pub fn observe_points_through(
    camera: &Camera,
    points_base: &[Vector3<f64>; 4],
    noise: &mut PixelNoise,
    lens: impl Fn(&Vector2<f64>) -> Vector2<f64>,
) -> [Option<Vector2<f64>>; 4] {
    points_base.map(|p| {
        let (pixel, depth) = match camera.project_unchecked(&p) {
            Some(seen) => seen,
            None => (Vector2::zeros(), 0.0),
        };
        let pixel = noise.perturb(&lens(&pixel));
        (depth > 0.0 && camera.contains(&pixel)).then_some(pixel)
    })
}

/// What the rig sees of the marker at `base_from_marker`: the left image, then the right.
pub fn observe(
    rig: &StereoRig,
    marker: &Marker,
    base_from_marker: &Isometry3<f64>,
    noise: &mut PixelNoise,
) -> StereoObservation {
    let corners = marker.corners_in_base(base_from_marker);
    let left = observe_points(&rig.left, &corners, noise);
    let right = if rig.mono { [None; 4] } else { observe_points(&rig.right, &corners, noise) };
    StereoObservation { left, right }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::vision::camera::cam_from_base_looking_at;
    use nalgebra::{Translation3, UnitQuaternion};

    /// A verging rig 1.5 m from the origin, baseline 0.5 m, f = 800 px, looking at the origin.
    pub(crate) fn test_rig() -> StereoRig {
        let target = Vector3::zeros();
        let left_eye = Vector3::new(1.5, 0.25, 0.2);
        let right_eye = Vector3::new(1.5, -0.25, 0.2);
        StereoRig {
            mono: false,
            left: Camera::from_pose(
                800.0,
                805.0,
                322.0,
                238.0,
                640,
                480,
                &cam_from_base_looking_at(&left_eye, &target, &Vector3::z()),
            ),
            right: Camera::from_pose(
                790.0,
                795.0,
                318.0,
                242.0,
                640,
                480,
                &cam_from_base_looking_at(&right_eye, &target, &Vector3::z()),
            ),
        }
    }

    /// The marker facing the rig (its +z towards +x), turned by `roll` about its normal.
    pub(crate) fn facing_rig(position: Vector3<f64>, roll: f64) -> Isometry3<f64> {
        let face = UnitQuaternion::face_towards(&Vector3::x(), &Vector3::z());
        Isometry3::from_parts(
            Translation3::from(position),
            face * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll),
        )
    }

    #[test]
    fn square_corners_are_clockwise_from_the_front() {
        let m = Marker::square(0.2);
        // Seen from +z, clockwise means the signed area (x right, y up) is negative.
        let area: f64 = (0..4)
            .map(|i| {
                let (a, b) = (m.corners[i], m.corners[(i + 1) % 4]);
                a.x * b.y - b.x * a.y
            })
            .sum();
        assert!((area / 2.0 + 0.04).abs() < 1e-15);
    }

    #[test]
    fn front_facing_marker_appears_clockwise_in_the_image() {
        // Image v grows downwards, so clockwise on screen has positive signed area in (u, v).
        let rig = test_rig();
        let obs =
            observe(&rig, &Marker::square(0.1), &facing_rig(Vector3::zeros(), 0.3), &mut PixelNoise::none());
        for side in [obs.left, obs.right] {
            let px = side.map(|p| p.expect("all corners in view"));
            let area: f64 = (0..4).map(|i| px[i].x * px[(i + 1) % 4].y - px[(i + 1) % 4].x * px[i].y).sum();
            assert!(area > 1000.0, "area {area}");
        }
    }

    #[test]
    fn noise_free_observation_is_the_projection() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        let pose = facing_rig(Vector3::new(0.1, -0.05, 0.1), 1.0);
        let obs = observe(&rig, &marker, &pose, &mut PixelNoise::none());
        assert!(obs.is_complete());
        for (i, c) in marker.corners_in_base(&pose).iter().enumerate() {
            assert_eq!(obs.left[i], rig.left.project(c));
            assert_eq!(obs.right[i], rig.right.project(c));
        }
    }

    #[test]
    fn corners_out_of_view_are_missing_and_do_not_shift_the_noise() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        // Far to the side: visible in neither camera.
        let lost = facing_rig(Vector3::new(0.0, 3.0, 0.0), 0.0);
        let seen = facing_rig(Vector3::zeros(), 0.0);
        let mut a = PixelNoise::new(0.5, false, 11);
        let mut b = PixelNoise::new(0.5, false, 11);
        let obs_lost = observe(&rig, &marker, &lost, &mut a);
        assert!(obs_lost.left.iter().chain(&obs_lost.right).all(Option::is_none));
        let _ = observe(&rig, &marker, &seen, &mut b);
        assert_eq!(a.rng, b.rng);
        // Behind the cameras.
        let behind = facing_rig(Vector3::new(3.0, 0.0, 0.2), 0.0);
        let obs = observe(&rig, &marker, &behind, &mut PixelNoise::none());
        assert!(!obs.is_complete() && obs.left.iter().all(Option::is_none));
    }

    #[test]
    fn noisy_observation_stays_near_the_projection() {
        let rig = test_rig();
        let marker = Marker::square(0.1);
        let pose = facing_rig(Vector3::zeros(), 0.0);
        let exact = observe(&rig, &marker, &pose, &mut PixelNoise::none());
        let noisy = observe(&rig, &marker, &pose, &mut PixelNoise::new(0.5, true, 1));
        for (e, n) in exact.left.iter().chain(&exact.right).zip(noisy.left.iter().chain(&noisy.right)) {
            let (e, n) = (e.unwrap(), n.unwrap());
            assert!((e - n).norm() < 4.0 && n == n.map(f64::round));
        }
    }
}
