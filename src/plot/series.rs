//! Quantities against time: one or more stacked charts sharing the time axis, each with
//! its own unit (feature errors, pose errors, velocity components, desired pose).

use std::path::Path;

use plotters::prelude::*;

use super::style::{
    emptiest_corner, legend_line, padded_range, tick_format, write_png, DrawResult, FONT, LABEL_PX, PANEL_PX,
    STACKED_PX, TITLE_PX,
};
use crate::error::Result;

/// One curve: a legend name, a colour and its points (t, value), split where the value
/// is unknown.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend name.
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Continuous stretches of (t (s), value).
    pub segments: Vec<Vec<(f64, f64)>>,
}

impl Curve {
    /// A curve from samples, broken where a value is `None`.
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
        Curve { label: label.into(), colour, dashed: false, segments }
    }

    /// The same curve, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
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
/// that spans `t_range` (s).
pub fn draw_time_panel(file: &Path, title: &str, t_range: (f64, f64), charts: &[TimeChart]) -> Result<()> {
    let size =
        if charts.len() > 1 { (STACKED_PX.0, STACKED_PX.1 * charts.len() as u32 / 2) } else { PANEL_PX };
    write_png(file, size, |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let areas = root.split_evenly((charts.len().max(1), 1));
        for (chart, area) in charts.iter().zip(areas.iter()) {
            draw_time_chart(area, t_range, chart)?;
        }
        Ok(())
    })
}

fn draw_time_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    t: (f64, f64),
    c: &TimeChart,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let values = c.curves.iter().flat_map(|k| k.segments.iter().flatten().map(|p| p.1));
    let (lo, hi) = padded_range(values, 1e-3);
    let t = if t.1 > t.0 { t } else { (t.0, t.0 + 1.0) };
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .margin_right(28)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(t.0..t.1, lo..hi)?;
    let (fx, fy) = (tick_format(t), tick_format((lo, hi)));
    chart
        .configure_mesh()
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .max_light_lines(4)
        .x_desc("t (s)")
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
        let style = curve.colour.stroke_width(2);
        let mut first = true;
        for seg in &curve.segments {
            let anno = if curve.dashed {
                chart.draw_series(DashedLineSeries::new(seg.iter().copied(), 8, 5, style))?
            } else {
                chart.draw_series(LineSeries::new(seg.iter().copied(), style))?
            };
            if first {
                let (colour, dashed) = (curve.colour, curve.dashed);
                anno.label(curve.label.as_str()).legend(move |p| legend_line(p, colour, dashed));
                first = false;
            }
        }
    }
    let points = c.curves.iter().flat_map(|k| k.segments.iter().flatten().copied());
    chart
        .configure_series_labels()
        .position(emptiest_corner(points, t, (hi, lo)))
        .label_font((FONT, LABEL_PX - 2))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()?;
    Ok(())
}
