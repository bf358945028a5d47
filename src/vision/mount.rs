//! Where the rig is carried: fixed in the world while the marker moves with the arm
//! (eye-to-hand, the paper's rig), or on the moving body while the marker stays put
//! (eye-in-hand). The rig's cameras are always given in the rig's own frame, in which the
//! laws work; the mount says what that frame is and where the marker sits in it.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A scenario's `[rig] mount`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mount {
    /// The rig is fixed in the world; the marker moves.
    #[default]
    EyeToHand,
    /// The rig is carried by the moving body; the marker is fixed.
    EyeInHand,
}

impl Mount {
    /// Whether this is the default, eye-to-hand (for `skip_serializing_if`).
    pub fn is_eye_to_hand(&self) -> bool {
        *self == Mount::EyeToHand
    }

    /// `eye_to_hand` or `eye_in_hand`, as a file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Mount::EyeToHand => "eye_to_hand",
            Mount::EyeInHand => "eye_in_hand",
        }
    }
}

/// The name of the moving frame an eye-in-hand arm carries its left camera at (added to the
/// robot model; also the recording's left camera frame).
pub const LEFT_CAMERA_FRAME: &str = "camera_left";

/// The mount of one run on the arm, resolved: what the arm's moving frame is and how the
/// marker's pose in the rig's frame follows from that frame's pose in the base frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum RigMount {
    /// The rig is fixed in the base frame (its cameras are posed there); the arm's moving
    /// frame is the marker's.
    #[default]
    EyeToHand,
    /// The rig rides on the flange, its cameras posed in the left camera's frame (the left
    /// camera at the origin); the arm's moving frame is that camera's ([`LEFT_CAMERA_FRAME`]);
    /// the marker is fixed at `base_from_marker`.
    EyeInHand {
        /// The marker's pose in the base (world) frame.
        base_from_marker: Isometry3<f64>,
    },
}

impl RigMount {
    /// The robot frame that moves: `marker` (eye-to-hand) or [`LEFT_CAMERA_FRAME`].
    pub fn body_frame(&self) -> &'static str {
        match self {
            RigMount::EyeToHand => "marker",
            RigMount::EyeInHand { .. } => LEFT_CAMERA_FRAME,
        }
    }

    /// The marker's pose in the rig's frame when the moving frame is at `base_from_body`:
    /// `base_from_body` itself (eye-to-hand: the rig's frame is the base), or
    /// `base_from_body⁻¹ · base_from_marker` (eye-in-hand: the rig's frame is the left camera).
    pub fn rig_from_marker(&self, base_from_body: &Isometry3<f64>) -> Isometry3<f64> {
        match self {
            RigMount::EyeToHand => *base_from_body,
            RigMount::EyeInHand { base_from_marker } => base_from_body.inverse() * base_from_marker,
        }
    }

    /// The moving frame's pose in the base frame at which the rig sees the marker at
    /// `rig_from_marker` (the inverse of [`RigMount::rig_from_marker`]).
    pub fn base_from_body(&self, rig_from_marker: &Isometry3<f64>) -> Isometry3<f64> {
        match self {
            RigMount::EyeToHand => *rig_from_marker,
            RigMount::EyeInHand { base_from_marker } => base_from_marker * rig_from_marker.inverse(),
        }
    }

    /// The scenario spelling of the mount.
    pub fn mount(&self) -> Mount {
        match self {
            RigMount::EyeToHand => Mount::EyeToHand,
            RigMount::EyeInHand { .. } => Mount::EyeInHand,
        }
    }
}

/// A pose as ViSP's `vpHomogeneousMatrix(t, θu)`: [x, y, z, θu_x, θu_y, θu_z] in m and
/// degrees.
pub fn pose_from_visp(p: &[f64; 6]) -> Isometry3<f64> {
    let tu = Vector3::new(p[3], p[4], p[5]) * std::f64::consts::PI / 180.0;
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), UnitQuaternion::from_scaled_axis(tu))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_in_the_rig_and_the_body_in_the_base_are_inverse_maps() {
        let marker = pose_from_visp(&[0.6, -0.1, 0.05, 170.0, 5.0, 20.0]);
        let body = pose_from_visp(&[0.5, 0.1, 0.7, -160.0, 10.0, -5.0]);
        for mount in [RigMount::EyeToHand, RigMount::EyeInHand { base_from_marker: marker }] {
            let seen = mount.rig_from_marker(&body);
            let back = mount.base_from_body(&seen);
            assert!((back.to_homogeneous() - body.to_homogeneous()).amax() < 1e-12, "{mount:?}");
        }
        // Eye-in-hand: the marker seen from the body is where the base puts it.
        let mount = RigMount::EyeInHand { base_from_marker: marker };
        let seen = mount.rig_from_marker(&body);
        let p = nalgebra::Point3::new(0.02, -0.03, 0.0);
        assert!((body * (seen * p) - marker * p).norm() < 1e-12);
        assert_eq!(mount.body_frame(), LEFT_CAMERA_FRAME);
        assert_eq!(RigMount::EyeToHand.body_frame(), "marker");
    }
}
