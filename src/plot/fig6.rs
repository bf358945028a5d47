//! Fig. 6 (Test 4, decoupling): rows 6DVS (a) and 2.5DVS (b), each with (1) the desired
//! pose, (2) pose errors, (3) 3D trajectory, (4) image trajectory of the reference points.

use std::path::{Path, PathBuf};

use super::panels::{cartesian_3d, desired_pose, image_reference_points, label_of, pose_errors};
use super::run::PlotRun;
use super::selection::{nominal_runs, require};
use super::style::law_look;
use crate::error::Result;

/// The laws of Fig. 6 (rows a, b).
pub const LAWS: [&str; 2] = ["6dvs", "2.5dvs"];

/// Draw Fig. 6 from the Test 4 runs into `out_dir`; returns the files written.
pub fn draw_fig6(runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let runs = nominal_runs(runs, &LAWS);
    require("fig6", &runs)?;
    let mut files = Vec::new();
    for run in &runs {
        let row = if run.law == "6dvs" { "a" } else { "b" };
        let (law, name) = (label_of(run), run.law.as_str());
        let file = out_dir.join(format!("fig6_1_desired_pose_{name}.png"));
        desired_pose(&file, &format!("Fig. 6({row}1) Test 4: {law} desired marker pose"), run)?;
        files.push(file);
        let file = out_dir.join(format!("fig6_2_pose_errors_{name}.png"));
        pose_errors(&file, &format!("Fig. 6({row}2) Test 4: {law} marker pose errors"), run)?;
        files.push(file);
        let file = out_dir.join(format!("fig6_3_cartesian_3d_{name}.png"));
        let path = [(*run, law_look(&run.law), law.clone())];
        cartesian_3d(&file, &format!("Fig. 6({row}3) Test 4: {law} marker-centre trajectory X_b"), &path)?;
        files.push(file);
        let file = out_dir.join(format!("fig6_4_image_reference_{name}.png"));
        let title = format!("Fig. 6({row}4) Test 4: {law} image path of point 1 and marker centre");
        image_reference_points(&file, &title, run)?;
        files.push(file);
    }
    Ok(files)
}
