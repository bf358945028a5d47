//! The tag detector: kornia-apriltag (a pure-Rust port of the reference AprilTag library)
//! on a rendered frame, its corners put in the marker's corner order and refined to
//! sub-pixel accuracy (`refine`).

use kornia_apriltag::family::TagFamilyKind;
use kornia_apriltag::{AprilTagDecoder, DecodeTagsConfig};
use kornia_image::{Image, ImageSize};
use nalgebra::Vector2;

use super::refine::refine_corners;
use super::render::GrayImage;

/// The tag-frame coordinates of the marker's corners 1–4: the printed tag's top-left,
/// top-right, bottom-right and bottom-left (the detector's tag frame has y down the rows).
const TAG_CORNERS: [(f32, f32); 4] = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];

/// Where the detector puts the centre of pixel (0, 0): the reference AprilTag library (and
/// its port) counts pixel (u, v) as the square [u, u + 1] × [v, v + 1], so its centre is at
/// (u + ½, v + ½); OpenCV's convention, and this crate's, put it at (u, v).
const PIXEL_CENTRE: Vector2<f64> = Vector2::new(0.5, 0.5);

/// Decoders kept, one per image size (the search windows' few sizes and the whole frame's).
const DECODERS: usize = 12;

/// A tag36h11 detector, its decoder for each image size built on first use (a clone starts
/// afresh: a decoder keeps only scratch buffers).
pub struct TagDetector {
    decimate: usize,
    /// The decoders by image size, the most recently used last.
    decoders: Vec<(ImageSize, AprilTagDecoder)>,
}

impl Clone for TagDetector {
    fn clone(&self) -> Self {
        TagDetector::new(self.decimate)
    }
}

impl std::fmt::Debug for TagDetector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TagDetector").field("decimate", &self.decimate).finish_non_exhaustive()
    }
}

impl TagDetector {
    /// A detector that searches quads on the image decimated by `decimate` (corners are
    /// refined on the full image).
    pub fn new(decimate: usize) -> TagDetector {
        TagDetector { decimate, decoders: Vec::new() }
    }

    fn decoder(&mut self, size: ImageSize) -> Option<&mut AprilTagDecoder> {
        match self.decoders.iter().position(|(s, _)| *s == size) {
            Some(i) => {
                let d = self.decoders.remove(i);
                self.decoders.push(d);
            }
            None => {
                let mut config = DecodeTagsConfig::new(vec![TagFamilyKind::Tag36H11]).ok()?;
                config.downscale_factor = self.decimate;
                config.min_tag_width = (8 / self.decimate).max(3);
                if self.decoders.len() == DECODERS {
                    self.decoders.remove(0);
                }
                self.decoders.push((size, AprilTagDecoder::new(config, size).ok()?));
            }
        }
        self.decoders.last_mut().map(|(_, d)| d)
    }

    /// The corners 1–4 of tag `id` in `image` (px, sub-pixel), or None when the detector
    /// does not find that tag (or finds it more than once).
    pub fn detect(&mut self, image: &GrayImage, id: u16) -> Option<[Vector2<f64>; 4]> {
        let size = ImageSize { width: image.width as usize, height: image.height as usize };
        let frame = Image::<u8, 1>::new(size, image.pixels.clone()).ok()?;
        let detections = self.decoder(size)?.decode(&frame).ok()?;
        let mut found = detections.iter().filter(|d| d.id == id);
        let det = found.next()?;
        if found.next().is_some() {
            return None;
        }
        // The quad's corners keep the order the quad search found them in; the decoded
        // homography knows which is which. Each marker corner is the quad corner nearest
        // the homography's image of its tag-frame corner.
        let corners = det.quad.corners.map(|c| Vector2::new(f64::from(c.x), f64::from(c.y)) - PIXEL_CENTRE);
        let mut out = [Vector2::zeros(); 4];
        for (slot, (x, y)) in out.iter_mut().zip(TAG_CORNERS) {
            let h = det.quad.homography_project(x, y);
            let h = Vector2::new(f64::from(h.x), f64::from(h.y)) - PIXEL_CENTRE;
            *slot = *corners
                .iter()
                .min_by(|a, b| (*a - h).norm().total_cmp(&(*b - h).norm()))
                .expect("four corners");
        }
        Some(refine_corners(image, &out))
    }
}
