//! The `[sensing]` table: what the cameras deliver, points or rendered images.

use serde::{Deserialize, Serialize};

use crate::field_check::FieldCheck;

/// What a camera frame is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SensingKind {
    /// The corners' projections with Gaussian pixel noise (`[noise]`): the default.
    #[default]
    Points,
    /// An 8-bit image rendered per camera and a tag detector's corners.
    Images,
}

/// Where the detector searches each frame for the tag.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DetectorSearch {
    /// In a window around where it found the tag in the camera's last frame, as a tracker
    /// does; in the whole frame when it has not found it there (the default).
    #[default]
    Tracked,
    /// In the whole frame, every frame.
    Whole,
}

/// `[sensing]`: the kind of frame and, for images, the scene and the sensor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingSpec {
    /// `"points"` (default) or `"images"`.
    pub kind: SensingKind,
    /// The tag36h11 id printed on the marker (default 0).
    pub tag_id: u16,
    /// Side of the white square plate the tag is printed on, centred on the marker (m); the
    /// default, 0, means 10/8 of the marker's side: the tag's own white ring.
    pub plate_side_m: f64,
    /// Grey level of the scene behind the plate (0–255, default 90).
    pub background: u8,
    /// Grey level of the tag's black (default 25).
    pub black: u8,
    /// Grey level of the plate's white (default 230).
    pub white: u8,
    /// Samples per pixel side: each pixel is the mean of n × n point samples over its area
    /// (default 4).
    pub supersampling: u32,
    /// Exposure time (s): the image is the mean over sub-poses of the marker during the
    /// exposure, which ends at the frame's instant (default 0: sharp).
    pub exposure_s: f64,
    /// Sub-poses averaged over the exposure (default 5; unused when sharp).
    pub blur_samples: usize,
    /// Electrons a white pixel collects: shot noise is Poisson in them (0, the default: none).
    pub full_well_e: f64,
    /// Read noise, Gaussian (grey levels, default 0).
    pub read_noise_dn: f64,
    /// The detector's decimation of the image for its quad search (default 2, as the
    /// reference detector's); corners are refined on the full image.
    pub detector_decimate: usize,
    /// `"tracked"` (default): the detector searches a window around its last detection, the
    /// whole frame when that finds no tag; `"whole"`: the whole frame every time.
    pub detector_search: DetectorSearch,
}

impl Default for SensingSpec {
    fn default() -> Self {
        SensingSpec {
            kind: SensingKind::Points,
            tag_id: 0,
            plate_side_m: 0.0,
            background: 90,
            black: 25,
            white: 230,
            supersampling: 4,
            exposure_s: 0.0,
            blur_samples: 5,
            full_well_e: 0.0,
            read_noise_dn: 0.0,
            detector_decimate: 2,
            detector_search: DetectorSearch::Tracked,
        }
    }
}

fn fail(field: &str, reason: impl Into<String>) -> FieldCheck {
    crate::field_check::fail(&format!("sensing.{field}"), reason)
}

impl SensingSpec {
    /// Whether the frames are points (the table would not change a run).
    pub fn is_points(&self) -> bool {
        self.kind == SensingKind::Points
    }

    /// The plate's side for a marker of side `marker_side_m` (m).
    pub fn plate_side(&self, marker_side_m: f64) -> f64 {
        if self.plate_side_m > 0.0 {
            self.plate_side_m
        } else {
            marker_side_m * 10.0 / 8.0
        }
    }

    /// An id of the family, a plate that holds the tag and its white ring, a black darker
    /// than the white, and sensor settings that make sense. `marker_side_m` is the marker's.
    pub fn check(&self, marker_side_m: f64) -> FieldCheck {
        if self.tag_id >= 587 {
            return fail("tag_id", format!("tag36h11 has ids 0 to 586, got {}", self.tag_id));
        }
        let ring = marker_side_m * 10.0 / 8.0;
        if self.plate_side_m != 0.0 && !(self.plate_side_m.is_finite() && self.plate_side_m >= ring - 1e-12) {
            return fail(
                "plate_side_m",
                format!(
                    "must hold the tag and its white ring ({ring} m for this marker), got {}",
                    self.plate_side_m
                ),
            );
        }
        if self.black >= self.white {
            return fail("black", format!("must be darker than white ({}), got {}", self.white, self.black));
        }
        if !(1..=16).contains(&self.supersampling) {
            return fail("supersampling", format!("must lie in 1–16, got {}", self.supersampling));
        }
        if !(self.exposure_s.is_finite() && self.exposure_s >= 0.0) {
            return fail("exposure_s", format!("must be zero or more, got {}", self.exposure_s));
        }
        if self.exposure_s > 0.0 && self.blur_samples < 2 {
            return fail("blur_samples", "a blurred exposure needs at least 2 sub-poses");
        }
        if !(self.full_well_e.is_finite() && self.full_well_e >= 0.0) {
            return fail("full_well_e", format!("must be zero or more, got {}", self.full_well_e));
        }
        if !(self.read_noise_dn.is_finite() && self.read_noise_dn >= 0.0) {
            return fail("read_noise_dn", format!("must be zero or more, got {}", self.read_noise_dn));
        }
        if !(1..=4).contains(&self.detector_decimate) {
            return fail("detector_decimate", format!("must lie in 1–4, got {}", self.detector_decimate));
        }
        Ok(())
    }
}
