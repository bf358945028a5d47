//! Fig. 9 (Sec. V, Experiment 2, a moving target around a person), one panel per scenario:
//! (a) live tracking and (b) the target lost — the marker position, the hand's against the
//! robot's, with the lost stretches marked; (c)–(f) the singularity, the table,
//! self-collision and the obstacle — the constraint's margin against time with its field on
//! and off (below zero a violation).

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

use super::fig8::{hand_and_robot_positions, HAND};
use super::run::PlotRun;
use super::selection::require;
use super::series::{draw_time_panel, Curve, TimeChart};
use super::stroke::{Dash, Look, MarkerShape};
use super::style::law_label;
use crate::error::{Error, Result};

/// The law Fig. 9 shows.
pub const LAW: &str = "6dvs";
/// The runs it draws: with the fields, and with them off.
pub const VARIANTS: [&str; 2] = ["nominal", "fields_off"];

/// The panel letter and name of each Experiment 2 scenario.
pub const PANELS: [(&str, &str, &str); 6] = [
    ("exp2_tracking", "a", "live tracking"),
    ("exp2_target_lost", "b", "target lost and re-acquired"),
    ("exp2_singularity", "c", "elbow singularity"),
    ("exp2_table", "d", "table"),
    ("exp2_self_collision", "e", "self-collision"),
    ("exp2_obstacle", "f", "obstacle"),
];

const FIELD_ON: RGBColor = RGBColor(31, 119, 180);
const FIELD_OFF: RGBColor = RGBColor(214, 39, 40);

/// Field off: dashed with squares, so where it runs with the field on (before the field
/// acts) both show.
fn field_off_look() -> Look {
    Look { colour: FIELD_OFF, dash: Dash::Dashed, marker: Some(MarkerShape::Square), phase_px: 40.0 }
}

fn t_range(run: &PlotRun) -> (f64, f64) {
    match (run.t.first(), run.t.last()) {
        (Some(a), Some(b)) if b > a => (*a, *b),
        _ => (0.0, 1.0),
    }
}

/// Times the target's detection is lost or found again.
fn detection_changes(run: &PlotRun) -> Vec<f64> {
    let Some(target) = &run.target else { return Vec::new() };
    (1..run.t.len()).filter(|&i| target.detected[i] != target.detected[i - 1]).map(|i| run.t[i]).collect()
}

/// Draw the Fig. 9 panel of `scenario` from its runs into `out_dir`.
pub fn draw_fig9(scenario: &str, runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let (_, letter, what) = PANELS.iter().find(|(s, _, _)| *s == scenario).copied().ok_or_else(|| {
        Error::Plot { what: "fig9".into(), reason: format!("{scenario} is not an Experiment 2 scenario") }
    })?;
    let pick = |v: &str| runs.iter().find(|r| r.law == LAW && r.variant == v);
    let run = pick(VARIANTS[0]).ok_or_else(|| Error::Plot {
        what: "fig9".into(),
        reason: format!("no {LAW} nominal run among the runs"),
    })?;
    require("fig9", &[run])?;
    let law = law_label(LAW);
    let title = format!("Fig. 9({letter}) Exp. 2: {law}, {what}");
    let file = out_dir.join(format!("fig9_{letter}_{}_6dvs.png", scenario.trim_start_matches("exp2_")));
    let charts: Vec<TimeChart> = if run.constraints.is_empty() {
        let target = run.target.as_ref().ok_or_else(|| Error::Plot {
            what: "fig9".into(),
            reason: "the run tracked no moving target and measured no constraint".into(),
        })?;
        hand_and_robot_positions(run, target, None, detection_changes(run))
    } else {
        let off = pick(VARIANTS[1]);
        run.constraints
            .iter()
            .map(|(name, margins)| {
                let unit = if name == "singularity" { "rad" } else { "m" };
                let mut curves = vec![
                    Curve::from_samples(
                        format!("{name}, field on"),
                        FIELD_ON,
                        &run.t,
                        margins.iter().map(|m| Some(*m)),
                    ),
                    Curve::from_samples("violation below 0", HAND, &run.t, run.t.iter().map(|_| Some(0.0)))
                        .with_look(Look::solid(HAND).with_dash(Dash::Dotted)),
                ];
                let off_margins =
                    off.and_then(|o| Some((o, &o.constraints.iter().find(|(n, _)| n == name)?.1)));
                if let Some((o, m)) = off_margins {
                    let values = m.iter().map(|v| Some(*v));
                    let curve = Curve::from_samples(format!("{name}, field off"), FIELD_OFF, &o.t, values);
                    curves.push(curve.with_look(field_off_look()));
                }
                TimeChart { y_axis: format!("{name} margin ({unit})"), curves, marks_s: Vec::new() }
            })
            .collect()
    };
    draw_time_panel(&file, &title, t_range(run), &charts)?;
    Ok(vec![file])
}
