//! A finished run together with what its recording says about it besides the trajectory.

use crate::scenario::Scenario;
use crate::sim::Trajectory;
use crate::vision::StereoRig;

/// What a recording's `vs6d-sim` metadata and calibration say besides the trajectory (law
/// and variant are the trajectory's own).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunMetadata {
    /// Scenario name.
    pub scenario: String,
    /// The scenario file's text.
    pub scenario_toml: String,
    /// The text of the file it includes, if any.
    pub include_toml: Option<String>,
    /// The program's version that made the run.
    pub crate_version: String,
    /// The source revision it was built from (`unknown` outside a git checkout).
    pub git_revision: String,
    /// The left camera's image size [width, height] (px), from its calibration; None when
    /// the recording carries no calibration.
    pub image_size_px: Option<[f64; 2]>,
}

impl RunMetadata {
    /// The metadata a recording of a run of `scenario`, seen by `rig`, would carry: for
    /// runs simulated and used at once (plotted) without a file in between.
    pub fn of_run(scenario: &Scenario, rig: &StereoRig, git_revision: &str) -> Self {
        Self {
            scenario: scenario.spec.name.clone(),
            scenario_toml: scenario.source.text.clone(),
            include_toml: scenario.include.as_ref().map(|i| i.text.clone()),
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: git_revision.to_string(),
            image_size_px: Some([rig.left.width as f64, rig.left.height as f64]),
        }
    }
}

/// One finished run: its trajectory and its metadata, whether read from a file or just
/// simulated.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The run.
    pub trajectory: Trajectory,
    /// What else is known of it.
    pub metadata: RunMetadata,
}
