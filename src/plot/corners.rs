//! The detector's corner error against the true projection (issue 34's images-mode study),
//! drawn from plain data: against the slant, one curve per distance, the total error above
//! and its spread with the fitted noise model below, beside the points mode's σ.

use std::path::Path;

use super::series::{draw_xy_panel, Curve, TimeChart};
use super::style::component_colour;
use crate::error::Result;

/// One distance's measurements over the slants.
#[derive(Debug, Clone, PartialEq)]
pub struct CornerCurve {
    /// The distance (m).
    pub distance_m: f64,
    /// The slants (deg).
    pub slants_deg: Vec<f64>,
    /// The RMS corner error at each slant (px; None where nothing was detected).
    pub rms_px: Vec<Option<f64>>,
    /// The measured σ per axis at each slant (px).
    pub sigma_px: Vec<Option<f64>>,
    /// The fitted model's σ at each slant (px).
    pub model_sigma_px: Vec<f64>,
}

/// Draw `curves` into `file` under `title`, with the points mode's σ (`points_sigma_px`) as a
/// grey line when above zero.
pub fn draw_corner_error(
    file: &Path,
    title: &str,
    curves: &[CornerCurve],
    points_sigma_px: f64,
) -> Result<()> {
    let (mut rms, mut sigma) = (Vec::new(), Vec::new());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, c) in curves.iter().enumerate() {
        let colour = component_colour(i);
        let label = format!("{:.1} m", c.distance_m);
        lo = lo.min(c.slants_deg.first().copied().unwrap_or(0.0));
        hi = hi.max(c.slants_deg.last().copied().unwrap_or(1.0));
        rms.push(Curve::from_samples(label.clone(), colour, &c.slants_deg, c.rms_px.iter().copied()));
        sigma.push(Curve::from_samples(
            format!("{label}, measured"),
            colour,
            &c.slants_deg,
            c.sigma_px.iter().copied(),
        ));
        sigma.push(
            Curve::from_samples(
                format!("{label}, model"),
                colour,
                &c.slants_deg,
                c.model_sigma_px.iter().map(|v| Some(*v)),
            )
            .dashed(),
        );
    }
    if points_sigma_px > 0.0 {
        let grey = plotters::style::RGBColor(120, 120, 120);
        let line = Curve::from_samples("points mode σ", grey, &[lo, hi], [Some(points_sigma_px); 2]).dashed();
        sigma.push(line);
    }
    let charts = [
        TimeChart { y_axis: "RMS corner error (px)".into(), curves: rms, marks_s: Vec::new() },
        TimeChart { y_axis: "σ per axis (px)".into(), curves: sigma, marks_s: Vec::new() },
    ];
    draw_xy_panel(file, title, ("slant of the marker from the line of sight (deg)", (lo, hi)), &charts)
}
