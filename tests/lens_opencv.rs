//! The lens model against OpenCV's own numbers: projections through random Brown–Conrady
//! lenses (k1, k2, p1, p2, k3) match `cv2.projectPoints`, and undistortions match OpenCV's
//! iterated `undistortPoints`, to 1e-9 px (tests/common/opencv_lens.json, written by
//! scripts/imaging/opencv_lens_fixture.py; python/tests/test_lens_opencv.py compares live).

use nalgebra::{Isometry3, Vector2, Vector3};
use serde::Deserialize;
use vs6d_sim::vision::{distort_pixel, undistort_pixel, Camera, Distortion};

#[derive(Deserialize)]
struct Case {
    intrinsics: [f64; 4],
    distortion: [f64; 5],
    points_cam: Vec<[f64; 3]>,
    projected_px: Vec<[f64; 2]>,
    undistorted_px: Vec<[f64; 2]>,
}

#[derive(Deserialize)]
struct Fixture {
    opencv: String,
    cases: Vec<Case>,
}

fn fixture() -> Fixture {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/common/opencv_lens.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("the fixture reads"))
        .expect("the fixture parses")
}

fn camera(case: &Case) -> Camera {
    let [fx, fy, cx, cy] = case.intrinsics;
    let [k1, k2, p1, p2, k3] = case.distortion;
    let pinhole = Camera::from_pose(fx, fy, cx, cy, 1, 1, &Isometry3::identity());
    Camera { distortion: Distortion { k1, k2, p1, p2, k3 }, ..pinhole }
}

#[test]
fn projection_matches_cv2_project_points_to_a_nanopixel() {
    let fixture = fixture();
    assert!(fixture.cases.len() >= 10 && !fixture.opencv.is_empty());
    let mut worst = 0.0f64;
    for case in &fixture.cases {
        let cam = camera(case);
        assert!(!cam.distortion.is_none());
        for (p, cv) in case.points_cam.iter().zip(&case.projected_px) {
            let ours = distort_pixel(&cam, &cam.pixel_of_camera_point(&Vector3::from(*p)));
            worst = worst.max((ours - Vector2::from(*cv)).amax());
        }
    }
    println!("projection: worst difference to cv2.projectPoints {worst:.3e} px (OpenCV {})", fixture.opencv);
    assert!(worst <= 1e-9, "{worst} px");
}

#[test]
fn undistortion_matches_cv2_undistort_points_to_a_nanopixel() {
    let fixture = fixture();
    let mut worst = 0.0f64;
    for case in &fixture.cases {
        let cam = camera(case);
        for (seen, cv) in case.projected_px.iter().zip(&case.undistorted_px) {
            let ours = undistort_pixel(&cam, &Vector2::from(*seen));
            worst = worst.max((ours - Vector2::from(*cv)).amax());
        }
    }
    println!("undistortion: worst difference to cv2.undistortPoints (iterated) {worst:.3e} px");
    assert!(worst <= 1e-9, "{worst} px");
}
