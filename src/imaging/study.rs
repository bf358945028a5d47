//! The detector measured against the truth (issue 34): the tag rendered and detected at a
//! grid of distances and slants, with the scenario's sensor, lens and detector, each cell
//! over several rolls and noise draws; every corner's error against the true projection
//! through the lens, and a noise model fitted to it.
//!
//! The model is a zero-mean Gaussian per axis whose standard deviation grows as a power
//! of the distance and of 1/cos(slant), fitted by least squares on log σ over the cells:
//! σ(d, θ) = σ₀ · (d / 1 m)^α · (1 / cos θ)^β.

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector2, Vector3};

use super::detect::TagDetector;
use super::noise::frame_key;
use super::render::{render, GrayImage, Scene};
use super::spec::SensingSpec;
use super::tag::TagPattern;
use crate::error::Result;
use crate::vision::{distort_pixel, Camera, Marker};

/// The grid a study covers.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyGrid {
    /// Distances from the camera to the marker's centre, along the optical axis (m).
    pub distances_m: Vec<f64>,
    /// Slants of the marker's normal from the line of sight (deg).
    pub slants_deg: Vec<f64>,
    /// Frames per cell: each at its own roll about the marker's normal (evenly spread over a
    /// turn) and its own noise draw.
    pub draws: usize,
}

impl Default for StudyGrid {
    fn default() -> Self {
        StudyGrid {
            distances_m: vec![0.6, 0.9, 1.2, 1.6, 2.0],
            slants_deg: (0..=7).map(|i| 10.0 * f64::from(i)).collect(),
            draws: 16,
        }
    }
}

/// One cell of the grid: every corner error of its frames.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyCell {
    /// Distance (m).
    pub distance_m: f64,
    /// Slant (deg).
    pub slant_deg: f64,
    /// The marker's side in the image at this distance, fronto-parallel (px).
    pub side_px: f64,
    /// Frames rendered.
    pub frames: usize,
    /// Frames in which the tag was found.
    pub detected: usize,
    /// Each detected corner's error, detected − true (px), four per detected frame.
    pub errors_px: Vec<Vector2<f64>>,
}

impl StudyCell {
    /// The root-mean-square corner error, distance in the image (px); None with no detection.
    pub fn rms_px(&self) -> Option<f64> {
        let n = self.errors_px.len();
        (n > 0).then(|| (self.errors_px.iter().map(|e| e.norm_squared()).sum::<f64>() / n as f64).sqrt())
    }

    /// The mean error (the bias, px).
    pub fn mean_px(&self) -> Option<Vector2<f64>> {
        let n = self.errors_px.len();
        (n > 0).then(|| self.errors_px.iter().sum::<Vector2<f64>>() / n as f64)
    }

    /// The standard deviation per axis about the mean, both axes pooled (px).
    pub fn sigma_px(&self) -> Option<f64> {
        let n = self.errors_px.len();
        let mean = self.mean_px()?;
        (n > 1).then(|| {
            let ss: f64 = self.errors_px.iter().map(|e| (e - mean).norm_squared()).sum();
            (ss / (2 * n - 2) as f64).sqrt()
        })
    }
}

/// The fitted noise model and how well it fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseFit {
    /// σ at 1 m, fronto-parallel (px).
    pub sigma0_px: f64,
    /// The power of the distance.
    pub distance_exponent: f64,
    /// The power of 1/cos(slant).
    pub slant_exponent: f64,
    /// The fraction of the variance of log σ over the cells the model explains.
    pub r_squared_log: f64,
    /// Every corner error pooled: σ per axis (px).
    pub pooled_sigma_px: f64,
    /// The excess kurtosis of the errors normalised by their cell's σ (0 for a Gaussian).
    pub excess_kurtosis: f64,
}

impl NoiseFit {
    /// The model's σ at distance `d` (m) and slant `slant_deg` (px).
    pub fn sigma_at(&self, d: f64, slant_deg: f64) -> f64 {
        self.sigma0_px
            * d.powf(self.distance_exponent)
            * (1.0 / slant_deg.to_radians().cos()).powf(self.slant_exponent)
    }
}

/// The marker at `distance_m` on `camera`'s optical axis, facing it, slanted about the
/// camera's vertical axis and turned by `roll_deg` about its own normal (camera at the base
/// origin).
pub fn study_pose(distance_m: f64, slant_deg: f64, roll_deg: f64) -> Isometry3<f64> {
    let facing = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let slant = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), slant_deg.to_radians());
    let roll = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), roll_deg.to_radians());
    Isometry3::from_parts(Translation3::new(0.0, 0.0, distance_m), slant * facing * roll)
}

/// Run the study on `grid` for `camera`'s intrinsics and lens (placed at the origin),
/// `marker` and the sensor and detector of `spec`; noise from `seed`'s sequence. Cells in
/// grid order, distance-major.
pub fn corner_study(
    camera: &Camera,
    marker: &Marker,
    spec: &SensingSpec,
    grid: &StudyGrid,
    seed: u64,
) -> Result<Vec<StudyCell>> {
    let mut camera = *camera;
    camera.rotation = nalgebra::Matrix3::identity();
    camera.translation = Vector3::zeros();
    let scene = Scene::new(TagPattern::tag36h11(spec.tag_id)?, marker, spec);
    let mut detector = TagDetector::new(spec.detector_decimate);
    let mut frames = 0u64;
    let mut image = GrayImage::default();
    let mut cells = Vec::new();
    for &d in &grid.distances_m {
        for &slant in &grid.slants_deg {
            let mut cell = StudyCell {
                distance_m: d,
                slant_deg: slant,
                side_px: camera.fx * marker.side / d,
                frames: grid.draws,
                detected: 0,
                errors_px: Vec::new(),
            };
            for k in 0..grid.draws {
                let pose = study_pose(d, slant, 360.0 * k as f64 / grid.draws as f64 + 7.0);
                render(&camera, &scene, &[pose], spec, frame_key(seed, frames, 0), &mut image);
                frames += 1;
                let Some(found) = detector.detect(&image, spec.tag_id) else { continue };
                cell.detected += 1;
                for (f, c) in found.iter().zip(marker.corners_in_base(&pose)) {
                    let (ideal, _) = camera.project_unchecked(&c).expect("the marker is in front");
                    cell.errors_px.push(f - distort_pixel(&camera, &ideal));
                }
            }
            cells.push(cell);
        }
    }
    Ok(cells)
}

/// The noise model fitted to `cells` (those with at least two detections and a σ above zero);
/// None with fewer than four such cells.
pub fn fit_noise(cells: &[StudyCell]) -> Option<NoiseFit> {
    let usable: Vec<(&StudyCell, f64)> =
        cells.iter().filter_map(|c| c.sigma_px().filter(|s| *s > 0.0).map(|s| (c, s))).collect();
    if usable.len() < 4 {
        return None;
    }
    let a = DMatrix::from_fn(usable.len(), 3, |i, j| {
        let c = usable[i].0;
        match j {
            0 => 1.0,
            1 => c.distance_m.ln(),
            _ => -c.slant_deg.to_radians().cos().ln(),
        }
    });
    let y = DVector::from_iterator(usable.len(), usable.iter().map(|(_, s)| s.ln()));
    let x = a.clone().svd(true, true).solve(&y, 1e-12).ok()?;
    let residual = &y - &a * &x;
    let mean = y.mean();
    let total: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let r_squared_log = if total > 0.0 { 1.0 - residual.norm_squared() / total } else { 1.0 };
    let all: Vec<f64> = cells.iter().flat_map(|c| c.errors_px.iter().flat_map(|e| [e.x, e.y])).collect();
    let pooled_sigma_px = (all.iter().map(|v| v * v).sum::<f64>() / all.len().max(1) as f64).sqrt();
    let z: Vec<f64> = usable
        .iter()
        .flat_map(|(c, s)| {
            let m = c.mean_px().expect("detected");
            c.errors_px.iter().flat_map(move |e| [(e.x - m.x) / s, (e.y - m.y) / s])
        })
        .collect();
    let m2 = z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64;
    let m4 = z.iter().map(|v| v.powi(4)).sum::<f64>() / z.len() as f64;
    Some(NoiseFit {
        sigma0_px: x[0].exp(),
        distance_exponent: x[1],
        slant_exponent: x[2],
        r_squared_log,
        pooled_sigma_px,
        excess_kurtosis: m4 / (m2 * m2) - 3.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn cell(d: f64, slant: f64, sigma: f64, rng: &mut Rng) -> StudyCell {
        let errors_px =
            (0..400).map(|_| Vector2::new(sigma * rng.gaussian(), sigma * rng.gaussian())).collect();
        StudyCell { distance_m: d, slant_deg: slant, side_px: 1.0, frames: 100, detected: 100, errors_px }
    }

    #[test]
    fn the_fit_recovers_a_known_power_law_from_gaussian_errors() {
        let mut rng = Rng::seeded(3);
        let truth = NoiseFit {
            sigma0_px: 0.05,
            distance_exponent: 1.3,
            slant_exponent: 0.7,
            r_squared_log: 1.0,
            pooled_sigma_px: 0.0,
            excess_kurtosis: 0.0,
        };
        let mut cells = Vec::new();
        for d in [0.5, 1.0, 2.0] {
            for s in [0.0, 30.0, 60.0] {
                cells.push(cell(d, s, truth.sigma_at(d, s), &mut rng));
            }
        }
        let fit = fit_noise(&cells).unwrap();
        assert!((fit.sigma0_px / 0.05 - 1.0).abs() < 0.05, "{fit:?}");
        assert!((fit.distance_exponent - 1.3).abs() < 0.08, "{fit:?}");
        assert!((fit.slant_exponent - 0.7).abs() < 0.08, "{fit:?}");
        assert!(fit.r_squared_log > 0.98 && fit.excess_kurtosis.abs() < 0.3, "{fit:?}");
    }

    #[test]
    fn a_cell_reports_bias_spread_and_rms() {
        let c = StudyCell {
            distance_m: 1.0,
            slant_deg: 0.0,
            side_px: 1.0,
            frames: 2,
            detected: 1,
            errors_px: vec![Vector2::new(1.0, 0.0), Vector2::new(3.0, 0.0)],
        };
        assert_eq!(c.mean_px(), Some(Vector2::new(2.0, 0.0)));
        assert_eq!(c.rms_px(), Some(5.0f64.sqrt()));
        assert_eq!(c.sigma_px(), Some(1.0));
    }
}
