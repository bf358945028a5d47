//! Sub-pixel corners: each side of the tag's outer black square re-located from the image
//! along its normal, a straight line fitted to each side, the corners where adjacent lines
//! cross.
//!
//! Along a normal the grey level climbs from the black border to the white ring. An area-
//! sampled step edge keeps its area: with the profile n(s) scaled to 0 on the black and 1 on
//! the white, ∫ n ds over [−R, R] is R − e, e the edge's offset along the normal. That
//! locates the edge without a threshold and without a model of the blur; the reference
//! detector's own refinement (the gradient along a few normals) is biased by up to a few
//! tenths of a pixel where a side runs along the pixel grid.

use nalgebra::{Matrix2, Vector2};

use super::render::GrayImage;

/// Profile samples per pixel along a normal.
const STEPS_PER_PX: f64 = 4.0;

/// Room for a profile's samples: `refine_corners` reaches at most 3 px either side.
const MAX_PROFILE: usize = 32;

/// Normals per pixel of a side's length.
const NORMALS_PER_PX: f64 = 2.0;

/// The part of each side sampled (from corner to corner): away from the corners, where the
/// other side's edge would enter the profile.
const SIDE_SPAN: (f64, f64) = (0.12, 0.88);

/// The edge's offset (px) along `normal` (unit, black to white) from `p`, by the area of the
/// profile over [−reach, reach], the grey levels sampled bilinearly (pixel centres at whole
/// coordinates); black and white are the profile's means over its first and last half
/// pixel. None when the profile leaves the image's pixel centres or has no contrast.
fn edge_offset(image: &GrayImage, p: Vector2<f64>, normal: Vector2<f64>, reach: f64) -> Option<f64> {
    let n = (2.0 * reach * STEPS_PER_PX).round() as usize;
    let ds = 2.0 * reach / n as f64;
    let end = (0.5 / ds).round().max(1.0) as usize;
    let start = p - normal * reach;
    let (stop, step) = (p + normal * reach, normal * ds);
    let inside = |q: Vector2<f64>| {
        q.x >= 0.0 && q.y >= 0.0 && q.x + 1.0 < f64::from(image.width) && q.y + 1.0 < f64::from(image.height)
    };
    // The profile is a segment: inside the image's pixel centres when both its ends are.
    if !(inside(start) && inside(stop)) || n >= MAX_PROFILE {
        return None;
    }
    let (width, height) = (image.width as usize, image.height as usize);
    let mut profile = [0.0f64; MAX_PROFILE];
    for (i, g) in profile[..=n].iter_mut().enumerate() {
        let q = start + step * i as f64;
        // Truncation through i32 is the floor here (q ≥ 0), one instruction on this target;
        // the clamp only guards the last step's rounding past the end.
        let (u, v) = ((q.x as i32 as usize).min(width - 2), (q.y as i32 as usize).min(height - 2));
        let (fu, fv) = (q.x - u as f64, q.y - v as f64);
        let at = v * width + u;
        let (top, bottom) = (&image.pixels[at..at + 2], &image.pixels[at + width..at + width + 2]);
        let top = f64::from(top[0]) + (f64::from(top[1]) - f64::from(top[0])) * fu;
        let bottom = f64::from(bottom[0]) + (f64::from(bottom[1]) - f64::from(bottom[0])) * fu;
        *g = top + (bottom - top) * fv;
    }
    let profile = &profile[..=n];
    let first: f64 = profile[..end].iter().sum();
    let last: f64 = profile[n + 1 - end..].iter().sum();
    let ends = profile[0] + profile[n];
    let inner: f64 = profile[1..n].iter().sum();
    // The trapezoid's area of the profile scaled to black 0, white 1: the scaling is affine,
    // so it is applied to the sums.
    let (black, white) = (first / end as f64, last / end as f64);
    if white - black < 10.0 {
        return None;
    }
    let area = ds * ((inner - (n - 1) as f64 * black) + 0.5 * (ends - 2.0 * black)) / (white - black);
    Some(reach - area)
}

/// The straight line (point, unit direction) through the edge points of the side from `a` to
/// `b` of the square centred at `centre`, its normal reaching `reach` px either side; None
/// when too few normals found the edge.
fn fit_side(
    image: &GrayImage,
    a: Vector2<f64>,
    b: Vector2<f64>,
    centre: Vector2<f64>,
    reach: f64,
) -> Option<(Vector2<f64>, Vector2<f64>)> {
    let along = (b - a).normalize();
    let mut normal = Vector2::new(-along.y, along.x);
    if normal.dot(&(a - centre)) < 0.0 {
        normal = -normal;
    }
    let count = (((b - a).norm() * (SIDE_SPAN.1 - SIDE_SPAN.0)) * NORMALS_PER_PX).ceil() as usize;
    let points: Vec<Vector2<f64>> = (0..=count)
        .filter_map(|i| {
            let t = SIDE_SPAN.0 + (SIDE_SPAN.1 - SIDE_SPAN.0) * i as f64 / count.max(1) as f64;
            let p = a + (b - a) * t;
            edge_offset(image, p, normal, reach).map(|e| p + normal * e)
        })
        .collect();
    if points.len() < 4 {
        return None;
    }
    // Total least squares: the line through the mean along the scatter's major axis.
    let mean = points.iter().sum::<Vector2<f64>>() / points.len() as f64;
    let scatter: Matrix2<f64> = points.iter().map(|p| (p - mean) * (p - mean).transpose()).sum();
    let eigen = scatter.symmetric_eigen();
    let major = if eigen.eigenvalues[0] > eigen.eigenvalues[1] { 0 } else { 1 };
    Some((mean, eigen.eigenvectors.column(major).into_owned()))
}

/// Where two lines (point, direction) cross; None when they are parallel.
fn crossing(l1: (Vector2<f64>, Vector2<f64>), l2: (Vector2<f64>, Vector2<f64>)) -> Option<Vector2<f64>> {
    let m = Matrix2::from_columns(&[l1.1, -l2.1]);
    let t = m.try_inverse()? * (l2.0 - l1.0);
    Some(l1.0 + l1.1 * t.x)
}

/// The four corners `corners` (in order around the square) of a dark square on a light ring,
/// each moved to where its two sides' fitted lines cross. The sides are searched within a
/// band that stays inside the square's border, an eighth of the square across; the corners
/// are returned unchanged when the square is too small for that or a side is not found, or
/// when a refined corner moved more than a pixel (the search started on the wrong edge).
pub fn refine_corners(image: &GrayImage, corners: &[Vector2<f64>; 4]) -> [Vector2<f64>; 4] {
    let centre = corners.iter().sum::<Vector2<f64>>() / 4.0;
    let mut lines = Vec::with_capacity(4);
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        // The border's width along this side's normal: an eighth of the square's, about a
        // quarter of the side's distance to the centre.
        let along = (b - a).normalize();
        let to_centre = ((a - centre).perp(&along)).abs();
        let reach = (to_centre / 5.0 - 0.8).min(3.0);
        if reach < 1.2 {
            return *corners;
        }
        match fit_side(image, a, b, centre, reach) {
            Some(line) => lines.push(line),
            None => return *corners,
        }
    }
    let mut out = *corners;
    for (k, slot) in out.iter_mut().enumerate() {
        // Corner k joins side k − 1 (from corner k − 1) and side k (to corner k + 1).
        match crossing(lines[(k + 3) % 4], lines[k]) {
            Some(c) if (c - corners[k]).norm() <= 1.0 => *slot = c,
            _ => return *corners,
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An area-sampled image of a dark square (25) with corners `square` on white (230).
    fn square_image(square: &[Vector2<f64>; 4]) -> GrayImage {
        let (w, h) = (120u32, 100u32);
        let n = 8;
        let inside = |p: Vector2<f64>| {
            (0..4).all(|k| {
                let (a, b) = (square[k], square[(k + 1) % 4]);
                (b - a).perp(&(p - a)) >= 0.0
            })
        };
        let mut pixels = Vec::new();
        for v in 0..h {
            for u in 0..w {
                let mut dark = 0;
                for i in 0..n {
                    for j in 0..n {
                        let p = Vector2::new(
                            f64::from(u) - 0.5 + (f64::from(i) + 0.5) / f64::from(n),
                            f64::from(v) - 0.5 + (f64::from(j) + 0.5) / f64::from(n),
                        );
                        dark += usize::from(inside(p));
                    }
                }
                let f = dark as f64 / f64::from(n * n);
                pixels.push((230.0 - 205.0 * f).round() as u8);
            }
        }
        GrayImage { width: w, height: h, pixels }
    }

    #[test]
    fn corners_of_a_turned_square_come_back_to_a_few_hundredths() {
        // Clockwise in the image (y down): the order the detector gives.
        let c = Vector2::new(60.3, 49.7);
        let turn = 0.31f64;
        let (s, k) = (turn.sin(), turn.cos());
        let half = 24.0;
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y): (f64, f64)| c + Vector2::new(k * x - s * y, s * x + k * y) * half);
        let image = square_image(&square);
        // Start a few tenths off, as the detector's corners are.
        let start = [0.3, -0.2, 0.25, -0.3].map(|d| Vector2::new(d, -d));
        let guess = [0, 1, 2, 3].map(|i| square[i] + start[i]);
        let refined = refine_corners(&image, &guess);
        for (r, t) in refined.iter().zip(&square) {
            assert!((r - t).norm() < 0.03, "{r:?} vs {t:?}");
        }
    }

    #[test]
    fn a_square_too_small_keeps_its_corners() {
        let square =
            [(50.0, 40.0), (53.0, 40.0), (53.0, 43.0), (50.0, 43.0)].map(|(x, y)| Vector2::new(x, y));
        let image = square_image(&square);
        assert_eq!(refine_corners(&image, &square), square);
    }
}
