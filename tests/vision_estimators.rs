//! The stereo estimate and the left-camera PnP agree on where the marker is.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use vs6d_sim::vision::{
    cam_from_base_looking_at, marker_pose_from_stereo, observe, solve_pnp_all, triangulate_corners, Camera,
    Marker, PixelNoise, StereoRig,
};

fn rig() -> StereoRig {
    let target = Vector3::new(0.6, 0.0, 0.5);
    let camera = |eye: Vector3<f64>| {
        Camera::centred(800.0, 640, 480, &cam_from_base_looking_at(&eye, &target, &Vector3::z()))
    };
    StereoRig::stereo(camera(Vector3::new(0.8, 1.5, 0.3)), camera(Vector3::new(1.2, 1.4, 0.3)))
}

fn marker_pose() -> Isometry3<f64> {
    // Facing the rig (+y), tilted 30° about base z and rolled 20° about its normal.
    let face = UnitQuaternion::face_towards(&Vector3::y(), &Vector3::z());
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
    let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 20f64.to_radians());
    Isometry3::from_parts(Translation3::new(0.65, 0.05, 0.45), tilt * face * roll)
}

#[test]
fn stereo_and_pnp_agree_on_exact_data() {
    let (rig, marker, truth) = (rig(), Marker::square(0.1), marker_pose());
    let obs = observe(&rig, &marker, &truth, &mut PixelNoise::none());
    assert!(obs.is_complete());

    let stereo = marker_pose_from_stereo(&rig, &marker, &obs).unwrap();
    assert!((stereo.translation.vector - truth.translation.vector).norm() < 1e-9);
    assert!(stereo.rotation.angle_to(&truth.rotation) < 1e-9);

    let left_from_base = Isometry3::from_parts(
        Translation3::from(rig.left.translation),
        UnitQuaternion::from_matrix(&rig.left.rotation),
    );
    let pnp = solve_pnp_all(&rig.left, &marker, &obs.left).unwrap();
    let base_from_marker = left_from_base.inverse() * pnp[0].cam_from_marker;
    assert!((base_from_marker.translation.vector - truth.translation.vector).norm() < 1e-7);
    assert!(base_from_marker.rotation.angle_to(&truth.rotation) < 1e-7);
}

#[test]
fn noisy_stereo_estimate_is_close() {
    let (rig, marker, truth) = (rig(), Marker::square(0.1), marker_pose());
    let mut noise = PixelNoise::new(0.5, true, 2024);
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let obs = observe(&rig, &marker, &truth, &mut noise);
        let corners = triangulate_corners(&rig, &obs).unwrap();
        let exact = marker.corners_in_base(&truth);
        for (c, e) in corners.iter().zip(&exact) {
            worst = worst.max((c - e).norm());
        }
        let pose = marker_pose_from_stereo(&rig, &marker, &obs).unwrap();
        assert!((pose.translation.vector - truth.translation.vector).norm() < 0.01);
    }
    assert!(worst < 0.02, "worst corner error {worst} m");
}
