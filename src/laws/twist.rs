//! The relative camera twist, ViSP's v_c: the motion of a camera with respect to the
//! marker, in the camera frame. A law's J_img is taken with respect to V = [v; ω] of the
//! marker centre m in the law's frame (the base for eye-to-hand, the left camera for
//! eye-in-hand); `camera_twist_map` turns V into v_c of one camera, so a feature whose
//! interaction ViSP writes against v_c (L·v_c) has J_img = L·B.

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::vision::Camera;

/// B with v_c = B·V: V the twist of the marker centre `m` (law frame), v_c the camera's
/// twist relative to the marker, in the camera frame. With R = R_C^b and c the camera
/// centre, the marker's point at c moves at R(v − [c − m]× ω), so
/// B = −[R, −R[c − m]×; 0, R]. For a camera at the frame's origin (eye-in-hand's law frame)
/// B = −[I, [m]×; 0, I]. A camera whose model rotation is singular has no centre: B then
/// uses the origin.
pub fn camera_twist_map(camera: &Camera, m: &Vector3<f64>) -> Matrix6<f64> {
    let r: Matrix3<f64> = camera.rotation;
    let c = camera.centre_in_base().unwrap_or_else(Vector3::zeros);
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-r));
    b.fixed_view_mut::<3, 3>(0, 3).copy_from(&(r * (c - m).cross_matrix()));
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-r));
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vision::{cam_from_base_looking_at, Camera};
    use nalgebra::{UnitQuaternion, Vector6};

    /// The marker moved by the twist V (at m, law frame) for `h` seconds, seen from `camera`.
    fn moved_in_camera(
        camera: &Camera,
        m: &Vector3<f64>,
        v: &Vector6<f64>,
        h: f64,
        p: &Vector3<f64>,
    ) -> Vector3<f64> {
        let w = v.fixed_rows::<3>(3).into_owned();
        let rot = UnitQuaternion::from_scaled_axis(w * h);
        let moved = rot * (p - m) + m + v.fixed_rows::<3>(0) * h;
        camera.to_camera(&moved)
    }

    #[test]
    fn the_map_gives_the_camera_twist_that_moves_points_as_the_marker_twist_does() {
        let pose = cam_from_base_looking_at(&Vector3::new(1.4, 0.3, 0.5), &Vector3::zeros(), &Vector3::z());
        let camera = Camera::centred(800.0, 640, 480, &pose);
        let m = Vector3::new(0.05, -0.02, 0.1);
        let v = Vector6::new(0.1, -0.2, 0.05, 0.3, -0.1, 0.2);
        let vc = camera_twist_map(&camera, &m) * v;
        let (lin, ang) = (vc.fixed_rows::<3>(0).into_owned(), vc.fixed_rows::<3>(3).into_owned());
        for p in [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.1, 0.05, -0.05), Vector3::new(-0.1, 0.1, 0.2)] {
            let h = 1e-6;
            let numeric = (moved_in_camera(&camera, &m, &v, h, &p)
                - moved_in_camera(&camera, &m, &v, -h, &p))
                / (2.0 * h);
            // A point fixed to the marker, in a camera moving by v_c: Ẋ = −v − ω × X.
            let x = camera.to_camera(&p);
            let analytic = -lin - ang.cross(&x);
            assert!((numeric - analytic).norm() < 1e-8, "{numeric} vs {analytic}");
        }
        // A flipped sign moves the point the other way: the test can fail.
        let flipped = -camera_twist_map(&camera, &m) * v;
        let x = camera.to_camera(&m);
        let h = 1e-6;
        let numeric =
            (moved_in_camera(&camera, &m, &v, h, &m) - moved_in_camera(&camera, &m, &v, -h, &m)) / (2.0 * h);
        let wrong = -flipped.fixed_rows::<3>(0) - flipped.fixed_rows::<3>(3).cross(&x);
        assert!((numeric - wrong).norm() > 1e-3);
    }
}
