//! Images mode's renderer and detector against the true projection: a tag rendered at
//! known poses, fronto-parallel and at a 60° slant, is detected with its corners within
//! 0.1 px of where the camera projects the marker's corners when the image is sharp; the
//! error with motion blur is reported.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};
use vs6d_sim::imaging::{frame_key, render, GrayImage, Scene, SensingSpec, TagDetector, TagPattern};
use vs6d_sim::vision::{distort_pixel, Camera, Distortion, Marker};

/// The camera at the base origin looking along +z (image x right, y down).
fn camera() -> Camera {
    Camera::centred(600.0, 640, 480, &Isometry3::identity())
}

/// The marker at `distance_m` in front of the camera, facing it, turned `slant_deg` about
/// its vertical axis and `roll_deg` about its normal, shifted by `offset_m` sideways.
fn pose(distance_m: f64, slant_deg: f64, roll_deg: f64, offset_m: [f64; 2]) -> Isometry3<f64> {
    let facing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let slant = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), slant_deg.to_radians());
    let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll_deg.to_radians());
    Isometry3::from_parts(Translation3::new(offset_m[0], offset_m[1], distance_m), facing * slant * roll)
}

/// The worst corner error (px) of the detection of `marker` at `poses` (the exposure; the
/// truth is the last pose's projection through the lens), None if not detected.
fn worst_error(
    camera: &Camera,
    marker: &Marker,
    spec: &SensingSpec,
    poses: &[Isometry3<f64>],
) -> Option<f64> {
    let scene = Scene::new(TagPattern::tag36h11(spec.tag_id).unwrap(), marker, spec);
    let mut image = GrayImage::default();
    render(camera, &scene, poses, spec, frame_key(1, 0, 0), &mut image);
    let found = TagDetector::new(spec.detector_decimate).detect(&image, spec.tag_id)?;
    let last = poses.last().unwrap();
    let truth = marker.corners_in_base(last).map(|c| {
        let (px, _) = camera.project_unchecked(&c).unwrap();
        distort_pixel(camera, &px)
    });
    Some(found.iter().zip(&truth).map(|(f, t): (&Vector2<f64>, _)| (f - t).norm()).fold(0.0, f64::max))
}

#[test]
fn sharp_tag_corners_are_within_a_tenth_of_a_pixel_fronto_parallel_and_at_sixty_degrees() {
    let marker = Marker::square(0.1);
    let spec = SensingSpec::default();
    for slant in [0.0, 60.0] {
        for roll in [0.0, 17.0, 90.0, 200.0] {
            for offset in [[0.0, 0.0], [0.043, -0.021]] {
                let p = pose(0.8, slant, roll, offset);
                let err = worst_error(&camera(), &marker, &spec, &[p]).expect("tag detected");
                println!("slant {slant}° roll {roll}° offset {offset:?}: worst corner error {err:.4} px");
                assert!(err < 0.1, "slant {slant}° roll {roll}°: {err} px");
            }
        }
    }
}

#[test]
fn corners_keep_the_marker_order_whatever_the_roll() {
    // A corner matched to the wrong one would be off by a side (≈ 75 px here), so the
    // error bound above already pins the order; this checks a turned corner layout too.
    let mut marker = Marker::square(0.1);
    let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), (-80.0f64).to_radians());
    marker.corners = marker.corners.map(|c| turn * c);
    let spec = SensingSpec::default();
    for roll in [0.0, 45.0, 135.0, 260.0] {
        let err = worst_error(&camera(), &marker, &spec, &[pose(0.9, 30.0, roll, [0.0, 0.0])]).unwrap();
        assert!(err < 0.1, "roll {roll}°: {err} px");
    }
}

#[test]
fn a_lens_is_rendered_and_the_corners_follow_it() {
    let mut cam = camera();
    cam.distortion = Distortion { k1: -0.28, k2: 0.09, p1: 8e-4, p2: -5e-4, k3: 0.0 };
    let marker = Marker::square(0.1);
    let spec = SensingSpec::default();
    let p = pose(0.8, 20.0, 10.0, [0.18, 0.1]);
    let err = worst_error(&cam, &marker, &spec, &[p]).expect("tag detected");
    println!("through the lens: worst corner error {err:.4} px");
    // The detector fits straight edges; the lens bends them slightly over the tag.
    assert!(err < 0.5, "{err} px");
}

#[test]
fn motion_blur_error_is_reported() {
    let marker = Marker::square(0.1);
    let spec = SensingSpec { exposure_s: 0.01, ..SensingSpec::default() };
    // 0.5 m/s sideways over a 10 ms exposure: 5 mm, about 4 px at 0.8 m.
    let poses: Vec<_> =
        (0..9).map(|i| pose(0.8, 30.0, 10.0, [-0.005 + 0.005 * i as f64 / 8.0, 0.0])).collect();
    let err = worst_error(&camera(), &marker, &spec, &poses).expect("blurred tag detected");
    let mid = worst_error(&camera(), &marker, &spec, &[poses[4]]).unwrap();
    println!("blur of 4 px: worst corner error against the exposure's end {err:.3} px (sharp at mid-exposure {mid:.3} px)");
    assert!(err > 0.5 && err < 5.0, "{err} px");
}

/// The README's picture (`assets/readme/images_frame.png`): Test 1's desired pose in the
/// left camera in images mode, the detected corners marked in white crosses (rewritten with
/// `VS6D_BLESS_DOCS=1`, otherwise checked to decode at the camera's size).
#[test]
fn readme_frame_shows_a_detected_test1_tag() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = vs6d_sim::scenario::load(&root.join("scenarios/test1_images.toml")).unwrap();
    let solved = vs6d_sim::scenario::solve(&scenario).unwrap();
    let spec = &scenario.spec.sensing;
    let cam = solved.rig.left;
    let pose = solved.endpoint("desired").unwrap().base_from_marker;
    let scene = Scene::new(TagPattern::tag36h11(spec.tag_id).unwrap(), &solved.marker, spec);
    let mut image = GrayImage::default();
    render(&cam, &scene, &[pose], spec, frame_key(scenario.spec.noise.seed, 0, 0), &mut image);
    let found = TagDetector::new(spec.detector_decimate).detect(&image, spec.tag_id).expect("detected");
    let truth = solved.marker.corners_in_base(&pose).map(|c| cam.project_unchecked(&c).unwrap().0);
    for (f, t) in found.iter().zip(&truth) {
        assert!((f - t).norm() < 0.5, "{f:?} vs {t:?}");
    }
    let mut rgb: Vec<u8> = image.pixels.iter().flat_map(|&g| [g, g, g]).collect();
    for (k, c) in found.iter().enumerate() {
        let colour = [[230, 60, 60], [60, 200, 60], [70, 120, 255], [240, 200, 40]][k];
        for d in -6i32..=6 {
            for (du, dv) in [(d, 0), (0, d)] {
                let (u, v) = (c.x.round() as i32 + du, c.y.round() as i32 + dv);
                if (0..cam.width as i32).contains(&u) && (0..cam.height as i32).contains(&v) {
                    let i = 3 * (v as usize * cam.width as usize + u as usize);
                    rgb[i..i + 3].copy_from_slice(&colour);
                }
            }
        }
    }
    let path = root.join("assets/readme/images_frame.png");
    if std::env::var_os("VS6D_BLESS_DOCS").is_some() {
        let file = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let mut enc = png::Encoder::new(file, cam.width, cam.height);
        enc.set_color(png::ColorType::Rgb);
        enc.write_header().unwrap().write_image_data(&rgb).unwrap();
    }
    let bytes = std::fs::read(&path).expect("assets/readme/images_frame.png (VS6D_BLESS_DOCS=1 writes it)");
    let reader = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap();
    assert_eq!((reader.info().width, reader.info().height), (cam.width, cam.height));
}
