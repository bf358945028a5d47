//! What every figure shares: the bundled font, the look of each law (colour, dash and
//! marker) and of each variant, colours per corner and component, sizes, and how each
//! law's error vector e is laid out.

use crate::laws::registry::{self, entry, LawSettings};
use crate::laws::FeatureBlock;
use crate::record::Recording;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, IntoDrawingArea};
use plotters::style::{FontStyle, RGBColor, WHITE};

use super::stroke::{Dash, Look, MarkerShape, MARKER_SPACING_PX};

use crate::error::Error;

/// The font family every text element uses (the bundled DejaVu Sans).
pub const FONT: &str = "sans-serif";

// A panel is as wide as its chart plus the legend column at its right (see `legend`).

/// Size of a one-chart panel without its legend (px).
pub const PANEL_PX: (u32, u32) = (900, 640);
/// Size of a two-chart (stacked) panel without its legend (px).
pub const STACKED_PX: (u32, u32) = (900, 860);
/// Size of an image-plane panel without its legend (px), so the 640 × 480 image keeps its
/// aspect.
pub const IMAGE_PANEL_PX: (u32, u32) = (860, 700);
/// Size of a 3D panel without its legend (px).
pub const SPACE_PANEL_PX: (u32, u32) = (900, 800);
/// Size of a sweep's chart without its legend (px).
pub const SWEEP_PANEL_PX: (u32, u32) = (900, 600);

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

/// The look of a law in every figure: the registry's colour, and the dash and marker of its
/// place in the registry, so no two registered laws share colour, dash or marker (G6DVS's
/// curve over PBVS's shows both). The markers of different laws start at different
/// offsets along their paths, so where curves coincide their markers interleave. An unknown
/// law is grey, solid, with a plus.
pub fn law_look(law: &str) -> Look {
    match registry::LAWS.iter().position(|l| l.name == law) {
        Some(i) => Look {
            colour: law_colour(law),
            dash: Dash::ALL[i % Dash::ALL.len()],
            marker: Some(MarkerShape::ALL[i % MarkerShape::ALL.len()]),
            phase_px: law_phase_px(i),
        },
        None => Look {
            colour: law_colour(law),
            dash: Dash::Solid,
            marker: Some(MarkerShape::Plus),
            phase_px: 0.0,
        },
    }
}

/// Where the markers of the law at `index` of the registry start: the laws' offsets spread
/// evenly over one marker spacing.
fn law_phase_px(index: usize) -> f64 {
    let n = registry::LAWS.len().max(1);
    MARKER_SPACING_PX * (0.15 + (index % n) as f64 / n as f64)
}

/// The look of one run of `law`: the law's for the nominal run; another variant keeps the
/// law's colour and marker, with a dash of its own (dotted, or dashed for a dotted law) and
/// its markers half a step on.
pub fn run_look(law: &str, variant: &str) -> Look {
    let look = law_look(law);
    if variant == "nominal" {
        return look;
    }
    let dash = if look.dash == Dash::Dotted { Dash::Dashed } else { Dash::Dotted };
    Look {
        dash,
        phase_px: look.phase_px + 0.5 * MARKER_SPACING_PX / registry::LAWS.len().max(1) as f64,
        ..look
    }
}

/// The look of a camera-model variant (Fig. 4, where each panel is one law): nominal black
/// and solid, the erroneous models each with their colour, dash and marker.
pub fn variant_look(variant: &str) -> Look {
    let (colour, dash, marker, k) = match variant {
        "nominal" => (RGBColor(20, 20, 20), Dash::Solid, MarkerShape::Circle, 0.0),
        "literal" => (RGBColor(214, 39, 40), Dash::Dashed, MarkerShape::Triangle, 1.0),
        "consistent" => (RGBColor(31, 119, 180), Dash::Chain, MarkerShape::Square, 2.0),
        _ => (RGBColor(255, 127, 14), Dash::Dotted, MarkerShape::Diamond, 3.0),
    };
    Look { colour, dash, marker: Some(marker), phase_px: MARKER_SPACING_PX * (0.15 + k / 4.0) }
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
    registry::label(law)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_law_has_its_own_colour_dash_and_marker() {
        let looks: Vec<(&str, Look)> = registry::LAWS.iter().map(|l| (l.name, law_look(l.name))).collect();
        for (i, (a, la)) in looks.iter().enumerate() {
            assert!(la.marker.is_some(), "{a} has no marker");
            for (b, lb) in &looks[i + 1..] {
                // Each of the three alone tells them apart: a reader who cannot tell the
                // colours still has the dash, and a curve hidden under another its markers.
                assert_ne!(la.colour, lb.colour, "{a} and {b} share a colour");
                assert_ne!(la.dash, lb.dash, "{a} and {b} share a dash");
                assert_ne!(la.marker, lb.marker, "{a} and {b} share a marker");
                assert!((la.phase_px - lb.phase_px).abs() >= 10.0, "{a} and {b}'s markers fall together");
            }
        }
        // The pair issue 31 found hidden, by name.
        assert_ne!(
            (law_look("g6dvs").dash, law_look("g6dvs").marker),
            (law_look("pbvs").dash, law_look("pbvs").marker)
        );
    }

    #[test]
    fn a_variant_keeps_its_laws_colour_and_marker_with_another_dash() {
        for l in registry::LAWS {
            let (nominal, other) = (run_look(l.name, "nominal"), run_look(l.name, "desired"));
            assert_eq!(nominal, law_look(l.name));
            assert_eq!((other.colour, other.marker), (nominal.colour, nominal.marker));
            assert_ne!(other.dash, nominal.dash, "{}", l.name);
        }
        let v: Vec<Look> = ["nominal", "literal", "consistent"].iter().map(|v| variant_look(v)).collect();
        assert!(v[0].dash != v[1].dash && v[1].dash != v[2].dash && v[0].dash != v[2].dash);
        assert!(v[0].marker != v[1].marker && v[1].marker != v[2].marker && v[0].marker != v[2].marker);
    }
}
