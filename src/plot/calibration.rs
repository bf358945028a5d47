//! The online camera estimate of runs that estimate it (issue 14): its rotation and
//! optical-centre errors from the true left camera vs time, one curve per run.

use std::path::{Path, PathBuf};

use super::series::{draw_time_panel, Curve, TimeChart};
use super::style::{run_label, run_look};
use crate::error::Result;
use crate::record::Recording;

/// The file the figure of `scenario_name` is written to, in the output directory.
pub fn file_name(scenario_name: &str) -> String {
    format!("calibration_{scenario_name}.png")
}

/// Whether any run recorded an online estimate.
pub fn has_estimates(runs: &[Recording]) -> bool {
    runs.iter().any(|r| !r.trajectory.calibration.is_empty())
}

/// Draw the estimate errors of the runs that have one into `out_dir`; returns the file (none
/// when no run estimated).
pub fn draw_calibration(scenario_name: &str, runs: &[Recording], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let runs: Vec<&Recording> = runs.iter().filter(|r| !r.trajectory.calibration.is_empty()).collect();
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    let (mut deg, mut mm) = (Vec::new(), Vec::new());
    let mut t_end: f64 = 0.0;
    for r in &runs {
        let traj = &r.trajectory;
        let t: Vec<f64> = traj.calibration.iter().map(|s| s.t).collect();
        t_end = t_end.max(t.last().copied().unwrap_or(0.0));
        let label = run_label(&traj.law, &traj.variant);
        let look = run_look(&traj.law, &traj.variant);
        let curve = |values: Vec<Option<f64>>| {
            Curve::from_samples(label.clone(), look.colour, &t, values).with_look(look)
        };
        deg.push(curve(traj.calibration.iter().map(|s| Some(s.error_deg)).collect()));
        mm.push(curve(traj.calibration.iter().map(|s| Some(s.error_mm)).collect()));
    }
    let charts = [
        TimeChart { y_axis: "rotation error (deg)".into(), curves: deg, marks_s: Vec::new() },
        TimeChart { y_axis: "camera position error (mm)".into(), curves: mm, marks_s: Vec::new() },
    ];
    let file = out_dir.join(file_name(scenario_name));
    let title = format!("{scenario_name}: online estimate of the left camera vs the true one");
    draw_time_panel(&file, &title, (0.0, t_end.max(1e-3)), &charts)?;
    Ok(vec![file])
}
