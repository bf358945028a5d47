//! How far a run's paths moved from a reference run's: Test 2's "effects of the camera errors
//! on the Cartesian and image trajectories", measured against the same law without the error.
//!
//! The measure is the Fréchet distance between the two recorded paths (polylines through the
//! samples): the smallest, over every way of walking both paths from start to end without
//! going back, of the largest distance between the two walkers. It compares the shapes of the
//! paths whatever the speed along them, so a run that only goes slower (a camera error that
//! acts as a gain change) has no shift; a pointwise comparison at equal times or equal
//! arc-length fractions would count the lag, or a small wobble that lengthens one path, as a
//! shift of the whole path.
//!
//! It is computed as the discrete Fréchet distance between the paths [`resampled`] to a fine
//! step, which is within 1.4 steps of the Fréchet distance of the polylines (the recorded
//! samples alone, up to 2.6 mm and 0.8 px apart in Test 2, would leave an error that large).

use nalgebra::{SVector, Vector2, Vector3};
use serde::Serialize;

use crate::sim::trajectory::Trajectory;

/// The step the marker paths are resampled to (m): the shift is within 1.4 × this (0.7 mm)
/// of the Fréchet distance of the recorded paths (a bound; in Test 2, steps of 0.2 mm and
/// 0.1 px give the same shifts within 0.01 mm and 0.01 px). The cost grows with the square of
/// the points per path: at this step Test 2's six comparisons take about 70 ms each, under a
/// tenth of the time its nine runs take to simulate; at 0.2 mm and 0.1 px, four times that.
pub const PATH_STEP_M: f64 = 5e-4;

/// The step the image paths are resampled to (px): within 0.35 px.
pub const IMAGE_STEP_PX: f64 = 0.25;

/// The paths of one run that a shift compares: the marker centre in the base frame, and each
/// corner in the left image over the samples where it was seen, [`resampled`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunPaths {
    /// The marker centre, resampled to [`PATH_STEP_M`] (m).
    pub marker_m: Vec<Vector3<f64>>,
    /// Corners 1–4 in the true left image, at the samples where each is seen, resampled to
    /// [`IMAGE_STEP_PX`] (px).
    pub left_px: [Vec<Vector2<f64>>; 4],
}

impl RunPaths {
    /// The paths a trajectory recorded.
    pub fn of(traj: &Trajectory) -> RunPaths {
        let marker = traj.samples.iter().map(|s| s.base_from_marker.translation.vector);
        let left_px = std::array::from_fn(|k| {
            resampled(traj.samples.iter().filter_map(|s| s.left_px[k]), IMAGE_STEP_PX)
        });
        RunPaths { marker_m: resampled(marker, PATH_STEP_M), left_px }
    }
}

/// The points of a path, leaving out each one within `resolution` of the last one kept (the
/// last point is always kept).
///
/// Every point left out, and the path through it, is within `resolution` of the kept point
/// just before it or of the segment that replaces it, so the Fréchet distance to any other
/// path moves by at most `resolution`; a run's last seconds, creeping onto the goal, shrink
/// to a few points.
pub fn thinned<const D: usize>(
    points: impl IntoIterator<Item = SVector<f64, D>>,
    resolution: f64,
) -> Vec<SVector<f64, D>> {
    let mut kept: Vec<SVector<f64, D>> = Vec::new();
    let mut last = None;
    for p in points {
        if kept.last().is_none_or(|k| (k - p).norm() > resolution) {
            kept.push(p);
            last = None;
        } else {
            last = Some(p);
        }
    }
    kept.extend(last);
    kept
}

/// The path [`thinned`] to a fifth of `step`, then with every segment longer than `step`
/// split evenly: consecutive points at most `step` apart, at most a few per `step` of length.
///
/// The discrete Fréchet distance of two such paths exceeds the Fréchet distance of their
/// polylines by at most the longest segment (Eiter & Mannila 1994), `step`, and thinning both
/// moves it by at most 2 × `step`/5.
pub fn resampled<const D: usize>(
    points: impl IntoIterator<Item = SVector<f64, D>>,
    step: f64,
) -> Vec<SVector<f64, D>> {
    let kept = thinned(points, step / 5.0);
    let mut out = Vec::with_capacity(kept.len());
    for (i, p) in kept.iter().enumerate() {
        if let Some(a) = i.checked_sub(1).map(|j| kept[j]) {
            let pieces = ((p - a).norm() / step).ceil() as usize;
            out.extend((1..pieces).map(|k| a + (p - a) * (k as f64 / pieces as f64)));
        }
        out.push(*p);
    }
    out
}

/// How far one run's paths are from its reference run's (`summary.json` keys of their own).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct PathShift {
    /// Discrete Fréchet distance between the marker-centre paths (mm); None for a run with no
    /// reference (the reference itself, or a scenario without camera errors).
    pub path_shift_mm: Option<f64>,
    /// The largest over the four corners of the discrete Fréchet distance between their
    /// left-image paths (px); None without a reference, or when a corner is seen in one run
    /// and never in the other.
    pub image_path_shift_px: Option<f64>,
}

/// The shift of `run`'s paths from `reference`'s.
pub fn path_shift(run: &RunPaths, reference: &RunPaths) -> PathShift {
    let path_shift_mm =
        frechet_distance(&run.marker_m, &reference.marker_m, |a, b| (a - b).norm_squared()).map(|d| d * 1e3);
    let mut image_path_shift_px = Some(0.0f64);
    for (a, b) in run.left_px.iter().zip(&reference.left_px) {
        let corner = match (a.is_empty(), b.is_empty()) {
            (true, true) => Some(0.0),
            _ => frechet_distance(a, b, |p, q| (p - q).norm_squared()),
        };
        image_path_shift_px = image_path_shift_px.zip(corner).map(|(worst, c)| worst.max(c));
    }
    PathShift { path_shift_mm, image_path_shift_px }
}

/// The discrete Fréchet distance between the polylines `a` and `b` (Eiter & Mannila 1994),
/// given the squared distance between two of their points; None if either is empty.
///
/// The coupling table is filled row by row, keeping one row: O(|a|·|b|) time, O(|b|) memory.
///
/// ```
/// use nalgebra::Vector2;
/// use vs6d_sim::sim::metrics::frechet_distance;
/// let line: Vec<_> = (0..=10).map(|i| Vector2::new(i as f64, 0.0)).collect();
/// let lifted: Vec<_> = line.iter().map(|p| p + Vector2::new(0.0, 2.0)).collect();
/// let d = frechet_distance(&line, &lifted, |p, q| (p - q).norm_squared());
/// assert_eq!(d, Some(2.0));
/// ```
pub fn frechet_distance<P>(a: &[P], b: &[P], squared_distance: impl Fn(&P, &P) -> f64) -> Option<f64> {
    if a.is_empty() || b.is_empty() {
        return None;
    }
    // row[j] = the squared distance of the best coupling of a[..=i] with b[..=j]; first a[0]
    // with every prefix of b, then one row per further point of a.
    let mut row: Vec<f64> = Vec::with_capacity(b.len());
    let mut worst = 0.0f64;
    for q in b {
        worst = worst.max(squared_distance(&a[0], q));
        row.push(worst);
    }
    for p in &a[1..] {
        let mut diagonal = row[0];
        row[0] = row[0].max(squared_distance(p, &b[0]));
        let mut left = row[0];
        for (cell, q) in row[1..].iter_mut().zip(&b[1..]) {
            let up = *cell;
            let best_before = diagonal.min(up).min(left);
            diagonal = up;
            left = squared_distance(p, q).max(best_before);
            *cell = left;
        }
    }
    Some(row[b.len() - 1].sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn d2(p: &Vector2<f64>, q: &Vector2<f64>) -> f64 {
        (p - q).norm_squared()
    }

    fn polyline(points: &[(f64, f64)]) -> Vec<Vector2<f64>> {
        points.iter().map(|&(x, y)| Vector2::new(x, y)).collect()
    }

    #[test]
    fn resampling_finds_the_shift_of_the_polylines_not_of_their_samples() {
        // The same segment, sampled at its ends and at its ends and middle: the polylines
        // coincide, but the middle sample is half a segment from either end.
        let ends = polyline(&[(0.0, 0.0), (1.0, 0.0)]);
        let three = polyline(&[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0)]);
        assert_eq!(frechet_distance(&ends, &three, d2), Some(0.5));
        let (a, b) = (resampled(ends.clone(), 0.01), resampled(three.clone(), 0.01));
        assert!(frechet_distance(&a, &b, d2).unwrap() <= 0.014, "{:?}", frechet_distance(&a, &b, d2));
        for path in [&a, &b] {
            assert_eq!((path[0], path[path.len() - 1]), (ends[0], ends[1]));
            assert!(path.windows(2).all(|w| (w[1] - w[0]).norm() <= 0.01 + 1e-12));
            assert!(path.len() <= 110, "{}", path.len());
        }
        // A path that lingers (a run creeping onto its goal) keeps only a few points there.
        let creeping: Vec<_> = (0..1000).map(|i| Vector2::new(1.0 - 0.001 * 0.99f64.powi(i), 0.0)).collect();
        assert!(resampled(creeping, 0.01).len() <= 3);
    }

    #[test]
    fn a_path_is_no_distance_from_itself_however_it_is_sampled() {
        let coarse: Vec<_> =
            (0..=20).map(|i| Vector2::new(i as f64 * 0.05, (i as f64 * 0.05).powi(2))).collect();
        assert_eq!(frechet_distance(&coarse, &coarse, d2), Some(0.0));
        // The same points, each held for a while (a run that lingers): still no shift.
        let lingering: Vec<_> = coarse.iter().flat_map(|p| std::iter::repeat_n(*p, 3)).collect();
        assert_eq!(frechet_distance(&coarse, &lingering, d2), Some(0.0));
    }

    #[test]
    fn a_slower_traversal_is_no_shift_where_equal_times_would_see_one() {
        // The same straight 1 m path, one walker twice as slow over the first half.
        let fast: Vec<_> = (0..=100).map(|i| Vector2::new(i as f64 / 100.0, 0.0)).collect();
        let slow: Vec<_> = (0..=150)
            .map(|i| Vector2::new(if i < 100 { i as f64 / 200.0 } else { (i - 50) as f64 / 100.0 }, 0.0))
            .collect();
        let d = frechet_distance(&fast, &slow, d2).unwrap();
        assert!(d <= 0.005 + 1e-12, "{d}");
        let at_equal_times = fast.iter().zip(&slow).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
        assert!(at_equal_times > 0.4, "{at_equal_times}");
    }

    #[test]
    fn a_bend_shows_as_its_height() {
        // A straight segment against one that bulges out by 0.3 in its middle.
        let straight: Vec<_> = (0..=100).map(|i| Vector2::new(i as f64 / 100.0, 0.0)).collect();
        let bent: Vec<_> = (0..=100)
            .map(|i| {
                let x = i as f64 / 100.0;
                Vector2::new(x, 0.3 * (std::f64::consts::PI * x).sin())
            })
            .collect();
        let d = frechet_distance(&straight, &bent, d2).unwrap();
        assert!((d - 0.3).abs() < 1e-9, "{d}");
    }

    #[test]
    fn order_matters_unlike_a_set_distance() {
        // Same points, walked backwards: the walkers start 1 apart.
        let forth = polyline(&[(0.0, 0.0), (0.5, 0.0), (1.0, 0.0)]);
        let back = polyline(&[(1.0, 0.0), (0.5, 0.0), (0.0, 0.0)]);
        assert_eq!(frechet_distance(&forth, &back, d2), Some(1.0));
    }

    #[test]
    fn a_textbook_pair() {
        // Two zig-zags: the walkers must each pass a point 1 from every point of the other.
        let a = polyline(&[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
        let b = polyline(&[(0.0, 1.0), (1.0, 0.0), (2.0, 1.0)]);
        assert_eq!(frechet_distance(&a, &b, d2), Some(1.0));
        assert_eq!(frechet_distance(&a, &[], d2), None);
        assert_eq!(frechet_distance(&a[..1], &b[..1], d2), Some(1.0));
    }

    #[test]
    fn a_corner_seen_in_one_run_only_leaves_the_image_shift_unmeasured() {
        let seen = polyline(&[(10.0, 10.0), (20.0, 10.0)]);
        let marker = vec![Vector3::zeros(), Vector3::x() * 0.01];
        let run = RunPaths {
            marker_m: marker.clone(),
            left_px: [seen.clone(), seen.clone(), seen.clone(), vec![]],
        };
        let mut reference = run.clone();
        reference.left_px[3] = seen.clone();
        reference.marker_m[1] = Vector3::x() * 0.012;
        let s = path_shift(&run, &reference);
        assert!((s.path_shift_mm.unwrap() - 2.0).abs() < 1e-9, "{s:?}");
        assert_eq!(s.image_path_shift_px, None);
        reference.left_px[3].clear();
        assert_eq!(path_shift(&run, &reference).image_path_shift_px, Some(0.0));
    }

    proptest! {
        #[test]
        fn thinning_moves_the_distance_by_at_most_the_resolution(
            a in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 1..40),
            b in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 1..40),
            resolution in 0.0f64..0.5,
        ) {
            let a: Vec<_> = a.into_iter().map(Vector2::from).collect();
            let b: Vec<_> = b.into_iter().map(Vector2::from).collect();
            let norm = |p: &Vector2<f64>, q: &Vector2<f64>| (p - q).norm();
            let thin_a = thinned(a.iter().copied(), resolution);
            prop_assert_eq!(thin_a.first(), a.first());
            prop_assert_eq!(thin_a.last(), a.last());
            for pair in thin_a.windows(2).take(thin_a.len().saturating_sub(2)) {
                prop_assert!(norm(&pair[0], &pair[1]) > resolution);
            }
            let full = frechet_distance(&a, &b, d2).unwrap();
            let thin = frechet_distance(&thin_a, &b, d2).unwrap();
            prop_assert!((full - thin).abs() <= resolution + 1e-12, "{full} vs {thin}");
        }

        #[test]
        fn bounded_by_the_endpoints_and_by_the_largest_pointwise_gap(
            a in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 1..12),
            b in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 1..12),
        ) {
            let a: Vec<_> = a.into_iter().map(Vector2::from).collect();
            let b: Vec<_> = b.into_iter().map(Vector2::from).collect();
            let d = frechet_distance(&a, &b, d2).unwrap();
            prop_assert_eq!(Some(d), frechet_distance(&b, &a, d2));
            // Every coupling pairs the starts and the ends.
            prop_assert!(d >= (a[0] - b[0]).norm() - 1e-12);
            prop_assert!(d >= (a[a.len() - 1] - b[b.len() - 1]).norm() - 1e-12);
            // And no coupling is worse than the farthest pair of points.
            let far = a.iter().flat_map(|p| b.iter().map(move |q| (p - q).norm())).fold(0.0, f64::max);
            prop_assert!(d <= far + 1e-12);
        }
    }
}
