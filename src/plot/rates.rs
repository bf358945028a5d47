//! A sweep's figures, drawn from plain data (the sweep bins its rows and computes the
//! intervals): success rate per bin with its Wilson 95 % interval, one curve per law, and
//! where the failed runs sit.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::legend::{beside_legend, legend_width, LegendEntry, Swatch};
use super::stroke::{Look, MarkerAt, MarkerShape, StyledPath};
use super::style::{tick_format, write_png, DrawResult, FONT, LABEL_PX, SWEEP_PANEL_PX, TITLE_PX};
use crate::error::Result;

/// One bin of a success-rate curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateBin {
    /// The bin's centre on the x axis.
    pub x: f64,
    /// Runs in the bin.
    pub runs: usize,
    /// Converged runs in the bin.
    pub converged: usize,
    /// converged / runs.
    pub rate: f64,
    /// The Wilson 95 % interval of the rate, [lower, upper].
    pub ci95: [f64; 2],
}

/// One law's (or law-variant's) success rate over the bins.
#[derive(Debug, Clone, PartialEq)]
pub struct RateCurve {
    /// Legend name.
    pub label: String,
    /// How it is drawn (the law's look).
    pub look: Look,
    /// Per bin, None where the bin holds no run of it.
    pub bins: Vec<Option<RateBin>>,
}

/// Whether the intervals are also shaded: with more than two curves the bands would pile up
/// into one grey, and the error bars alone stay readable.
fn shaded(curves: &[RateCurve]) -> bool {
    curves.len() <= 2
}

/// How far apart (in bin widths) the curves' points are drawn in one bin, so that their
/// intervals do not hide each other; the whole spread stays within half a bin.
fn dodge(curve: usize, curves: usize, bin_width: f64) -> f64 {
    if curves < 2 {
        return 0.0;
    }
    let step = (0.5 / curves as f64).min(0.08);
    (curve as f64 - 0.5 * (curves - 1) as f64) * step * bin_width
}

/// Draw the success rate of `curves` against bins with `edges` into `file`: each curve's
/// interval as an error bar per bin (and as a shaded band, for one or two curves), its points
/// side by side within a bin, its rate as a line with the law's dash and a marker per bin;
/// the legend at the right.
pub fn draw_rate_chart(
    file: &Path,
    title: &str,
    x_label: &str,
    edges: &[f64],
    curves: &[RateCurve],
) -> Result<()> {
    let mut entries: Vec<LegendEntry> =
        curves.iter().map(|c| LegendEntry::new(c.label.clone(), Swatch::Line(c.look))).collect();
    let grey = RGBColor(90, 90, 90);
    entries.push(LegendEntry::new("Wilson 95 % interval", Swatch::ErrorBar(grey)));
    if shaded(curves) {
        entries.push(LegendEntry::new("the same, shaded", Swatch::Band(grey)));
    }
    let width = legend_width(&entries);
    write_png(file, (SWEEP_PANEL_PX.0 + width, SWEEP_PANEL_PX.1), |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let root = beside_legend(&root, &entries, width)?;
        let (x0, x1) = (edges[0], edges[edges.len() - 1]);
        let bin_width = (x1 - x0) / (edges.len() - 1).max(1) as f64;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_right(16)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, -0.03..1.03)?;
        let fx = tick_format((x0, x1));
        chart
            .configure_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&|v| format!("{v:.1}"))
            .max_light_lines(1)
            .x_desc(x_label)
            .y_desc("success rate (converged / runs)")
            .label_style((FONT, LABEL_PX - 2))
            .axis_desc_style((FONT, LABEL_PX))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        draw_curves(&mut chart, curves, &placed(curves, bin_width))?;
        Ok(())
    })
}

/// Each curve's stretches of bins, each bin at its dodged x.
type Placed = Vec<Vec<Vec<(f64, RateBin)>>>;

fn placed(curves: &[RateCurve], bin_width: f64) -> Placed {
    curves
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let dx = dodge(i, curves.len(), bin_width);
            runs_of_bins(&c.bins)
                .into_iter()
                .map(|run| run.into_iter().map(|b| (b.x + dx, b)).collect())
                .collect()
        })
        .collect()
}

/// The chart of a rate figure: x, and the rate from 0 to 1.
type RateChart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The bands, when shaded (all of them first, so no band covers another curve's line), then
/// per curve its error bars, its line and its markers.
fn draw_curves(chart: &mut RateChart, curves: &[RateCurve], placed: &Placed) -> DrawResult {
    for (c, runs) in curves.iter().zip(placed).filter(|_| shaded(curves)) {
        for run in runs {
            let band: Vec<(f64, f64)> = run
                .iter()
                .map(|(x, b)| (*x, b.ci95[1]))
                .chain(run.iter().rev().map(|(x, b)| (*x, b.ci95[0])))
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(band, c.look.colour.mix(0.12).filled())))?;
        }
    }
    for (c, runs) in curves.iter().zip(placed) {
        let bar = c.look.colour.stroke_width(1);
        for run in runs {
            for (x, b) in run {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(*x, b.ci95[0]), (*x, b.ci95[1])],
                    bar,
                )))?;
                for end in b.ci95 {
                    chart.draw_series(std::iter::once(
                        EmptyElement::at((*x, end)) + PathElement::new(vec![(-4, 0), (4, 0)], bar),
                    ))?;
                }
            }
            let line = Look { marker: None, ..c.look };
            chart
                .draw_series(std::iter::once(StyledPath::new(run.iter().map(|(x, b)| (*x, b.rate)), line)))?;
            if let Some(m) = c.look.marker {
                chart.draw_series(run.iter().map(|(x, b)| MarkerAt::new((*x, b.rate), m, c.look.colour)))?;
            }
        }
    }
    Ok(())
}

/// The stretches of consecutive bins that hold runs.
fn runs_of_bins(bins: &[Option<RateBin>]) -> Vec<Vec<RateBin>> {
    let mut out: Vec<Vec<RateBin>> = vec![Vec::new()];
    for b in bins {
        match b {
            Some(b) => out.last_mut().expect("never empty").push(*b),
            None if !out.last().expect("never empty").is_empty() => out.push(Vec::new()),
            None => {}
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// One law's failed runs on the failure map.
#[derive(Debug, Clone, PartialEq)]
pub struct FailedRuns {
    /// Legend name.
    pub label: String,
    /// How its points are drawn (the law's colour and marker).
    pub look: Look,
    /// (relative rotation, rotation about the optical axis) of each failed run (deg).
    pub points: Vec<(f64, f64)>,
}

/// Draw where runs fail into `file`: the converged runs' points in grey, each law's failed
/// runs with its marker (a law's a degree or two to the side of the next's).
pub fn draw_failure_map(
    file: &Path,
    title: &str,
    converged: &[(f64, f64)],
    failed: &[FailedRuns],
) -> Result<()> {
    let grey = RGBColor(185, 185, 185);
    let mut entries = vec![LegendEntry::new("converged (any law)", Swatch::Point(MarkerShape::Circle, grey))];
    entries.extend(failed.iter().map(|f| {
        LegendEntry::new(
            format!("{}: failed", f.label),
            Swatch::Point(f.look.marker.unwrap_or(MarkerShape::Plus), f.look.colour),
        )
    }));
    let width = legend_width(&entries);
    write_png(file, (SWEEP_PANEL_PX.0 + width, SWEEP_PANEL_PX.1), |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let root = beside_legend(&root, &entries, width)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_right(16)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..180.0, -180.0..180.0)?;
        let (fx, fy) = (tick_format((0.0, 180.0)), tick_format((-180.0, 180.0)));
        chart
            .configure_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .max_light_lines(1)
            .x_desc("relative rotation (deg)")
            .y_desc("about the optical axis (deg)")
            .label_style((FONT, LABEL_PX - 2))
            .axis_desc_style((FONT, LABEL_PX))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        chart.draw_series(converged.iter().map(|p| Circle::new(*p, 2, grey.filled())))?;
        // Several laws often fail at one pair: each law's points a little to the side, so
        // every marker shows.
        for (i, f) in failed.iter().enumerate() {
            let (m, dx) = (f.look.marker.unwrap_or(MarkerShape::Plus), dodge(i, failed.len(), 12.0));
            chart.draw_series(f.points.iter().map(|p| MarkerAt::new((p.0 + dx, p.1), m, f.look.colour)))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bin(x: f64) -> Option<RateBin> {
        Some(RateBin { x, runs: 1, converged: 1, rate: 1.0, ci95: [0.2, 1.0] })
    }

    #[test]
    fn a_bin_without_runs_breaks_the_curve() {
        let runs = runs_of_bins(&[None, bin(1.0), bin(2.0), None, bin(4.0)]);
        let xs: Vec<Vec<f64>> = runs.iter().map(|r| r.iter().map(|b| b.x).collect()).collect();
        assert_eq!(xs, vec![vec![1.0, 2.0], vec![4.0]]);
    }

    #[test]
    fn curves_in_one_bin_are_spread_symmetrically_within_half_a_bin() {
        for n in 1..8 {
            let d: Vec<f64> = (0..n).map(|i| dodge(i, n, 10.0)).collect();
            let (lo, hi) = (d[0], d[n - 1]);
            assert!((lo + hi).abs() < 1e-12 && hi - lo <= 5.0, "{d:?}");
            assert!(d.windows(2).all(|w| w[1] > w[0]) || n == 1, "{d:?}");
        }
    }
}
