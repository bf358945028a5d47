//! Images mode's frame: both cameras render the scene, the detector finds the tag in each.

use nalgebra::{Isometry3, Vector2};

use super::detect::TagDetector;
use super::render::{render, GrayImage, Scene};
use super::spec::SensingSpec;
use super::tag::TagPattern;
use crate::error::Result;
use crate::rng::Rng;
use crate::vision::{Marker, StereoObservation, StereoRig};

/// The rendered frames of both cameras and what the detector found in them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImageFrame {
    /// The left camera's image.
    pub left: GrayImage,
    /// The right camera's image.
    pub right: GrayImage,
    /// The detected corners 1–4 in each image (px, as the lens put them); None where the
    /// tag was not found.
    pub left_corners: Option<[Vector2<f64>; 4]>,
    /// The right image's detected corners.
    pub right_corners: Option<[Vector2<f64>; 4]>,
}

/// The camera side of images mode: the scene, the sensor's noise and the detector.
#[derive(Clone, Debug)]
pub struct Imager {
    spec: SensingSpec,
    scene: Scene,
    rng: Rng,
    detectors: [TagDetector; 2],
    frame: ImageFrame,
}

impl Imager {
    /// The imager of `spec` for `marker`, its noise drawn from the sequence of `seed`. An
    /// error when the tag id is not in the family.
    pub fn new(spec: &SensingSpec, marker: &Marker, seed: u64) -> Result<Imager> {
        let scene = Scene::new(TagPattern::tag36h11(spec.tag_id)?, marker, spec);
        let detector = TagDetector::new(spec.detector_decimate);
        Ok(Imager {
            spec: spec.clone(),
            scene,
            rng: Rng::seeded(seed),
            detectors: [detector.clone(), detector],
            frame: ImageFrame::default(),
        })
    }

    /// The corners the detector finds in both cameras' frames of the marker over the
    /// exposure's sub-poses `poses` (the last is the frame's instant): a camera whose image
    /// holds no detection sees no corner.
    pub fn observe(&mut self, rig: &StereoRig, poses: &[Isometry3<f64>]) -> StereoObservation {
        let id = self.spec.tag_id;
        render(&rig.left, &self.scene, poses, &self.spec, &mut self.rng, &mut self.frame.left);
        render(&rig.right, &self.scene, poses, &self.spec, &mut self.rng, &mut self.frame.right);
        self.frame.left_corners = self.detectors[0].detect(&self.frame.left, id);
        self.frame.right_corners = self.detectors[1].detect(&self.frame.right, id);
        let seen = |c: Option<[Vector2<f64>; 4]>| c.map_or([None; 4], |c| c.map(Some));
        StereoObservation { left: seen(self.frame.left_corners), right: seen(self.frame.right_corners) }
    }

    /// The last frame [`Imager::observe`] made.
    pub fn frame(&self) -> &ImageFrame {
        &self.frame
    }

    /// The settings it renders with.
    pub fn spec(&self) -> &SensingSpec {
        &self.spec
    }
}
