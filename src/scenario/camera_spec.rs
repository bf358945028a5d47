//! The `[rig.left]` and `[rig.right]` tables: one pinhole camera each, fixed in the world.

use serde::{Deserialize, Serialize};

use super::field_check::{fail, positive, FieldCheck};
use crate::vision::{Distortion, Mount};

/// One pinhole camera: intrinsics and its pose in the base frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    /// Focal length along u (px).
    pub fx_px: f64,
    /// Focal length along v (px).
    pub fy_px: f64,
    /// Principal point u (px).
    pub cx_px: f64,
    /// Principal point v (px).
    pub cy_px: f64,
    /// Image width (px).
    #[serde(default = "default_width")]
    pub width_px: u32,
    /// Image height (px).
    #[serde(default = "default_height")]
    pub height_px: u32,
    /// Optical centre in the base frame (m).
    pub position_m: [f64; 3],
    /// A point in the base frame on the optical axis (m).
    pub look_at_m: [f64; 3],
    /// The base-frame direction that appears "up" in the image (default +z).
    #[serde(default = "default_up")]
    pub up: [f64; 3],
    /// The lens's radial distortion coefficient of r² (OpenCV's k1; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub k1: f64,
    /// Radial coefficient of r⁴ (OpenCV's k2; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub k2: f64,
    /// First tangential coefficient (OpenCV's p1; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub p1: f64,
    /// Second tangential coefficient (OpenCV's p2; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub p2: f64,
    /// Radial coefficient of r⁶ (OpenCV's k3; default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub k3: f64,
    /// The controller's model of this lens (`[rig.left.controller_lens]`, fields k1, k2, p1,
    /// p2, k3, each default 0); absent, the controller knows the true lens. A wrong or
    /// missing distortion here is one more calibration error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_lens: Option<Distortion>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_up() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

impl CameraSpec {
    /// Intrinsics positive, the principal point inside the image, and a pose that defines a
    /// view: finite, looking somewhere, with an up not along the view. `field` is the
    /// camera's table (`rig.left`).
    pub fn check(&self, field: &str) -> FieldCheck {
        positive(&format!("{field}.fx_px"), self.fx_px)?;
        positive(&format!("{field}.fy_px"), self.fy_px)?;
        if self.width_px == 0 || self.height_px == 0 {
            return fail(&format!("{field}.width_px"), "image size must be positive");
        }
        let (w, h) = (self.width_px as f64, self.height_px as f64);
        if !(self.cx_px > 0.0 && self.cx_px < w && self.cy_px > 0.0 && self.cy_px < h) {
            return fail(
                &format!("{field}.cx_px"),
                format!(
                    "principal point ({}, {}) must lie inside the {}×{} image",
                    self.cx_px, self.cy_px, self.width_px, self.height_px
                ),
            );
        }
        self.check_lens(field)?;
        let all = self.position_m.iter().chain(&self.look_at_m).chain(&self.up);
        if all.clone().any(|x| !x.is_finite()) {
            return fail(&format!("{field}.position_m"), "position_m, look_at_m and up must be finite");
        }
        let p = nalgebra::Vector3::from(self.position_m);
        let view = nalgebra::Vector3::from(self.look_at_m) - p;
        if view.norm() < 1e-6 {
            return fail(&format!("{field}.look_at_m"), "look_at_m must differ from position_m");
        }
        let up = nalgebra::Vector3::from(self.up);
        if up.norm() < 1e-9 || view.normalize().cross(&up.normalize()).norm() < 1e-3 {
            return fail(&format!("{field}.up"), "up must not be zero or parallel to the viewing direction");
        }
        Ok(())
    }
}

impl CameraSpec {
    /// The true lens's distortion.
    pub fn lens(&self) -> Distortion {
        Distortion { k1: self.k1, k2: self.k2, p1: self.p1, p2: self.p2, k3: self.k3 }
    }

    /// Finite coefficients, in the true lens and in the controller's, that keep the
    /// distortion one-to-one over the image: the radial factor stays positive out to the
    /// image's corners (past that fold no undistortion exists).
    fn check_lens(&self, field: &str) -> FieldCheck {
        let (w, h) = (self.width_px as f64, self.height_px as f64);
        let corner_x = (self.cx_px.max(w - self.cx_px) / self.fx_px).abs();
        let corner_y = (self.cy_px.max(h - self.cy_px) / self.fy_px).abs();
        let r2_max = corner_x * corner_x + corner_y * corner_y;
        let named = [(String::new(), self.lens())]
            .into_iter()
            .chain(self.controller_lens.map(|l| ("controller_lens.".to_string(), l)));
        for (prefix, lens) in named {
            let names = ["k1", "k2", "p1", "p2", "k3"];
            for (name, c) in names.iter().zip(lens.coefficients()) {
                if !c.is_finite() {
                    return fail(&format!("{field}.{prefix}{name}"), format!("must be finite, got {c}"));
                }
            }
            // The radial factor and its derivative in r² along [0, r²_max], sampled finely.
            let folds = (0..=200).map(|i| r2_max * i as f64 / 200.0).any(|r2| {
                let radial = 1.0 + r2 * (lens.k1 + r2 * (lens.k2 + r2 * lens.k3));
                let slope = radial + 2.0 * r2 * (lens.k1 + r2 * (2.0 * lens.k2 + 3.0 * r2 * lens.k3));
                radial <= 0.0 || slope <= 0.0
            });
            if folds {
                return fail(
                    &format!("{field}.{prefix}k1"),
                    "the radial distortion folds over inside the image (r·(1 + k1·r² + k2·r⁴ + k3·r⁶) \
                     must grow out to the image corners)",
                );
            }
        }
        Ok(())
    }
}

/// The stereo rig: left camera C_l and right camera, both fixed in the world (eye-to-hand)
/// or both carried by the flange (eye-in-hand: each camera's `position_m`, `look_at_m` and
/// `up` are then in the flange frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSpec {
    /// `eye_to_hand` (default: the rig is fixed, the marker rides on the flange) or
    /// `eye_in_hand` (the rig rides on the flange, the marker is fixed at
    /// `[marker] base_from_marker`).
    #[serde(default, skip_serializing_if = "Mount::is_eye_to_hand")]
    pub mount: Mount,
    /// The left camera (the paper's C_l; Table I is in its image).
    pub left: CameraSpec,
    /// The right camera.
    pub right: CameraSpec,
}

impl RigSpec {
    /// Both cameras (`rig.left`, then `rig.right`).
    pub fn check(&self) -> FieldCheck {
        self.left.check("rig.left")?;
        self.right.check("rig.right")
    }

    /// The smallest side of either image (px).
    pub fn smallest_image_side_px(&self) -> f64 {
        let (l, r) = (&self.left, &self.right);
        l.width_px.min(l.height_px).min(r.width_px).min(r.height_px) as f64
    }
}
