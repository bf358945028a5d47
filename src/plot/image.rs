//! The left image plane: the paths of image points over a run, with start and desired
//! points marked. The v axis points down, as in the image.

use std::path::Path;

use plotters::prelude::*;

use super::legend::{beside_legend, legend_width, LegendEntry, Swatch};
use super::stroke::{Look, StyledPath};
use super::style::{write_png, FONT, IMAGE_PANEL_PX, LABEL_PX, TITLE_PX};
use crate::error::Result;

/// The path of one image point over a run, split where the point is not seen.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelPath {
    /// Legend name (`None`: not in the legend).
    pub label: Option<String>,
    /// Colour, dash and marker.
    pub look: Look,
    /// Continuous stretches of (u, v) (px).
    pub segments: Vec<Vec<(f64, f64)>>,
}

impl PixelPath {
    /// A solid path of `colour` from per-sample pixels, broken where a pixel is `None`.
    pub fn from_pixels(
        label: Option<String>,
        colour: RGBColor,
        px: impl IntoIterator<Item = Option<(f64, f64)>>,
    ) -> Self {
        let mut segments = vec![Vec::new()];
        for p in px {
            match p {
                Some(p) => segments.last_mut().expect("never empty").push(p),
                None if !segments.last().expect("never empty").is_empty() => segments.push(Vec::new()),
                None => {}
            }
        }
        segments.retain(|s| !s.is_empty());
        PixelPath { label, look: Look::solid(colour), segments }
    }
}

/// How a point is marked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkShape {
    /// Hollow circle: where a path starts.
    Start,
    /// Cross: a desired point.
    Desired,
    /// Hollow triangle: an earlier desired point (before a setpoint change).
    EarlierDesired,
}

/// A marked point with an optional text beside it.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelMark {
    /// (u, v) (px).
    pub at: (f64, f64),
    /// Shape.
    pub shape: MarkShape,
    /// Colour.
    pub colour: RGBColor,
    /// Text beside the mark (e.g. the corner number).
    pub text: Option<String>,
}

/// Draw the element of a mark at `p` (backend coordinates), for the chart and the legend.
pub fn mark_element<DB: DrawingBackend>(
    shape: MarkShape,
    p: (i32, i32),
    colour: RGBColor,
) -> DynElement<'static, DB, (i32, i32)> {
    let style = colour.stroke_width(2);
    match shape {
        MarkShape::Start => Circle::new(p, 6, style).into_dyn(),
        MarkShape::Desired => Cross::new(p, 6, style).into_dyn(),
        MarkShape::EarlierDesired => TriangleMarker::new(p, 7, style).into_dyn(),
    }
}

/// Draw an image panel of `size_px` = [width, height] into `file`: `paths` drawn in
/// order, then `marks`; the legend, at the right, names the labelled paths and then the
/// mark shapes of `legend_marks`.
pub fn draw_image_panel(
    file: &Path,
    title: &str,
    size_px: [f64; 2],
    paths: &[PixelPath],
    marks: &[PixelMark],
    legend_marks: &[(MarkShape, String)],
) -> Result<()> {
    let mut entries: Vec<LegendEntry> =
        paths.iter().filter_map(|p| Some(LegendEntry::new(p.label.clone()?, Swatch::Line(p.look)))).collect();
    entries.extend(
        legend_marks
            .iter()
            .map(|(shape, label)| LegendEntry::new(label.clone(), Swatch::Mark(*shape, BLACK))),
    );
    let width = legend_width(&entries);
    write_png(file, (IMAGE_PANEL_PX.0 + width, IMAGE_PANEL_PX.1), |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let root = beside_legend(&root, &entries, width)?;
        let (w, h) = (size_px[0], size_px[1]);
        // The reversed v range puts v = 0 at the top, as in the image.
        let mut chart = ChartBuilder::on(&root)
            .margin(12)
            .margin_right(16)
            .x_label_area_size(44)
            .y_label_area_size(62)
            .build_cartesian_2d(0.0..w, h..0.0)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .max_light_lines(2)
            .x_desc("u (px)")
            .y_desc("v (px)")
            .label_style((FONT, LABEL_PX - 2))
            .axis_desc_style((FONT, LABEL_PX))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for path in paths {
            for seg in &path.segments {
                chart.draw_series(std::iter::once(StyledPath::new(seg.iter().copied(), path.look)))?;
            }
        }
        for m in marks {
            let (shape, colour) = (m.shape, m.colour);
            chart
                .draw_series(std::iter::once(EmptyElement::at(m.at) + mark_element(shape, (0, 0), colour)))?;
            if let Some(text) = &m.text {
                chart.draw_series(std::iter::once(
                    EmptyElement::at(m.at)
                        + Text::new(text.clone(), (8, -18), (FONT, LABEL_PX - 2).into_font().color(&colour)),
                ))?;
            }
        }
        Ok(())
    })
}
