//! Fig. 8 (Sec. V, Experiment 1, teach and execute): (1) the 3D visual position of 6DVS,
//! desired (the taught features) vs actual; (2) the Cartesian position and (3) the ZYX Euler
//! angles of the marker, the hand's (noisy, trembling) against the robot's (smooth), with the
//! run without feed-forward for contrast.

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use super::run::{PlotRun, PlotTarget};
use super::selection::require;
use super::series::{draw_time_panel, Curve, TimeChart};
use super::style::{component_colour, feature_layout, law_label, law_look};
use crate::error::{Error, Result};
use crate::laws::DEG;

/// The law Fig. 8 shows.
pub const LAW: &str = "6dvs";
/// The runs it draws: with and without feed-forward.
pub const VARIANTS: [&str; 2] = ["nominal", "no_feed_forward"];

/// The hand's colour (the taught, noisy target).
pub(crate) const HAND: RGBColor = RGBColor(150, 150, 150);

fn t_range(run: &PlotRun) -> (f64, f64) {
    match (run.t.first(), run.t.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (0.0, 1.0),
    }
}

/// The marker-centre position of `run` against the hand's (`target`), x, y and z stacked, with
/// `contrast`'s dashed (the run without feed-forward) and vertical lines at `marks_s`.
pub(crate) fn hand_and_robot_positions(
    run: &PlotRun,
    target: &PlotTarget,
    contrast: Option<&PlotRun>,
    marks_s: Vec<f64>,
) -> Vec<TimeChart> {
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, axis)| {
            let hand = target.held_position_m.iter().map(|p| Some(p[k]));
            let robot = run.position_m.iter().map(|p| Some(p[k]));
            let mut curves = vec![
                Curve::from_samples(format!("{axis} hand"), HAND, &run.t, hand),
                Curve::from_samples(format!("{axis} robot"), component_colour(k), &run.t, robot),
            ];
            if let Some(c) = contrast {
                let values = c.position_m.iter().map(|p| Some(p[k]));
                let label = format!("{axis} robot, no feed-forward");
                curves.push(Curve::from_samples(label, component_colour(k), &c.t, values).dashed());
            }
            TimeChart { y_axis: format!("{axis} (m)"), curves, marks_s: marks_s.clone() }
        })
        .collect()
}

/// Draw Fig. 8 from the Experiment 1 runs into `out_dir`; returns the files written.
pub fn draw_fig8(runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let pick = |v: &str| runs.iter().find(|r| r.law == LAW && r.variant == v);
    let run = pick(VARIANTS[0]).ok_or_else(|| Error::Plot {
        what: "fig8".into(),
        reason: format!("no {LAW} run with feed-forward among the runs"),
    })?;
    require("fig8", &[run])?;
    let target = run.target.as_ref().ok_or_else(|| Error::Plot {
        what: "fig8".into(),
        reason: "the run tracked no moving target (no /target/* in its recording)".into(),
    })?;
    let contrast = pick(VARIANTS[1]);
    let law = law_label(LAW);
    let panels = [
        (
            "fig8_1_visual_position_6dvs.png",
            format!("Fig. 8(1) Exp. 1: {law} 3D visual position, desired vs actual"),
            visual_position(run)?,
        ),
        (
            "fig8_2_cartesian_position_6dvs.png",
            format!("Fig. 8(2) Exp. 1: {law} marker position, hand vs robot"),
            hand_and_robot_positions(run, target, contrast, Vec::new()),
        ),
        (
            "fig8_3_euler_angles_6dvs.png",
            format!("Fig. 8(3) Exp. 1: {law} ZYX Euler angles, hand (noisy) vs robot (smooth)"),
            euler_angles(run, target),
        ),
    ];
    let mut files = Vec::new();
    for (name, title, charts) in panels {
        let file = out_dir.join(name);
        draw_time_panel(&file, &title, t_range(run), &charts)?;
        files.push(file);
    }
    Ok(files)
}

/// Panel (1): the law's first feature block (the 3D visual position), desired (the taught
/// features, s − e) against actual.
fn visual_position(run: &PlotRun) -> Result<Vec<TimeChart>> {
    let n = run.features.iter().map(Vec::len).max().unwrap_or(0);
    let block = feature_layout(LAW, &run.law_settings, n)
        .into_iter()
        .next()
        .ok_or_else(|| Error::Plot { what: "fig8".into(), reason: "the run recorded no features".into() })?;
    Ok(block
        .indices
        .iter()
        .zip(&block.names)
        .map(|(&k, name)| {
            let actual = run.features.iter().map(|s| s.get(k).map(|v| v * block.scale));
            let desired = run
                .features
                .iter()
                .zip(&run.feature_error)
                .map(|(s, e)| Some((s.get(k)? - e.get(k)?) * block.scale));
            TimeChart {
                y_axis: format!("{name} (px)"),
                curves: vec![
                    Curve::from_samples(format!("{name} desired (taught)"), HAND, &run.t, desired),
                    Curve::from_samples(format!("{name} robot"), law_look(LAW).colour, &run.t, actual)
                        .with_look(law_look(LAW)),
                ],
                marks_s: Vec::new(),
            }
        })
        .collect())
}

/// Panel (3): the marker's ZYX Euler angles, the hand's against the robot's.
fn euler_angles(run: &PlotRun, target: &PlotTarget) -> Vec<TimeChart> {
    ["α", "β", "γ"]
        .iter()
        .enumerate()
        .map(|(k, axis)| TimeChart {
            y_axis: format!("{axis} (deg)"),
            curves: vec![
                Curve::from_samples(
                    format!("{axis} hand"),
                    HAND,
                    &run.t,
                    target.held_euler_rad.iter().map(|a| Some(a[k] * DEG)),
                ),
                Curve::from_samples(
                    format!("{axis} robot"),
                    component_colour(k),
                    &run.t,
                    run.euler_rad.iter().map(|a| Some(a[k] * DEG)),
                ),
            ],
            marks_s: Vec::new(),
        })
        .collect()
}
