//! Images mode's detector against the truth over a run: at every exposure, each camera's
//! detected corners against the true projection of the marker through that camera's lens at
//! the exposure's instant (the end of a blurred one), and the frames in which it found no tag.

use nalgebra::{Isometry3, Vector2};
use serde::Serialize;

use crate::imaging::ImageFrame;
use crate::vision::{distort_pixel, Camera, Marker, StereoRig};

/// What the detector delivered over a run: sums kept as it goes (no per-frame storage).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DetectorTally {
    /// Camera images exposed (two per stereo frame).
    pub images: usize,
    /// Images in which the tag was found.
    pub detected: usize,
    /// Detected corners compared with the truth.
    pub corners: usize,
    /// Σ |detected − true|² over those corners (px²).
    pub sum_sq_px2: f64,
    /// The largest |detected − true| (px).
    pub max_px: f64,
    /// Images whose tag was searched for in the whole frame (no window to track it in, or
    /// the window held no tag).
    pub whole_frame_searches: usize,
}

/// The detector's figures of a run (`summary.json`; every field null in points mode).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct DetectorMetrics {
    /// RMS over every detected corner of every exposed image of |detected − true| (px),
    /// the truth being the marker's projection through the camera's lens.
    pub detector_corner_rms_px: Option<f64>,
    /// The largest such error (px).
    pub detector_corner_max_px: Option<f64>,
    /// The share of exposed images in which the detector found no tag.
    pub detector_miss_rate: Option<f64>,
    /// The share of exposed images whose tag was searched for in the whole frame, not in a
    /// window around the last detection (the first frame, and every frame after a miss).
    pub detector_whole_frame_rate: Option<f64>,
}

impl DetectorTally {
    /// Count one exposure of `rig` whose frame is `frame`, the marker at `base_from_marker`.
    pub fn add(
        &mut self,
        rig: &StereoRig,
        marker: &Marker,
        base_from_marker: &Isometry3<f64>,
        frame: &ImageFrame,
    ) {
        let corners = marker.corners_in_base(base_from_marker);
        let cameras = [(&rig.left, &frame.left_corners), (&rig.right, &frame.right_corners)];
        for (c, (camera, found)) in cameras.into_iter().take(if rig.mono { 1 } else { 2 }).enumerate() {
            self.images += 1;
            self.whole_frame_searches += usize::from(frame.searched_whole[c]);
            let Some(found) = found else { continue };
            self.detected += 1;
            for (f, c) in found.iter().zip(&corners) {
                if let Some(truth) = lens_pixel(camera, c) {
                    let e = (f - truth).norm();
                    self.corners += 1;
                    self.sum_sq_px2 += e * e;
                    self.max_px = self.max_px.max(e);
                }
            }
        }
    }

    /// The run's figures.
    pub fn metrics(&self) -> DetectorMetrics {
        DetectorMetrics {
            detector_corner_rms_px: (self.corners > 0)
                .then(|| (self.sum_sq_px2 / self.corners as f64).sqrt()),
            detector_corner_max_px: (self.corners > 0).then_some(self.max_px),
            detector_miss_rate: (self.images > 0).then(|| 1.0 - self.detected as f64 / self.images as f64),
            detector_whole_frame_rate: (self.images > 0)
                .then(|| self.whole_frame_searches as f64 / self.images as f64),
        }
    }
}

/// Where `camera`'s lens puts base-frame point `p` (None behind the camera).
fn lens_pixel(camera: &Camera, p: &nalgebra::Vector3<f64>) -> Option<Vector2<f64>> {
    camera.project_unchecked(p).map(|(ideal, _)| distort_pixel(camera, &ideal))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    #[test]
    fn the_tally_measures_offsets_and_misses() {
        let cam = Camera::centred(600.0, 640, 480, &Isometry3::identity());
        let rig = StereoRig { left: cam, right: cam, mono: false };
        let marker = Marker::square(0.1);
        let facing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.0), facing);
        let truth = marker.corners_in_base(&pose).map(|c| lens_pixel(&cam, &c).unwrap());
        let frame = ImageFrame {
            left_corners: Some(truth.map(|p| p + Vector2::new(0.3, 0.4))),
            right_corners: None,
            searched_whole: [true, false],
            ..ImageFrame::default()
        };
        let mut tally = DetectorTally::default();
        tally.add(&rig, &marker, &pose, &frame);
        let m = tally.metrics();
        assert!((m.detector_corner_rms_px.unwrap() - 0.5).abs() < 1e-12);
        assert!((m.detector_corner_max_px.unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(m.detector_miss_rate, Some(0.5));
        assert_eq!(m.detector_whole_frame_rate, Some(0.5));
        assert_eq!(DetectorTally::default().metrics(), DetectorMetrics::default());
    }
}
