//! Rendering one camera's frame: the tag on its plate over the background, seen through the
//! camera's lens, each pixel the mean of point samples over its area and over the sub-poses
//! of the exposure, then shot and read noise.
//!
//! Pixel centres are at whole coordinates (OpenCV's and the AprilTag detector's
//! convention): pixel (u, v) covers [u − ½, u + ½] × [v − ½, v + ½].

use nalgebra::{Isometry3, Matrix3, Point3, Vector2, Vector3};

use super::noise::NormalTable;
use super::spec::SensingSpec;
use super::tag::{TagPattern, TAG_BLACK_CELLS, TAG_CELLS};
use crate::rng::Rng;
use crate::vision::{distort_pixel, Camera, Marker, MIN_DEPTH};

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
}

/// What the camera looks at: the tag on its plate, in the marker's frame, and the grey levels.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pattern: TagPattern,
    /// The tag's top-left outer black corner (the marker's corner 1), marker frame (m).
    origin: Vector2<f64>,
    /// Unit vectors along the tag's columns (corner 1 → 2) and rows (corner 1 → 4).
    col_axis: Vector2<f64>,
    row_axis: Vector2<f64>,
    /// One cell's side (m) and half the plate's side (m).
    cell_m: f64,
    half_plate_m: f64,
    /// The plate's four corners in the marker frame (m).
    plate_corners: [Vector3<f64>; 4],
    /// The corners where a region that is not convex turns inward (the plate's, for the
    /// background, and the tag's white ring's outer corners, for the plate), marker frame (m).
    reflex_corners: [Vector3<f64>; 8],
    /// The sensor noise's standard normal draws.
    normal: NormalTable,
    black: f32,
    white: f32,
    background: f32,
}

impl Scene {
    /// The tag `pattern` printed so that its outer black square's corners are `marker`'s
    /// corners 1–4 (top-left, top-right, bottom-right, bottom-left seen from the front), on
    /// a plate of `spec`'s side.
    pub fn new(pattern: TagPattern, marker: &Marker, spec: &SensingSpec) -> Scene {
        let c = marker.corners.map(|c| c.xy());
        let side = marker.side;
        let (col_axis, row_axis) = ((c[1] - c[0]) / side, (c[3] - c[0]) / side);
        let half = spec.plate_side(side) / 2.0;
        let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
        let corner = |s: f64, t: f64| {
            let p = centre + col_axis * (s * half) + row_axis * (t * half);
            Vector3::new(p.x, p.y, 0.0)
        };
        let ring = |s: f64, t: f64| {
            let p = centre
                + (col_axis * s + row_axis * t) * (side * TAG_CELLS as f64 / TAG_BLACK_CELLS as f64 / 2.0);
            Vector3::new(p.x, p.y, 0.0)
        };
        let plate_corners = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
        let ring_corners = [ring(-1.0, -1.0), ring(1.0, -1.0), ring(1.0, 1.0), ring(-1.0, 1.0)];
        let mut reflex_corners = [Vector3::zeros(); 8];
        reflex_corners[..4].copy_from_slice(&plate_corners);
        reflex_corners[4..].copy_from_slice(&ring_corners);
        Scene {
            pattern,
            reflex_corners,
            normal: NormalTable::new(),
            origin: c[0],
            col_axis,
            row_axis,
            cell_m: side / TAG_BLACK_CELLS as f64,
            half_plate_m: half,
            plate_corners,
            black: f32::from(spec.black),
            white: f32::from(spec.white),
            background: f32::from(spec.background),
        }
    }

    /// Which region the point (x, y) of the marker's plane (marker frame, m) is in: a cell
    /// of the tag (row · 10 + column, the white ring's cells included), the plate around it
    /// ([`PLATE`]) or the background ([`BACKGROUND`]).
    fn cell(&self, p: Vector2<f64>) -> i32 {
        let d = p - self.origin;
        let (along_col, along_row) = (d.dot(&self.col_axis), d.dot(&self.row_axis));
        // The plate is centred on the tag, four cells from its corner along each axis.
        let half_tag = 4.0 * self.cell_m;
        if (along_col - half_tag).abs() > self.half_plate_m
            || (along_row - half_tag).abs() > self.half_plate_m
        {
            return BACKGROUND;
        }
        let (row, col) = (along_row / self.cell_m + 1.0, along_col / self.cell_m + 1.0);
        let cells = 0.0..TAG_CELLS as f64;
        if cells.contains(&row) && cells.contains(&col) {
            (row as i32) * TAG_CELLS as i32 + col as i32
        } else {
            PLATE
        }
    }

    /// The grey level of a region [`Scene::cell`] names.
    fn shade_of(&self, cell: i32) -> f32 {
        match cell {
            BACKGROUND => self.background,
            PLATE => self.white,
            c => {
                let (row, col) = ((c / TAG_CELLS as i32) as usize, (c % TAG_CELLS as i32) as usize);
                if self.pattern.black[row][col] {
                    self.black
                } else {
                    self.white
                }
            }
        }
    }
}

/// [`Scene::cell`] of a point off the plate.
const BACKGROUND: i32 = -1;

/// [`Scene::cell`] of a point on the plate but outside the tag.
const PLATE: i32 = -2;

/// G = H⁻¹, with H the homography from the marker plane (x, y, 1) to the camera's ideal
/// normalised image: H = [r₁ r₂ t] of `camera`·`base_from_marker`. G of a normalised point
/// gives the plane point in homogeneous form, third entry positive in front of the camera.
fn image_to_plane(camera: &Camera, base_from_marker: &Isometry3<f64>) -> Option<Matrix3<f64>> {
    let a = camera.rotation * base_from_marker.rotation.to_rotation_matrix().into_inner();
    let b = camera.rotation * base_from_marker.translation.vector + camera.translation;
    Matrix3::from_columns(&[a.column(0).into_owned(), a.column(1).into_owned(), b]).try_inverse()
}

/// The pixel rectangle [u0, u1) × [v0, v1) the plate can cover at any of `poses` (with a
/// margin for the lens and the samples), or the whole image when a plate corner is behind
/// the camera.
fn region(camera: &Camera, scene: &Scene, poses: &[Isometry3<f64>]) -> [u32; 4] {
    let (w, h) = (camera.width, camera.height);
    let (mut lo, mut hi) = (Vector2::repeat(f64::INFINITY), Vector2::repeat(f64::NEG_INFINITY));
    for pose in poses {
        for c in &scene.plate_corners {
            let p_cam = camera.to_camera(&(pose * Point3::from(*c)).coords);
            if p_cam.z <= MIN_DEPTH {
                return [0, w, 0, h];
            }
            let px = distort_pixel(camera, &camera.pixel_of_camera_point(&p_cam));
            lo = lo.inf(&px);
            hi = hi.sup(&px);
        }
    }
    // Barrel distortion can bow a straight edge outward past its corners' box.
    let margin = 3.0 + if camera.distortion.is_none() { 0.0 } else { 0.05 * (hi - lo).max() };
    let clip = |x: f64, n: u32| x.clamp(0.0, f64::from(n)) as u32;
    [
        clip((lo.x - margin).floor(), w),
        clip((hi.x + margin).ceil() + 1.0, w),
        clip((lo.y - margin).floor(), h),
        clip((hi.y + margin).ceil() + 1.0, h),
    ]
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

/// The region ([`Scene::cell`]) a ray meets through a sub-pose's image-to-plane map.
type CellOf<'a> = dyn Fn(&Option<Matrix3<f64>>, &Vector3<f64>) -> i32 + 'a;

/// The region of every pixel corner (u ± ½, v ± ½) of the `size` grid from pixel `origin`,
/// at every sub-pose's map (pose-major, then rows): a pixel whose four corners lie in one
/// convex region (a tag cell) lies wholly in it and needs no samples.
fn corner_cells(
    maps: &[Option<Matrix3<f64>>],
    origin: [u32; 2],
    size: [usize; 2],
    ray: &dyn Fn(Vector2<f64>) -> Vector3<f64>,
    cell: &CellOf<'_>,
) -> Vec<i32> {
    let [cw, ch] = size;
    let mut corners = vec![BACKGROUND; cw * ch * maps.len()];
    for j in 0..ch {
        for i in 0..cw {
            let r = ray(Vector2::new(
                f64::from(origin[0]) + i as f64 - 0.5,
                f64::from(origin[1]) + j as f64 - 0.5,
            ));
            for (m, map) in maps.iter().enumerate() {
                corners[(m * ch + j) * cw + i] = cell(map, &r);
            }
        }
    }
    corners
}

/// Which pixels of the `size` block from `origin` lie within a pixel of an inward corner of
/// the background or the plate (regions that are not convex) at any sub-pose: they are
/// sampled whatever their corners say.
fn near_reflex_corners(
    camera: &Camera,
    scene: &Scene,
    poses: &[Isometry3<f64>],
    origin: [u32; 2],
    size: [usize; 2],
) -> Vec<bool> {
    let [pw, ph] = size;
    let mut near = vec![false; pw * ph];
    for pose in poses {
        for c in &scene.reflex_corners {
            let p_cam = camera.to_camera(&(pose * Point3::from(*c)).coords);
            if p_cam.z <= MIN_DEPTH {
                continue;
            }
            let px = distort_pixel(camera, &camera.pixel_of_camera_point(&p_cam));
            let (cu, cv) =
                (px.x.round() as i64 - i64::from(origin[0]), px.y.round() as i64 - i64::from(origin[1]));
            for dv in -1..=1 {
                for du in -1..=1 {
                    let (iu, iv) = (cu + du, cv + dv);
                    if (0..pw as i64).contains(&iu) && (0..ph as i64).contains(&iv) {
                        near[iv as usize * pw + iu as usize] = true;
                    }
                }
            }
        }
    }
    near
}

/// `camera`'s frame of `scene` over the exposure's sub-poses `poses` (at least one), into
/// `image` (resized to the camera's resolution); noise drawn from `rng` when `spec` asks.
pub fn render(
    camera: &Camera,
    scene: &Scene,
    poses: &[Isometry3<f64>],
    spec: &SensingSpec,
    rng: &mut Rng,
    image: &mut GrayImage,
) {
    let (w, h) = (camera.width, camera.height);
    image.width = w;
    image.height = h;
    let mut levels = vec![scene.background; (w * h) as usize];
    let maps: Vec<Option<Matrix3<f64>>> = poses.iter().map(|p| image_to_plane(camera, p)).collect();
    let [u0, u1, v0, v1] = region(camera, scene, poses);
    let ray = |px: Vector2<f64>| {
        let ideal = camera.distortion.undistort(&camera.normalise(&px));
        Vector3::new(ideal.x, ideal.y, 1.0)
    };
    let cell = |map: &Option<Matrix3<f64>>, ray: &Vector3<f64>| match map.map(|g| g * ray) {
        Some(q) if q.z > 0.0 => scene.cell(q.xy() / q.z),
        _ => BACKGROUND,
    };
    let (cw, ch) = ((u1 - u0 + 1) as usize, (v1 - v0 + 1) as usize);
    let corners = corner_cells(&maps, [u0, v0], [cw, ch], &ray, &cell);
    let (pw, ph) = (cw - 1, ch - 1);
    let sample_anyway = near_reflex_corners(camera, scene, poses, [u0, v0], [pw, ph]);
    let n = spec.supersampling.max(1);
    let offsets = sample_offsets(n);
    let weight = 1.0 / (n * n) as f32 / maps.len() as f32;
    for v in v0..v1 {
        for u in u0..u1 {
            let (i, j) = ((u - u0) as usize, (v - v0) as usize);
            let uniform = |m: usize| {
                let at = |di: usize, dj: usize| corners[(m * ch + j + dj) * cw + i + di];
                let c = at(0, 0);
                (at(1, 0) == c && at(0, 1) == c && at(1, 1) == c && c >= 0).then_some(c)
            };
            // A pixel wholly inside one cell in every sub-pose takes those cells' shades
            // (summed without a buffer: this runs once per pixel).
            let whole = if sample_anyway[j * pw + i] {
                None
            } else {
                (0..maps.len()).try_fold(0.0f32, |sum, m| uniform(m).map(|c| sum + scene.shade_of(c)))
            };
            levels[(v * w + u) as usize] = match whole {
                Some(sum) => sum / maps.len() as f32,
                None => {
                    let mut sum = 0.0f32;
                    for (du, dv) in &offsets {
                        let r = ray(Vector2::new(f64::from(u) + du, f64::from(v) + dv));
                        for map in &maps {
                            sum += scene.shade_of(cell(map, &r));
                        }
                    }
                    sum * weight
                }
            };
        }
    }
    image.pixels.clear();
    image.pixels.reserve(levels.len());
    add_noise_into(&levels, spec, &scene.normal, rng, &mut image.pixels);
}

/// `levels` with shot noise (Poisson in the electrons, drawn as its Gaussian limit) and read
/// noise when `spec` has them (one draw of `rng` per pixel, through `normal`; none drawn
/// otherwise), each rounded to its 8-bit grey level and appended to `pixels`. One pass: σ is
/// computed once per run of equal levels (the background's, mostly), the same bits as per pixel.
fn add_noise_into(
    levels: &[f32],
    spec: &SensingSpec,
    normal: &NormalTable,
    rng: &mut Rng,
    pixels: &mut Vec<u8>,
) {
    let gain = if spec.full_well_e > 0.0 { f64::from(spec.white) / spec.full_well_e } else { 0.0 };
    let read = spec.read_noise_dn;
    if gain == 0.0 && read == 0.0 {
        pixels.extend(levels.iter().map(|&l| grey_level(l)));
        return;
    }
    let sigma_of = |l: f32| (f64::from(l).max(0.0) * gain + read * read).sqrt();
    let mut last = (f32::NAN, 0.0);
    for &l in levels {
        if l != last.0 {
            last = (l, sigma_of(l));
        }
        pixels.push(grey_level((f64::from(l) + last.1 * normal.draw(rng)) as f32));
    }
}

/// `x.round().clamp(0.0, 255.0) as u8` (halves away from zero, NaN to 0) without the call
/// `round` is on this target: the truncation and the fraction are exact for 0 < x < 255.
fn grey_level(x: f32) -> u8 {
    if x.is_nan() || x <= 0.0 {
        return 0;
    }
    if x >= 255.0 {
        return 255;
    }
    let whole = x as u32;
    (whole + u32::from(x - whole as f32 >= 0.5)) as u8
}

#[cfg(test)]
mod tests {
    use super::grey_level;

    /// The reference: what the renderer wrote before `grey_level`.
    fn rounded(x: f32) -> u8 {
        x.round().clamp(0.0, 255.0) as u8
    }

    #[test]
    fn grey_levels_are_rounded_as_before_bit_for_bit() {
        // Every f32 within 64 representable steps of each half and whole number in
        // [−2, 258] but zero, the specials, and a million values spread over [−10, 300].
        for k in (-4..=516).filter(|k| *k != 0) {
            let centre = k as f32 / 2.0;
            let bits = centre.to_bits();
            for step in 0..=128u32 {
                let x = f32::from_bits(bits - 64 + step);
                assert_eq!(grey_level(x), rounded(x), "{x:e} ({:#x})", x.to_bits());
            }
        }
        let specials =
            [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, -0.0, 0.0, f32::MIN_POSITIVE, -f32::MIN_POSITIVE];
        for x in specials.into_iter().chain([0.49999997, 0.5, 254.49998, 254.5, 255.5, 1e-30]) {
            assert_eq!(grey_level(x), rounded(x), "{x:e}");
        }
        let mut rng = crate::rng::Rng::seeded(5);
        for _ in 0..1_000_000 {
            let x = ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 310.0 - 10.0) as f32;
            assert_eq!(grey_level(x), rounded(x), "{x:e}");
        }
    }
}
