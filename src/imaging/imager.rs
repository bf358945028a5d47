//! Images mode's frame: both cameras render the scene, the detector finds the tag in each.
//!
//! As a tracker does, the detector searches each camera's frame in a window around where it
//! last found the tag (`[sensing] detector_search = "tracked"`, the default), and the whole
//! frame when it has not found it before or the window holds no tag. Only the window is
//! rendered; a frame the recording keeps is rendered whole afterwards, the same pixels
//! (`render_window`), so the recording shows what the camera saw.

use nalgebra::{Isometry3, Vector2};

use super::detect::TagDetector;
use super::noise::frame_key;
use super::render::{render_window, GrayImage, Scene, Window};
use super::spec::{DetectorSearch, SensingSpec};
use super::tag::TagPattern;
use crate::error::Result;
use crate::vision::{Camera, Marker, StereoObservation, StereoRig};

/// The rendered frames of both cameras and what the detector found in them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImageFrame {
    /// The left camera's image: the window the detector searched, or the whole frame
    /// ([`Imager::whole_frame`]).
    pub left: GrayImage,
    /// The right camera's image.
    pub right: GrayImage,
    /// The detected corners 1–4 in each image (px of the whole frame, as the lens put them);
    /// None where the tag was not found.
    pub left_corners: Option<[Vector2<f64>; 4]>,
    /// The right image's detected corners.
    pub right_corners: Option<[Vector2<f64>; 4]>,
    /// Where in each camera's frame the detector found the tag (or last searched for it):
    /// left, right.
    pub windows: [Window; 2],
    /// Whether each camera's tag was searched for in the whole frame (no window to track it
    /// in, or the window held no tag): left, right.
    pub searched_whole: [bool; 2],
}

impl ImageFrame {
    /// Camera `c`'s image (0: left, 1: right).
    fn image_mut(&mut self, c: usize) -> &mut GrayImage {
        if c == 0 {
            &mut self.left
        } else {
            &mut self.right
        }
    }

    /// Camera `c`'s detected corners (0: left, 1: right).
    fn corners(&self, c: usize) -> Option<[Vector2<f64>; 4]> {
        if c == 0 {
            self.left_corners
        } else {
            self.right_corners
        }
    }

    /// Camera `c`'s detected corners, to set.
    fn corners_mut(&mut self, c: usize) -> &mut Option<[Vector2<f64>; 4]> {
        if c == 0 {
            &mut self.left_corners
        } else {
            &mut self.right_corners
        }
    }
}

/// What the last exposure was: enough to render its frames again.
#[derive(Clone, Debug)]
struct Exposure {
    rig: StereoRig,
    poses: Vec<Isometry3<f64>>,
    keys: [u64; 2],
}

/// The camera side of images mode: the scene, the sensor's noise and the detector.
#[derive(Clone, Debug)]
pub struct Imager {
    spec: SensingSpec,
    scene: Scene,
    seed: u64,
    /// Frames exposed so far (each one image per camera).
    exposures: u64,
    last: Option<Exposure>,
    detectors: [TagDetector; 2],
    frame: ImageFrame,
}

/// The smallest search window's side (px).
const MIN_WINDOW_PX: f64 = 64.0;
/// The search window's margin around the last detected corners: this share of their span,
/// plus [`WINDOW_MARGIN_PX`] (room for the tag's white ring and for the motion between frames).
const WINDOW_MARGIN_SHARE: f64 = 0.15;
/// See [`WINDOW_MARGIN_SHARE`] (px).
const WINDOW_MARGIN_PX: f64 = 16.0;
/// Window sides are multiples of this (px), so that a few sizes recur and the detector keeps
/// a decoder for each.
const WINDOW_STEP_PX: u32 = 16;
/// Window origins are multiples of this (px): the detector's threshold tiles (4 px of the
/// image decimated twice, 8 px here) then fall where they fall in the whole frame.
const WINDOW_ALIGN_PX: u32 = 8;

/// The square window, its side a multiple of [`WINDOW_STEP_PX`] and its origin aligned,
/// that holds `corners` with their margin in `camera`'s image; None when it would not be
/// smaller than the image.
pub fn search_window(camera: &Camera, corners: &[Vector2<f64>; 4]) -> Option<Window> {
    let lo = corners.iter().fold(Vector2::repeat(f64::INFINITY), |a, c| a.inf(c));
    let hi = corners.iter().fold(Vector2::repeat(f64::NEG_INFINITY), |a, c| a.sup(c));
    let span = (hi - lo).max();
    let want = (span + 2.0 * (WINDOW_MARGIN_SHARE * span + WINDOW_MARGIN_PX)).max(MIN_WINDOW_PX);
    let side = (want / f64::from(WINDOW_STEP_PX)).ceil() as u32 * WINDOW_STEP_PX;
    if side >= camera.width || side >= camera.height {
        return None;
    }
    let centre = (lo + hi) / 2.0;
    let origin = |c: f64, n: u32| {
        let start = (c - f64::from(side) / 2.0).max(0.0) as u32;
        (start.min(n - side) / WINDOW_ALIGN_PX) * WINDOW_ALIGN_PX
    };
    Some(Window {
        u0: origin(centre.x, camera.width),
        v0: origin(centre.y, camera.height),
        width: side,
        height: side,
    })
}

impl Imager {
    /// The imager of `spec` for `marker`, its noise keyed by `seed`. An error when the tag id
    /// is not in the family.
    pub fn new(spec: &SensingSpec, marker: &Marker, seed: u64) -> Result<Imager> {
        let scene = Scene::new(TagPattern::tag36h11(spec.tag_id)?, marker, spec);
        let detector = TagDetector::new(spec.detector_decimate);
        Ok(Imager {
            spec: spec.clone(),
            scene,
            seed,
            exposures: 0,
            last: None,
            detectors: [detector.clone(), detector],
            frame: ImageFrame::default(),
        })
    }

    /// The corners the detector finds in both cameras' frames of the marker over the
    /// exposure's sub-poses `poses` (the last is the frame's instant; kept to render the
    /// frame again whole): a camera whose image holds no detection sees no corner.
    pub fn observe(&mut self, rig: &StereoRig, poses: Vec<Isometry3<f64>>) -> StereoObservation {
        let keys = [0, 1].map(|c| frame_key(self.seed, self.exposures, c));
        self.exposures += 1;
        let exposure = Exposure { rig: *rig, poses, keys };
        for (c, camera) in [&rig.left, &rig.right].into_iter().enumerate() {
            self.search(c, camera, &exposure);
        }
        self.last = Some(exposure);
        let seen = |c: usize| self.frame.corners(c).map_or([None; 4], |c| c.map(Some));
        StereoObservation { left: seen(0), right: seen(1) }
    }

    /// Camera `c`'s detection in its window, and in its whole frame when that finds nothing.
    fn search(&mut self, c: usize, camera: &Camera, exposure: &Exposure) {
        let tracked = match self.spec.detector_search {
            // The last frame's corners, where the tag was last found.
            DetectorSearch::Tracked => self.frame.corners(c).and_then(|t| search_window(camera, &t)),
            DetectorSearch::Whole => None,
        };
        let mut window = tracked.unwrap_or_else(|| Window::full(camera));
        let mut found = self.detect_in(c, camera, exposure, &window);
        let whole = tracked.is_none() || found.is_none();
        if found.is_none() && tracked.is_some() {
            window = Window::full(camera);
            found = self.detect_in(c, camera, exposure, &window);
        }
        self.frame.windows[c] = window;
        self.frame.searched_whole[c] = whole;
        *self.frame.corners_mut(c) = found;
    }

    /// Render camera `c`'s `window` of `exposure` and detect the tag in it (corners in the
    /// whole frame's pixels).
    fn detect_in(
        &mut self,
        c: usize,
        camera: &Camera,
        exposure: &Exposure,
        window: &Window,
    ) -> Option<[Vector2<f64>; 4]> {
        let image = self.frame.image_mut(c);
        render_window(camera, &self.scene, &exposure.poses, &self.spec, exposure.keys[c], window, image);
        let offset = Vector2::new(f64::from(window.u0), f64::from(window.v0));
        self.detectors[c].detect(image, self.spec.tag_id).map(|k| k.map(|p| p + offset))
    }

    /// The last frame [`Imager::observe`] made: each camera's searched window.
    pub fn frame(&self) -> &ImageFrame {
        &self.frame
    }

    /// The last frame with each camera's whole image, rendered again (the same pixels in the
    /// windows the detector searched) and the same detections.
    pub fn whole_frame(&self) -> ImageFrame {
        let mut frame = self.frame.clone();
        if let Some(e) = &self.last {
            for (c, camera) in [&e.rig.left, &e.rig.right].into_iter().enumerate() {
                if !frame.windows[c].is_full(camera) {
                    let image = frame.image_mut(c);
                    let window = Window::full(camera);
                    render_window(camera, &self.scene, &e.poses, &self.spec, e.keys[c], &window, image);
                }
            }
        }
        frame
    }

    /// The settings it renders with.
    pub fn spec(&self) -> &SensingSpec {
        &self.spec
    }
}
