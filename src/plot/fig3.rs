//! Fig. 3 (Test 1, large motion): (1) 3D marker trajectories of all laws, (2) image
//! trajectories per law, (3) feature (pixel) errors per law, (4) pose errors per law.

use std::path::{Path, PathBuf};

use super::panels::{cartesian_3d, image_corners, label_of, pixel_errors, pose_errors};
use super::run::PlotRun;
use super::selection::{nominal_runs, require};
use super::style::law_look;
use crate::error::Result;

/// The laws of Fig. 3, in the paper's order.
pub const LAWS: [&str; 4] = ["6dvs", "2.5dvs", "ibvs", "pbvs"];

/// Draw Fig. 3 from the Test 1 runs into `out_dir`; returns the files written.
pub fn draw_fig3(runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let runs = nominal_runs(runs, &LAWS);
    require("fig3", &runs)?;
    let mut files = Vec::new();
    let file = out_dir.join("fig3_1_cartesian_3d.png");
    let all: Vec<_> = runs.iter().map(|r| (*r, law_look(&r.law), label_of(r))).collect();
    cartesian_3d(&file, "Fig. 3(1) Test 1: marker-centre trajectory X_b, all laws", &all)?;
    files.push(file);
    for run in &runs {
        let (law, name) = (label_of(run), run.law.as_str());
        let file = out_dir.join(format!("fig3_2_image_{name}.png"));
        image_corners(&file, &format!("Fig. 3(2) Test 1: {law} image trajectories s, left camera"), run)?;
        files.push(file);
        let file = out_dir.join(format!("fig3_3_feature_errors_{name}.png"));
        pixel_errors(&file, &format!("Fig. 3(3) Test 1: {law} feature errors, left image"), run)?;
        files.push(file);
        let file = out_dir.join(format!("fig3_4_pose_errors_{name}.png"));
        pose_errors(&file, &format!("Fig. 3(4) Test 1: {law} marker pose errors"), run)?;
        files.push(file);
    }
    Ok(files)
}
