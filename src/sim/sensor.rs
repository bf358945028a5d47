//! What one exposure of the true rig gives the controller: the corners as the lens and the
//! sensor deliver them (points with pixel noise, or a detector's corners in rendered
//! images), then undistorted through the controller's own model of each lens.
//!
//! The ideal (pinhole) image is the frame every other part of the loop works in: Table I's
//! pixels, the desired features and the logged truth. A lens acts only here, between the
//! marker and the controller, so a lens the controller models exactly costs nothing but the
//! undistortion's rounding, and one it models wrongly is a calibration error.

use std::collections::VecDeque;

use nalgebra::{Isometry3, Vector2};

use crate::error::Result;
use crate::imaging::{ImageFrame, Imager, SensingKind, SensingSpec};
use crate::scenario::NoiseSpec;
use crate::vision::{
    distort_pixel, observe_points_through, undistort_pixel, Camera, Marker, PixelNoise, StereoObservation,
    StereoRig,
};

/// Where a frame's corners come from.
#[derive(Debug, Clone)]
enum FrameSource {
    /// Projected corners with Gaussian pixel noise.
    Points(PixelNoise),
    /// A tag detector on rendered images.
    Images(Box<Imager>),
}

/// The true rig's sensor and the controller's undistortion of what it delivers.
#[derive(Debug, Clone)]
pub struct Sensor {
    source: FrameSource,
    /// The controller's model of each camera (its lens undistorts the delivered corners).
    model: StereoRig,
    /// The marker's poses over the last exposure, one per physics step (images with blur).
    recent: VecDeque<Isometry3<f64>>,
    /// Physics steps an exposure spans (0: sharp).
    exposure_steps: usize,
    blur_samples: usize,
}

impl Sensor {
    /// The sensor of `sensing` (noise from `noise`, its seed for images too), undistorting
    /// through `model`'s lenses; `dt` is the physics step (s).
    pub fn new(
        sensing: &SensingSpec,
        noise: &NoiseSpec,
        marker: &Marker,
        model: &StereoRig,
        dt: f64,
    ) -> Result<Sensor> {
        let source = match sensing.kind {
            SensingKind::Points => {
                FrameSource::Points(PixelNoise::new(noise.sigma_px, noise.round_to_pixel, noise.seed))
            }
            SensingKind::Images => FrameSource::Images(Box::new(Imager::new(sensing, marker, noise.seed)?)),
        };
        let exposure_steps = match sensing.kind {
            SensingKind::Images if sensing.exposure_s > 0.0 => {
                (sensing.exposure_s / dt).round().max(1.0) as usize
            }
            _ => 0,
        };
        Ok(Sensor {
            source,
            model: *model,
            recent: VecDeque::new(),
            exposure_steps,
            blur_samples: sensing.blur_samples,
        })
    }

    /// Whether the sensor needs the marker's pose at every physics step ([`Sensor::remember`]).
    pub fn wants_every_pose(&self) -> bool {
        self.exposure_steps > 0
    }

    /// The images and detections of the last exposure, in images mode (each image the
    /// window the detector searched); None in points mode.
    pub fn frame(&self) -> Option<&ImageFrame> {
        match &self.source {
            FrameSource::Images(imager) => Some(imager.frame()),
            FrameSource::Points(_) => None,
        }
    }

    /// The last exposure's frame with each camera's whole image, in images mode.
    pub fn whole_frame(&self) -> Option<ImageFrame> {
        match &self.source {
            FrameSource::Images(imager) => Some(imager.whole_frame()),
            FrameSource::Points(_) => None,
        }
    }

    /// The marker's true pose at this physics step, for the exposure's sub-poses.
    pub fn remember(&mut self, base_from_marker: &Isometry3<f64>) {
        self.recent.push_back(*base_from_marker);
        while self.recent.len() > self.exposure_steps + 1 {
            self.recent.pop_front();
        }
    }

    /// What the controller gets of one exposure of `rig` ending with the marker at
    /// `base_from_marker`: corners in the controller's ideal image (None where not seen).
    pub fn observe(
        &mut self,
        rig: &StereoRig,
        marker: &Marker,
        base_from_marker: &Isometry3<f64>,
    ) -> StereoObservation {
        let seen = match &mut self.source {
            FrameSource::Points(noise) => {
                let corners = marker.corners_in_base(base_from_marker);
                StereoObservation {
                    left: through_lens(&rig.left, &corners, noise),
                    right: through_lens(&rig.right, &corners, noise),
                }
            }
            FrameSource::Images(imager) => {
                let poses =
                    exposure_poses(&self.recent, base_from_marker, self.exposure_steps, self.blur_samples);
                imager.observe(rig, poses)
            }
        };
        StereoObservation {
            left: seen.left.map(|p| p.map(|p| undistort_pixel(&self.model.left, &p))),
            right: seen.right.map(|p| p.map(|p| undistort_pixel(&self.model.right, &p))),
        }
    }
}

/// The exposure's sub-poses: `samples` of the last `steps + 1` physics steps' poses, evenly
/// spread, ending at `now`; `now` alone when sharp (or before any history).
fn exposure_poses(
    recent: &VecDeque<Isometry3<f64>>,
    now: &Isometry3<f64>,
    steps: usize,
    samples: usize,
) -> Vec<Isometry3<f64>> {
    if steps == 0 || recent.len() < 2 {
        return vec![*now];
    }
    let last = recent.len() - 1;
    (0..samples)
        .map(|i| {
            let at = (i as f64 * last as f64 / (samples - 1) as f64).round() as usize;
            recent[at.min(last)]
        })
        .collect()
}

/// The detector's view of base-frame points in one camera, as [`crate::vision::observe_points`]
/// but through the camera's lens: projected, distorted, perturbed by `noise`, kept if in front
/// and inside the image. With no lens the pixels are `observe_points`'s, bit for bit.
fn through_lens(
    camera: &Camera,
    points_base: &[nalgebra::Vector3<f64>; 4],
    noise: &mut PixelNoise,
) -> [Option<Vector2<f64>>; 4] {
    observe_points_through(camera, points_base, noise, |pixel| distort_pixel(camera, pixel))
}
