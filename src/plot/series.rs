//! Quantities against time: one or more stacked charts sharing the time axis, each with
//! its own unit (feature errors, pose errors, velocity components, desired pose).

use std::path::Path;

use plotters::prelude::*;

use super::legend::{beside_legend, legend_width, LegendEntry, Swatch};
use super::stroke::{Dash, Look, StyledPath};
use super::style::{
    padded_range, tick_format, write_png, DrawResult, FONT, LABEL_PX, PANEL_PX, STACKED_PX, TITLE_PX,
};
use crate::error::Result;

/// One curve: a legend name, how it is drawn and its points (t, value), split where the
/// value is unknown.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend name.
    pub label: String,
    /// Colour, dash and marker.
    pub look: Look,
    /// Continuous stretches of (t (s), value).
    pub segments: Vec<Vec<(f64, f64)>>,
}

impl Curve {
    /// A solid curve of `colour` from samples, broken where a value is `None`.
    pub fn from_samples(
        label: impl Into<String>,
        colour: RGBColor,
        t: &[f64],
        values: impl IntoIterator<Item = Option<f64>>,
    ) -> Self {
        let mut segments = vec![Vec::new()];
        for (ti, v) in t.iter().zip(values) {
            match v.filter(|v| v.is_finite()) {
                Some(v) => segments.last_mut().expect("never empty").push((*ti, v)),
                None if !segments.last().expect("never empty").is_empty() => segments.push(Vec::new()),
                None => {}
            }
        }
        segments.retain(|s| !s.is_empty());
        Curve { label: label.into(), look: Look::solid(colour), segments }
    }

    /// The same curve, dashed.
    pub fn dashed(mut self) -> Self {
        self.look.dash = Dash::Dashed;
        self
    }

    /// The same curve drawn with `look` (a law's, so it looks as in every other figure).
    pub fn with_look(mut self, look: Look) -> Self {
        self.look = look;
        self
    }

    /// Its legend entry.
    pub fn legend_entry(&self) -> LegendEntry {
        LegendEntry::new(self.label.clone(), Swatch::Line(self.look))
    }
}

/// One chart of a time panel.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeChart {
    /// Label of the value axis, with unit.
    pub y_axis: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Times marked by a vertical grey line (setpoint changes), s.
    pub marks_s: Vec<f64>,
}

/// Draw `charts` stacked top to bottom into `file`, under `title`, sharing a time axis
/// that spans `t_range` (s). Each chart's legend is in a column at its right, one width for
/// all, so the time axes stay aligned.
pub fn draw_time_panel(file: &Path, title: &str, t_range: (f64, f64), charts: &[TimeChart]) -> Result<()> {
    draw_xy_panel(file, title, ("t (s)", t_range), charts)
}

/// As [`draw_time_panel`], against another quantity: `x` is the axis's label (with unit) and
/// range; the curves' points are (x, value).
pub fn draw_xy_panel(file: &Path, title: &str, x: (&str, (f64, f64)), charts: &[TimeChart]) -> Result<()> {
    let entries: Vec<Vec<LegendEntry>> = charts.iter().map(TimeChart::legend).collect();
    let width = entries.iter().map(|e| legend_width(e)).max().unwrap_or(0);
    let chart_px =
        if charts.len() > 1 { (STACKED_PX.0, STACKED_PX.1 * charts.len() as u32 / 2) } else { PANEL_PX };
    write_png(file, (chart_px.0 + width, chart_px.1), |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let areas = root.split_evenly((charts.len().max(1), 1));
        for ((chart, area), entries) in charts.iter().zip(areas.iter()).zip(&entries) {
            let area = beside_legend(area, entries, width)?;
            draw_time_chart(&area, x, chart)?;
        }
        Ok(())
    })
}

impl TimeChart {
    /// Its legend: one entry per curve, in order.
    pub fn legend(&self) -> Vec<LegendEntry> {
        self.curves.iter().map(Curve::legend_entry).collect()
    }
}

fn draw_time_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    x: (&str, (f64, f64)),
    c: &TimeChart,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let values = c.curves.iter().flat_map(|k| k.segments.iter().flatten().map(|p| p.1));
    let (lo, hi) = padded_range(values, 1e-3);
    let (x_desc, t) = x;
    let t = if t.1 > t.0 { t } else { (t.0, t.0 + 1.0) };
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .margin_right(16)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(t.0..t.1, lo..hi)?;
    let (fx, fy) = (tick_format(t), tick_format((lo, hi)));
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .max_light_lines(4)
        .x_desc(x_desc)
        .y_desc(c.y_axis.as_str())
        .label_style((FONT, LABEL_PX - 2))
        .axis_desc_style((FONT, LABEL_PX))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    if lo < 0.0 && hi > 0.0 {
        chart.draw_series(std::iter::once(PathElement::new(vec![(t.0, 0.0), (t.1, 0.0)], BLACK.mix(0.4))))?;
    }
    for &m in &c.marks_s {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(m, lo), (m, hi)],
            RGBColor(120, 120, 120).stroke_width(1),
        )))?;
    }
    for curve in &c.curves {
        for seg in &curve.segments {
            chart.draw_series(std::iter::once(StyledPath::new(seg.iter().copied(), curve.look)))?;
        }
    }
    Ok(())
}
