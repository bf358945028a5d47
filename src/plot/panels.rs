//! The panel kinds of Figs. 3–6, each drawn from [`PlotRun`]s into one PNG.

use std::path::Path;

use nalgebra::Vector2;
use plotters::style::RGBColor;

use super::image::{draw_image_panel, MarkShape, PixelMark, PixelPath};
use super::run::{diagonal_intersection, PlotRun};
use super::series::{draw_time_panel, Curve, TimeChart};
use super::space::{draw_space_panel, SpaceMark, SpacePath};
use super::stroke::Look;
use super::style::{component_colour, corner_colour, feature_layout, run_label};
use crate::error::Result;

const DEG: f64 = 180.0 / std::f64::consts::PI;

fn t_range(runs: &[&PlotRun]) -> (f64, f64) {
    let lo = runs.iter().filter_map(|r| r.t.first()).copied().fold(f64::INFINITY, f64::min);
    let hi = runs.iter().filter_map(|r| r.t.last()).copied().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// Setpoint changes of a run (goal start times after t = 0), s.
fn switch_times(run: &PlotRun) -> Vec<f64> {
    run.goals.iter().skip(1).map(|g| g.from_t).collect()
}

fn tuple(p: Vector2<f64>) -> (f64, f64) {
    (p.x, p.y)
}

fn desired_marks(run: &PlotRun, colour: impl Fn(usize) -> RGBColor, numbered: bool) -> Vec<PixelMark> {
    let last = run.goals.len().saturating_sub(1);
    let mut marks = Vec::new();
    for (g, goal) in run.goals.iter().enumerate() {
        let shape = if g == last { MarkShape::Desired } else { MarkShape::EarlierDesired };
        for (i, p) in goal.left_px.iter().enumerate() {
            let text = (numbered && g == last).then(|| format!("{}", i + 1));
            marks.push(PixelMark { at: tuple(*p), shape, colour: colour(i), text });
        }
    }
    marks
}

fn desired_legend(run: &PlotRun) -> Vec<(MarkShape, String)> {
    let mut legend = vec![(MarkShape::Start, "start".to_string())];
    if run.goals.len() > 1 {
        for g in &run.goals[..run.goals.len() - 1] {
            legend.push((MarkShape::EarlierDesired, format!("desired, t ≥ {:.0} s", g.from_t)));
        }
        let last = run.goals.last().expect("more than one goal");
        legend.push((MarkShape::Desired, format!("desired, t ≥ {:.0} s", last.from_t)));
    } else {
        legend.push((MarkShape::Desired, "desired".to_string()));
    }
    legend
}

/// Image-plane trajectories of the four corners of one run (left camera), one colour per
/// corner, start and desired points marked.
pub fn image_corners(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let mut paths = Vec::new();
    let mut marks = Vec::new();
    for c in 0..4 {
        let px = run.left_px.iter().map(|p| p[c].map(tuple));
        paths.push(PixelPath::from_pixels(Some(format!("point {}", c + 1)), corner_colour(c), px));
        if let Some(p) = run.left_px.iter().find_map(|p| p[c]) {
            marks.push(PixelMark {
                at: tuple(p),
                shape: MarkShape::Start,
                colour: corner_colour(c),
                text: None,
            });
        }
    }
    marks.extend(desired_marks(run, corner_colour, true));
    draw_image_panel(file, title, run.image_size_px, &paths, &marks, &desired_legend(run))
}

/// Image-plane trajectories of several runs overlaid (one look per run, all corners),
/// start and desired points marked.
pub fn image_overlay(file: &Path, title: &str, runs: &[(&PlotRun, Look, String)]) -> Result<()> {
    let mut paths = Vec::new();
    let mut marks = Vec::new();
    for (run, look, label) in runs {
        for c in 0..4 {
            let px = run.left_px.iter().map(|p| p[c].map(tuple));
            let mut path = PixelPath::from_pixels((c == 0).then(|| label.clone()), look.colour, px);
            path.look = *look;
            paths.push(path);
        }
    }
    if let Some((first, _, _)) = runs.first() {
        for c in 0..4 {
            if let Some(p) = first.left_px.iter().find_map(|p| p[c]) {
                marks.push(PixelMark {
                    at: tuple(p),
                    shape: MarkShape::Start,
                    colour: RGBColor(0, 0, 0),
                    text: None,
                });
            }
        }
        marks.extend(desired_marks(first, |_| RGBColor(0, 0, 0), true));
    }
    let size = runs.first().map_or([640.0, 480.0], |r| r.0.image_size_px);
    let legend = runs.first().map(|r| desired_legend(r.0)).unwrap_or_default();
    draw_image_panel(file, title, size, &paths, &marks, &legend)
}

/// Image-plane trajectory of the reference points of one run: corner 1 and the marker
/// centre (intersection of the image diagonals), start and desired points marked.
pub fn image_reference_points(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let centre_colour = RGBColor(20, 20, 20);
    let c1 = PixelPath::from_pixels(
        Some("point 1".into()),
        corner_colour(0),
        run.left_px.iter().map(|p| p[0].map(tuple)),
    );
    let centre = PixelPath::from_pixels(
        Some("marker centre (diagonals)".into()),
        centre_colour,
        (0..run.t.len()).map(|i| run.centre_px(i).map(tuple)),
    );
    let mut marks = Vec::new();
    let start_c1 = run.left_px.iter().find_map(|p| p[0]);
    let start_centre = (0..run.t.len()).find_map(|i| run.centre_px(i));
    for (start, colour) in [(start_c1, corner_colour(0)), (start_centre, centre_colour)] {
        if let Some(p) = start {
            marks.push(PixelMark { at: tuple(p), shape: MarkShape::Start, colour, text: None });
        }
    }
    let last = run.goals.len().saturating_sub(1);
    for (g, goal) in run.goals.iter().enumerate() {
        let shape = if g == last { MarkShape::Desired } else { MarkShape::EarlierDesired };
        marks.push(PixelMark { at: tuple(goal.left_px[0]), shape, colour: corner_colour(0), text: None });
        if let Some(c) = diagonal_intersection(&goal.left_px) {
            marks.push(PixelMark { at: tuple(c), shape, colour: centre_colour, text: None });
        }
    }
    draw_image_panel(file, title, run.image_size_px, &[c1, centre], &marks, &desired_legend(run))
}

/// Left-image pixel errors s − s_d of the four corners (u and v) of one run vs time.
pub fn pixel_errors(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let mut curves = Vec::new();
    for c in 0..4 {
        for (k, axis) in ["u", "v"].iter().enumerate() {
            let values = (0..run.t.len()).map(|i| run.pixel_error(i, c).map(|e| e[k]));
            let curve = Curve::from_samples(format!("{axis}{}", c + 1), corner_colour(c), &run.t, values);
            curves.push(if k == 1 { curve.dashed() } else { curve });
        }
    }
    let chart = TimeChart { y_axis: "s − s_d, left image (px)".into(), curves, marks_s: switch_times(run) };
    draw_time_panel(file, title, t_range(&[run]), &[chart])
}

/// The law's own feature error e of one run vs time, one chart per unit (left camera
/// only for IBVS).
pub fn feature_errors(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let n = run.feature_error.iter().map(Vec::len).max().unwrap_or(0);
    let charts: Vec<TimeChart> = feature_layout(&run.law, &run.law_settings, n)
        .into_iter()
        .map(|b| {
            let curves = b
                .indices
                .iter()
                .zip(&b.names)
                .enumerate()
                .map(|(k, (&idx, name))| {
                    let values = run.feature_error.iter().map(|e| e.get(idx).map(|v| v * b.scale));
                    if b.corner_pairs {
                        // Pixel pairs (u_i, v_i): corner colour, v dashed, as in the pixel-error panel.
                        let curve = Curve::from_samples(name.clone(), corner_colour(k / 2), &run.t, values);
                        if k % 2 == 1 {
                            curve.dashed()
                        } else {
                            curve
                        }
                    } else {
                        Curve::from_samples(name.clone(), component_colour(k), &run.t, values)
                    }
                })
                .collect();
            TimeChart { y_axis: b.axis, curves, marks_s: switch_times(run) }
        })
        .collect();
    draw_time_panel(file, title, t_range(&[run]), &charts)
}

/// Position (mm) and ZYX Euler-angle (deg) errors of the marker against the goal in force.
pub fn pose_errors(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let errors: Vec<_> = (0..run.t.len()).map(|i| run.pose_error(i)).collect();
    let pos = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let values = errors.iter().map(|e| Some(e.0[k] * 1000.0));
            Curve::from_samples(format!("Δ{n}"), component_colour(k), &run.t, values)
        })
        .collect();
    let rot = ["α", "β", "γ"]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let values = errors.iter().map(|e| Some(e.1[k] * DEG));
            Curve::from_samples(format!("Δ{n}"), component_colour(k), &run.t, values)
        })
        .collect();
    let marks = switch_times(run);
    let charts = [
        TimeChart { y_axis: "position error (mm)".into(), curves: pos, marks_s: marks.clone() },
        TimeChart { y_axis: "ZYX Euler angle error (deg)".into(), curves: rot, marks_s: marks },
    ];
    draw_time_panel(file, title, t_range(&[run]), &charts)
}

/// The six velocity components of the marker centre, v (mm/s) and ω (deg/s), base frame.
pub fn velocities(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let make = |names: [&str; 3], offset: usize, scale: f64| -> Vec<Curve> {
        names
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let values = run.twist.iter().map(|w| Some(w[offset + k] * scale));
                Curve::from_samples(*n, component_colour(k), &run.t, values)
            })
            .collect()
    };
    let marks = switch_times(run);
    let charts = [
        TimeChart {
            y_axis: "v (mm/s)".into(),
            curves: make(["v_x", "v_y", "v_z"], 0, 1000.0),
            marks_s: marks.clone(),
        },
        TimeChart {
            y_axis: "ω (deg/s)".into(), curves: make(["ω_x", "ω_y", "ω_z"], 3, DEG), marks_s: marks
        },
    ];
    draw_time_panel(file, title, t_range(&[run]), &charts)
}

/// The desired pose (setpoint) of one run vs time: position (m) and ZYX Euler angles
/// (deg), stepping where the goal changes.
pub fn desired_pose(file: &Path, title: &str, run: &PlotRun) -> Result<()> {
    let goal_values =
        |f: &dyn Fn(usize) -> f64| run.t.iter().map(|&t| Some(f(run.goal_index_at(t)))).collect::<Vec<_>>();
    let pos = ["x_d", "y_d", "z_d"]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let v = goal_values(&|g| run.goals[g].position_m[k]);
            Curve::from_samples(*n, component_colour(k), &run.t, v)
        })
        .collect();
    let rot = ["α_d", "β_d", "γ_d"]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let v = goal_values(&|g| run.goals[g].euler_rad[k] * DEG);
            Curve::from_samples(*n, component_colour(k), &run.t, v)
        })
        .collect();
    let marks = switch_times(run);
    let charts = [
        TimeChart { y_axis: "desired position (m)".into(), curves: pos, marks_s: marks.clone() },
        TimeChart { y_axis: "desired ZYX Euler angles (deg)".into(), curves: rot, marks_s: marks },
    ];
    draw_time_panel(file, title, t_range(&[run]), &charts)
}

/// 3D trajectories of the marker centre of several runs (a look per run), with the start
/// and every goal marked.
pub fn cartesian_3d(file: &Path, title: &str, runs: &[(&PlotRun, Look, String)]) -> Result<()> {
    let paths: Vec<SpacePath> = runs
        .iter()
        .map(|(run, look, label)| SpacePath {
            label: label.clone(),
            look: *look,
            points: run.position_m.clone(),
        })
        .collect();
    let mut marks = Vec::new();
    let mut legend = vec![(MarkShape::Start, "start".to_string())];
    if let Some((first, _, _)) = runs.first() {
        if let Some(p) = first.position_m.first() {
            marks.push(SpaceMark { at: *p, shape: MarkShape::Start, colour: RGBColor(0, 0, 0) });
        }
        let last = first.goals.len().saturating_sub(1);
        for (g, goal) in first.goals.iter().enumerate() {
            let shape = if g == last { MarkShape::Desired } else { MarkShape::EarlierDesired };
            marks.push(SpaceMark { at: goal.position_m, shape, colour: RGBColor(0, 0, 0) });
        }
        legend.extend(desired_legend(first).into_iter().skip(1));
    }
    draw_space_panel(file, title, &paths, &marks, &legend)
}

/// Legend and title name of a run.
pub fn label_of(run: &PlotRun) -> String {
    run_label(&run.law, &run.variant)
}
