//! Fig. 5 (Test 3, local minima): rows 6DVS (a) and IBVS (b), each with (1) image
//! trajectories, (2) feature errors e, (3) six velocity components, (4) 3D trajectory.
//! Drawn from Table I's Test 3 (`fig5_*`) and from the found IBVS local minimum
//! (`test3_found_local_minimum`, `fig5_found_*`).

use std::path::{Path, PathBuf};

use super::panels::{cartesian_3d, feature_errors, image_corners, label_of, velocities};
use super::run::PlotRun;
use super::selection::{nominal_runs, require};
use super::style::law_look;
use crate::error::Result;

/// The laws of Fig. 5 (rows a, b).
pub const LAWS: [&str; 2] = ["6dvs", "ibvs"];

/// The scenarios Fig. 5 is drawn from: name, panel file prefix, title.
pub const SCENARIOS: [(&str, &str, &str); 2] = [
    ("test3_local_minima", "fig5_", "Test 3"),
    ("test3_found_local_minimum", "fig5_found_", "Test 3 (found minimum)"),
];

/// Draw Fig. 5 from the runs of `scenario_name` (one of [`SCENARIOS`]) into `out_dir`;
/// returns the files written.
pub fn draw_fig5(scenario_name: &str, runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let (_, prefix, test) =
        SCENARIOS.iter().find(|(name, _, _)| *name == scenario_name).copied().unwrap_or(SCENARIOS[0]);
    let runs = nominal_runs(runs, &LAWS);
    require("fig5", &runs)?;
    let mut files = Vec::new();
    for run in &runs {
        let row = if run.law == "6dvs" { "a" } else { "b" };
        let (law, name) = (label_of(run), run.law.as_str());
        let file = out_dir.join(format!("{prefix}1_image_{name}.png"));
        image_corners(
            &file,
            &format!("Fig. 5({row}1) {test}: {law} image trajectories s, left camera"),
            run,
        )?;
        files.push(file);
        let file = out_dir.join(format!("{prefix}2_feature_errors_{name}.png"));
        feature_errors(&file, &format!("Fig. 5({row}2) {test}: {law} feature errors e"), run)?;
        files.push(file);
        let file = out_dir.join(format!("{prefix}3_velocity_{name}.png"));
        velocities(&file, &format!("Fig. 5({row}3) {test}: {law} marker-centre velocity, base frame"), run)?;
        files.push(file);
        let file = out_dir.join(format!("{prefix}4_cartesian_3d_{name}.png"));
        let path = [(*run, law_look(&run.law), law.clone())];
        cartesian_3d(&file, &format!("Fig. 5({row}4) {test}: {law} marker-centre trajectory X_b"), &path)?;
        files.push(file);
    }
    Ok(files)
}
