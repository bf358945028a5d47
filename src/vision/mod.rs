//! Cameras, the stereo rig, triangulation and pose estimation.
//!
//! The true rig produces a `StereoObservation` of the marker (`observe`); the controller's own
//! camera model turns it back into geometry (`triangulate_corners`, `marker_pose_from_stereo`,
//! `solve_pnp`). Nothing here assumes the model's rotation is orthonormal.

mod camera;
mod distortion;
mod kabsch;
mod mount;
mod noise;
mod pnp;
mod rig;
mod triangulate;

pub use camera::{border_margin, cam_from_base_looking_at, Camera, MIN_DEPTH, UNSEEN_MARGIN_PX};
pub use distortion::{distort_pixel, undistort_pixel, Distortion, UNDISTORT_MAX_ITERATIONS};
pub use kabsch::{
    corners_from_mono, corners_from_stereo, kabsch_rotation, marker_pose_from_points, marker_pose_from_stereo,
};
pub use kabsch::{weighted_rigid_fit, weighted_spread};
pub use mount::{pose_from_visp, Mount, RigMount, LEFT_CAMERA_FRAME};
pub use noise::PixelNoise;
pub use pnp::{solve_pnp, solve_pnp_all, PnpSolution};
#[cfg(test)]
pub(crate) use rig::tests;
pub use rig::{observe, observe_points, observe_points_through, Marker, StereoObservation, StereoRig};
pub use triangulate::{triangulate, triangulate_corners, triangulate_in_left, MIN_PARALLAX_RAD};
