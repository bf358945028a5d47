//! Rendering one camera's frame: the tag on its plate over the background, seen through the
//! camera's lens, each pixel the mean shade of its area over the sub-poses of the exposure,
//! then shot and read noise.
//!
//! Pixel centres are at whole coordinates (OpenCV's and the AprilTag detector's
//! convention): pixel (u, v) covers [u − ½, u + ½] × [v − ½, v + ½].
//!
//! A pixel's four corners, mapped onto the marker's plane, bound its footprint there (a
//! convex quadrilateral: a homography keeps straight lines), and the box they span in the
//! tag's cell coordinates says what the footprint meets (judged for 4 px blocks first): one
//! shade, which the pixel takes; two on either side of one straight line, whose share of
//! the pixel's area is exact (without a lens); or more, when the pixel is the mean of its
//! `supersampling`² point samples. Any window of a frame can be rendered alone, with the
//! pixels the whole frame has there (the noise is keyed by the pixel, `SensorNoise`).

use nalgebra::{Isometry3, Point3, Vector2};

use super::footprint::{half_plane_share, Footprints};
use super::noise::RowAt;
use super::scene::Meets;
pub use super::scene::Scene;
use super::spec::SensingSpec;
use crate::vision::{distort_pixel, Camera, MIN_DEPTH};

/// An 8-bit grey image, row-major, one byte per pixel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GrayImage {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// `width × height` grey levels, row 0 at the top.
    pub pixels: Vec<u8>,
}

impl GrayImage {
    /// The grey level at column `u`, row `v`.
    pub fn at(&self, u: u32, v: u32) -> u8 {
        self.pixels[(v * self.width + u) as usize]
    }

    /// The part of the image inside `window` (which it must hold).
    pub fn crop(&self, window: &Window) -> GrayImage {
        let mut pixels = Vec::with_capacity((window.width * window.height) as usize);
        for v in window.v0..window.v0 + window.height {
            let row = (v * self.width + window.u0) as usize;
            pixels.extend_from_slice(&self.pixels[row..row + window.width as usize]);
        }
        GrayImage { width: window.width, height: window.height, pixels }
    }
}

/// A rectangle of a camera's pixels: columns u0 … u0 + width − 1, rows v0 … v0 + height − 1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Window {
    /// The first column.
    pub u0: u32,
    /// The first row.
    pub v0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

impl Window {
    /// The whole of `camera`'s image.
    pub fn full(camera: &Camera) -> Window {
        Window { u0: 0, v0: 0, width: camera.width, height: camera.height }
    }

    /// Whether the window is the whole of `camera`'s image.
    pub fn is_full(&self, camera: &Camera) -> bool {
        *self == Window::full(camera)
    }
}

/// The pixel rectangle [u0, u1) × [v0, v1) of `window` the plate can cover at any of
/// `poses` (with a margin for the lens and the samples), or the whole window when a plate
/// corner is behind the camera.
fn region(camera: &Camera, scene: &Scene, poses: &[Isometry3<f64>], window: &Window) -> [u32; 4] {
    let (w0, w1, h0, h1) = (window.u0, window.u0 + window.width, window.v0, window.v0 + window.height);
    let (mut lo, mut hi) = (Vector2::repeat(f64::INFINITY), Vector2::repeat(f64::NEG_INFINITY));
    for pose in poses {
        for c in &scene.plate_corners {
            let p_cam = camera.to_camera(&(pose * Point3::from(*c)).coords);
            if p_cam.z <= MIN_DEPTH {
                return [w0, w1, h0, h1];
            }
            let px = distort_pixel(camera, &camera.pixel_of_camera_point(&p_cam));
            lo = lo.inf(&px);
            hi = hi.sup(&px);
        }
    }
    // Barrel distortion can bow a straight edge outward past its corners' box.
    let margin = 3.0 + if camera.distortion.is_none() { 0.0 } else { 0.05 * (hi - lo).max() };
    let clip = |x: f64, a: u32, b: u32| x.clamp(f64::from(a), f64::from(b)) as u32;
    let (u0, v0) = (clip((lo.x - margin).floor(), w0, w1), clip((lo.y - margin).floor(), h0, h1));
    [u0, clip((hi.x + margin).ceil() + 1.0, u0, w1), v0, clip((hi.y + margin).ceil() + 1.0, v0, h1)]
}

/// The n × n sample points of a pixel, offsets from its centre: a grid sheared by a cell's
/// n-th (an "n-rooks" pattern), so that the n² samples sit at n² distinct columns and rows.
/// A side along the pixel grid then meets a sample every 1/n² px instead of every 1/n: its
/// rendered position is off by at most 1/(2n²) px, not 1/(2n).
fn sample_offsets(n: u32) -> Vec<(f64, f64)> {
    let n2 = f64::from(n * n);
    (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (f64::from(i * n + j) + 0.5) / n2 - 0.5)
        .zip((0..n).flat_map(|i| (0..n).map(move |j| (f64::from(j * n + i) + 0.5) / n2 - 0.5)))
        .collect()
}

/// Pixels along a side of the blocks a region is judged by first: a block whose footprint
/// meets one shade is filled without looking at its pixels.
const BLOCK: u32 = 4;

/// `camera`'s frame of `scene` over the exposure's sub-poses `poses` (at least one), into
/// `image` (resized to the camera's resolution); the sensor's noise keyed by `noise_key`
/// (`noise::frame_key`) when `spec` asks for noise.
pub fn render(
    camera: &Camera,
    scene: &Scene,
    poses: &[Isometry3<f64>],
    spec: &SensingSpec,
    noise_key: u64,
    image: &mut GrayImage,
) {
    render_window(camera, scene, poses, spec, noise_key, &Window::full(camera), image);
}

/// The part `window` of [`render`]'s frame, the same pixels, into `image` (resized to the
/// window).
pub fn render_window(
    camera: &Camera,
    scene: &Scene,
    poses: &[Isometry3<f64>],
    spec: &SensingSpec,
    noise_key: u64,
    window: &Window,
    image: &mut GrayImage,
) {
    let view = Footprints::new(camera, scene, poses);
    let [u0, u1, v0, v1] = region(camera, scene, poses, window);
    let levels = region_levels(&view, spec, [u0, u1, v0, v1]);
    let rw = (u1 - u0) as usize;
    image.width = window.width;
    image.height = window.height;
    image.pixels.clear();
    image.pixels.reserve((window.width * window.height) as usize);
    let (noise, bg, out) = (&scene.noise, scene.background, &mut image.pixels);
    let w_end = window.u0 + window.width;
    for v in window.v0..window.v0 + window.height {
        let at = |u0: u32| RowAt { key: noise_key, width: camera.width, v, u0 };
        if (v0..v1).contains(&v) && rw > 0 {
            noise.flat_row_into(at(window.u0), (u0 - window.u0) as usize, bg, out);
            noise.row_into(at(u0), &levels[(v - v0) as usize * rw..][..rw], out);
            noise.flat_row_into(at(u1), (w_end - u1) as usize, bg, out);
        } else {
            noise.flat_row_into(at(window.u0), window.width as usize, bg, out);
        }
    }
}

/// The grey levels (before noise) of the pixels [u0, u1) × [v0, v1), row-major.
fn region_levels(view: &Footprints<'_>, spec: &SensingSpec, [u0, u1, v0, v1]: [u32; 4]) -> Vec<f32> {
    let maps = view.maps.len();
    let width = (u1 - u0) as usize;
    let mut levels = vec![view.scene.background; width * (v1 - v0) as usize];
    let offsets = sample_offsets(spec.supersampling.max(1));
    let (mut grid, mut block, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    for bv in (v0..v1).step_by(BLOCK as usize) {
        for bu in (u0..u1).step_by(BLOCK as usize) {
            let (eu, ev) = ((bu + BLOCK).min(u1), (bv + BLOCK).min(v1));
            let at = |u: u32, v: u32| (v - v0) as usize * width + (u - u0) as usize;
            let square = [(bu, bv), (eu, bv), (bu, ev), (eu, ev)]
                .map(|(u, v)| Vector2::new(f64::from(u) - 0.5, f64::from(v) - 0.5));
            block.clear();
            block.extend((0..maps).map(|m| view.meets(square.map(|c| view.cells_at(m, c)))));
            let whole = block.iter().try_fold(0.0f32, |sum, b| match b {
                Meets::Whole(s) => Some(sum + s),
                _ => None,
            });
            if let Some(sum) = whole {
                for v in bv..ev {
                    levels[at(bu, v)..at(eu, v)].fill(sum / maps as f32);
                }
                continue;
            }
            // A block one straight line splits (in every sub-pose): each pixel is on one side
            // of it or split by it, judged by its corners against the line alone.
            if split_lines(view, &block, &mut lines) {
                for v in bv..ev {
                    for u in bu..eu {
                        levels[at(u, v)] = split_block_level(&lines, offsets.len(), u, v);
                    }
                }
                continue;
            }
            let (cw, ch) = ((eu - bu + 1) as usize, (ev - bv + 1) as usize);
            view.corners_into([bu, bv], [cw, ch], &mut grid);
            for v in bv..ev {
                for u in bu..eu {
                    let (i, j) = ((u - bu) as usize, (v - bv) as usize);
                    let corners = |m: usize| {
                        let at = (m * ch + j) * cw + i;
                        [grid[at], grid[at + 1], grid[at + cw], grid[at + cw + 1]]
                    };
                    levels[at(u, v)] = pixel_level(view, &offsets, u, v, corners);
                }
            }
        }
    }
    levels
}

/// A sub-pose's footprint of a block: one shade, or two on either side of a line in pixel
/// coordinates (a·u + b·v + c ≥ 0 on the `above` side).
#[derive(Clone, Copy, Debug)]
enum BlockSide {
    Whole(f32),
    Line { line: [f64; 3], below: f32, above: f32 },
}

/// Each sub-pose's [`BlockSide`] of a block that `block` (its footprints) says is one shade
/// or split by one straight line in every sub-pose, into `lines`; false when a footprint
/// meets more, or with a lens.
fn split_lines(view: &Footprints<'_>, block: &[Meets], lines: &mut Vec<BlockSide>) -> bool {
    lines.clear();
    for (m, b) in block.iter().enumerate() {
        let side = match b {
            Meets::Whole(s) => BlockSide::Whole(*s),
            Meets::Split(split) => match view.split_line(m, split) {
                Some(line) => BlockSide::Line { line, below: split.below, above: split.above },
                None => return false,
            },
            Meets::Mixed => return false,
        };
        lines.push(side);
    }
    true
}

/// A pixel's mean shade over the sub-poses, one sub-pose at a time: the mean of the shades
/// when every sub-pose took one whole, otherwise the sum over the sub-poses of `samples` ×
/// their mean shade, over `samples` × the sub-poses.
struct PixelMean {
    samples: usize,
    whole: f32,
    all_whole: bool,
    total: f32,
}

impl PixelMean {
    fn new(samples: usize) -> PixelMean {
        PixelMean { samples, whole: 0.0, all_whole: true, total: 0.0 }
    }

    /// A sub-pose whose footprint has the one shade `s`.
    fn whole(&mut self, s: f32) {
        self.whole += s;
        self.total += s * self.samples as f32;
    }

    /// A sub-pose whose footprint's shades sum to `sum` over `samples` samples.
    fn sum(&mut self, sum: f32) {
        self.all_whole = false;
        self.total += sum;
    }

    /// A sub-pose whose footprint is `below` and `above` with `share` of its area above.
    fn split(&mut self, below: f32, above: f32, share: f64) {
        let (lo, hi) = (f64::from(below), f64::from(above));
        self.sum(((lo + share * (hi - lo)) * self.samples as f64) as f32);
    }

    /// The mean over `maps` sub-poses.
    fn level(&self, maps: usize) -> f32 {
        if self.all_whole {
            self.whole / maps as f32
        } else {
            self.total * (1.0 / self.samples as f32 / maps as f32)
        }
    }
}

/// Pixel (u, v)'s grey level in a block split by `lines` (one per sub-pose), as
/// [`pixel_level`] gives it: a pixel whose corners are all on one side of a sub-pose's line
/// takes that side's shade there, one the line crosses takes each side's share of its area.
fn split_block_level(lines: &[BlockSide], samples: usize, u: u32, v: u32) -> f32 {
    let (x, y) = (f64::from(u), f64::from(v));
    let mut mean = PixelMean::new(samples);
    for side in lines {
        match *side {
            BlockSide::Whole(s) => mean.whole(s),
            BlockSide::Line { line: [a, b, c], below, above } => {
                let f = |dx: f64, dy: f64| a * (x + dx) + b * (y + dy) + c >= 0.0;
                let corners = [f(-0.5, -0.5), f(0.5, -0.5), f(-0.5, 0.5), f(0.5, 0.5)];
                if corners.iter().all(|&k| k) {
                    mean.whole(above)
                } else if corners.iter().all(|&k| !k) {
                    mean.whole(below)
                } else {
                    mean.split(below, above, half_plane_share(a, b, c, x, y))
                }
            }
        }
    }
    mean.level(lines.len())
}

/// Pixel (u, v)'s grey level before noise, its corners at sub-pose m given by `corner(m)`:
/// a pixel whose footprint meets one shade in every sub-pose takes those shades; otherwise
/// the mean over the sub-poses of its area's shades: the exact share of each side where one
/// straight line splits the footprint in two shades (without a lens), the mean of its
/// point samples elsewhere.
fn pixel_level(
    view: &Footprints<'_>,
    offsets: &[(f64, f64)],
    u: u32,
    v: u32,
    corner: impl Fn(usize) -> [Option<Vector2<f64>>; 4],
) -> f32 {
    let maps = view.maps.len();
    let mut mean = PixelMean::new(offsets.len());
    for m in 0..maps {
        match view.meets(corner(m)) {
            Meets::Whole(s) => mean.whole(s),
            Meets::Split(split) => match view.split_share(m, u, v, &split) {
                Some(share) => mean.split(split.below, split.above, share),
                None => mean.sum(view.sample_sum(m, u, v, offsets, Some(&split))),
            },
            Meets::Mixed => mean.sum(view.sample_sum(m, u, v, offsets, None)),
        }
    }
    mean.level(maps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imaging::noise::frame_key;
    use crate::imaging::TagPattern;
    use crate::vision::Marker;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn camera() -> Camera {
        Camera::centred(600.0, 640, 480, &Isometry3::identity())
    }

    fn pose(distance_m: f64, yaw: f64, roll: f64, x: f64) -> Isometry3<f64> {
        let facing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let slant = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), yaw);
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll);
        Isometry3::from_parts(Translation3::new(x, -0.02, distance_m), facing * slant * turn)
    }

    /// The reference: every pixel sampled, none taken whole and none split.
    fn sampled_everywhere(
        camera: &Camera,
        scene: &Scene,
        poses: &[Isometry3<f64>],
        spec: &SensingSpec,
    ) -> Vec<u8> {
        let view = Footprints::new(camera, scene, poses);
        let offsets = sample_offsets(spec.supersampling);
        let mut out = Vec::new();
        for v in 0..camera.height {
            for u in 0..camera.width {
                out.push(super::super::noise::grey_level(view.sampled(u, v, &offsets)));
            }
        }
        out
    }

    /// How pixel (u, v)'s footprint meets the scene at the pose of `view` (one sub-pose).
    fn meets_of(view: &Footprints<'_>, u: u32, v: u32) -> Meets {
        let corners = [(0, 0), (1, 0), (0, 1), (1, 1)]
            .map(|(i, j)| Vector2::new(f64::from(u + i) - 0.5, f64::from(v + j) - 0.5));
        view.meets(corners.map(|c| view.cells_at(0, c)))
    }

    #[test]
    fn pixels_are_their_areas_shades() {
        let marker = Marker::square(0.1);
        let spec = SensingSpec { plate_side_m: 0.14, ..SensingSpec::default() };
        let scene = Scene::new(TagPattern::tag36h11(3).unwrap(), &marker, &spec);
        let cam = camera();
        // A 64 × 64 grid of point samples: a straight edge's share within 2/64 of the area.
        let grid: Vec<(f64, f64)> = (0..64)
            .flat_map(|i| {
                (0..64).map(move |j| ((f64::from(i) + 0.5) / 64.0 - 0.5, (f64::from(j) + 0.5) / 64.0 - 0.5))
            })
            .collect();
        // Small and large, slanted and turned, so that pixels meet cells' corners and edges
        // at every angle, the plate's corners included.
        for (d, yaw, roll, x) in
            [(0.9, 0.0, 0.0, 0.0), (0.45, 0.9, 0.4, 0.05), (1.6, -1.1, 2.2, -0.1), (0.3, 0.2, 0.78, 0.0)]
        {
            let p = pose(d, yaw, roll, x);
            let mut image = GrayImage::default();
            render(&cam, &scene, &[p], &spec, 0, &mut image);
            let reference = sampled_everywhere(&cam, &scene, &[p], &spec);
            let view = Footprints::new(&cam, &scene, &[p]);
            let mut splits = 0;
            for v in 0..cam.height {
                for u in 0..cam.width {
                    let k = (v * cam.width + u) as usize;
                    let Meets::Split(split) = meets_of(&view, u, v) else {
                        // Taken whole or sampled: the reference's pixel, bit for bit.
                        assert_eq!(image.pixels[k], reference[k], "pose {d} {yaw} {roll}: pixel ({u}, {v})");
                        continue;
                    };
                    splits += 1;
                    // Every sample of the pixel has the shade of its side of the line ...
                    let (mut above, mut total) = (0usize, 0usize);
                    for (du, dv) in &grid {
                        let px = Vector2::new(f64::from(u) + du, f64::from(v) + dv);
                        let a = view.cells_at(0, px).expect("in front");
                        let on_side = scene.split_shade(&split, a[split.axis]);
                        assert_eq!(
                            scene.shade_at(a),
                            on_side,
                            "pose {d} {yaw} {roll}: pixel ({u}, {v}) {split:?}"
                        );
                        above += usize::from(a[split.axis] >= split.at);
                        total += 1;
                    }
                    // ... and the line's share of the area is the samples' share.
                    let share = view.split_share(0, u, v, &split).expect("no lens");
                    let sampled = above as f64 / total as f64;
                    assert!(
                        (share - sampled).abs() <= 2.0 / 64.0,
                        "pose {d} {yaw} {roll}: ({u}, {v}) {share} vs {sampled}"
                    );
                }
            }
            assert!(splits > 100, "the poses have edges");
        }
    }

    #[test]
    fn a_half_planes_share_of_a_pixel_is_its_area() {
        use crate::imaging::footprint::half_plane_share;
        // x ≥ u: half; y ≥ v + 0.25: a quarter; x + y ≥ u + v: half (diagonal); the corner
        // x + y ≥ u + v + 0.5: an eighth; no crossing: all or nothing.
        let (u, v) = (7.0, 3.0);
        let cases = [
            ((1.0, 0.0, -u), 0.5),
            ((0.0, 1.0, -(v + 0.25)), 0.25),
            ((1.0, 1.0, -(u + v)), 0.5),
            ((1.0, 1.0, -(u + v + 0.5)), 0.125),
            ((1.0, 0.0, -(u + 2.0)), 0.0),
            ((-1.0, 0.0, u + 2.0), 1.0),
        ];
        for ((a, b, c), share) in cases {
            let got = half_plane_share(a, b, c, u, v);
            assert!((got - share).abs() < 1e-12, "{a} {b} {c}: {got}");
            // The other side has the rest.
            assert!((half_plane_share(-a, -b, -c, u, v) - (1.0 - share)).abs() < 1e-12);
        }
    }

    #[test]
    fn a_window_has_the_pixels_of_the_whole_frame_there() {
        let marker = Marker::square(0.1);
        let spec = SensingSpec {
            full_well_e: 9000.0,
            read_noise_dn: 2.0,
            exposure_s: 0.01,
            ..SensingSpec::default()
        };
        let scene = Scene::new(TagPattern::tag36h11(0).unwrap(), &marker, &spec);
        let mut cam = camera();
        cam.distortion.k1 = -0.2;
        let poses = [pose(0.7, 0.3, 0.1, 0.0), pose(0.7, 0.32, 0.12, 0.004)];
        let key = frame_key(11, 7, 1);
        let mut whole = GrayImage::default();
        render(&cam, &scene, &poses, &spec, key, &mut whole);
        for window in [
            Window { u0: 0, v0: 0, width: 640, height: 480 },
            Window { u0: 200, v0: 120, width: 256, height: 224 },
            Window { u0: 3, v0: 1, width: 7, height: 5 },
            Window { u0: 600, v0: 400, width: 40, height: 80 },
        ] {
            let mut part = GrayImage::default();
            render_window(&cam, &scene, &poses, &spec, key, &window, &mut part);
            assert_eq!(part, whole.crop(&window), "{window:?}");
        }
        // Another key, another noise; the same key, the same frame.
        let mut other = GrayImage::default();
        render(&cam, &scene, &poses, &spec, frame_key(11, 8, 1), &mut other);
        assert_ne!(other.pixels, whole.pixels);
        render(&cam, &scene, &poses, &spec, key, &mut other);
        assert_eq!(other, whole);
    }
}
