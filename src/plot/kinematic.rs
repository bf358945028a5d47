//! The figure of a kinematic scenario (`[plant] kind = "kinematic"`): per run, against time,
//! the largest corner error (log scale), the commanded speed and how far the moving body is
//! from where it started — the three that tell a camera backing away from a pure turn.

use std::path::{Path, PathBuf};

use super::series::{draw_time_panel, Curve, TimeChart};
use super::style::{run_label, run_look};
use crate::error::Result;

/// One run's curves, as plain data.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicCurves {
    /// The law.
    pub law: String,
    /// The variant ("nominal" for the scenario's settings).
    pub variant: String,
    /// Times of the law ticks (s).
    pub t: Vec<f64>,
    /// Largest corner error against the goal (px).
    pub error_px: Vec<f64>,
    /// Commanded linear speed after the limits (m/s).
    pub speed_m_s: Vec<f64>,
    /// Distance of the moving body from its start (m).
    pub excursion_m: Vec<f64>,
}

/// The figure's file name.
pub fn kinematic_file_name(scenario: &str) -> String {
    format!("{scenario}_kinematic.png")
}

/// Draw the figure of `runs` into `out_dir`; the file written.
pub fn draw_kinematic(scenario: &str, runs: &[KinematicCurves], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let curves = |f: &dyn Fn(&KinematicCurves) -> Vec<Option<f64>>| -> Vec<Curve> {
        runs.iter()
            .map(|r| {
                Curve::from_samples(
                    run_label(&r.law, &r.variant),
                    run_look(&r.law, &r.variant).colour,
                    &r.t,
                    f(r),
                )
                .with_look(run_look(&r.law, &r.variant))
            })
            .collect()
    };
    let log = |v: &[f64]| v.iter().map(|x| (*x > 0.0).then(|| x.log10())).collect();
    let plain = |v: &[f64]| v.iter().map(|x| Some(*x)).collect();
    let charts = [
        TimeChart {
            y_axis: "log₁₀ max corner error (px)".into(),
            curves: curves(&|r| log(&r.error_px)),
            marks_s: vec![],
        },
        TimeChart {
            y_axis: "commanded speed (m/s)".into(),
            curves: curves(&|r| plain(&r.speed_m_s)),
            marks_s: vec![],
        },
        TimeChart {
            y_axis: "distance from start (m)".into(),
            curves: curves(&|r| plain(&r.excursion_m)),
            marks_s: vec![],
        },
    ];
    let end = runs.iter().filter_map(|r| r.t.last().copied()).fold(0.0, f64::max);
    let file = out_dir.join(kinematic_file_name(scenario));
    draw_time_panel(&file, &format!("{scenario}: free-flying camera"), (0.0, end.max(1e-3)), &charts)?;
    Ok(vec![file])
}
