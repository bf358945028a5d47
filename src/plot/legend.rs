//! Legends beside the data, never on it: a chart's area is split into the plotting part and
//! a column at its right, sized to the longest entry, where the entries are drawn top down.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::image::{mark_element, MarkShape};
use super::stroke::{dash_pieces, Look, MarkerAt, MarkerShape, LINE_WIDTH_PX};
use super::style::{register_font, FONT, LABEL_PX};

/// What an entry shows left of its text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    /// A line sample with its dash and marker.
    Line(Look),
    /// A marker alone (a scatter's points).
    Point(MarkerShape, RGBColor),
    /// A mark shape of the image and 3D panels (start, desired).
    Mark(MarkShape, RGBColor),
    /// A shaded patch (a confidence band).
    Band(RGBColor),
    /// An error bar with its caps (a confidence interval).
    ErrorBar(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// Its text.
    pub label: String,
    /// Its sample.
    pub swatch: Swatch,
}

impl LegendEntry {
    /// An entry of `label` with `swatch`.
    pub fn new(label: impl Into<String>, swatch: Swatch) -> Self {
        LegendEntry { label: label.into(), swatch }
    }
}

/// Width of a line sample (px).
const SAMPLE_PX: i32 = 40;
/// Height of one entry (px).
const ROW_PX: i32 = 22;
/// Space around the column's contents (px).
const PAD_PX: i32 = 10;
/// The column's top, level with the top of a chart's plotting area (px).
const TOP_PX: i32 = 14;

fn font() -> TextStyle<'static> {
    (FONT, LABEL_PX - 2).into_font().color(&BLACK)
}

/// The width (px) a legend column needs for `entries` (0 without entries): a panel is its
/// chart's width plus this.
pub fn legend_width(entries: &[LegendEntry]) -> u32 {
    register_font();
    let font = font();
    let text = entries
        .iter()
        .map(|e| font.font.box_size(&e.label).map_or(9 * e.label.chars().count() as u32, |s| s.0))
        .max();
    text.map_or(0, |w| w + (SAMPLE_PX + 3 * PAD_PX) as u32)
}

/// Split `width` px off the right of `area`, draw `entries` there and return the rest, where
/// the chart goes. A `width` of 0 leaves the area whole.
pub fn beside_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    width: u32,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    if width == 0 || entries.is_empty() || width >= w {
        return Ok(area.clone());
    }
    let (chart, column) = area.split_horizontally(w - width);
    draw_entries(&column, entries)?;
    Ok(chart)
}

/// The entries top down in `column`, in a framed box.
fn draw_entries<DB: DrawingBackend>(
    column: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = column.dim_in_pixel();
    let rows = entries.len() as i32;
    let bottom = (TOP_PX + rows * ROW_PX + PAD_PX).min(h as i32 - 2);
    column.draw(&Rectangle::new([(4, TOP_PX - PAD_PX), (w as i32 - 4, bottom)], RGBColor(170, 170, 170)))?;
    for (i, e) in entries.iter().enumerate() {
        let y = TOP_PX + ROW_PX / 2 + i as i32 * ROW_PX - 2;
        let x = 4 + PAD_PX;
        draw_swatch(column, e.swatch, (x, y))?;
        column.draw(&Text::new(e.label.clone(), (x + SAMPLE_PX + PAD_PX, y - 8), font()))?;
    }
    Ok(())
}

fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mid = (x + SAMPLE_PX / 2, y);
    match swatch {
        Swatch::Line(look) => {
            let line = [(x as f64, y as f64), ((x + SAMPLE_PX) as f64, y as f64)];
            for piece in dash_pieces(&line, look.dash.pattern()) {
                let pts: Vec<(i32, i32)> = piece.iter().map(|p| (p.0 as i32, p.1 as i32)).collect();
                area.draw(&PathElement::new(pts, look.colour.stroke_width(LINE_WIDTH_PX)))?;
            }
            if let Some(m) = look.marker {
                area.draw(&MarkerAt::new(mid, m, look.colour))?;
            }
        }
        Swatch::Point(m, colour) => area.draw(&MarkerAt::new(mid, m, colour))?,
        Swatch::Mark(shape, colour) => {
            area.draw(&(EmptyElement::at(mid) + mark_element(shape, (0, 0), colour)))?
        }
        Swatch::ErrorBar(colour) => {
            let (cx, style) = (x + SAMPLE_PX / 2, colour.stroke_width(1));
            area.draw(&PathElement::new(vec![(cx, y - 8), (cx, y + 8)], style))?;
            for end in [y - 8, y + 8] {
                area.draw(&PathElement::new(vec![(cx - 4, end), (cx + 4, end)], style))?;
            }
        }
        Swatch::Band(colour) => {
            area.draw(&Rectangle::new([(x, y - 6), (x + SAMPLE_PX, y + 6)], colour.mix(0.25).filled()))?
        }
    }
    Ok(())
}
