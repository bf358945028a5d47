//! What a recording is made from.

use crate::robot::RobotModel;
use crate::safety::Safety;
use crate::scenario::Scenario;
use crate::sim::{RunSetup, Trajectory};
use crate::vision::{Marker, StereoRig};

/// What a recording is made from, all borrowed.
#[derive(Debug, Clone, Copy)]
pub struct RunRecordInput<'a> {
    /// The run.
    pub trajectory: &'a Trajectory,
    /// The robot the plant simulated (for the link frames).
    pub robot: &'a RobotModel,
    /// The true rig that made the images.
    pub rig: &'a StereoRig,
    /// The marker.
    pub marker: &'a Marker,
    /// Scenario name.
    pub scenario_name: &'a str,
    /// The scenario file's text.
    pub scenario_toml: &'a str,
    /// The text of the file it includes, if any.
    pub include_toml: Option<&'a str>,
    /// The URDF's text (attached as `robot.urdf`).
    pub urdf_text: &'a str,
    /// The source revision the program was built from (`git rev-parse HEAD`, or `unknown`).
    pub git_revision: &'a str,
    /// The run's safety fields, whose geometry `/scene` shows; None without.
    pub safety: Option<&'a Safety>,
}

impl<'a> RunRecordInput<'a> {
    /// The recording of `trajectory`, a run of `run` planned from `scenario`.
    pub fn for_run(
        trajectory: &'a Trajectory,
        run: &'a RunSetup,
        scenario: &'a Scenario,
        urdf_text: &'a str,
        git_revision: &'a str,
    ) -> Self {
        Self {
            trajectory,
            robot: &run.plant_model,
            rig: &run.true_rig,
            marker: &run.marker,
            scenario_name: &scenario.spec.name,
            scenario_toml: &scenario.source.text,
            include_toml: scenario.include.as_ref().map(|i| i.text.as_str()),
            urdf_text,
            git_revision,
            safety: run.safety.as_ref(),
        }
    }
}
