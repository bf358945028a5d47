//! Fig. 4 (Test 2, camera errors): for 6DVS, IBVS and PBVS, (1) image trajectories and
//! (2) 3D trajectories with the nominal camera model against the erroneous ones.

use std::path::{Path, PathBuf};

use super::panels::{cartesian_3d, image_overlay};
use super::run::PlotRun;
use super::selection::require;
use super::style::{law_label, variant_look};
use crate::error::Result;

/// The laws of Fig. 4 (rows a, b, c).
pub const LAWS: [&str; 3] = ["6dvs", "ibvs", "pbvs"];

/// Legend name of a Test 2 variant.
fn variant_label(variant: &str) -> String {
    match variant {
        "nominal" => "nominal camera model".into(),
        "literal" => "camera model f, T × 1.1 (literal)".into(),
        "consistent" => "camera model f, T × 1.1 (consistent)".into(),
        other => other.into(),
    }
}

/// Draw Fig. 4 from the Test 2 runs into `out_dir`; returns the files written.
pub fn draw_fig4(runs: &[PlotRun], out_dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for (row, law) in ["a", "b", "c"].iter().zip(LAWS) {
        // Nominal first: listed first, and drawn on top in the 3D panel.
        let mut of_law: Vec<&PlotRun> = runs.iter().filter(|r| r.law == law).collect();
        of_law.sort_by_key(|r| r.variant != "nominal");
        if of_law.is_empty() {
            continue;
        }
        let name = law_label(law);
        let overlay: Vec<_> =
            of_law.iter().map(|r| (*r, variant_look(&r.variant), variant_label(&r.variant))).collect();
        let file = out_dir.join(format!("fig4_1_image_{law}.png"));
        image_overlay(
            &file,
            &format!("Fig. 4({row}1) Test 2: {name} image trajectories, left camera"),
            &overlay,
        )?;
        files.push(file);
        let file = out_dir.join(format!("fig4_2_cartesian_3d_{law}.png"));
        cartesian_3d(
            &file,
            &format!("Fig. 4({row}2) Test 2: {name} marker-centre trajectory X_b"),
            &overlay,
        )?;
        files.push(file);
    }
    let drawn: Vec<&PlotRun> = runs.iter().filter(|r| LAWS.contains(&r.law.as_str())).collect();
    require("fig4", &drawn)?;
    Ok(files)
}
