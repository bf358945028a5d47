//! What every figure shares: the bundled font, colours per law, variant and corner, sizes,
//! and how each law's error vector e is laid out.

use crate::laws::registry::{self, entry, LawSettings};
use crate::laws::FeatureBlock;
use crate::record::Recording;
use std::path::Path;
use std::sync::Once;

use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::DrawingBackend;
use plotters::prelude::{BitMapBackend, DrawingArea, IntoDrawingArea};
use plotters::style::Color;
use plotters::style::{FontStyle, RGBColor, WHITE};
use plotters_backend::DrawingErrorKind;

use crate::error::Error;

/// The font family every text element uses (the bundled DejaVu Sans).
pub const FONT: &str = "sans-serif";

/// Size of a one-chart panel (px).
pub const PANEL_PX: (u32, u32) = (900, 640);
/// Size of a two-chart (stacked) panel (px).
pub const STACKED_PX: (u32, u32) = (900, 860);
/// Size of an image-plane panel (px), so the 640 × 480 image keeps its aspect.
pub const IMAGE_PANEL_PX: (u32, u32) = (860, 700);
/// Size of a 3D panel (px).
pub const SPACE_PANEL_PX: (u32, u32) = (900, 800);

/// Title font size (px).
pub const TITLE_PX: u32 = 22;
/// Axis-label and legend font size (px).
pub const LABEL_PX: u32 = 17;

static FONT_ONCE: Once = Once::new();

/// Register the bundled DejaVu Sans as [`FONT`] (once per process), so no system font
/// or font library is needed.
pub fn register_font() {
    FONT_ONCE.call_once(|| {
        // The bytes are a known-good TTF compiled into the binary; failure is a build defect.
        plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
        )
        .unwrap_or_else(|_| panic!("the bundled DejaVuSans.ttf is not a valid font"));
    });
}

/// The colour of a law, the same in every figure (the registry's; grey for an unknown law).
pub fn law_colour(law: &str) -> RGBColor {
    entry(law).map_or(RGBColor(90, 90, 90), |l| RGBColor(l.colour[0], l.colour[1], l.colour[2]))
}

/// The colour of a camera-model variant (Fig. 4, where each panel is one law).
pub fn variant_colour(variant: &str) -> RGBColor {
    match variant {
        "nominal" => RGBColor(20, 20, 20),
        "literal" => RGBColor(214, 39, 40),
        "consistent" => RGBColor(31, 119, 180),
        _ => RGBColor(255, 127, 14),
    }
}

/// Colour of corner `i` (0-based) of the marker in image panels.
pub fn corner_colour(i: usize) -> RGBColor {
    [RGBColor(214, 39, 40), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(255, 127, 14)][i % 4]
}

/// Colour of the k-th component of a vector quantity (x, y, z or α, β, γ …).
pub fn component_colour(k: usize) -> RGBColor {
    [
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
    ][k % 8]
}

/// The display name of a law, as the paper writes it (the registry's label).
pub fn law_label(law: &str) -> &str {
    entry(law).map_or(law, |l| l.label)
}

/// Law and variant for a legend or title: `6DVS`, `PBVS (literal)`.
pub fn run_label(law: &str, variant: &str) -> String {
    if variant == "nominal" {
        law_label(law).to_string()
    } else {
        format!("{} ({variant})", law_label(law))
    }
}

/// How the error e of a law is laid out under the run's `settings`, in blocks of one unit
/// each: the law's own layout ([`Law::feature_layout`](crate::laws::Law::feature_layout)). `n`
/// is the length of e; an unknown law, or an e of another length, is one unitless block.
pub fn feature_layout(law: &str, settings: &LawSettings, n: usize) -> Vec<FeatureBlock> {
    match registry::build(law, settings) {
        Some(l) if l.dim() == n => l.feature_layout(),
        _ => vec![FeatureBlock::unitless(n)],
    }
}

/// The law settings a recorded run used: its scenario's `[law_settings]` (the file's own
/// table, else its include's, as loading merges whole tables), with the setting the law's
/// runs vary read from the run's variant name (`ibvs` `desired`: the desired interaction).
pub fn recorded_law_settings(recording: &Recording) -> LawSettings {
    #[derive(serde::Deserialize)]
    struct Tables {
        law_settings: Option<LawSettings>,
    }
    let read = |text: &str| toml::from_str::<Tables>(text).ok().and_then(|t| t.law_settings);
    let meta = &recording.metadata;
    let base =
        read(&meta.scenario_toml).or_else(|| meta.include_toml.as_deref().and_then(read)).unwrap_or_default();
    let traj = &recording.trajectory;
    let Some(axis) = entry(&traj.law).and_then(|e| e.setting) else { return base };
    traj.variant.split('-').find_map(|v| (axis.with)(&base, v)).unwrap_or(base)
}

/// A plotting failure on `file` as the library's error.
pub fn plot_error(file: &Path, reason: impl std::fmt::Display) -> Error {
    Error::Plot { what: file.display().to_string(), reason: reason.to_string() }
}

/// What a drawing closure returns: plotters' errors boxed, turned into [`Error::Plot`] by
/// [`write_png`].
pub type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// Create `file` as a PNG of `size` px on a white background, let `draw` fill it, and
/// write it out.
pub fn write_png(
    file: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> crate::error::Result<()> {
    register_font();
    let root = BitMapBackend::new(file, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(file, e))?;
    draw(&root).map_err(|e| plot_error(file, e))?;
    root.present().map_err(|e| plot_error(file, e))?;
    Ok(())
}

/// The range of `values` with 5 % padding on each side; a degenerate or empty range is
/// widened to at least `min_span`.
pub fn padded_range(values: impl IntoIterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-0.5 * min_span, 0.5 * min_span);
    }
    if hi - lo < min_span {
        let mid = 0.5 * (lo + hi);
        lo = mid - 0.5 * min_span;
        hi = mid + 0.5 * min_span;
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// The corner of a chart where the legend covers the fewest data points. `x` and `y`
/// give the value at the left and right, top and bottom of the plotting area.
pub fn emptiest_corner(
    points: impl IntoIterator<Item = (f64, f64)>,
    x: (f64, f64),
    y_top_bottom: (f64, f64),
) -> SeriesLabelPosition {
    // Counts for upper-left, upper-right, lower-left, lower-right boxes of 40 % × 45 %.
    let mut count = [0usize; 4];
    for (px, py) in points {
        let fx = (px - x.0) / (x.1 - x.0);
        let fy = (py - y_top_bottom.0) / (y_top_bottom.1 - y_top_bottom.0);
        let (left, right, top, bottom) = (fx < 0.4, fx > 0.6, fy < 0.45, fy > 0.55);
        for (k, inside) in
            [left && top, right && top, left && bottom, right && bottom].into_iter().enumerate()
        {
            count[k] += inside as usize;
        }
    }
    let order = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    let index = |p: &SeriesLabelPosition| match p {
        SeriesLabelPosition::UpperLeft => 0,
        SeriesLabelPosition::UpperRight => 1,
        SeriesLabelPosition::LowerLeft => 2,
        _ => 3,
    };
    // Ties go to the first in `order`: upper right is where a reader looks first.
    order.into_iter().min_by_key(|p| count[index(p)]).expect("four candidates")
}

/// A tick-label format for values spanning `range`: as many decimals as a tenth of the
/// span needs, so labels read `10`, `0.5`, `0.05` rather than `10.0`, `0.50`.
pub fn tick_format(range: (f64, f64)) -> impl Fn(&f64) -> String {
    let step = ((range.1 - range.0).abs() / 10.0).max(1e-12);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        // "-0" and "-0.00" read as a sign error.
        if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
            text.trim_start_matches('-').to_string()
        } else {
            text
        }
    }
}

/// A legend's line sample: 22 px long from its point, solid or dashed like the curve
/// it names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegendLine {
    /// Left end (backend px).
    pub at: (i32, i32),
    /// Colour.
    pub colour: RGBColor,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// The legend sample of a curve at `at`.
pub fn legend_line(at: (i32, i32), colour: RGBColor, dashed: bool) -> LegendLine {
    LegendLine { at, colour, dashed }
}

impl<'b> PointCollection<'b, (i32, i32)> for &'b LegendLine {
    type Point = &'b (i32, i32);
    type IntoIter = std::iter::Once<&'b (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> Drawable<DB> for LegendLine {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> std::result::Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else { return Ok(()) };
        let style = self.colour.stroke_width(2);
        let pieces: &[(i32, i32)] = if self.dashed { &[(0, 8), (14, 22)] } else { &[(0, 22)] };
        for &(a, b) in pieces {
            backend.draw_line((x + a, y), (x + b, y), &style)?;
        }
        Ok(())
    }
}
