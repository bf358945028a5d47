//! The camera model's lens distortion, for checks against OpenCV: `project_points` (as
//! `cv2.projectPoints` with no rotation or translation) and `undistort_points` (as
//! `cv2.undistortPoints` with P = K, iterated to convergence).

use nalgebra::{Isometry3, Vector2, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use vs6d_sim::vision::{distort_pixel, undistort_pixel, Camera, Distortion};

use crate::arg;
use crate::errors::argument;

/// The camera of intrinsics [fx, fy, cx, cy] and coefficients (k1, k2, p1, p2, k3) at the
/// base origin (so camera and base frames coincide).
fn camera(args: &Bound<'_, PyTuple>) -> PyResult<Camera> {
    let k: Vec<f64> = arg(args, 1)?;
    let d: Vec<f64> = arg(args, 2)?;
    let ([fx, fy, cx, cy], [k1, k2, p1, p2, k3]) = (
        <[f64; 4]>::try_from(k).map_err(|_| argument("intrinsics", "give [fx, fy, cx, cy]"))?,
        <[f64; 5]>::try_from(d).map_err(|_| argument("distortion", "give [k1, k2, p1, p2, k3]"))?,
    );
    let c = Camera::from_pose(fx, fy, cx, cy, 1, 1, &Isometry3::identity());
    Ok(Camera { distortion: Distortion { k1, k2, p1, p2, k3 }, ..c })
}

/// project_points(points_cam, [fx, fy, cx, cy], [k1, k2, p1, p2, k3]): the pixels of
/// camera-frame points through the lens, list of [u, v].
pub fn project_points(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let points: Vec<[f64; 3]> = arg(args, 0)?;
    let cam = camera(args)?;
    let out: Vec<[f64; 2]> = points
        .iter()
        .map(|p| {
            let ideal = cam.pixel_of_camera_point(&Vector3::from(*p));
            let d = distort_pixel(&cam, &ideal);
            [d.x, d.y]
        })
        .collect();
    Ok(out.into_pyobject(py)?.into_any().unbind())
}

/// undistort_points(pixels, [fx, fy, cx, cy], [k1, k2, p1, p2, k3]): the ideal pixels of
/// pixels seen through the lens, list of [u, v].
pub fn undistort_points(py: Python<'_>, args: &Bound<'_, PyTuple>) -> PyResult<Py<PyAny>> {
    let pixels: Vec<[f64; 2]> = arg(args, 0)?;
    let cam = camera(args)?;
    let out: Vec<[f64; 2]> = pixels
        .iter()
        .map(|p| {
            let u = undistort_pixel(&cam, &Vector2::from(*p));
            [u.x, u.y]
        })
        .collect();
    Ok(out.into_pyobject(py)?.into_any().unbind())
}
