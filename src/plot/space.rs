//! 3D Cartesian trajectories of the marker centre in the base frame X_b, with start and
//! goal marked. plotters' 3D y axis is vertical, so it carries the base z.

use std::path::Path;

use nalgebra::Vector3;
use plotters::coord::cartesian::Cartesian3d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::image::{mark_element, MarkShape};
use super::legend::{beside_legend, legend_width, LegendEntry, Swatch};
use super::stroke::{Look, StyledPath};
use super::style::{
    padded_range, tick_format, write_png, DrawResult, FONT, LABEL_PX, SPACE_PANEL_PX, TITLE_PX,
};
use crate::error::Result;

/// The path of the marker centre over one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SpacePath {
    /// Legend name.
    pub label: String,
    /// Colour, dash and marker.
    pub look: Look,
    /// Positions in the base frame (m).
    pub points: Vec<Vector3<f64>>,
}

/// A marked point in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceMark {
    /// Position, base frame (m).
    pub at: Vector3<f64>,
    /// Shape.
    pub shape: MarkShape,
    /// Colour.
    pub colour: RGBColor,
}

/// Base-frame (x, y, z) → plotters' (x, vertical, depth).
fn to_chart(p: &Vector3<f64>) -> (f64, f64, f64) {
    (p.x, p.z, p.y)
}

/// The 3D chart of a space panel: base x, z (vertical) and y on its three axes.
type SpaceChart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>;

/// Draw the 3D panel into `file`: `paths` then `marks`; the legend, at the right, names the
/// paths and then the mark shapes of `legend_marks`.
pub fn draw_space_panel(
    file: &Path,
    title: &str,
    paths: &[SpacePath],
    marks: &[SpaceMark],
    legend_marks: &[(MarkShape, String)],
) -> Result<()> {
    let cube = cube_ranges(paths, marks);
    let mut entries: Vec<LegendEntry> =
        paths.iter().map(|p| LegendEntry::new(p.label.clone(), Swatch::Line(p.look))).collect();
    entries.extend(
        legend_marks
            .iter()
            .map(|(shape, label)| LegendEntry::new(label.clone(), Swatch::Mark(*shape, BLACK))),
    );
    let width = legend_width(&entries);
    write_png(file, (SPACE_PANEL_PX.0 + width, SPACE_PANEL_PX.1), |root| {
        let root = root.titled(title, (FONT, TITLE_PX))?;
        let root = beside_legend(&root, &entries, width)?;
        let (x, y, z) = (cube[0], cube[1], cube[2]);
        let mut chart =
            ChartBuilder::on(&root).margin(20).build_cartesian_3d(x.0..x.1, z.0..z.1, y.0..y.1)?;
        chart.with_projection(|mut pb| {
            pb.yaw = 0.6;
            pb.pitch = 0.35;
            pb.scale = 0.78;
            pb.into_matrix()
        });
        draw_axes(&mut chart, &cube)?;
        draw_depth_cues(&mut chart, paths, marks, z.0)?;
        draw_paths_and_marks(&mut chart, paths, marks)?;
        Ok(())
    })
}

/// The base-frame (x, y, z) ranges of everything drawn, padded, about their centres.
fn cube_ranges(paths: &[SpacePath], marks: &[SpaceMark]) -> Vec<(f64, f64)> {
    let all = || paths.iter().flat_map(|p| p.points.iter()).chain(marks.iter().map(|m| &m.at));
    let ranges: Vec<(f64, f64)> = (0..3).map(|k| padded_range(all().map(|p| p[k]), 0.05)).collect();
    // No axis shorter than 40 % of the longest, so a nearly flat path is not blown up
    // into false curvature (straight lines stay straight under any axis scaling).
    let longest = ranges.iter().map(|r| r.1 - r.0).fold(0.0, f64::max);
    ranges
        .iter()
        .map(|r| {
            let half = 0.5 * (r.1 - r.0).max(0.4 * longest);
            (0.5 * (r.0 + r.1) - half, 0.5 * (r.0 + r.1) + half)
        })
        .collect()
}

/// The axes, their grids and ticks, and a name beside each.
fn draw_axes(chart: &mut SpaceChart, cube: &[(f64, f64)]) -> DrawResult {
    let (x, y, z) = (cube[0], cube[1], cube[2]);
    let (fx, fy, fz) = (tick_format(x), tick_format(y), tick_format(z));
    chart
        .configure_axes()
        .label_style((FONT, LABEL_PX - 4))
        .light_grid_style(RGBColor(235, 235, 235))
        .bold_grid_style(RGBColor(200, 200, 200))
        .max_light_lines(2)
        .x_formatter(&fx)
        .y_formatter(&fz)
        .z_formatter(&fy)
        .draw()?;
    // plotters draws no 3D axis titles: put each name beside the middle of the edge
    // that carries its ticks (for this yaw: x front-left, y front-right, z left).
    let label = (FONT, LABEL_PX).into_font();
    let mid = |r: (f64, f64)| 0.5 * (r.0 + r.1);
    let names = [
        ("x_b (m)", (mid(x), z.0, y.1), (-110, 28)),
        ("y_b (m)", (x.1, z.0, mid(y)), (50, 28)),
        ("z_b (m)", (x.0, z.1, y.1), (-30, -34)),
    ];
    for (name, at, offset) in names {
        chart.draw_series(std::iter::once(EmptyElement::at(at) + Text::new(name, offset, label.clone())))?;
    }
    Ok(())
}

/// Shadows of the paths on the floor (at base z = `floor`) and drop lines from the marks: the
/// depth a reader cannot see in a projection.
fn draw_depth_cues(
    chart: &mut SpaceChart,
    paths: &[SpacePath],
    marks: &[SpaceMark],
    floor: f64,
) -> DrawResult {
    for path in paths {
        let shadow = path.points.iter().map(|p| (p.x, floor, p.y));
        chart.draw_series(LineSeries::new(shadow, path.look.colour.mix(0.3).stroke_width(1)))?;
    }
    for m in marks {
        let drop = vec![to_chart(&m.at), (m.at.x, floor, m.at.y)];
        chart.draw_series(DashedLineSeries::new(drop, 4, 4, m.colour.mix(0.5).stroke_width(1)))?;
    }
    Ok(())
}

/// The paths, then the marks.
fn draw_paths_and_marks<'a, 'b: 'a>(
    chart: &mut SpaceChart<'a, 'b>,
    paths: &[SpacePath],
    marks: &[SpaceMark],
) -> DrawResult {
    // Drawn last to first so the first run (the paper's own law) lies on top.
    for path in paths.iter().rev() {
        chart.draw_series(std::iter::once(StyledPath::new(path.points.iter().map(to_chart), path.look)))?;
    }
    for m in marks {
        let (shape, colour) = (m.shape, m.colour);
        chart.draw_series(std::iter::once(
            EmptyElement::at(to_chart(&m.at)) + mark_element(shape, (0, 0), colour),
        ))?;
    }
    Ok(())
}
