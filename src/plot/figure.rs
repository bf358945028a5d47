//! Which paper figure a scenario has, which runs it draws, and drawing it.

use std::path::{Path, PathBuf};

use super::fig3::{self, draw_fig3};
use super::fig4::{self, draw_fig4};
use super::fig5::{self, draw_fig5};
use super::fig6::{self, draw_fig6};
use super::fig8::{self, draw_fig8};
use super::fig9::{self, draw_fig9};
use super::run::PlotRun;
use crate::error::{Error, Result};
use crate::record::Recording;

/// The figure of a scenario: `test1_large_motion` → Fig. 3, `test2_calibration_error` →
/// Fig. 4, `test3_local_minima` and `test3_found_local_minimum` → Fig. 5,
/// `test4_decoupling` → Fig. 6, `exp1_teach_execute` → Fig. 8, and the Experiment 2
/// scenarios of Fig. 9's panels → Fig. 9.
pub fn figure_of(scenario_name: &str) -> Option<u32> {
    match scenario_name {
        "test1_large_motion" => Some(3),
        "test2_calibration_error" => Some(4),
        s if fig5::SCENARIOS.iter().any(|(name, _, _)| *name == s) => Some(5),
        "test4_decoupling" => Some(6),
        "exp1_teach_execute" => Some(8),
        s if fig9::PANELS.iter().any(|(name, _, _)| *name == s) => Some(9),
        _ => None,
    }
}

/// Whether the figure of `scenario_name` draws the run `law`/`variant`, so a caller can
/// skip simulating (or reading) the others. Unknown scenarios want every run.
pub fn wants(scenario_name: &str, law: &str, variant: &str) -> bool {
    match figure_of(scenario_name) {
        Some(3) => fig3::LAWS.contains(&law) && variant == "nominal",
        Some(4) => fig4::LAWS.contains(&law),
        Some(5) => fig5::LAWS.contains(&law) && variant == "nominal",
        Some(6) => fig6::LAWS.contains(&law) && variant == "nominal",
        Some(8) => law == fig8::LAW && fig8::VARIANTS.contains(&variant),
        Some(9) => law == fig9::LAW && fig9::VARIANTS.contains(&variant),
        _ => true,
    }
}

/// Draw the figure of `scenario_name` (see [`figure_of`]) from its runs into `out_dir`
/// (created if missing); returns the files written.
///
/// Runs that estimated their cameras online also get [`super::calibration::file_name`]; a scenario
/// without a paper figure draws only that.
pub fn draw_all(scenario_name: &str, runs: &[Recording], out_dir: &Path) -> Result<Vec<PathBuf>> {
    if figure_of(scenario_name).is_none() && super::calibration::has_estimates(runs) {
        std::fs::create_dir_all(out_dir).map_err(|e| Error::Io { path: out_dir.to_path_buf(), cause: e })?;
        return super::calibration::draw_calibration(scenario_name, runs, out_dir);
    }
    let figure = figure_of(scenario_name).ok_or_else(|| Error::Plot {
        what: scenario_name.into(),
        reason:
            "no paper figure for this scenario (known: test1_large_motion, test2_calibration_error, \
                 test3_local_minima, test3_found_local_minimum, test4_decoupling, exp1_teach_execute, exp2_*)"
                .into(),
    })?;
    std::fs::create_dir_all(out_dir).map_err(|e| Error::Io { path: out_dir.to_path_buf(), cause: e })?;
    let estimates = super::calibration::draw_calibration(scenario_name, runs, out_dir)?;
    let runs: Vec<PlotRun> = runs.iter().map(PlotRun::new).collect();
    let runs = &runs[..];
    let mut files = match figure {
        3 => draw_fig3(runs, out_dir),
        4 => draw_fig4(runs, out_dir),
        5 => draw_fig5(scenario_name, runs, out_dir),
        6 => draw_fig6(runs, out_dir),
        8 => draw_fig8(runs, out_dir),
        _ => draw_fig9(scenario_name, runs, out_dir),
    }?;
    files.extend(estimates);
    Ok(files)
}
