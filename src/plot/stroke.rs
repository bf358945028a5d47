//! How a curve is stroked: a dash pattern and a marker shape beside its colour, so two curves
//! that coincide stay apart for a reader who cannot tell their colours (or sees one drawn
//! over the other). [`StyledPath`] draws a polyline with a [`Look`] in any chart, 2D or 3D:
//! the pattern and the markers are laid out in pixels along the drawn path, so they look the
//! same whatever the axes' scales.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, RGBColor, ShapeStyle, WHITE};
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// A line's dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dash {
    /// Unbroken.
    Solid,
    /// 10 px on, 5 px off.
    Dashed,
    /// Long dashes: 18 px on, 6 px off.
    Long,
    /// Dash-dot (a chain line): 10 px on, 4 off, 2 on, 4 off.
    Chain,
    /// 3 px on, 4 px off.
    Dotted,
}

impl Dash {
    /// Every pattern, in the order laws are given them.
    pub const ALL: [Dash; 5] = [Dash::Solid, Dash::Long, Dash::Chain, Dash::Dashed, Dash::Dotted];

    /// The on/off lengths (px) along the path, starting with "on"; empty for solid.
    pub fn pattern(self) -> &'static [f64] {
        match self {
            Dash::Solid => &[],
            Dash::Dashed => &[10.0, 5.0],
            Dash::Long => &[18.0, 6.0],
            Dash::Chain => &[10.0, 4.0, 2.0, 4.0],
            Dash::Dotted => &[3.0, 4.0],
        }
    }
}

/// A marker shape, drawn along a curve and in its legend sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MarkerShape {
    /// Filled circle.
    Circle,
    /// Hollow square.
    Square,
    /// Filled triangle, apex up.
    Triangle,
    /// Hollow diamond.
    Diamond,
    /// Diagonal cross (×).
    Cross,
    /// Upright cross (+).
    Plus,
}

impl MarkerShape {
    /// Every shape, in the order laws are given them.
    pub const ALL: [MarkerShape; 6] = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::Triangle,
        MarkerShape::Diamond,
        MarkerShape::Cross,
        MarkerShape::Plus,
    ];
}

/// Everything that tells one curve from another: colour, dash, marker and where along the
/// path the markers start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Colour.
    pub colour: RGBColor,
    /// Dash pattern.
    pub dash: Dash,
    /// Marker shape, or none.
    pub marker: Option<MarkerShape>,
    /// Arc length (px) of the first marker; curves of different laws start at different
    /// offsets so that their markers interleave where the curves coincide.
    pub phase_px: f64,
}

impl Look {
    /// A solid line without markers.
    pub fn solid(colour: RGBColor) -> Self {
        Look { colour, dash: Dash::Solid, marker: None, phase_px: 0.0 }
    }

    /// The same look with dash `dash`.
    pub fn with_dash(self, dash: Dash) -> Self {
        Look { dash, ..self }
    }
}

/// Spacing of the markers along a path (px of arc length).
pub const MARKER_SPACING_PX: f64 = 90.0;
/// Half the size of a marker (px).
pub const MARKER_RADIUS_PX: i32 = 5;
/// Stroke width of curves (px).
pub const LINE_WIDTH_PX: u32 = 2;

/// A polyline drawn with a [`Look`]: its dash pattern, then its markers every
/// [`MARKER_SPACING_PX`] from the look's phase.
#[derive(Debug, Clone, PartialEq)]
pub struct StyledPath<Coord> {
    /// The points, in the chart's coordinates.
    pub points: Vec<Coord>,
    /// How it is drawn.
    pub look: Look,
}

impl<Coord> StyledPath<Coord> {
    /// The path through `points` drawn with `look`.
    pub fn new(points: impl IntoIterator<Item = Coord>, look: Look) -> Self {
        StyledPath { points: points.into_iter().collect(), look }
    }
}

impl<'a, Coord> PointCollection<'a, Coord> for &'a StyledPath<Coord> {
    type Point = &'a Coord;
    type IntoIter = &'a [Coord];
    fn point_iter(self) -> &'a [Coord] {
        &self.points
    }
}

impl<Coord, DB: DrawingBackend> Drawable<DB> for StyledPath<Coord> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let px: Vec<(f64, f64)> = points.map(|(x, y)| (f64::from(x), f64::from(y))).collect();
        let style = self.look.colour.stroke_width(LINE_WIDTH_PX);
        for piece in dash_pieces(&px, self.look.dash.pattern()) {
            backend.draw_path(piece.into_iter().map(round), &style)?;
        }
        if let Some(marker) = self.look.marker {
            for at in points_along(&px, self.look.phase_px, MARKER_SPACING_PX) {
                draw_marker(backend, marker, round(at), self.look.colour)?;
            }
        }
        Ok(())
    }
}

/// One marker at a point, in the chart's coordinates (a scatter point).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerAt<Coord> {
    /// Where.
    pub at: [Coord; 1],
    /// Shape.
    pub marker: MarkerShape,
    /// Colour.
    pub colour: RGBColor,
}

impl<Coord> MarkerAt<Coord> {
    /// A `marker` of `colour` at `at`.
    pub fn new(at: Coord, marker: MarkerShape, colour: RGBColor) -> Self {
        MarkerAt { at: [at], marker, colour }
    }
}

impl<'a, Coord> PointCollection<'a, Coord> for &'a MarkerAt<Coord> {
    type Point = &'a Coord;
    type IntoIter = &'a [Coord];
    fn point_iter(self) -> &'a [Coord] {
        &self.at
    }
}

impl<Coord, DB: DrawingBackend> Drawable<DB> for MarkerAt<Coord> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        match points.next() {
            Some(p) => draw_marker(backend, self.marker, p, self.colour),
            None => Ok(()),
        }
    }
}

fn round(p: (f64, f64)) -> BackendCoord {
    (p.0.round() as i32, p.1.round() as i32)
}

/// The "on" stretches of the polyline `px` under the on/off `pattern` (px), each as its own
/// polyline; the whole line when the pattern is empty. The pattern runs on across vertices.
pub fn dash_pieces(px: &[(f64, f64)], pattern: &[f64]) -> Vec<Vec<(f64, f64)>> {
    if pattern.is_empty() || pattern.iter().all(|l| *l <= 0.0) {
        return if px.len() > 1 { vec![px.to_vec()] } else { Vec::new() };
    }
    let mut pieces = Vec::new();
    let (mut k, mut left) = (0usize, pattern[0]);
    let mut current: Vec<(f64, f64)> = px.first().map(|p| vec![*p]).unwrap_or_default();
    for w in px.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let mut done = 0.0;
        while len - done > left {
            done += left;
            let f = done / len;
            let p = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
            if k % 2 == 0 {
                current.push(p);
                pieces.push(std::mem::take(&mut current));
            } else {
                current = vec![p];
            }
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= len - done;
        if k % 2 == 0 {
            current.push(b);
        }
    }
    if k % 2 == 0 && current.len() > 1 {
        pieces.push(current);
    }
    pieces
}

/// Points along the polyline `px` at arc lengths `phase`, `phase + spacing`, … (px).
pub fn points_along(px: &[(f64, f64)], phase: f64, spacing: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut next = phase.max(0.0);
    let mut travelled = 0.0;
    for w in px.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        while next <= travelled + len && len > 0.0 {
            let f = (next - travelled) / len;
            out.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
            next += spacing.max(1.0);
        }
        travelled += len;
    }
    out
}

/// Draw `marker` centred on `p` (backend px): the filled shapes with a white rim, so a marker
/// on top of another curve still shows its outline.
pub fn draw_marker<DB: DrawingBackend>(
    backend: &mut DB,
    marker: MarkerShape,
    p: BackendCoord,
    colour: RGBColor,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    let r = MARKER_RADIUS_PX;
    let (x, y) = p;
    let line = colour.stroke_width(2);
    let fill: ShapeStyle = colour.filled();
    let rim = WHITE.stroke_width(1);
    match marker {
        MarkerShape::Circle => {
            backend.draw_circle(p, r as u32, &fill, true)?;
            backend.draw_circle(p, (r + 1) as u32, &rim, false)
        }
        MarkerShape::Square => {
            backend.draw_rect((x - r + 1, y - r + 1), (x + r - 1, y + r - 1), &line, false)
        }
        MarkerShape::Triangle => {
            let tri = [(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)];
            backend.fill_polygon(tri, &fill)?;
            backend.draw_path([tri[0], tri[1], tri[2], tri[0]], &rim)
        }
        MarkerShape::Diamond => backend.draw_path(
            [(x, y - r - 1), (x + r + 1, y), (x, y + r + 1), (x - r - 1, y), (x, y - r - 1)],
            &line,
        ),
        MarkerShape::Cross => {
            backend.draw_line((x - r, y - r), (x + r, y + r), &line)?;
            backend.draw_line((x - r, y + r), (x + r, y - r), &line)
        }
        MarkerShape::Plus => {
            backend.draw_line((x - r - 1, y), (x + r + 1, y), &line)?;
            backend.draw_line((x, y - r - 1), (x, y + r + 1), &line)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn length(piece: &[(f64, f64)]) -> f64 {
        piece.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum()
    }

    #[test]
    fn a_dash_pattern_cuts_a_line_into_its_on_lengths() {
        let line = [(0.0, 0.0), (50.0, 0.0)];
        let pieces = dash_pieces(&line, Dash::Dashed.pattern());
        // 10 on, 5 off: on at 0–10, 15–25, 30–40, 45–50.
        assert_eq!(pieces.len(), 4);
        let lengths: Vec<f64> = pieces.iter().map(|p| length(p)).collect();
        assert_eq!(lengths, [10.0, 10.0, 10.0, 5.0]);
        assert_eq!(pieces[1][0], (15.0, 0.0));
        assert_eq!(dash_pieces(&line, Dash::Solid.pattern()), vec![line.to_vec()]);
    }

    #[test]
    fn the_pattern_runs_on_across_vertices() {
        // A corner at 6 px, inside the first 10 px dash: one piece bends round it.
        let bent = [(0.0, 0.0), (6.0, 0.0), (6.0, 20.0)];
        let pieces = dash_pieces(&bent, Dash::Dashed.pattern());
        assert_eq!(pieces[0], vec![(0.0, 0.0), (6.0, 0.0), (6.0, 4.0)]);
        assert_eq!(pieces[1][0], (6.0, 9.0));
    }

    #[test]
    fn markers_sit_at_the_phase_then_every_spacing() {
        let line = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0)];
        let at = points_along(&line, 30.0, 90.0);
        assert_eq!(at, vec![(30.0, 0.0), (100.0, 20.0)]);
        assert!(points_along(&[(1.0, 1.0)], 0.0, 90.0).is_empty());
    }
}
